<launch>
  <!-- Benchmark (not a test): sim_node as fast as possible with every publisher on, in lockstep with the
       trivial echo_controller (echo:=true) or free-running alone (echo:=false); measure_rtf.py prints the
       real-time factor from the simulator's diagnostics. -->
  <arg name="echo" default="true" doc="run the echo controller (lockstep round trip through ROS)"/>
  <arg name="seconds" default="20" doc="wall seconds to measure"/>
  <arg name="config" doc="sim parameters: quadruped_bringup config/sim.yaml"/>
  <param name="/use_sim_time" value="true"/>
  <param name="robot_description" textfile="$(find quadruped_description)/urdf/quadruped.urdf"/>
  <node name="sim_node" pkg="quadruped_sim" type="sim_node" output="screen">
    <rosparam command="load" file="$(arg config)"/>
    <rosparam param="initial/joints" command="load" file="$(find quadruped_description)/config/nominal_stance.yaml"/>
    <param name="lockstep" value="true"/>
    <param name="real_time_factor" value="0.0"/>
  </node>
  <node name="echo_controller" pkg="quadruped_sim" type="echo_controller" if="$(arg echo)"/>
  <node name="robot_state_publisher" pkg="robot_state_publisher" type="robot_state_publisher"/>
  <node name="measure_rtf" pkg="quadruped_sim" type="measure_rtf.py" args="$(arg seconds)" output="screen"
        required="true"/>
</launch>
