<launch>
  <!-- Soak trial (scripts/soak): sim.launch in lockstep, uncapped, with a fixed seed, and the soak node (required:
       the launch ends with it; its exit status is the verdict). 30 min of sim time take about 10 min here. -->
  <arg name="duration" default="1800.0" doc="[s] sim time of random commands"/>
  <arg name="seed" default="1" doc="seed of the command profile and of the simulator"/>
  <arg name="warmup" default="60.0" doc="[s] sim time after the profile start before the memory baseline"/>
  <arg name="report" default="" doc="path of the JSON report (empty: none)"/>
  <arg name="nodelet" default="false" doc="sim, gait, ik and attitude filter in one nodelet manager"/>
  <include file="$(find quadruped_bringup)/launch/sim.launch">
    <arg name="real_time_factor" value="0.0"/>
    <arg name="lockstep" value="true"/>
    <arg name="nodelet" value="$(arg nodelet)"/>
    <arg name="tf" value="false"/>
  </include>
  <param name="sim_node/physics/seed" value="$(arg seed)"/>
  <node name="soak" pkg="quadruped_trials" type="soak" required="true" output="screen">
    <param name="duration" value="$(arg duration)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="warmup" value="$(arg warmup)"/>
    <param name="report" value="$(arg report)"/>
  </node>
</launch>
