<launch>
  <!-- The simulated robot: ODE sim_node (same topics as the real robot), robot_state_publisher, and rviz
       if asked. Runs headless by default (no display needed). All parameters: config/sim.yaml.
       With controller:=true (default) also ik_node + gait_node + attitude_node: the robot stands up and waits for /cmd_vel
       (demo:=true drives a scripted walk; or rosrun quadruped_gait teleop_key.py in another terminal; with
       assist:=true, demo:=true is the simulated worker pushing the handle, followed by the force follower).
       nodelet:=true loads sim, ik, gait and the attitude filter into one nodelet manager (quadruped_manager):
       messages pass as shared pointers, no serialisation; nodelet:=false runs them as separate processes. -->
  <arg name="rviz" default="false" doc="start rviz (needs a display)"/>
  <arg name="lockstep" default="true" doc="step in lockstep with /joint_commands (while a controller publishes)"/>
  <arg name="real_time_factor" default="1.0" doc="sim speed cap in sim s per wall s; 0: as fast as possible"/>
  <arg name="config" default="$(find quadruped_bringup)/config/sim.yaml" doc="simulator parameters"/>
  <arg name="sim_overrides" default="" doc="optional YAML of simulator parameters loaded over config"/>
  <arg name="model" default="$(find quadruped_description)/urdf/quadruped.urdf" doc="URDF file"/>
  <arg name="controller" default="true" doc="run ik_node + gait_node (stand, then walk on /cmd_vel)"/>
  <arg name="gait" default="trot" doc="gait preset of config/gait.yaml: trot, walk, pace"/>
  <arg name="gait_config" default="$(find quadruped_bringup)/config/gait.yaml" doc="gait parameters"/>
  <arg name="gait_overrides" default="" doc="optional YAML of gait parameters loaded over gait_config"/>
  <arg name="imu_from_truth" default="false"
       doc="heading for the gait from the simulator's true attitude instead of the attitude filter (debugging)"/>
  <arg name="demo" default="false"
       doc="scripted demo: a /cmd_vel script (forward, turn, sideways, back, stop); with assist:=true the simulated worker pushing the handle instead (config/demo_walker.yaml)"/>
  <arg name="assist" default="false" doc="force_follower + command_mux on the simulated load cell (assist.launch)"/>
  <arg name="nodelet" default="false" doc="sim, ik, gait, attitude filter as nodelets in one process (zero copy)"/>
  <arg name="manager" default="quadruped_manager" doc="nodelet manager name (nodelet:=true)"/>
  <arg name="tf" default="true" doc="robot_state_publisher (tf of the links; trials do not need it)"/>
  <arg name="manager_prefix" default="" doc="launch-prefix of the nodelet manager (trials: nice, see sim_trial.launch)"/>

  <param name="/use_sim_time" value="true"/>
  <param name="robot_description" textfile="$(arg model)"/>

  <node if="$(arg nodelet)" name="$(arg manager)" pkg="nodelet" type="nodelet" args="manager" output="screen"
        required="true" launch-prefix="$(arg manager_prefix)"/>
  <!-- The same SimRos class in both: the nodelet steps ODE on its own thread with a private callback queue. -->
  <node unless="$(arg nodelet)" name="sim_node" pkg="quadruped_sim" type="sim_node" output="screen" required="true">
    <rosparam command="load" file="$(arg config)"/>
    <rosparam param="initial/joints" command="load" file="$(find quadruped_description)/config/nominal_stance.yaml"/>
    <rosparam command="load" file="$(arg sim_overrides)" if="$(eval sim_overrides != '')"/>
    <rosparam command="load" ns="human" file="$(find quadruped_bringup)/config/demo_walker.yaml"
              if="$(eval demo and assist)"/>
    <param name="lockstep" value="$(arg lockstep)"/>
    <param name="real_time_factor" value="$(arg real_time_factor)"/>
  </node>
  <node if="$(arg nodelet)" name="sim_node" pkg="nodelet" type="nodelet"
        args="load quadruped_sim/SimNodelet $(arg manager)" output="screen" required="true">
    <rosparam command="load" file="$(arg config)"/>
    <rosparam param="initial/joints" command="load" file="$(find quadruped_description)/config/nominal_stance.yaml"/>
    <rosparam command="load" file="$(arg sim_overrides)" if="$(eval sim_overrides != '')"/>
    <rosparam command="load" ns="human" file="$(find quadruped_bringup)/config/demo_walker.yaml"
              if="$(eval demo and assist)"/>
    <param name="lockstep" value="$(arg lockstep)"/>
    <param name="real_time_factor" value="$(arg real_time_factor)"/>
  </node>

  <!-- robot_state_publisher 1.15 searches the master for tf_prefix at every publish: publish_frequency
       (robot_state_publisher.yaml) bounds those calls. It reads a copy of the URDF whose root link has no
       inertia, which KDL cannot hold (it warned at every start); the simulator and IK read the original. -->
  <group if="$(arg tf)">
    <param name="robot_description_kdl" command="rosrun quadruped_sim urdf_without_root_inertia.py $(arg model)"/>
    <node name="robot_state_publisher" pkg="robot_state_publisher" type="robot_state_publisher">
      <remap from="robot_description" to="robot_description_kdl"/>
      <rosparam command="load" file="$(find quadruped_bringup)/config/robot_state_publisher.yaml"/>
    </node>
  </group>

  <group if="$(arg controller)">
    <node unless="$(arg nodelet)" name="ik_node" pkg="quadruped_ik" type="ik_node" output="screen">
      <rosparam command="load" file="$(find quadruped_bringup)/config/ik.yaml"/>
    </node>
    <node if="$(arg nodelet)" name="ik_node" pkg="nodelet" type="nodelet" args="load quadruped_ik/IkNodelet $(arg manager)"
          output="screen">
      <rosparam command="load" file="$(find quadruped_bringup)/config/ik.yaml"/>
    </node>
    <include file="$(find quadruped_gait)/launch/gait.launch">
      <arg name="config" value="$(arg gait_config)"/>
      <arg name="overrides" value="$(arg gait_overrides)"/>
      <arg name="gait" value="$(arg gait)"/>
      <arg name="nodelet" value="$(arg nodelet)"/>
      <arg name="manager" value="$(arg manager)"/>
      <arg name="lockstep" value="$(arg lockstep)"/>
    </include>
    <node name="ground_truth_to_imu" pkg="quadruped_sim" type="ground_truth_to_imu.py" if="$(arg imu_from_truth)"/>
    <!-- The attitude filter on the simulated MPU-9250 (/imu/data_raw, one sample per control cycle). -->
    <include file="$(find quadruped_bringup)/launch/attitude.launch" unless="$(arg imu_from_truth)">
      <arg name="driver" value="false"/>
      <arg name="expected_rate" value="300.0"/>
      <arg name="manager" value="$(eval manager if nodelet else '')"/>
    </include>
    <node name="demo_walk" pkg="quadruped_gait" type="demo_walk.py" output="screen" if="$(eval demo and not assist)"/>
  </group>
  <!-- In lockstep the force chain is stamped (config/assist_lockstep.yaml): the follower stamps each command
       at its force sample + command_delay, the mux forwards that stamp on cmd_vel_stamped (not /cmd_vel), and
       the gait applies it at that cycle: the cycle a command takes effect no longer depends on scheduling. -->
  <include file="$(find quadruped_bringup)/launch/assist.launch" if="$(arg assist)">
    <arg name="bridge" value="false"/>
    <arg name="overrides" value="$(eval find('quadruped_bringup') + '/config/assist_lockstep.yaml' if lockstep else '')"/>
    <arg name="require_button" value="false"/>
  </include>
  <node name="rviz" pkg="rviz" type="rviz" args="-d $(find quadruped_description)/rviz/quadruped.rviz" if="$(arg rviz)"
        required="false"/>
</launch>
