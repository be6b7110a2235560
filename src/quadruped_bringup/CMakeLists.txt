cmake_minimum_required(VERSION 3.10)
project(quadruped_bringup)

find_package(catkin REQUIRED)
catkin_package()

# udev rules and the systemd unit are copied to /etc by hand (README "On the robot (UP board)").
install(DIRECTORY config launch rviz systemd udev DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
# record.launch's metadata node and replay.launch's path publisher.
catkin_install_python(PROGRAMS scripts/record_metadata scripts/trial_paths bench/bench_loop_latency
                      DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  add_rostest(test/rosinstall.test)
  # sim_node and its nodelet alone in lockstep (determinism, reset, services, commands), sim.launch headless,
  # and sim.launch with the demo and the true attitude.
  add_rostest(test/sim_node.test)
  add_rostest(test/sim_nodelet.test)
  # sim_node's real_time_factor caps sim time at that multiple of the wall clock.
  add_rostest(test/sim_pacing.test)
  add_rostest(test/sim_launch.test)
  add_rostest(test/sim_launch_demo.test)
  # demo:=true assist:=true: the simulated worker pushes, the force follower drives (no /cmd_vel script).
  add_rostest(test/sim_launch_demo_assist.test)
  # launch/attitude.launch on the simulated MPU-9250 register map.
  add_rostest(test/attitude_launch.test)
  # launch/loadcell.launch reading the Nano firmware in simavr (quadruped_loadcell's simavr test).
  add_rostest(test/loadcell_launch.test)
  # gait_node / its nodelet with gait.yaml (quadruped_gait's interface test).
  add_rostest(test/gait_node.test)
  add_rostest(test/gait_nodelet.test)
  add_rostest(test/gait_estop.test)
  # launch/assist.launch: follower + mux on a synthetic load cell, and the e-stop.
  add_rostest(test/assist_launch.test)
  # Closed-loop force following in the simulator (walker human model, follower + mux + gait, lockstep).
  add_rostest(test/sim_assist_walker.test)
  add_rostest(test/sim_assist_walker_proportional.test)
  # ik_node / its nodelet with ik.yaml (quadruped_ik's test_ik_node, built by quadruped_ik's tests).
  add_rostest(test/ik_node.test)
  add_rostest(test/ik_nodelet.test)
  # Leg odometry (quadruped_estimation via launch/estimation.launch) against the ground truth, beside the
  # gait's commanded-velocity odometry; reproducible (quadruped_estimation README "Figures").
  foreach(trial forward turn rough_slope)
    add_rostest(test/sim_odometry_${trial}.test)
  endforeach()
  # Walker trials of issue 10 (sim_walker_trial.launch + test_sim_walker.py), measured before registering.
  add_rostest(test/sim_walker_button_release.test)
  add_rostest(test/sim_walker_constant_015.test)
  add_rostest(test/sim_walker_planar_turn.test)
  add_rostest(test/sim_walker_steps.test)
  add_rostest(test/sim_walker_rough_slope.test)
  add_rostest(test/sim_walker_payload_1kg_posture.test)
  # gait_node's lockstep hold on the stamped command stream (the simulator's force chain).
  add_rostest(test/gait_cmd_hold.test)
  # robot.launch emulate:=true: the real drivers against sim_node's emulated bus and load cell.
  add_rostest(test/robot_emulate.test)
  # Simulator walking trials (lockstep, fixed seed; sim + ik + gait + attitude), measured on /sim/ground_truth.
  # Run by hand, to keep the suite under 20 min on 2 cores (README "Tests"): sim_forward_025 (sim_forward_030 is the
  # top speed), the mirror images sim_right_005 and sim_turn_right_05, sim_rough_slope_long_stance_posture.
  foreach(trial backward_010 forward_010 forward_020 forward_030 left_005 rough_slope_long_stance stand_still
          turn_left_05 walk_gait_005 pace_010)
    add_rostest(test/sim_${trial}.test)
  endforeach()
  # Trot 0.10 m/s across a 2 cm step up / down with touchdown detection on (issue 13; identical in three runs).
  foreach(trial step_up_2cm step_down_2cm)
    add_rostest(test/sim_${trial}.test)
  endforeach()
  # Posture and sway (issue 13): trot 0.15 m/s, sway with posture control off then on in one test (at most half).
  add_rostest(test/sim_sway_015.test)
  # The rough slope with posture control on (test/posture_on.yaml), Table 1's trot (long stance: by hand, above).
  add_rostest(test/sim_rough_slope_trot_posture.test)
  # Simulator trials with the attitude filter in the loop (sim + ik + gait + attitude_node, lockstep).
  foreach(trial attitude_accuracy fig7_correction_off fig7_correction_on)
    add_rostest(test/sim_${trial}.test)
  endforeach()
  # Identical runs: the same trial twice (beside a CPU hog and a second robot), bit-identical ground truth.
  # (The processes variant once differed from t = 0.0099 s after the reset: an answer to a state from before
  # the reset, still in flight, was applied; sim_node now drops it.)
  add_rostest(test/sim_determinism_processes.test)
  # The nodelet variant (ik, gait and the filter in one manager). It once differed from t = 2.51 s beside a second
  # full run: the robot beside had joined another master (quadruped_gait README "Identical runs").
  add_rostest(test/sim_determinism_nodelets.test)
endif()
