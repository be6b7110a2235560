<launch>
  <!-- Force following: force_follower (load-cell force -> assist/cmd_vel, assist/cmd_vel_stamped) and
       command_mux (teleop over follower over demo, under /estop -> /cmd_vel; or, stamped, -> cmd_vel_stamped),
       parameters from config/assist.yaml (its sections force_follower and command_mux are the nodes' private
       namespaces), then the optional overrides.
       On the robot (robot.launch includes this) bridge:=true also starts the load cell bridge; in the
       simulator (sim.launch assist:=true) bridge:=false: sim_node publishes /loadcell/force itself.

       bridge:=true includes launch/loadcell.launch (port, open_grace and manager passed on). -->
  <arg name="bridge" default="true" doc="start loadcell_bridge (launch/loadcell.launch) for the real load cell"/>
  <arg name="config" default="$(find quadruped_bringup)/config/assist.yaml" doc="follower and mux parameters"/>
  <arg name="overrides" default=""
       doc="optional YAML loaded over config (sim.launch in lockstep: config/assist_lockstep.yaml, stamped chain)"/>
  <arg name="mode" default="admittance" doc="force_follower mode: proportional (eq. 12), admittance, planar"/>
  <arg name="require_button" default="true" doc="motion only while /loadcell/button is held (false in sim)"/>
  <arg name="loadcell_port" default="" doc="serial device of the Nano; empty: the port in loadcell.yaml"/>
  <arg name="open_grace" default="" doc="[s] override of the bridge's open_grace; empty: loadcell.yaml's"/>
  <arg name="manager" default="" doc="nodelet manager for the bridge; empty: its own process"/>
  <arg name="follower" default="true" doc="run force_follower"/>
  <arg name="mux" default="true" doc="run command_mux (publishes /cmd_vel)"/>

  <include file="$(find quadruped_bringup)/launch/loadcell.launch" if="$(arg bridge)">
    <arg name="port" value="$(arg loadcell_port)"/>
    <arg name="open_grace" value="$(arg open_grace)"/>
    <arg name="manager" value="$(arg manager)"/>
  </include>
  <rosparam command="load" file="$(arg config)"/>
  <rosparam command="load" file="$(arg overrides)" if="$(eval overrides != '')"/>
  <node name="force_follower" pkg="quadruped_assist" type="force_follower" output="screen" if="$(arg follower)">
    <param name="mode" value="$(arg mode)"/>
    <param name="require_button" value="$(arg require_button)"/>
  </node>
  <node name="command_mux" pkg="quadruped_assist" type="command_mux" output="screen" if="$(arg mux)"/>
</launch>
