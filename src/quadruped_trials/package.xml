<?xml version="1.0"?>
<package format="3">
  <name>quadruped_trials</name>
  <version>0.1.0</version>
  <description>Trials of the quadruped from rosbags: record metadata, offline analysis (metrics JSON, plots, HTML report),
    attitude-filter replay, and parameter sweeps of simulated trials on Dask.</description>
  <maintainer email="dev@quadruped-assist.invalid">Quadruped assist developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <buildtool_depend condition="$ROS_PYTHON_VERSION == 3">python3-setuptools</buildtool_depend>

  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>quadruped_attitude</exec_depend>
  <exec_depend>quadruped_bringup</exec_depend>
  <exec_depend>quadruped_gait</exec_depend>
  <exec_depend>quadruped_msgs</exec_depend>
  <exec_depend>rosbag</exec_depend>
  <exec_depend>rosgraph</exec_depend>
  <exec_depend>roslaunch</exec_depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>rosout</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-rospkg</exec_depend>
  <exec_depend>python3-pykdl</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <!-- Dask (Debian: python3-distributed). No rosdep key of that name is known to this machine's offline
       rosdep database; on Noetic install it with pip (distributed) if rosdep cannot resolve it. -->
  <exec_depend>python3-distributed</exec_depend>

  <test_depend>rostest</test_depend>
  <test_depend>rosunit</test_depend>
</package>
