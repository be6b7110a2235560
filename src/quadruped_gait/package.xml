<?xml version="1.0"?>
<package format="3">
  <name>quadruped_gait</name>
  <version>0.1.0</version>
  <description>Trot gait of the quadruped (paper section 3): pattern generator, foot trajectories, heading correction and gait odometry in a ROS-free core; gait_node and the same class as a nodelet.</description>
  <maintainer email="dev@quadruped-assist.invalid">Quadruped assist developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>

  <depend>diagnostic_updater</depend>
  <depend>dynamic_reconfigure</depend>
  <depend>eigen</depend>
  <depend>geometry_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>quadruped_common</depend>
  <depend>quadruped_ik</depend>
  <depend>quadruped_msgs</depend>
  <depend>roscpp</depend>
  <depend>roslib</depend>
  <depend>sensor_msgs</depend>
  <depend>std_msgs</depend>
  <depend>std_srvs</depend>
  <depend>tf2_ros</depend>
  <depend>visualization_msgs</depend>

  <exec_depend>quadruped_description</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>rospy</exec_depend>

  <test_depend>python3-yaml</test_depend>
  <test_depend>rosgraph</test_depend>
  <test_depend>rosmaster</test_depend>
  <test_depend>rosunit</test_depend>
  <test_depend>tf2_msgs</test_depend>

  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>
