<launch>
  <!-- One simulated trial for run_trial / sweep: sim.launch (lockstep, as fast as possible), the parameter
       overrides of the trial, record.launch, and the trial driver (required: the launch ends with it). -->
  <arg name="prefix" doc="bag path prefix (its directory must exist)"/>
  <arg name="record" default="true" doc="record the trial with record.launch"/>
  <arg name="overrides" default="" doc="YAML of parameters by absolute name, loaded over the bringup YAML"/>
  <arg name="profile" default="[[4.0, 0.15, 0.0, 0.0]]" doc="command profile [[duration s, vx, vy, wz], ...]"/>
  <arg name="settle" default="1.0" doc="[s] from the profile start to the measured window"/>
  <arg name="stand_time" default="1.0" doc="[s] standing before the profile"/>
  <arg name="result_file" default="" doc="JSON of the live measurement"/>
  <arg name="cmd_topic" default="cmd_vel" doc="topic of the profile's command"/>
  <arg name="gait" default="trot" doc="gait preset of gait.yaml"/>
  <arg name="real_time_factor" default="0.0"/>

  <include file="$(find quadruped_bringup)/launch/sim.launch">
    <arg name="real_time_factor" value="$(arg real_time_factor)"/>
    <arg name="lockstep" value="true"/>
    <arg name="gait" value="$(arg gait)"/>
  </include>
  <!-- After the include: these override the bringup YAML (roslaunch applies parameters in order). -->
  <rosparam command="load" file="$(arg overrides)" if="$(eval overrides != '')"/>
  <include if="$(arg record)" file="$(find quadruped_bringup)/launch/record.launch">
    <arg name="prefix" value="$(arg prefix)"/>
    <arg name="launch_args" value="trial.launch profile:=$(arg profile) overrides:=$(arg overrides) gait:=$(arg gait)"/>
  </include>
  <node name="trial_driver" pkg="quadruped_trials" type="trial_driver" required="true" output="screen">
    <rosparam param="profile" subst_value="true">$(arg profile)</rosparam>
    <param name="settle" value="$(arg settle)"/>
    <param name="stand_time" value="$(arg stand_time)"/>
    <param name="result_file" value="$(arg result_file)"/>
    <param name="cmd_topic" value="$(arg cmd_topic)"/>
  </node>
</launch>
