<?xml version="1.0"?>
<package format="3">
  <name>quadruped_msgs</name>
  <version>0.1.0</version>
  <description>Messages of the quadruped stack that no standard type covers: FootTargets and GaitState, and the simulator's ApplyWrench service.</description>
  <maintainer email="dev@quadruped-assist.invalid">Quadruped assist developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>message_generation</build_depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <exec_depend>message_runtime</exec_depend>
</package>
