<?xml version="1.0"?>
<package format="3">
  <name>quadruped_sim</name>
  <version>0.1.0</version>
  <description>
    Headless ODE simulator of the quadruped (replaces Gazebo): the robot from robot_description, XM430 servo
    models, IMU, load cell, terrain, a human pushing the handle, lockstep with the control chain. sim_node
    publishes the same topics as the real robot.
  </description>
  <maintainer email="dev@quadruped-assist.invalid">Quadruped assist developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <buildtool_depend>pkg-config</buildtool_depend>

  <depend>diagnostic_msgs</depend>
  <depend>diagnostic_updater</depend>
  <depend>eigen</depend>
  <depend>geometry_msgs</depend>
  <depend>libode-dev</depend>
  <depend>nav_msgs</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>quadruped_common</depend>
  <depend>quadruped_dynamixel</depend>
  <depend>quadruped_loadcell</depend>
  <depend>quadruped_msgs</depend>
  <depend>rosgraph_msgs</depend>
  <depend>roscpp</depend>
  <depend>sensor_msgs</depend>
  <depend>std_msgs</depend>
  <depend>std_srvs</depend>
  <depend>urdfdom</depend>
  <!-- sim_benchmark and the tests read nominal_stance.yaml -->
  <build_depend>yaml-cpp</build_depend>

  <!-- The node's rostests need quadruped_bringup's sim.yaml, so they live in quadruped_bringup/test
       (bringup depends on this package, not the other way round). -->
  <exec_depend>quadruped_description</exec_depend>
  <exec_depend>robot_state_publisher</exec_depend>
  <exec_depend>rospy</exec_depend>

  <test_depend>kdl_parser</test_depend>
  <test_depend>quadruped_description</test_depend>
  <test_depend>orocos_kdl</test_depend>
  <test_depend>rostest</test_depend>
  <test_depend>tf2_ros</test_depend>

  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>
