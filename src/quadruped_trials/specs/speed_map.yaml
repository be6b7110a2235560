# Speed map: command speed x gait period x duty factor. For each (period, duty factor) the summary gives
# the highest commanded speed whose mean speed is within 10 % of the command (speed_map_best.csv/.png).
# Run: rosrun quadruped_trials sweep $(rospack find quadruped_trials)/specs/speed_map.yaml --out /tmp/speed_map
name: speed_map
time_limit: 300            # [s] wall clock per trial (the trial kills its process group after it)
workers: 2                 # LocalCluster workers (one core each)
base:
  settle: 2.0              # [s] from the command start to the measured window
  stand_time: 1.0          # [s] standing before the command
  duration: 8.0            # [s] command duration (a variable: used in the profile below)
  profile: [["${duration}", "${cmd_vx}", 0.0, 0.0]]
  sim_node/physics/seed: 1
grid:
  cmd_vx: [0.05, 0.10, 0.15, 0.20, 0.25, 0.30]            # [m/s] commanded forward speed (a variable)
  gait_node/period: [0.4, 0.5, 0.6]                        # T [s]
  gait_node/gaits/trot/duty_factor: [0.5, 0.6, 0.7]        # beta [-]
summary:
  - name: speed_map_best
    type: best
    by: [gait_node/period, gait_node/gaits/trot/duty_factor]
    over: cmd_vx
    metric: speed_error_rel
    tol: 0.10
  - name: speed_against_command
    type: plot
    x: cmd_vx
    metric: mean_speed
    group: gait_node/period
