<launch>
  <!-- Shows the robot model: robot_state_publisher + joint_state_publisher (+ rviz).
       rviz:=false runs without a display (servers, tests); gui:=true gives joint sliders. -->
  <arg name="rviz" default="true" doc="start rviz (needs a display)"/>
  <arg name="gui" default="false" doc="joint_state_publisher_gui sliders instead of the fixed nominal stance"/>
  <arg name="model" default="$(find quadruped_description)/urdf/quadruped.urdf" doc="URDF file"/>

  <param name="robot_description" textfile="$(arg model)"/>

  <node name="joint_state_publisher" pkg="joint_state_publisher" type="joint_state_publisher" unless="$(arg gui)">
    <!-- Nominal stance (body 0.15 m above the ground), as documented in the URDF. -->
    <rosparam param="zeros" command="load" file="$(find quadruped_description)/config/nominal_stance.yaml"/>
    <param name="rate" value="20"/>
  </node>
  <node name="joint_state_publisher_gui" pkg="joint_state_publisher_gui" type="joint_state_publisher_gui" if="$(arg gui)"/>
  <node name="robot_state_publisher" pkg="robot_state_publisher" type="robot_state_publisher"/>
  <node name="rviz" pkg="rviz" type="rviz" args="-d $(find quadruped_description)/rviz/quadruped.rviz" if="$(arg rviz)"
        required="false"/>
</launch>
