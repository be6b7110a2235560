<launch>
  <!-- Benchmark (not a test): the whole lockstep loop (sim + gait + ik + attitude filter, quadruped_bringup's
       sim.launch) walking at 0.1 m/s as fast as possible (real_time_factor 0), as nodelets in one manager
       (nodelet:=true) or as separate processes (nodelet:=false); measure_rtf.py prints the real-time factor. -->
  <arg name="sim_launch" doc="quadruped_bringup/launch/sim.launch (bringup depends on this package)"/>
  <arg name="nodelet" default="true" doc="one nodelet manager or separate processes"/>
  <arg name="seconds" default="20" doc="wall seconds to measure"/>
  <include file="$(arg sim_launch)">
    <arg name="nodelet" value="$(arg nodelet)"/>
    <arg name="real_time_factor" value="0.0"/>
    <arg name="tf" value="false"/>
  </include>
  <node name="walk_command" pkg="quadruped_sim" type="walk_command.py" args="0.1"/>
  <!-- CPU time of the process that runs the simulator: the manager with nodelets. -->
  <arg name="cpu_node" value="$(eval '/quadruped_manager' if nodelet else '/sim_node')"/>
  <node name="measure_rtf" pkg="quadruped_sim" type="measure_rtf.py" output="screen" required="true"
        args="$(arg seconds) $(arg cpu_node)"/>
</launch>
