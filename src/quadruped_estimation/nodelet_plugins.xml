<library path="lib/libquadruped_estimation_nodelet">
  <class name="quadruped_estimation/LegOdometryNodelet" type="quadruped_estimation::LegOdometryNodelet"
         base_class_type="nodelet::Nodelet">
    <description>Leg odometry: /joint_states + /imu/data + /gait/state to /odom and tf (same class as leg_odometry_node).</description>
  </class>
</library>
