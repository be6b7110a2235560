<launch>
  <!-- IMU chain: mpu9250_node (robot) and the attitude filter (node or nodelet). In sim, sim_node
       publishes /imu/data_raw and /imu/mag: driver:=false. -->
  <arg name="driver" default="true" doc="start mpu9250_node (false when sim_node provides the IMU)"/>
  <arg name="i2c_device" default="" doc="i2c-dev adapter; 'sim' for the simulated register map; empty: the node's default"/>
  <arg name="calibration_file" default="" doc="calibration YAML from calibrate_imu (overrides mpu9250.yaml)"/>
  <!-- Empty: the node's default (AttitudeFilterParams / AttitudeRos; documented in config/attitude.yaml). -->
  <arg name="use_mag" default="" doc="magnetometer yaw in the filter (true/false); empty: the filter's default"/>
  <arg name="expected_rate" default="" doc="rate of /imu/data_raw [Hz] (sim: its IMU rate); empty: the node's default"/>
  <arg name="manager" default="" doc="nodelet manager to load the filter into; empty: its own process"/>

  <node if="$(arg driver)" pkg="quadruped_attitude" type="mpu9250_node" name="mpu9250_node" output="screen">
    <rosparam command="load" file="$(find quadruped_bringup)/config/mpu9250.yaml"/>
    <rosparam if="$(eval calibration_file != '')" command="load" file="$(arg calibration_file)"/>
    <param if="$(eval i2c_device != '')" name="i2c_device" value="$(arg i2c_device)"/>
  </node>

  <node if="$(eval manager == '')" pkg="quadruped_attitude" type="attitude_node" name="attitude_node"
        output="screen">
    <rosparam command="load" file="$(find quadruped_bringup)/config/attitude.yaml"/>
    <param if="$(eval use_mag != '')" name="use_mag" type="bool" value="$(arg use_mag)"/>
    <param if="$(eval expected_rate != '')" name="expected_rate" type="double" value="$(arg expected_rate)"/>
  </node>
  <node unless="$(eval manager == '')" pkg="nodelet" type="nodelet" name="attitude_node"
        args="load quadruped_attitude/AttitudeNodelet $(arg manager)" output="screen">
    <rosparam command="load" file="$(find quadruped_bringup)/config/attitude.yaml"/>
    <param if="$(eval use_mag != '')" name="use_mag" type="bool" value="$(arg use_mag)"/>
    <param if="$(eval expected_rate != '')" name="expected_rate" type="double" value="$(arg expected_rate)"/>
  </node>
</launch>
