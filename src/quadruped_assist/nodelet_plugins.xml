<library path="lib/libquadruped_assist_nodelet">
  <class name="quadruped_assist/ForceFollowerNodelet" type="quadruped_assist::ForceFollowerNodelet"
         base_class_type="nodelet::Nodelet">
    <description>Load-cell force to velocity command with the safety latches (same class as force_follower).</description>
  </class>
  <class name="quadruped_assist/CommandMuxNodelet" type="quadruped_assist::CommandMuxNodelet"
         base_class_type="nodelet::Nodelet">
    <description>Velocity command mux with priorities, timeouts and the e-stop (same class as command_mux).</description>
  </class>
</library>
