<library path="lib/libquadruped_gait_nodelet">
  <class name="quadruped_gait/GaitNodelet" type="quadruped_gait::GaitNodelet" base_class_type="nodelet::Nodelet">
    <description>Gait controller (same class as gait_node): /joint_states in, /gait/foot_targets out.</description>
  </class>
</library>
