# Lockstep bounds of a simulated trial (quadruped_trials/launch/trial.launch loads this after the other bringup
# YAML, before the trial's overrides). A sweep's workers share the cores: on a loaded machine wait (wall clock)
# for each cycle's inputs rather than run a cycle without them, which would make the trial another trial (the
# trial driver reports such cycles as fallbacks). The bounds of bringup's own trial tests (test/sim_trial.launch).
sim_node:
  lockstep_timeout: 2.0     # [s, wall] a step waits this long for its /joint_commands
gait_node:
  lockstep_imu_wait: 1.5    # [s, wall] a cycle waits this long for its /imu/data (below lockstep_timeout)
