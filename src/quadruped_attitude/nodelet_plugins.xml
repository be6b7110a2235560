<library path="lib/libquadruped_attitude_nodelet">
  <class name="quadruped_attitude/AttitudeNodelet" type="quadruped_attitude::AttitudeNodelet" base_class_type="nodelet::Nodelet">
    <description>Error-state Kalman attitude filter: /imu/data_raw (+ /imu/mag) to /imu/data.</description>
  </class>
</library>
