<launch>
  <!-- One closed-loop walker trial (included by the sim_walker_*.test and sim_assist_walker*.test files):
       sim.launch assist:=true (force_follower + command_mux on the simulated load cell and button, gait, ik,
       attitude filter), lockstep with a fixed seed, the walker human model. The .test file adds its own
       sim_node/force_follower parameters after this include (they override) and the test node.
       real_time_factor 1: until the controllers publish, the simulator runs free (lockstep waits only while
       a controller exists); capped at real time the nodes are up and the robot stands before the walker
       starts at start_time even on a loaded machine (test_sim_follow.py checks that it stood). -->
  <arg name="start_time" default="8.0" doc="[s] sim time the walker starts"/>
  <arg name="follower_mode" default="admittance" doc="force_follower mode: proportional, admittance, planar"/>
  <arg name="require_button" default="false" doc="the follower moves only while /loadcell/button is held"/>
  <include file="$(find quadruped_bringup)/launch/sim.launch">
    <arg name="real_time_factor" value="1.0"/>
    <arg name="lockstep" value="true"/>
    <arg name="assist" value="true"/>
    <arg name="tf" value="false"/>
  </include>
  <param name="force_follower/mode" value="$(arg follower_mode)"/>
  <param name="force_follower/require_button" value="$(arg require_button)"/>
  <param name="sim_node/physics/seed" value="1"/>
  <param name="sim_node/human/mode" value="walker"/>
  <param name="sim_node/human/start_time" value="$(arg start_time)"/>
</launch>
