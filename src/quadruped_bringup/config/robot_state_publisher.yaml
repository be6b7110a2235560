# robot_state_publisher (Debian's 1.15) in sim.launch. Each publish of the joint transforms also searches the
# master for tf_prefix (two XML-RPC calls), so its rate is the master's load: at 50 Hz (its default) and a
# sim running 5x real time that was about 230 calls per wall second.
publish_frequency: 20.0   # [Hz, sim time] /tf of the moving joints (rviz needs no more); fixed joints go to /tf_static once
use_tf_static: true       # fixed joints (imu_link, loadcell_link, feet) latched on /tf_static
