<launch>
  <!-- Compute-time benchmark of the gait core and gait + IK (prints median / p99 and exits). -->
  <!-- config: quadruped_bringup/config/gait.yaml (passed in: bringup depends on this package). -->
  <arg name="config" doc="gait parameter YAML"/>
  <arg name="cycles" default="30000" doc="measured control cycles"/>
  <param name="robot_description" textfile="$(find quadruped_description)/urdf/quadruped.urdf"/>
  <node name="gait_benchmark" pkg="quadruped_gait" type="gait_benchmark" output="screen" required="true">
    <rosparam command="load" file="$(arg config)"/>
    <rosparam command="load" ns="nominal_stance" file="$(find quadruped_description)/config/nominal_stance.yaml"/>
    <param name="cycles" value="$(arg cycles)"/>
  </node>
</launch>
