<?xml version="1.0"?>
<package format="3">
  <name>quadruped_bringup</name>
  <version>0.1.0</version>
  <description>Launch files (robot, simulator, recording, replay) and every parameter YAML of the quadruped stack.</description>
  <maintainer email="dev@quadruped-assist.invalid">Quadruped assist developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>

  <exec_depend>nodelet</exec_depend>
  <exec_depend>quadruped_assist</exec_depend>
  <exec_depend>quadruped_attitude</exec_depend>
  <exec_depend>quadruped_description</exec_depend>
  <exec_depend>quadruped_dynamixel</exec_depend>
  <exec_depend>quadruped_estimation</exec_depend>
  <exec_depend>quadruped_gait</exec_depend>
  <exec_depend>quadruped_ik</exec_depend>
  <exec_depend>quadruped_loadcell</exec_depend>
  <exec_depend>quadruped_sim</exec_depend>
  <exec_depend>robot_state_publisher</exec_depend>
  <exec_depend>rviz</exec_depend>
  <exec_depend>roslaunch</exec_depend>
  <!-- record.launch, replay.launch and their scripts -->
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>python3-psutil</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>rosbag</exec_depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>std_msgs</exec_depend>

  <test_depend>rostest</test_depend>
  <test_depend>rosnode</test_depend>
  <test_depend>diagnostic_msgs</test_depend>
  <test_depend>dynamic_reconfigure</test_depend>
  <test_depend>quadruped_msgs</test_depend>
</package>
