<?xml version="1.0"?>
<package format="3">
  <name>quadruped_assist</name>
  <version>0.1.0</version>
  <description>
    Force following for the transport assist: force_follower turns the handle load cell's force into a
    body velocity command (eq. 12 of the paper, and a virtual-mass admittance with dead-band, limits,
    a sway notch at 2/T and safety latches), command_mux merges teleop, follower and demo commands by
    priority and timeout under the /estop. ROS-free core library, nodes and nodelets.
  </description>
  <maintainer email="dev@quadruped-assist.invalid">Quadruped assist developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>

  <depend>diagnostic_msgs</depend>
  <depend>diagnostic_updater</depend>
  <depend>geometry_msgs</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>quadruped_common</depend>
  <depend>quadruped_msgs</depend>
  <depend>roscpp</depend>
  <depend>std_msgs</depend>
  <depend>std_srvs</depend>

  <test_depend>rosgraph_msgs</test_depend>
  <test_depend>rospy</test_depend>
  <test_depend>rostest</test_depend>

  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>
