<launch>
  <!-- One simulator walking trial (included by the sim_*.test files): sim.launch (sim + ik + gait + attitude
       filter; separate processes, or nodelets with nodelet:=true), lockstep as fast as possible with a fixed seed,
       and the test node that restarts the sim, sends its command profile ahead of time (cmd_vel_stamped) and
       measures /sim/ground_truth. -->
  <arg name="test_name"/>
  <arg name="vx" default="0.0"/>
  <arg name="vy" default="0.0"/>
  <arg name="wz" default="0.0"/>
  <arg name="duration" default="6.0" doc="measured window [s] (after 2 s of settling)"/>
  <arg name="speed_tol" default="0.15"/>
  <arg name="terrain" default="flat" doc="flat or rough (1 cm bumps on a 5 degree slope, test/data/rough_slope.csv)"/>
  <arg name="seed" default="1"/>
  <arg name="gait" default="trot" doc="gait preset"/>
  <arg name="time_limit" default="600.0"/>
  <arg name="gait_overrides" default="" doc="optional YAML of gait parameters over gait.yaml"/>
  <arg name="sim_overrides" default="" doc="optional YAML of sim_node parameters over sim.yaml"/>
  <!-- Separate processes by default. With the stamped command schedule (quadruped_gait.trial) the driver no longer
       has to keep up with the nodelet loop: sim_forward_010 with nodelet:=true passed three times with the same
       figures as in processes (6.8 s wall vs 7.5 s); the other trials are not yet checked in nodelets. -->
  <arg name="nodelet" default="false" doc="sim, ik, gait, attitude as nodelets in one process (true) or processes"/>
  <arg name="expect" default="{}"
       doc="recorded figures and margins asserted by test_sim_walk.py, e.g. {expect_v_along: 0.095, margin_v: 0.003}"/>

  <include file="$(find quadruped_bringup)/launch/sim.launch">
    <arg name="real_time_factor" value="0.0"/>
    <arg name="lockstep" value="true"/>
    <arg name="gait_overrides" value="$(arg gait_overrides)"/>
    <arg name="gait" value="$(arg gait)"/>
    <arg name="nodelet" value="$(arg nodelet)"/>
    <arg name="tf" value="false"/>
  </include>
  <!-- Declared after the include, so these override sim.yaml. -->
  <param name="sim_node/physics/seed" value="$(arg seed)"/>
  <!-- Ground truth at every step (sim.yaml's ground_truth_rate): the test asserts a complete window. A Python
       recorder that falls behind 303 Hz no longer measures a wrong window: the window is chosen by stamp, the
       driver waits for its last sample, and sim_node's /sim/ground_truth queue is deep (10000). -->
  <!-- Identical runs on a loaded machine: wait (wall clock) rather than run a cycle without its inputs. -->
  <param name="sim_node/lockstep_timeout" value="2.0"/>
  <param name="gait_node/lockstep_imu_wait" value="1.5"/>
  <group if="$(eval terrain == 'rough')">
    <param name="sim_node/terrain/type" value="csv"/>
    <param name="sim_node/terrain/csv_file" value="$(find quadruped_bringup)/test/data/rough_slope.csv"/>
    <param name="sim_node/terrain/resolution" value="0.02"/>
  </group>
  <rosparam command="load" ns="sim_node" file="$(arg sim_overrides)" if="$(eval sim_overrides != '')"/>

  <test test-name="$(arg test_name)" pkg="quadruped_gait" type="test_sim_walk.py" time-limit="$(arg time_limit)">
    <param name="vx" value="$(arg vx)"/>
    <param name="vy" value="$(arg vy)"/>
    <param name="wz" value="$(arg wz)"/>
    <param name="duration" value="$(arg duration)"/>
    <param name="speed_tol" value="$(arg speed_tol)"/>
    <rosparam subst_value="true">$(arg expect)</rosparam>
  </test>
</launch>
