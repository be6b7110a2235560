<?xml version="1.0"?>
<package format="3">
  <name>quadruped_gait</name>
  <version>0.1.0</version>
  <description>Trot gait of the quadruped (paper section 3): pattern generator, foot trajectories, heading correction and gait odometry; gait_node and its nodelet.</description>
  <maintainer email="dev@quadruped-assist.invalid">Quadruped assist developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>

  <depend>eigen</depend>

  <test_depend>rosunit</test_depend>
</package>
