<?xml version="1.0"?>
<package format="3">
  <name>quadruped_estimation</name>
  <version>0.1.0</version>
  <description>
    Leg odometry of the quadruped: body velocity from the stance feet (KDL forward kinematics and
    Jacobian of the measured joints, IMU rate and attitude) fused with the IMU acceleration in a
    Kalman filter on position and velocity, with slip gating. leg_odometry_node / the
    quadruped_estimation/LegOdometryNodelet publish /odom and tf odom -> base_link.
  </description>
  <maintainer email="dev@quadruped-assist.invalid">Quadruped assist developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>

  <depend>diagnostic_msgs</depend>
  <depend>diagnostic_updater</depend>
  <depend>eigen</depend>
  <depend>geometry_msgs</depend>
  <depend>kdl_parser</depend>
  <depend>nav_msgs</depend>
  <depend>nodelet</depend>
  <depend>orocos_kdl</depend>
  <depend>pluginlib</depend>
  <depend>quadruped_common</depend>
  <depend>quadruped_ik</depend>
  <depend>quadruped_msgs</depend>
  <depend>roscpp</depend>
  <depend>sensor_msgs</depend>
  <depend>tf2_ros</depend>
  <depend>urdf</depend>

  <test_depend>quadruped_description</test_depend>
  <test_depend>quadruped_gait</test_depend>
  <test_depend>rospy</test_depend>
  <test_depend>rostest</test_depend>

  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>
