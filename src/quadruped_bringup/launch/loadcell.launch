<launch>
  <!-- The handle load cell alone: loadcell_bridge (node, or nodelet in `manager`) with
       config/loadcell.yaml. assist.launch includes this on the robot. -->
  <arg name="port" default="" doc="serial device of the Nano; empty: the port in loadcell.yaml"/>
  <arg name="overrides" default="" doc="YAML loaded over loadcell.yaml: a calibration: block from calibrate, test settings"/>
  <arg name="open_grace" default="" doc="[s] override of open_grace (tests with a pty: short)"/>
  <arg name="manager" default="" doc="nodelet manager to load the bridge into; empty: its own process"/>

  <node if="$(eval manager == '')" pkg="quadruped_loadcell" type="loadcell_bridge" name="loadcell_bridge"
        output="screen">
    <rosparam command="load" file="$(find quadruped_bringup)/config/loadcell.yaml"/>
    <rosparam if="$(eval overrides != '')" command="load" file="$(arg overrides)"/>
    <param if="$(eval port != '')" name="port" value="$(arg port)"/>
    <param if="$(eval open_grace != '')" name="open_grace" value="$(arg open_grace)"/>
  </node>
  <node unless="$(eval manager == '')" pkg="nodelet" type="nodelet" name="loadcell_bridge"
        args="load quadruped_loadcell/LoadcellBridgeNodelet $(arg manager)" output="screen">
    <rosparam command="load" file="$(find quadruped_bringup)/config/loadcell.yaml"/>
    <rosparam if="$(eval overrides != '')" command="load" file="$(arg overrides)"/>
    <param if="$(eval port != '')" name="port" value="$(arg port)"/>
    <param if="$(eval open_grace != '')" name="open_grace" value="$(arg open_grace)"/>
  </node>
</launch>
