cmake_minimum_required(VERSION 3.10)
project(quadruped_bringup)

find_package(catkin REQUIRED)
catkin_package()

install(DIRECTORY config launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  add_rostest(test/rosinstall.test)
  # sim_node alone in lockstep (determinism, reset, services), and sim.launch headless.
  add_rostest(test/sim_node.test)
  add_rostest(test/sim_launch.test)
  # launch/attitude.launch on the simulated MPU-9250 register map.
  add_rostest(test/attitude_launch.test)
  # gait_node / its nodelet with gait.yaml (quadruped_gait's interface test).
  add_rostest(test/gait_node.test)
  add_rostest(test/gait_nodelet.test)
  # Simulator walking trials (lockstep, fixed seed; sim + ik + gait), measured on /sim/ground_truth.
  foreach(trial backward_010 forward_010 forward_020 left_005 right_005 rough_slope_long_stance
          stand_still turn_left_05 turn_right_05 walk_gait_005 pace_010)
    add_rostest(test/sim_${trial}.test)
  endforeach()
  # Simulator trials with the attitude filter in the loop (sim + ik + gait + attitude_node, lockstep).
  foreach(trial attitude_accuracy fig7_correction_off fig7_correction_on)
    add_rostest(test/sim_${trial}.test)
  endforeach()
  # Identical runs: the same trial twice (beside a CPU hog and a second robot), bit-identical ground truth.
  add_rostest(test/sim_determinism_processes.test)
  add_rostest(test/sim_determinism_nodelets.test)
endif()
