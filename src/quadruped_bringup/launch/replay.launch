<launch>
  <!-- Review a recorded trial in rviz: `roslaunch quadruped_bringup replay.launch bag:=/path/trial.bag`.
       rosbag play publishes the bag's /clock (use_sim_time), tf and topics; robot_description comes from
       the parameters saved beside the bag (PREFIX.params.yaml) if present, else from the URDF file. -->
  <arg name="bag" doc="bag file to play"/>
  <arg name="rate" default="1.0" doc="playback speed factor"/>
  <arg name="start" default="0.0" doc="[s] start this far into the bag"/>
  <arg name="loop" default="false" doc="play in a loop"/>
  <arg name="rviz" default="true" doc="start rviz (needs a display; xvfb-run for headless)"/>
  <arg name="model" default="$(find quadruped_description)/urdf/quadruped.urdf" doc="URDF if the bag has no parameters"/>
  <arg name="rviz_config" default="$(find quadruped_bringup)/rviz/trial.rviz"/>

  <param name="/use_sim_time" value="true"/>
  <param name="robot_description" textfile="$(arg model)"/>
  <node name="replay_params" pkg="quadruped_bringup" type="record_metadata" args="--load-params $(arg bag)" output="screen"/>
  <node unless="$(arg loop)" name="play" pkg="rosbag" type="play" required="true" output="screen"
        args="--clock -r $(arg rate) -s $(arg start) $(arg bag)"/>
  <node if="$(arg loop)" name="play" pkg="rosbag" type="play" required="true" output="screen"
        args="--clock -l -r $(arg rate) -s $(arg start) $(arg bag)"/>
  <node name="trial_paths" pkg="quadruped_bringup" type="trial_paths" output="log"/>
  <node if="$(arg rviz)" name="rviz" pkg="rviz" type="rviz" args="-d $(arg rviz_config)"/>
</launch>
