<library path="lib/libquadruped_dynamixel_nodelet">
  <class name="quadruped_dynamixel/DynamixelNodelet" type="quadruped_dynamixel::DynamixelNodelet"
         base_class_type="nodelet::Nodelet">
    <description>Dynamixel bus driver: /joint_commands to the servos, /joint_states from them (same class as dynamixel_node).</description>
  </class>
</library>
