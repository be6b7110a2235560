<launch>
  <!-- The simulated robot: ODE sim_node (same topics as the real robot), robot_state_publisher, and rviz
       if asked. Runs headless by default (no display needed). All parameters: config/sim.yaml. -->
  <arg name="rviz" default="false" doc="start rviz (needs a display)"/>
  <arg name="lockstep" default="true" doc="step in lockstep with /joint_commands (while a controller publishes)"/>
  <arg name="real_time_factor" default="1.0" doc="sim speed cap in sim s per wall s; 0: as fast as possible"/>
  <arg name="config" default="$(find quadruped_bringup)/config/sim.yaml" doc="simulator parameters"/>
  <arg name="model" default="$(find quadruped_description)/urdf/quadruped.urdf" doc="URDF file"/>

  <param name="/use_sim_time" value="true"/>
  <param name="robot_description" textfile="$(arg model)"/>

  <node name="sim_node" pkg="quadruped_sim" type="sim_node" output="screen" required="true">
    <rosparam command="load" file="$(arg config)"/>
    <rosparam param="initial/joints" command="load" file="$(find quadruped_description)/config/nominal_stance.yaml"/>
    <param name="lockstep" value="$(arg lockstep)"/>
    <param name="real_time_factor" value="$(arg real_time_factor)"/>
  </node>
  <node name="robot_state_publisher" pkg="robot_state_publisher" type="robot_state_publisher"/>
  <node name="rviz" pkg="rviz" type="rviz" args="-d $(find quadruped_description)/rviz/quadruped.rviz" if="$(arg rviz)"
        required="false"/>
</launch>
