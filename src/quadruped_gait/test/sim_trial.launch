<launch>
  <!-- One simulator walking trial (included by the sim_*.test files): sim (lockstep, fixed seed) + ik +
       gait + the true attitude relayed to /imu/data (until the attitude filter runs in the sim), and the
       test node that commands /cmd_vel and measures /sim/ground_truth. -->
  <arg name="test_name"/>
  <arg name="vx" default="0.0"/>
  <arg name="vy" default="0.0"/>
  <arg name="wz" default="0.0"/>
  <arg name="duration" default="6.0" doc="measured window [s] (after 2 s of settling)"/>
  <arg name="speed_tol" default="0.15"/>
  <arg name="terrain" default="flat" doc="flat or rough (1 cm bumps on a 5 degree slope, test/data/rough_slope.csv)"/>
  <arg name="seed" default="1"/>
  <arg name="time_limit" default="600.0"/>
  <arg name="gait_overrides" default="" doc="optional YAML of gait parameters over gait.yaml"/>
  <arg name="sim_overrides" default="" doc="optional YAML of sim_node parameters"/>

  <param name="use_sim_time" value="true"/>
  <param name="robot_description" textfile="$(find quadruped_description)/urdf/quadruped.urdf"/>

  <node name="sim_node" pkg="quadruped_sim" type="sim_node" output="screen" required="true">
    <param name="lockstep" value="true"/>
    <param name="real_time_factor" value="0.0"/>
    <param name="physics/seed" value="$(arg seed)"/>
    <rosparam command="load" ns="initial/joints" file="$(find quadruped_description)/config/nominal_stance.yaml"/>
    <param name="terrain/type" value="csv" if="$(eval terrain == 'rough')"/>
    <param name="terrain/csv_file" value="$(find quadruped_gait)/test/data/rough_slope.csv" if="$(eval terrain == 'rough')"/>
    <param name="terrain/resolution" value="0.02" if="$(eval terrain == 'rough')"/>
    <rosparam command="load" file="$(arg sim_overrides)" if="$(eval sim_overrides != '')"/>
  </node>
  <node name="ik_node" pkg="quadruped_ik" type="ik_node" output="screen">
    <rosparam command="load" file="$(find quadruped_bringup)/config/ik.yaml"/>
  </node>
  <include file="$(find quadruped_gait)/launch/gait.launch">
    <arg name="config" value="$(find quadruped_bringup)/config/gait.yaml"/>
    <arg name="overrides" value="$(arg gait_overrides)"/>
  </include>
  <node name="ground_truth_to_imu" pkg="quadruped_gait" type="ground_truth_to_imu.py"/>

  <test test-name="$(arg test_name)" pkg="quadruped_gait" type="test_sim_walk.py" time-limit="$(arg time_limit)">
    <param name="vx" value="$(arg vx)"/>
    <param name="vy" value="$(arg vy)"/>
    <param name="wz" value="$(arg wz)"/>
    <param name="duration" value="$(arg duration)"/>
    <param name="speed_tol" value="$(arg speed_tol)"/>
  </test>
</launch>
