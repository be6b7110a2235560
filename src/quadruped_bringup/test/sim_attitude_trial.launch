<launch>
  <!-- Simulator trial with the attitude filter in the loop (included by the sim_*.test files):
       sim (lockstep, fixed seed, MPU-9250 noise) + ik + gait + attitude_node on the simulated IMU. -->
  <arg name="test_name"/>
  <arg name="mode" doc="accuracy (60 s trot with turns) or fig7 (yaw torque pulse while walking straight)"/>
  <arg name="heading_correction" default="true"/>
  <arg name="seed" default="1"/>
  <arg name="torques" default="[1.5, 3.0, 3.5]" doc="fig7: yaw torques of the pulses, one after another [N m]"/>
  <arg name="pulse_duration" default="0.3" doc="fig7: duration of each pulse [s]"/>
  <arg name="time_limit" default="900.0"/>
  <arg name="expect" default="{}" doc="recorded figures and margins asserted by test_sim_attitude.py"/>

  <param name="use_sim_time" value="true"/>
  <param name="robot_description" textfile="$(find quadruped_description)/urdf/quadruped.urdf"/>

  <node name="sim_node" pkg="quadruped_sim" type="sim_node" output="screen" required="true">
    <rosparam command="load" file="$(find quadruped_bringup)/config/sim.yaml"/>
    <param name="lockstep" value="true"/>
    <param name="real_time_factor" value="0.0"/>
    <!-- Identical runs on a loaded machine: wait (wall clock) rather than step without the commands. -->
    <param name="lockstep_timeout" value="2.0"/>
    <param name="physics/seed" value="$(arg seed)"/>
    <!-- An uncalibrated zero-rate offset (about 1 deg/s): the filter has to learn it at the first rest. -->
    <param name="imu/gyro_bias_initial_std" value="0.02"/>
    <rosparam command="load" ns="initial/joints" file="$(find quadruped_description)/config/nominal_stance.yaml"/>
  </node>
  <node name="ik_node" pkg="quadruped_ik" type="ik_node" output="screen">
    <rosparam command="load" file="$(find quadruped_bringup)/config/ik.yaml"/>
  </node>
  <include file="$(find quadruped_gait)/launch/gait.launch">
    <arg name="config" value="$(find quadruped_bringup)/config/gait.yaml"/>
    <arg name="lockstep" value="true"/>
    <arg name="overrides" value="$(find quadruped_bringup)/test/lockstep_trial.yaml"/>
  </include>
  <param name="gait_node/heading_correction" value="$(arg heading_correction)"/>
  <include file="$(find quadruped_bringup)/launch/attitude.launch">
    <arg name="driver" value="false"/>
    <arg name="expected_rate" value="300.0"/>
  </include>

  <test test-name="$(arg test_name)" pkg="quadruped_attitude" type="test_sim_attitude.py"
        time-limit="$(arg time_limit)">
    <param name="mode" value="$(arg mode)"/>
    <param name="heading_correction" value="$(arg heading_correction)"/>
    <rosparam param="torques" subst_value="true">$(arg torques)</rosparam>
    <param name="pulse_duration" value="$(arg pulse_duration)"/>
    <rosparam subst_value="true">$(arg expect)</rosparam>
  </test>
</launch>
