<?xml version="1.0"?>
<package format="3">
  <name>quadruped_attitude</name>
  <version>0.1.0</version>
  <description>MPU-9250 / AK8963 driver (Linux i2c-dev, simulated register map for tests) and an error-state Kalman attitude filter (orientation quaternion and gyro bias) for the quadruped: mpu9250_node, attitude_node (also a nodelet), calibrate_imu.</description>
  <maintainer email="dev@quadruped-assist.invalid">Quadruped assist developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>

  <depend>diagnostic_msgs</depend>
  <depend>diagnostic_updater</depend>
  <depend>dynamic_reconfigure</depend>
  <depend>eigen</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>quadruped_common</depend>
  <depend>roscpp</depend>
  <depend>sensor_msgs</depend>

  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>rosbag</exec_depend>
  <exec_depend>roslaunch</exec_depend>
  <exec_depend>rospy</exec_depend>

  <test_depend>geometry_msgs</test_depend>
  <test_depend>gtest</test_depend>
  <test_depend>nav_msgs</test_depend>
  <test_depend>quadruped_gait</test_depend>
  <test_depend>quadruped_msgs</test_depend>
  <test_depend>rostest</test_depend>
  <test_depend>std_msgs</test_depend>

  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>
