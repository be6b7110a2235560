<?xml version="1.0"?>
<package format="3">
  <name>quadruped_loadcell</name>
  <version>0.1.0</version>
  <description>
    The handle load cell: Arduino Nano + HX711 firmware (avr-gcc, plain Makefile), the framed serial
    protocol shared by firmware and host (lc_frame.h, CRC-16/CCITT-FALSE), loadcell_bridge (and the
    quadruped_loadcell/LoadcellBridgeNodelet nodelet) publishing /loadcell/force, /loadcell/button and
    /loadcell/saturated with the /loadcell/tare service, a calibration tool, and a simavr runner that
    executes the firmware against an emulated HX711 for the tests.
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
  <depend>roscpp</depend>
  <depend>std_msgs</depend>
  <depend>std_srvs</depend>
  <!-- firmware build (make, avr-gcc, avr-libc, avr-size) and the simavr runner -->
  <build_depend>gcc-avr</build_depend>
  <build_depend>avr-libc</build_depend>
  <build_depend>binutils-avr</build_depend>
  <build_depend>libsimavr-dev</build_depend>
  <build_depend>libelf-dev</build_depend>

  <test_depend>rostest</test_depend>
  <test_depend>rospy</test_depend>
  <test_depend>rosunit</test_depend>
  <test_depend>python3-serial</test_depend>

  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>
