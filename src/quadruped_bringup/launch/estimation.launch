<launch>
  <!-- State estimation: the one publisher of /odom and tf odom -> base_link.
       odometry:=legs (default): leg_odometry_node (quadruped_estimation, leg kinematics + IMU in a Kalman filter);
       gait_node's tf is switched off (include this file after gait.launch, so that the override wins).
       odometry:=command: gait_node's commanded-velocity odometry stays the publisher, nothing is started here.
       gait_node's own /odom topic cannot be switched off: the including file remaps it (to gait/odom) for legs.
       Needs robot_description, /joint_states, /imu/data (attitude filter) and /gait/state. -->
  <arg name="odometry" default="legs" doc="legs or command"/>
  <arg name="config" default="$(find quadruped_bringup)/config/estimation.yaml" doc="estimator parameters"/>
  <arg name="odom_topic" default="odom"
       doc="topic of the leg odometry (odom_legs when gait_node still publishes /odom, e.g. for a comparison)"/>
  <arg name="publish_tf" default="true" doc="leg odometry broadcasts tf odom -> base_link"/>
  <arg name="nodelet" default="false" doc="load as a nodelet into the manager named by the manager arg"/>
  <arg name="manager" default="quadruped_manager" doc="nodelet manager name"/>

  <group if="$(eval odometry == 'legs')">
    <param name="gait_node/publish_tf" value="false" if="$(arg publish_tf)"/>
    <node name="leg_odometry" pkg="quadruped_estimation" type="leg_odometry_node" output="screen"
          unless="$(arg nodelet)">
      <rosparam command="load" file="$(arg config)"/>
      <param name="publish_tf" value="$(arg publish_tf)"/>
      <remap from="odom" to="$(arg odom_topic)"/>
    </node>
    <node name="leg_odometry" pkg="nodelet" type="nodelet" output="screen" if="$(arg nodelet)"
          args="load quadruped_estimation/LegOdometryNodelet $(arg manager)">
      <rosparam command="load" file="$(arg config)"/>
      <param name="publish_tf" value="$(arg publish_tf)"/>
      <remap from="odom" to="$(arg odom_topic)"/>
    </node>
  </group>
</launch>
