<launch>
  <!-- The robot itself (UP board): dynamixel_node on the servo bus, mpu9250_node + attitude filter, the load
       cell bridge + force_follower + command_mux (assist.launch), gait_node, ik_node, robot_state_publisher.
       Wall-clock time (use_sim_time false). /estop (std_msgs/Bool, latched) stops the mux, the gait and the
       servo driver.

       emulate:=true runs the same launch against the simulator: sim_node emulates the 12 XM430s on a pty
       (emulated_bus) and the Nano's load-cell frames on another (emulated_loadcell); the drivers talk to those
       exactly as to the hardware. sim_node runs at real time on the wall clock, publishes /sim/* and, as the
       one exception, the IMU (/imu/data_raw, /imu/mag: mpu9250_node is not started, see README).
       nodelet:=true loads the servo driver, gait, ik and the attitude filter into one nodelet manager. -->
  <arg name="emulate" default="false" doc="the simulator behind the real drivers instead of the hardware"/>
  <arg name="nodelet" default="false" doc="driver, gait, ik and attitude filter as nodelets in one manager"/>
  <arg name="manager" default="robot_manager" doc="nodelet manager name (nodelet:=true)"/>
  <arg name="bus_port" default="/dev/ttyDXL" doc="servo bus serial device (udev link, see README)"/>
  <arg name="loadcell_port" default="/dev/ttyLOADCELL" doc="load-cell Nano serial device (udev link)"/>
  <arg name="emulated_bus" default="/tmp/quadruped_emulated_bus" doc="emulate:=true: link to the bus pty"/>
  <arg name="emulated_loadcell" default="/tmp/quadruped_emulated_loadcell" doc="emulate:=true: link to the load-cell pty"/>
  <arg name="i2c_device" default="" doc="i2c-dev adapter of the MPU-9250; empty: mpu9250.yaml's"/>
  <arg name="model" default="$(find quadruped_description)/urdf/quadruped.urdf" doc="URDF file"/>
  <arg name="gait" default="trot" doc="gait preset of config/gait.yaml: trot, walk, pace"/>
  <arg name="assist" default="true" doc="load cell bridge + force_follower + command_mux"/>
  <arg name="require_button" default="$(eval not emulate)"
       doc="follower moves only while the handle button is held (the emulated load cell has no button)"/>
  <arg name="sim_overrides" default="" doc="emulate:=true: optional YAML loaded over config/sim.yaml"/>
  <arg name="record" default="false" doc="record a bag (record.launch)"/>
  <arg name="record_prefix" default="robot" doc="record:=true: bag path without .bag"/>

  <arg name="port" value="$(eval emulated_bus if emulate else bus_port)"/>
  <arg name="lc_port" value="$(eval emulated_loadcell if emulate else loadcell_port)"/>
  <arg name="mgr" value="$(eval manager if nodelet else '')"/>

  <param name="/use_sim_time" value="false"/>
  <param name="robot_description" textfile="$(arg model)"/>

  <node if="$(arg nodelet)" name="$(arg manager)" pkg="nodelet" type="nodelet" args="manager" output="screen"
        required="true"/>

  <!-- The simulated robot behind the drivers: servos on the emulated bus, load cell as firmware frames. -->
  <node if="$(arg emulate)" name="sim_node" pkg="quadruped_sim" type="sim_node" output="screen" required="true">
    <rosparam command="load" file="$(find quadruped_bringup)/config/sim.yaml"/>
    <rosparam param="initial/joints" command="load" file="$(find quadruped_description)/config/nominal_stance.yaml"/>
    <rosparam command="load" file="$(arg sim_overrides)" if="$(eval sim_overrides != '')"/>
    <rosparam command="load" ns="dynamixel" file="$(find quadruped_bringup)/config/dynamixel.yaml"/>
    <rosparam command="load" ns="loadcell_bridge" file="$(find quadruped_bringup)/config/loadcell.yaml"/>
    <param name="servo_bus" value="$(arg emulated_bus)"/>
    <param name="loadcell_port" value="$(arg emulated_loadcell)" if="$(arg assist)"/>
    <param name="servo/latency" value="0.0"/>  <!-- the emulated bus adds its own -->
    <param name="lockstep" value="false"/>
    <param name="real_time_factor" value="1.0"/>
  </node>

  <include file="$(find quadruped_bringup)/launch/dynamixel.launch">
    <arg name="port" value="$(arg port)"/>
    <arg name="overrides" value="$(eval find('quadruped_bringup') + '/config/dynamixel_emulated.yaml' if emulate else '')"/>
    <arg name="model" value="$(arg model)"/>
    <arg name="nodelet" value="$(arg nodelet)"/>
    <arg name="manager" value="$(arg manager)"/>
  </include>

  <include file="$(find quadruped_bringup)/launch/attitude.launch">
    <arg name="driver" value="$(eval not emulate)"/>
    <arg name="i2c_device" value="$(arg i2c_device)"/>
    <arg name="expected_rate" value="$(eval '300.0' if emulate else '')"/>
    <arg name="manager" value="$(arg mgr)"/>
  </include>

  <include file="$(find quadruped_bringup)/launch/assist.launch" if="$(arg assist)">
    <arg name="bridge" value="true"/>
    <arg name="loadcell_port" value="$(arg lc_port)"/>
    <arg name="open_grace" value="$(eval '0.2' if emulate else '')"/>
    <arg name="require_button" value="$(arg require_button)"/>
  </include>

  <node unless="$(arg nodelet)" name="ik_node" pkg="quadruped_ik" type="ik_node" output="screen">
    <rosparam command="load" file="$(find quadruped_bringup)/config/ik.yaml"/>
  </node>
  <node if="$(arg nodelet)" name="ik_node" pkg="nodelet" type="nodelet" args="load quadruped_ik/IkNodelet $(arg manager)"
        output="screen">
    <rosparam command="load" file="$(find quadruped_bringup)/config/ik.yaml"/>
  </node>
  <include file="$(find quadruped_gait)/launch/gait.launch">
    <arg name="config" value="$(find quadruped_bringup)/config/gait.yaml"/>
    <arg name="gait" value="$(arg gait)"/>
    <arg name="nodelet" value="$(arg nodelet)"/>
    <arg name="manager" value="$(arg manager)"/>
  </include>

  <!-- KDL cannot hold the root link's inertia: robot_state_publisher reads a copy without it (as sim.launch). -->
  <param name="robot_description_kdl" command="rosrun quadruped_sim urdf_without_root_inertia.py $(arg model)"/>
  <node name="robot_state_publisher" pkg="robot_state_publisher" type="robot_state_publisher">
    <remap from="robot_description" to="robot_description_kdl"/>
    <rosparam command="load" file="$(find quadruped_bringup)/config/robot_state_publisher.yaml"/>
  </node>

  <include file="$(find quadruped_bringup)/launch/record.launch" if="$(arg record)">
    <arg name="prefix" value="$(arg record_prefix)"/>
  </include>
</launch>
