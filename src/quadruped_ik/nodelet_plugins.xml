<library path="lib/libquadruped_ik_nodelet">
  <class name="quadruped_ik/IkNodelet" type="quadruped_ik::IkNodelet" base_class_type="nodelet::Nodelet">
    <description>Inverse kinematics: /gait/foot_targets to /joint_commands (same class as ik_node).</description>
  </class>
</library>
