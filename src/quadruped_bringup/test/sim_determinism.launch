<launch>
  <!-- Identical runs (quadruped_gait README): the whole loop in lockstep as fast as possible, run twice by the
       test node (the second time beside a CPU hog and a second simulated robot on its own master), which asserts
       bit-identical /sim/ground_truth. nodelet:=true runs ik, gait and the attitude filter as nodelets in one
       manager (sim_node stays a process). -->
  <arg name="test_name"/>
  <arg name="nodelet" default="false"/>
  <arg name="seed" default="1"/>
  <arg name="time_limit" default="600.0"/>

  <param name="use_sim_time" value="true"/>
  <param name="robot_description" textfile="$(find quadruped_description)/urdf/quadruped.urdf"/>
  <node name="sim_node" pkg="quadruped_sim" type="sim_node" output="screen" required="true">
    <rosparam command="load" file="$(find quadruped_bringup)/config/sim.yaml"/>
    <rosparam command="load" ns="initial/joints" file="$(find quadruped_description)/config/nominal_stance.yaml"/>
    <param name="lockstep" value="true"/>
    <param name="real_time_factor" value="0.0"/>
    <!-- Identical runs on a loaded machine: wait (wall clock) rather than step without the commands; the run
         beside a CPU hog and a second robot stalled a process for over 2 s once (a step without its command). -->
    <param name="lockstep_timeout" value="10.0"/>
    <param name="physics/seed" value="$(arg seed)"/>
    <param name="imu/gyro_bias_initial_std" value="0.02"/>
  </node>
  <node if="$(arg nodelet)" name="quadruped_manager" pkg="nodelet" type="nodelet" args="manager" output="screen"/>
  <node unless="$(arg nodelet)" name="ik_node" pkg="quadruped_ik" type="ik_node" output="screen">
    <rosparam command="load" file="$(find quadruped_bringup)/config/ik.yaml"/>
  </node>
  <node if="$(arg nodelet)" name="ik_node" pkg="nodelet" type="nodelet" args="load quadruped_ik/IkNodelet quadruped_manager"
        output="screen">
    <rosparam command="load" file="$(find quadruped_bringup)/config/ik.yaml"/>
  </node>
  <include file="$(find quadruped_gait)/launch/gait.launch">
    <arg name="config" value="$(find quadruped_bringup)/config/gait.yaml"/>
    <arg name="lockstep" value="true"/>
    <arg name="overrides" value="$(find quadruped_bringup)/test/lockstep_trial.yaml"/>
    <arg name="nodelet" value="$(arg nodelet)"/>
  </include>
  <!-- The same for a cycle's /imu/data (below the simulator's bound). -->
  <param name="gait_node/lockstep_imu_wait" value="8.0"/>
  <include file="$(find quadruped_bringup)/launch/attitude.launch">
    <arg name="driver" value="false"/>
    <arg name="expected_rate" value="300.0"/>
    <arg name="manager" value="quadruped_manager" if="$(arg nodelet)"/>
  </include>

  <test test-name="$(arg test_name)" pkg="quadruped_gait" type="test_sim_determinism.py" time-limit="$(arg time_limit)">
    <param name="nodelet" value="$(arg nodelet)"/>
  </test>
</launch>
