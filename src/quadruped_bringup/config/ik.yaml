# ik_node / quadruped_ik/IkNodelet (private parameters). Foot targets -> joint angles by KDL from
# the URDF on /robot_description. Every value here is also the node's built-in default except the
# foot-target rate window.

# Frames: the chains run from base_link to <leg> + foot_suffix (fr_foot, fl_foot, br_foot, bl_foot).
base_link: base_link        # root frame of the leg chains; foot targets must be in it (frame_id) [-]
foot_suffix: _foot          # tip frame of leg L is L + foot_suffix [-]

# Solver (KDL ChainIkSolverPos_NR_JL, then a projected Levenberg-Marquardt fallback).
max_iterations: 100         # Newton / descent iterations per leg and stage [-]
tolerance: 1.0e-9           # [m] solver stop criterion on the foot position error
reach_tolerance: 1.0e-6     # [m] a leg whose foot ends farther than this from its target fails the cycle

# Warm start: each cycle starts from the previous cycle's solution; if that is older than this
# (controller paused, simulator reset) the solve starts from the last /joint_states instead.
reseed_after: 0.5           # [s]

# Diagnostics: expected rate of /gait/foot_targets, one per control cycle (1 / dt, dt = 3.3 ms).
# 0 disables a bound (the built-in defaults are 0 and 0: rate reported, never judged).
min_rate: 270.0             # [Hz] below this the "Foot target rate" status is a warning
max_rate: 330.0             # [Hz] above this likewise
