cmake_minimum_required(VERSION 3.10)
project(quadruped_trials)

find_package(catkin REQUIRED)
catkin_python_setup()
catkin_package()

catkin_install_python(PROGRAMS scripts/analyze_trial scripts/sweep scripts/run_trial scripts/trial_driver
                      scripts/replay_attitude scripts/soak bench/measure_spread DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY launch specs DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  # analyze_trial on synthetic bags: metrics formulas, a bag lacking topics, truncated, empty, corrupt (no sim).
  add_rostest(test/analyze_synthetic.test)
  # A simulated trial recorded by record.launch, analysed (mean speed against the live ground truth), and its
  # /imu/data_raw replayed twice through attitude_node (identical, and against the live /imu/data).
  add_rostest(test/record_analyze_replay.test)
  # quadruped_bringup/launch/replay.launch (rviz off) on a small synthetic bag.
  add_rostest(test/replay_launch.test)
  # The sweep spec format, overrides, resume key, table and summaries (no trials).
  add_rostest(test/sweep_spec.test)
  # The soak's logic and a 40 s soak of random commands against the simulator (launch/soak.launch runs 30 min).
  add_rostest(test/soak_short.test)
  # test/sweep_local.test (4 trials on a LocalCluster of 2 workers, each equal to the same trial alone to the last
  # bit; a failing and a hung trial are rows; about 2 min) runs by hand: with catkin's serial test order it would
  # take the suite near its 20 min budget. rostest quadruped_trials sweep_local.test
endif()
