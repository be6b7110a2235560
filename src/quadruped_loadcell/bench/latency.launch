<launch>
  <!-- Benchmark (not a test): pty -> /loadcell/force latency. The bridge runs with the test settings
       (test/bridge_test.yaml), a throw-away pty path and a plain calibration (force = scale * counts). -->
  <arg name="samples" default="2000"/>
  <arg name="port" value="/tmp/$(anon loadcell_latency_pty)"/>
  <node pkg="quadruped_loadcell" type="loadcell_bridge" name="loadcell_bridge" output="screen">
    <rosparam command="load" file="$(find quadruped_loadcell)/test/bridge_test.yaml"/>
    <param name="port" value="$(arg port)"/>
    <param name="open_grace" value="0.2"/>
    <param name="calibration/scale" value="0.001"/>
    <param name="calibration/offset" value="0.0"/>
    <param name="calibration/sign" value="1"/>
  </node>
  <node pkg="quadruped_loadcell" type="loadcell_latency_benchmark" name="latency_benchmark" output="screen"
        required="true">
    <param name="port" value="$(arg port)"/>
    <param name="samples" value="$(arg samples)"/>
    <param name="scale" value="0.001"/>
  </node>
</launch>
