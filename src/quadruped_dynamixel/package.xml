<?xml version="1.0"?>
<package format="3">
  <name>quadruped_dynamixel</name>
  <version>0.1.0</version>
  <description>
    Dynamixel Protocol 2.0 bus driver for the quadruped's 12 XM430-W210 servos: a ROS-free core (packets, CRC,
    byte stuffing, Sync/Fast Sync/Bulk Read, Sync Write, Linux serial port), dynamixel_node and the
    quadruped_dynamixel/DynamixelNodelet nodelet (/joint_states at the bus rate, /joint_commands, safety,
    diagnostics), setup and calibration tools, and a ROS-free bus emulator on a pseudo-terminal.
  </description>
  <maintainer email="dev@quadruped-assist.invalid">Quadruped assist developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>

  <depend>diagnostic_msgs</depend>
  <depend>diagnostic_updater</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>quadruped_common</depend>
  <depend>roscpp</depend>
  <depend>sensor_msgs</depend>
  <depend>std_msgs</depend>
  <depend>std_srvs</depend>
  <depend>urdf</depend>
  <depend>yaml-cpp</depend>

  <test_depend>quadruped_description</test_depend>
  <test_depend>rostest</test_depend>
  <test_depend>rospy</test_depend>

  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>
