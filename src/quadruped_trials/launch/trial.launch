<launch>
  <!-- One simulated trial for run_trial / sweep: sim.launch (lockstep, as fast as possible), the parameter
       overrides of the trial, and the trial driver (required: the launch ends with it). With record:=true the
       driver starts record.launch itself while the simulator is held, before the reset that begins the trial,
       so the bag holds the trial from its t = 0 state (scripts/trial_driver). -->
  <arg name="prefix" default="" doc="bag path prefix (its directory must exist; relative: to ROS_HOME)"/>
  <arg name="record" default="true" doc="record the trial with record.launch (needs prefix)"/>
  <arg name="overrides" default="" doc="YAML of parameters by absolute name, loaded over the bringup YAML"/>
  <arg name="profile" default="[[4.0, 0.15, 0.0, 0.0]]" doc="command profile [[duration s, vx m/s, vy m/s, wz rad/s], ...]"/>
  <arg name="settle" default="1.0" doc="[s] from the profile start to the measured window"/>
  <arg name="stand_time" default="1.0" doc="[s] standing after the stand-up before the profile"/>
  <arg name="result_file" default="" doc="JSON of the live measurement"/>
  <arg name="drive" default="schedule" doc="schedule: the profile on gait/schedule_commands; none: no command (e.g. the force follower drives)"/>
  <arg name="gait" default="trot" doc="gait preset of gait.yaml"/>
  <arg name="real_time_factor" default="0.0"/>
  <arg name="nodelet" default="false" doc="sim, gait, ik and attitude filter in one nodelet manager"/>
  <arg name="assist" default="false" doc="force_follower + command_mux on the simulated load cell (use drive:=none)"/>

  <include file="$(find quadruped_bringup)/launch/sim.launch">
    <arg name="real_time_factor" value="$(arg real_time_factor)"/>
    <arg name="lockstep" value="true"/>
    <arg name="gait" value="$(arg gait)"/>
    <arg name="nodelet" value="$(arg nodelet)"/>
    <arg name="assist" value="$(arg assist)"/>
  </include>
  <!-- After the include: these override the bringup YAML (roslaunch applies parameters in order). -->
  <rosparam command="load" file="$(find quadruped_bringup)/config/trial_lockstep.yaml"/>
  <rosparam command="load" file="$(arg overrides)" if="$(eval overrides != '')"/>

  <node name="trial_driver" pkg="quadruped_trials" type="trial_driver" required="true" output="screen">
    <rosparam param="profile" subst_value="true">$(arg profile)</rosparam>
    <param name="settle" value="$(arg settle)"/>
    <param name="stand_time" value="$(arg stand_time)"/>
    <param name="result_file" value="$(arg result_file)"/>
    <param name="drive" value="$(arg drive)"/>
    <!-- The assist chain must be up before the reset: its commands reach the gait through the mux. -->
    <rosparam param="required_topics" if="$(arg assist)">[/assist/cmd_vel_stamped, /cmd_vel_stamped]</rosparam>
    <param name="record_prefix" value="$(arg prefix)" if="$(arg record)"/>
    <param name="record_launch_args" value="trial.launch profile=$(arg profile) overrides=$(arg overrides) gait=$(arg gait) drive=$(arg drive) nodelet=$(arg nodelet) assist=$(arg assist)"/>
  </node>
</launch>
