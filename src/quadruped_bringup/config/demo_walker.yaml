# sim.launch demo:=true assist:=true: the simulated worker (sim_node human model, loaded into ~human over
# sim.yaml's) walks behind the robot pushing the handle; the force follower drives the gait. The /cmd_vel script
# (demo_walk.py) does not run then: it would compete with the follower for the gait.
mode: walker
start_time: 4.0     # [s] sim time the worker starts walking (the robot stands up in 1.5 s)
profile: ramp       # speed ramps from 0 to `speed` over ramp_time
speed: 0.12         # [m/s] the worker's final walking speed
ramp_time: 4.0      # [s]
path: straight      # along the handle's initial heading
