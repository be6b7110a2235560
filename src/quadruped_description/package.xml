<?xml version="1.0"?>
<package format="3">
  <name>quadruped_description</name>
  <version>0.1.0</version>
  <description>URDF of the transport-assist quadruped (12 DYNAMIXEL XM430-W210-R joints), rviz config and display.launch.</description>
  <maintainer email="dev@quadruped-assist.invalid">Quadruped assist developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>

  <exec_depend>robot_state_publisher</exec_depend>
  <exec_depend>joint_state_publisher</exec_depend>
  <exec_depend>joint_state_publisher_gui</exec_depend>
  <exec_depend>rviz</exec_depend>
  <exec_depend>roslaunch</exec_depend>

  <test_depend>rostest</test_depend>
  <test_depend>urdfdom</test_depend>
  <test_depend>kdl_parser</test_depend>
  <test_depend>orocos_kdl</test_depend>
  <test_depend>eigen</test_depend>
  <test_depend>rospy</test_depend>
  <test_depend>tf2_ros</test_depend>
  <test_depend>yaml-cpp</test_depend>
  <test_depend>sensor_msgs</test_depend>
</package>
