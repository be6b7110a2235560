# gait_node overrides of the trials: on a loaded machine wait (wall clock) for each cycle's /imu/data rather than
# run the cycle without it (below the trials' sim_node lockstep_timeout of 2 s).
lockstep_imu_wait: 1.5     # [s, wall clock]
