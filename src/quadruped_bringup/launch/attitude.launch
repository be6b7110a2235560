<launch>
  <!-- IMU chain: mpu9250_node (robot) and the attitude filter (node or nodelet). In sim, sim_node
       publishes /imu/data_raw and /imu/mag: driver:=false. -->
  <arg name="driver" default="true" doc="start mpu9250_node (false when sim_node provides the IMU)"/>
  <arg name="i2c_device" default="/dev/i2c-1" doc="i2c-dev adapter; 'sim' for the simulated register map"/>
  <arg name="calibration_file" default="" doc="calibration YAML from calibrate_imu (overrides mpu9250.yaml)"/>
  <arg name="use_mag" default="false" doc="magnetometer yaw in the filter"/>
  <arg name="expected_rate" default="200.0" doc="rate of /imu/data_raw [Hz] (sim: its IMU rate)"/>
  <arg name="manager" default="" doc="nodelet manager to load the filter into; empty: its own process"/>

  <node if="$(arg driver)" pkg="quadruped_attitude" type="mpu9250_node" name="mpu9250_node" output="screen">
    <rosparam command="load" file="$(find quadruped_bringup)/config/mpu9250.yaml"/>
    <rosparam if="$(eval calibration_file != '')" command="load" file="$(arg calibration_file)"/>
    <param name="i2c_device" value="$(arg i2c_device)"/>
  </node>

  <node if="$(eval manager == '')" pkg="quadruped_attitude" type="attitude_node" name="attitude_node"
        output="screen">
    <rosparam command="load" file="$(find quadruped_bringup)/config/attitude.yaml"/>
    <param name="use_mag" value="$(arg use_mag)"/>
    <param name="expected_rate" value="$(arg expected_rate)"/>
  </node>
  <node unless="$(eval manager == '')" pkg="nodelet" type="nodelet" name="attitude_node"
        args="load quadruped_attitude/AttitudeNodelet $(arg manager)" output="screen">
    <rosparam command="load" file="$(find quadruped_bringup)/config/attitude.yaml"/>
    <param name="use_mag" value="$(arg use_mag)"/>
    <param name="expected_rate" value="$(arg expected_rate)"/>
  </node>
</launch>
