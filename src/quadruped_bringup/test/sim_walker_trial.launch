<launch>
  <!-- One closed-loop walker trial (included by the sim_walker_*.test and sim_assist_walker*.test files):
       sim.launch assist:=true (force_follower + command_mux on the simulated load cell and button, gait, ik,
       attitude filter), lockstep with a fixed seed, the walker human model. The .test file adds its own
       sim_node/force_follower parameters after this include (they override) and the test node.
       Reproducible and uncapped (real_time_factor 0): in lockstep the force chain is stamped
       (config/assist_lockstep.yaml); test_sim_walker.py waits for the stack and restarts it with /sim/reset
       (sim, filter, gait, follower, mux and the walker start over at t = 0 together), so how long the nodes
       took to come up no longer matters; it fails on any lockstep fallback. -->
  <arg name="start_time" default="8.0" doc="[s] sim time the walker starts"/>
  <arg name="follower_mode" default="admittance" doc="force_follower mode: proportional, admittance, planar"/>
  <arg name="require_button" default="false" doc="the follower moves only while /loadcell/button is held"/>
  <include file="$(find quadruped_bringup)/launch/sim.launch">
    <arg name="real_time_factor" value="0.0"/>
    <arg name="lockstep" value="true"/>
    <arg name="assist" value="true"/>
    <arg name="tf" value="false"/>
  </include>
  <param name="force_follower/mode" value="$(arg follower_mode)"/>
  <param name="force_follower/require_button" value="$(arg require_button)"/>
  <param name="sim_node/physics/seed" value="1"/>
  <!-- Identical runs on a loaded machine: wait (wall clock) rather than run a cycle without its inputs. The
       bounds of the determinism test (sim_determinism.launch): with 2 s / 1.5 s the force chain (follower and mux,
       two processes) missed the bound 4 times in one trial while CI ran two test packages at once. -->
  <param name="sim_node/lockstep_timeout" value="10.0"/>
  <param name="gait_node/lockstep_imu_wait" value="8.0"/>
  <param name="sim_node/human/mode" value="walker"/>
  <param name="sim_node/human/start_time" value="$(arg start_time)"/>
</launch>
