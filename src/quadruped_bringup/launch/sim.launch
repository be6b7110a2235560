<launch>
  <!-- The simulated robot: ODE sim_node (same topics as the real robot), robot_state_publisher, and rviz
       if asked. Runs headless by default (no display needed). All parameters: config/sim.yaml.
       With controller:=true (default) also ik_node + gait_node + attitude_node: the robot stands up and waits for /cmd_vel
       (demo:=true drives a scripted walk; or rosrun quadruped_gait teleop_key.py in another terminal). -->
  <arg name="rviz" default="false" doc="start rviz (needs a display)"/>
  <arg name="lockstep" default="true" doc="step in lockstep with /joint_commands (while a controller publishes)"/>
  <arg name="real_time_factor" default="1.0" doc="sim speed cap in sim s per wall s; 0: as fast as possible"/>
  <arg name="config" default="$(find quadruped_bringup)/config/sim.yaml" doc="simulator parameters"/>
  <arg name="model" default="$(find quadruped_description)/urdf/quadruped.urdf" doc="URDF file"/>
  <arg name="controller" default="true" doc="run ik_node + gait_node (stand, then walk on /cmd_vel)"/>
  <arg name="gait" default="trot" doc="gait preset of config/gait.yaml: trot, walk, pace"/>
  <arg name="gait_config" default="$(find quadruped_bringup)/config/gait.yaml" doc="gait parameters"/>
  <arg name="gait_overrides" default="" doc="optional YAML of gait parameters loaded over gait_config"/>
  <arg name="imu_from_truth" default="false"
       doc="heading for the gait from the simulator's true attitude instead of the attitude filter (debugging)"/>
  <arg name="demo" default="false" doc="scripted /cmd_vel demo (forward, turn, sideways, back, stop)"/>

  <param name="/use_sim_time" value="true"/>
  <param name="robot_description" textfile="$(arg model)"/>

  <node name="sim_node" pkg="quadruped_sim" type="sim_node" output="screen" required="true">
    <rosparam command="load" file="$(arg config)"/>
    <rosparam param="initial/joints" command="load" file="$(find quadruped_description)/config/nominal_stance.yaml"/>
    <param name="lockstep" value="$(arg lockstep)"/>
    <param name="real_time_factor" value="$(arg real_time_factor)"/>
  </node>
  <node name="robot_state_publisher" pkg="robot_state_publisher" type="robot_state_publisher"/>

  <group if="$(arg controller)">
    <node name="ik_node" pkg="quadruped_ik" type="ik_node" output="screen">
      <rosparam command="load" file="$(find quadruped_bringup)/config/ik.yaml"/>
    </node>
    <include file="$(find quadruped_gait)/launch/gait.launch">
      <arg name="config" value="$(arg gait_config)"/>
      <arg name="overrides" value="$(arg gait_overrides)"/>
      <arg name="gait" value="$(arg gait)"/>
      <arg name="lockstep" value="$(arg lockstep)"/>
    </include>
    <node name="ground_truth_to_imu" pkg="quadruped_gait" type="ground_truth_to_imu.py" if="$(arg imu_from_truth)"/>
    <!-- The attitude filter on the simulated MPU-9250 (/imu/data_raw, one sample per control cycle). -->
    <include file="$(find quadruped_bringup)/launch/attitude.launch" unless="$(arg imu_from_truth)">
      <arg name="driver" value="false"/>
      <arg name="expected_rate" value="300.0"/>
    </include>
    <node name="demo_walk" pkg="quadruped_gait" type="demo_walk.py" output="screen" if="$(arg demo)"/>
  </group>
  <node name="rviz" pkg="rviz" type="rviz" args="-d $(find quadruped_description)/rviz/quadruped.rviz" if="$(arg rviz)"
        required="false"/>
</launch>
