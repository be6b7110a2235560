<?xml version="1.0"?>
<package format="3">
  <name>quadruped_ik</name>
  <version>0.1.0</version>
  <description>
    Leg kinematics of the quadruped from its URDF (KDL chains base_link to each foot via kdl_parser):
    forward kinematics for measured joints, joint-limited inverse kinematics with a closed-form
    cross-check, and ik_node / the quadruped_ik/IkNodelet nodelet turning /gait/foot_targets into
    /joint_commands.
  </description>
  <maintainer email="dev@quadruped-assist.invalid">Quadruped assist developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>

  <depend>diagnostic_msgs</depend>
  <depend>diagnostic_updater</depend>
  <depend>eigen</depend>
  <depend>kdl_parser</depend>
  <depend>nodelet</depend>
  <depend>orocos_kdl</depend>
  <depend>pluginlib</depend>
  <depend>quadruped_common</depend>
  <depend>quadruped_msgs</depend>
  <depend>roscpp</depend>
  <depend>sensor_msgs</depend>
  <depend>urdfdom</depend>
  <!-- ik_benchmark and the tests read nominal_stance.yaml -->
  <build_depend>yaml-cpp</build_depend>

  <test_depend>quadruped_description</test_depend>
  <test_depend>rostest</test_depend>

  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>
