<library path="lib/libquadruped_loadcell_nodelet">
  <class name="quadruped_loadcell/LoadcellBridgeNodelet" type="quadruped_loadcell::LoadcellBridgeNodelet"
         base_class_type="nodelet::Nodelet">
    <description>loadcell_bridge as a nodelet: HX711 frames from the Nano to /loadcell/force.</description>
  </class>
</library>
