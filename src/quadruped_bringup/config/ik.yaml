# ik_node / quadruped_ik/IkNodelet (private parameters). Foot targets -> joint angles by KDL from
# the URDF on /robot_description. ik_node runs from /robot_description alone: every key below has its
# default written once, in IkOptions (quadruped_ik/leg_kinematics.h) or IkCycleOptions
# (quadruped_ik/ik_cycle.h). They are listed here with unit and meaning; uncomment one only to run with
# another value. The stack sets only the foot-target rate window.

# Frames: the chains run from base_link to <leg> + foot_suffix (fr_foot, fl_foot, br_foot, bl_foot).
# base_link:        [-] root frame of the leg chains; foot targets must be in it (frame_id)
# foot_suffix:      [-] tip frame of leg L is L + foot_suffix

# Solver (KDL ChainIkSolverPos_NR_JL, then a projected Levenberg-Marquardt fallback).
# max_iterations:   [-] Newton / descent iterations per leg and stage
# tolerance:        [m] solver stop criterion on the foot position error
# reach_tolerance:  [m] a leg whose foot ends farther than this from its target is unreachable: the
#                   nearest reachable angles are published and the cycle is flagged in diagnostics

# Warm start: each cycle starts from the previous cycle's solution; if that is older than this
# (controller paused, simulator reset) the solve starts from the last /joint_states instead.
# reseed_after:     [s]

# Diagnostics: expected rate of /gait/foot_targets, one per control cycle (1 / dt, dt = 3.3 ms).
# 0 disables a bound (the defaults are 0 and 0: rate reported, never judged).
min_rate: 270.0             # [Hz] below this the "Foot target rate" status is a warning
max_rate: 330.0             # [Hz] above this likewise
