<launch>
  <!-- Record a trial (works beside sim.launch or robot.launch, or included by them): every topic of
       the topic table of docs/architecture.md except /clock (rosbag play regenerates it with its clock option), plus tf, the gait's state,
       targets and markers, /sim/fallen, the assist topics and the trial driver's events; LZ4 compressed.
       Beside the bag, its record_metadata node writes PREFIX.params.yaml (the parameter server,
       dumped at the start and again at the end), PREFIX.info.yaml (git revision, launch arguments, host)
       and publishes both, latched, on /trial/info so that the bag holds them too.
       The directory of PREFIX must exist. Relative prefixes are relative to ROS_HOME (the nodes' cwd). -->
  <arg name="prefix" default="trial" doc="path of the bag without .bag: PREFIX.bag, PREFIX.params.yaml, PREFIX.info.yaml"/>
  <arg name="launch_args" default="" doc="free text saved in PREFIX.info.yaml, e.g. the arguments given to sim.launch (as NAME=VALUE: roslaunch ignores a value holding :=)"/>
  <arg name="extra_topics" default="" doc="more topics to record, space separated"/>
  <arg name="wait_for_description" default="30.0"
       doc="[s, wall] the metadata waits this long for /robot_description before dumping the parameters"/>
  <arg name="buffsize" default="512" doc="rosbag record input queue [MB] (a slow disk must not drop 300 Hz topics)"/>

  <node name="record" pkg="rosbag" type="record" output="log"
        args="--lz4 --buffsize=$(arg buffsize) -O $(arg prefix).bag
              /cmd_vel /joint_states /gait/foot_targets /joint_commands /imu/data_raw /imu/mag /imu/data
              /loadcell/force /loadcell/button /assist/turn /estop /odom /sim/ground_truth /diagnostics
              /tf /tf_static /gait/state /gait/markers /sim/fallen
              /assist/cmd_vel /assist/cmd_vel_stamped /cmd_vel_stamped /mux/active /force_follower/state
              /trial/event /trial/info $(arg extra_topics)"/>
  <node name="record_metadata" pkg="quadruped_bringup" type="record_metadata" output="log">
    <param name="prefix" value="$(arg prefix)"/>
    <param name="launch_args" value="$(arg launch_args)"/>
    <param name="wait_for_description" value="$(arg wait_for_description)"/>
  </node>
</launch>
