<?xml version="1.0"?>
<package format="3">
  <name>quadruped_common</name>
  <version>0.1.0</version>
  <description>
    What several packages of the quadruped stack share: angle helpers (paper eq. 10 yaw, roll, pitch,
    wrapping to (-pi, pi]), parameter validators, a JointState name-to-index cache (ROS-free library), and
    a header of ROS parameter helpers (required parameters, fixed-size vectors, unknown-parameter warnings).
  </description>
  <maintainer email="dev@quadruped-assist.invalid">Quadruped assist developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>

  <!-- only ros_params.h (header-only, for the node wrappers) uses roscpp; the library is ROS-free -->
  <depend>roscpp</depend>

  <test_depend>rosunit</test_depend>
</package>
