<launch>
  <!-- The servo bus of the real robot: dynamixel_node with config/dynamixel.yaml (port, baud, mapping).
       nodelet:=true loads it as quadruped_dynamixel/DynamixelNodelet into manager:=<name> instead. -->
  <arg name="config" default="$(find quadruped_bringup)/config/dynamixel.yaml" doc="driver parameters and mapping"/>
  <arg name="port" default="/dev/ttyDXL" doc="serial device of the bus"/>
  <arg name="model" default="$(find quadruped_description)/urdf/quadruped.urdf" doc="URDF (joint limits)"/>
  <arg name="overrides" default="" doc="optional YAML loaded over config (robot.launch emulate:=true)"/>
  <arg name="nodelet" default="false" doc="run as a nodelet in manager"/>
  <arg name="manager" default="robot_manager" doc="nodelet manager name (with nodelet:=true)"/>

  <param name="robot_description" textfile="$(arg model)"/>
  <node unless="$(arg nodelet)" name="dynamixel_node" pkg="quadruped_dynamixel" type="dynamixel_node" output="screen">
    <rosparam command="load" file="$(arg config)"/>
    <rosparam if="$(eval overrides != '')" command="load" file="$(arg overrides)"/>
    <param name="port" value="$(arg port)"/>
  </node>
  <node if="$(arg nodelet)" name="dynamixel_node" pkg="nodelet" type="nodelet" output="screen"
        args="load quadruped_dynamixel/DynamixelNodelet $(arg manager)">
    <rosparam command="load" file="$(arg config)"/>
    <rosparam if="$(eval overrides != '')" command="load" file="$(arg overrides)"/>
    <param name="port" value="$(arg port)"/>
  </node>
</launch>
