<?xml version="1.0"?>
<package format="3">
  <name>quadruped_attitude</name>
  <version>0.1.0</version>
  <description>MPU-9250 / AK8963 driver (Linux i2c-dev) and an error-state Kalman attitude filter (orientation and gyro bias) for the quadruped.</description>
  <maintainer email="dev@quadruped-assist.invalid">Quadruped assist developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>

  <depend>diagnostic_msgs</depend>
  <depend>diagnostic_updater</depend>
  <depend>eigen</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>roscpp</depend>
  <depend>sensor_msgs</depend>

  <test_depend>gtest</test_depend>
</package>
