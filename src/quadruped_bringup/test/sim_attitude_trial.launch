<launch>
  <!-- Simulator trial with the attitude filter in the loop (included by the sim_*.test files): sim.launch
       (lockstep as fast as possible, fixed seed, sim.yaml's calibrated MPU-9250) with ik, gait and
       attitude_node; separate processes, or nodelets with nodelet:=true. -->
  <arg name="test_name"/>
  <arg name="mode" doc="accuracy (60 s trot with turns) or fig7 (yaw torque pulse while walking straight)"/>
  <arg name="heading_correction" default="true"/>
  <arg name="seed" default="1"/>
  <arg name="torques" default="[1.5, 3.0, 3.5]" doc="fig7: yaw torques of the pulses, one after another [N m]"/>
  <arg name="pulse_duration" default="0.3" doc="fig7: duration of each pulse [s]"/>
  <arg name="time_limit" default="900.0"/>
  <!-- Separate processes by default. With the stamped command schedule (quadruped_gait.trial) the driver no longer
       has to keep up with the nodelet loop: sim_forward_010 with nodelet:=true passed three times with the same
       figures as in processes (6.8 s wall vs 7.5 s); the other trials are not yet checked in nodelets. -->
  <arg name="nodelet" default="false" doc="sim, ik, gait, attitude as nodelets in one process (true) or processes"/>
  <arg name="expect" default="{}" doc="recorded figures and margins asserted by test_sim_attitude.py"/>
  <arg name="uncalibrated" default="false"
       doc="an uncalibrated zero-rate offset (about 1 deg/s) instead of calibrate_imu's residual"/>

  <include file="$(find quadruped_bringup)/launch/sim.launch">
    <arg name="real_time_factor" value="0.0"/>
    <arg name="lockstep" value="true"/>
    <arg name="nodelet" value="$(arg nodelet)"/>
    <arg name="tf" value="false"/>
  </include>
  <!-- Declared after the include, so these override sim.yaml and gait.yaml. -->
  <param name="sim_node/physics/seed" value="$(arg seed)"/>
  <!-- Ground truth at every step (sim.yaml's ground_truth_rate): the test asserts a complete window. A Python
       recorder that falls behind 303 Hz no longer measures a wrong window: the window is chosen by stamp, the
       driver waits for its last sample, and sim_node's /sim/ground_truth queue is deep (10000). -->
  <!-- Identical runs on a loaded machine: wait (wall clock) rather than step without the commands. -->
  <param name="sim_node/lockstep_timeout" value="2.0"/>
  <rosparam command="load" ns="gait_node" file="$(find quadruped_bringup)/test/lockstep_trial.yaml"/>
  <!-- The filter has to learn this offset at the first rest (the test stands 4 s before walking). -->
  <param if="$(arg uncalibrated)" name="sim_node/imu/gyro_bias_initial_std" value="0.02"/>
  <param name="gait_node/heading_correction" value="$(arg heading_correction)"/>

  <test test-name="$(arg test_name)" pkg="quadruped_attitude" type="test_sim_attitude.py"
        time-limit="$(arg time_limit)">
    <param name="mode" value="$(arg mode)"/>
    <param name="heading_correction" value="$(arg heading_correction)"/>
    <rosparam param="torques" subst_value="true">$(arg torques)</rosparam>
    <param name="pulse_duration" value="$(arg pulse_duration)"/>
    <rosparam subst_value="true">$(arg expect)</rosparam>
  </test>
</launch>
