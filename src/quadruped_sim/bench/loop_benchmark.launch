<launch>
  <!-- Benchmark (not a test): the whole lockstep loop (sim + gait + ik + attitude filter, sim.launch) walking
       at 0.1 m/s as fast as possible (real_time_factor 0), as nodelets in one manager (nodelet:=true) or as
       separate processes (nodelet:=false); measure_rtf.py prints the real-time factor. -->
  <arg name="nodelet" default="true" doc="one nodelet manager or separate processes"/>
  <arg name="seconds" default="20" doc="wall seconds to measure"/>
  <include file="$(find quadruped_bringup)/launch/sim.launch">
    <arg name="nodelet" value="$(arg nodelet)"/>
    <arg name="real_time_factor" value="0.0"/>
    <arg name="tf" value="false"/>
  </include>
  <!-- /cmd_vel in sim time: stand 2 s, then 0.1 m/s forward. -->
  <node name="walk" pkg="quadruped_gait" type="demo_walk.py">
    <rosparam param="script">[[2.0, 0.0, 0.0, 0.0], [100000.0, 0.1, 0.0, 0.0]]</rosparam>
  </node>
  <node name="measure_rtf" pkg="quadruped_sim" type="measure_rtf.py" output="screen" required="true"
        args="$(arg seconds) $(eval '/quadruped_manager' if nodelet else '/sim_node')"/>
</launch>
