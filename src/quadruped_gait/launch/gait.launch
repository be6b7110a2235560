<launch>
  <!-- gait_node with its parameters (quadruped_bringup/config/gait.yaml) and the nominal stance.
       Needs robot_description. nodelet:=true loads it into the nodelet manager `manager` instead. -->
  <arg name="nodelet" default="false" doc="load as a nodelet into the manager named by the manager arg"/>
  <arg name="manager" default="quadruped_manager" doc="nodelet manager name"/>
  <arg name="gait" default="" doc="gait preset of gait.yaml (trot, walk, pace, ...); empty: the YAML's gait"/>
  <!-- config: the gait parameter file, normally quadruped_bringup/config/gait.yaml (sim.launch passes it;
       quadruped_bringup depends on this package, not the other way round). -->
  <arg name="config" doc="gait parameter YAML"/>
  <arg name="overrides" default="" doc="optional YAML loaded after config (experiments, tests)"/>
  <arg name="lockstep" default="false" doc="simulator lockstep: wait for each cycle's /imu/data (false on the robot)"/>

  <node name="gait_node" pkg="quadruped_gait" type="gait_node" output="screen" unless="$(arg nodelet)">
    <rosparam command="load" file="$(arg config)"/>
    <rosparam command="load" ns="nominal_stance" file="$(find quadruped_description)/config/nominal_stance.yaml"/>
    <param name="gait" value="$(arg gait)" if="$(eval gait != '')"/>
    <param name="lockstep" value="$(arg lockstep)"/>
    <rosparam command="load" file="$(arg overrides)" if="$(eval overrides != '')"/>
  </node>
  <node name="gait_node" pkg="nodelet" type="nodelet" args="load quadruped_gait/GaitNodelet $(arg manager)"
        output="screen" if="$(arg nodelet)">
    <rosparam command="load" file="$(arg config)"/>
    <rosparam command="load" ns="nominal_stance" file="$(find quadruped_description)/config/nominal_stance.yaml"/>
    <param name="gait" value="$(arg gait)" if="$(eval gait != '')"/>
    <param name="lockstep" value="$(arg lockstep)"/>
    <rosparam command="load" file="$(arg overrides)" if="$(eval overrides != '')"/>
  </node>
</launch>
