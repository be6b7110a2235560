# Force-follower tuning: virtual mass x damping of quadruped_assist's force_follower (M dv/dt + D v = f)
# against the command ripple and the handle-force ripple, with the simulated worker walking at 0.15 m/s
# behind the handle. The parameter names are the follower's (force_follower/...): the spec format is generic
# (parameter path -> values), so a parameter added to the follower needs no change here or in the code.
name: follower_tuning
time_limit: 300
workers: 2
base:
  settle: 3.0
  stand_time: 1.0
  profile: [[12.0, 0.0, 0.0, 0.0]]       # the trial's length [s]
  assist: true                           # force_follower and command_mux in the trial (sim.launch assist:=true)
  drive: none                            # no command from the driver: the follower drives
  sim_node/human/mode: walker
  sim_node/human/profile: constant
  sim_node/human/speed: 0.15             # [m/s]
  sim_node/human/start_time: 3.0         # [s] after the stand-up (1.5 s) and stand_time
  sim_node/physics/seed: 1
  force_follower/mode: admittance
grid:
  force_follower/virtual_mass: [2.0, 5.0, 10.0, 20.0]    # M [kg]
  force_follower/damping: [25.0, 50.0, 100.0]            # D [N s/m] (eq. 12: 1/K_f = 50)
summary:
  - name: cmd_ripple
    type: plot
    x: force_follower/virtual_mass
    metric: cmd_ripple_rms
    group: force_follower/damping
  - name: force_ripple
    type: plot
    x: force_follower/virtual_mass
    metric: force_ripple_rms
    group: force_follower/damping
