<library path="lib/libquadruped_sim_nodelet">
  <class name="quadruped_sim/SimNodelet" type="quadruped_sim::SimNodelet" base_class_type="nodelet::Nodelet">
    <description>ODE simulator (same SimRos class as sim_node), stepping on its own thread with a private callback queue.</description>
  </class>
</library>
