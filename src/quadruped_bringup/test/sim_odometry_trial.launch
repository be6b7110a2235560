<launch>
  <!-- Leg-odometry trial (included by the sim_odometry_*.test files): sim.launch as it is (sim + ik + gait +
       attitude filter, lockstep as fast as possible, fixed seed), plus estimation.launch with the leg odometry
       on /odom_legs (gait_node still publishes its commanded-velocity odometry on /odom), and the test node that
       walks the robot and measures both against /sim/ground_truth. -->
  <arg name="test_name"/>
  <arg name="vx" default="0.0"/>
  <arg name="wz" default="0.0"/>
  <arg name="duration" default="8.0" doc="walking time measured [s]"/>
  <arg name="terrain" default="flat" doc="flat or rough (1 cm bumps on a 5 degree slope, test/data/rough_slope.csv)"/>
  <arg name="seed" default="1"/>
  <arg name="gait" default="trot"/>
  <arg name="max_drift_ratio" doc="leg odometry: largest position error allowed / distance walked"/>
  <arg name="max_heading_error" default="0.05" doc="leg odometry: largest heading change error allowed [rad]"/>
  <arg name="time_limit" default="600.0"/>
  <arg name="bag" default="" doc="record the trial's topics to this bag file (debugging)"/>
  <arg name="sim_overrides" default="" doc="optional YAML of sim_node parameters over sim.yaml"/>

  <include file="$(find quadruped_bringup)/launch/sim.launch">
    <arg name="real_time_factor" value="0.0"/>
    <arg name="lockstep" value="true"/>
    <arg name="gait" value="$(arg gait)"/>
  </include>
  <param name="sim_node/physics/seed" value="$(arg seed)"/>
  <group if="$(eval terrain == 'rough')">
    <param name="sim_node/terrain/type" value="csv"/>
    <param name="sim_node/terrain/csv_file" value="$(find quadruped_bringup)/test/data/rough_slope.csv"/>
    <param name="sim_node/terrain/resolution" value="0.02"/>
  </group>
  <rosparam command="load" ns="sim_node" file="$(arg sim_overrides)" if="$(eval sim_overrides != '')"/>
  <include file="$(find quadruped_bringup)/launch/estimation.launch">
    <arg name="odometry" value="legs"/>
    <arg name="odom_topic" value="odom_legs"/>
  </include>

  <node name="record" pkg="rosbag" type="record" if="$(eval bag != '')"
        args="-O $(arg bag) /odom /odom_legs /sim/ground_truth /gait/state /joint_states /imu/data /diagnostics"/>

  <test test-name="$(arg test_name)" pkg="quadruped_estimation" type="test_sim_odometry.py"
        time-limit="$(arg time_limit)">
    <param name="vx" value="$(arg vx)"/>
    <param name="wz" value="$(arg wz)"/>
    <param name="duration" value="$(arg duration)"/>
    <param name="max_drift_ratio" value="$(arg max_drift_ratio)"/>
    <param name="max_heading_error" value="$(arg max_heading_error)"/>
  </test>
</launch>
