# gait_node parameters (private namespace of the node). Paper Table 1 values are marked [Table 1].
# Loaded by quadruped_gait/launch/gait.launch (and so by sim.launch / robot.launch).

# --- gait pattern (eqs. 1-2) ------------------------------------------------------------------
gait: trot                 # active preset of `gaits` below
period: 0.5                # T [s], gait period [Table 1]; live-tunable (dynamic_reconfigure)
# Presets: phase offset phi_i,offset in [0, 1) per leg (eq. 2) and duty factor beta (stance fraction
# of the cycle, a leg is in stance while phi_i < beta). A change takes effect at a cycle boundary.
gaits:
  trot:                    # diagonal pairs alternate [Table 1]
    offsets: {fr: 0.0, fl: 0.5, br: 0.5, bl: 0.0}
    duty_factor: 0.6       # beta [Table 1]
  trot_long_stance:        # trot with more four-foot support (not Table 1): in the simulator it tracks
    offsets: {fr: 0.0, fl: 0.5, br: 0.5, bl: 0.0}   # speed better and handles the rough slope
    duty_factor: 0.7
  walk:                    # crawl, one leg at a time (three feet down), lateral sequence bl, fl, br, fr
    offsets: {fr: 0.0, fl: 0.5, br: 0.25, bl: 0.75}
    duty_factor: 0.75
  pace:                    # lateral pairs alternate; beta 0.75 (0.6 rolls the body off the one-sided support line:
    offsets: {fr: 0.0, fl: 0.5, br: 0.0, bl: 0.5}   # 0.02 m/s at 0.1 commanded, 0.4 rad/s turn, 17 deg tilt in sim)
    duty_factor: 0.75

# --- foot trajectories (eqs. 3-9) ---------------------------------------------------------------
body_height: 0.15          # h [m], base_link above the ground [Table 1]; stance foot-sphere centre at
                           # z = -(h - r), r = the URDF foot sphere radius; live-tunable (ramped)
step_height: 0.03          # Delta h [m], swing apex above the stance height [Table 1]; live-tunable
control_period: 0.0033     # Delta t [s], control period of the joint source [Table 1] (used for the
                           # rate check in diagnostics; the gait integrates the real stamp differences)
max_dt: 0.05               # [s] a longer gap between two /joint_states is integrated as this much
body_height_rate: 0.05     # [m/s] maximum rate of body height changes
servo_lag_compensation: 0.03 # [s] tau: while walking send p + tau dp/dt (inverse of a first-order servo
                           # lag: position loop time constant + bus delay) so the real foot follows the plan; 0: off
liftoff_from_measured: false  # swing start p0: true = FK of the measured joints at lift-off (paper),
                           # false = the last commanded target (no jump when the servos lag the command)
touchdown_at_liftoff_height: false  # true: a swing ends at the foot height measured (FK) at lift-off,
                           # false: at the nominal -(h - r) (paper eq. 8)
# nominal_stance/<joint>: joint angles [rad] of the nominal stance; gait.launch loads them from
# quadruped_description/config/nominal_stance.yaml and the nominal foot x/y come from their FK.

# --- heading correction (eqs. 10-11) ----------------------------------------------------------
heading_correction: true   # close the yaw loop with /imu/data (false: open loop)
heading_gain: 2.0          # K_theta [1/s], omega_d = omega_cmd + K_theta wrap(theta_ref - theta) [Table 1]
imu_timeout: 0.2           # [s] /imu/data older than this: walk open loop (diagnostics say so)

# Body attitude damping from /imu/data roll and pitch (not in the paper; superseded by posture/ below): the foot
# targets are tilted against the deviation of the body attitude from its low-passed value,
# dz_i = gain (y_i e_roll - x_i e_pitch).
attitude:
  gain: 0.0                # [-] 1 cancels the measured deviation geometrically; 0: off
  reference_time: 1.0      # [s] time constant of the reference attitude (a steady slope is kept)
  max_offset: 0.015        # [m] limit of each foot's dz

# Posture and sway control (issue 13; quadruped_gait README "Posture and sway"; supersedes attitude/gain, which
# must stay 0 when this is on). The foot targets are turned about base_link by u = attitude_gain e +
# attitude_integral_gain integral(e), e = IMU roll/pitch minus the reference (level: 0; slope: the ground under the
# stance feet, from their FK), and all feet are shifted so the body moves com_gain of the way toward the support
# line of the diagonal pair that carries it next.
posture:
  enable: false            # off by default: with it on (speed tracking off), sim_forward_010 / sim_forward_020 walked
                           # 0.1007 / 0.1985 m/s against their then recorded 0.0951 / 0.1775 +- 0.003 (now 0.1015 /
                           # 0.1884 with speed tracking): turning it on means re-recording the trials with it
                           # (quadruped_gait README "Posture and sway"). The posture trials enable it
                           # (quadruped_bringup/test/posture_on.yaml, sim_sway_015 by dynamic_reconfigure).
  mode: slope              # level: body level relative to gravity; slope: parallel to the ground under the feet.
                           # slope: on the rough 5 deg slope level mode made the robot turn (0.05 rad/s, a heading
                           # error of 0.47 rad the IMU did not see); slope mode walks straight there
  attitude_gain: 1.0       # kp [-]: 1 turns the feet by the whole measured attitude error; 0: no attitude feedback
                           # (sim_sway_015, level mode, com_gain 0.3: kp 0 / 1 / 1.5: sway 0.47 / 0.29 / 0.24 deg)
  attitude_integral_gain: 0.0  # ki [1/s]: integral of the error (a steady tilt, e.g. level mode on a slope); 0: off
  max_correction: 0.1      # [rad] limit of the correction angle u about x and about y
  max_rate: 2.0            # [rad/s] rate limit of u (a stale IMU fades the correction out at this rate)
  ground_time_constant: 1.0  # [s] low-pass of the ground slope estimated from >= 3 stance feet (slope mode)
  com_gain: 0.3            # [-] fraction of the offset from the COM (base_link origin) to the next support line that
                           # the body is shifted by; 0: no shift (level mode, kp 1: com 0 / 0.3 / 0.5 / 1: sway 0.84 / 0.29 /
                           # 0.69 / 1.25 deg; more than 0.3 overshoots)
  com_time_constant: 0.05  # [s] low-pass of that shift (the trot's four-foot overlap lasts (beta - 0.5) T = 0.05 s)
  max_shift: 0.015         # [m] limit of the body shift (xy norm)
  max_offset: 0.02         # [m] limit of each foot's total posture offset (norm)

# --- touchdown detection from the measured joint torques (README "Touchdown detection") -------------
# Load of a foot = vertical (base_link z) ground reaction -J^-T tau of its leg, from /joint_states effort.
touchdown:
  enable: false            # off: the feet follow the plan (paper eqs. 4-9) whatever the torques say
  load_threshold: 4.0      # [N] load counted as contact; a swing foot loaded above it in the second half of its
                           # swing stops there and stands (early touchdown: ground higher than planned)
  max_extra_reach: 0.03    # [m] a foot unloaded at its planned touchdown keeps descending, at most this much
                           # (checked against the IK workspace at start); 0: no search
  extend_speed: 0.2        # [m/s] descent rate of that search
  return_rate: 0.05        # [m/s] a held foot height returns to the planned stance height while the foot stands
                           # (the body regains its height over the new ground; without it the servo sag ratchets
                           # the body down at every touchdown); 0: held as found

# --- speed tracking (quadruped_gait README "Speed tracking"; not in the paper) ----------------------
# Outer loop on the stance stroke: the body velocity estimated from the stance feet (FK of /joint_states, each
# foot taken as fixed on the ground) is compared with the command; the integral of the relative error scales the
# stroke velocity (eqs. 3, 9) by (1 + c). Feet that slip together read as tracking (the loop does not chase
# a slip); stance feet that disagree drop the sample. Reset when standing. On by default: every walking trial
# passes with it (and period_schedule) on; flat 0.25 / 0.30 m/s tracked within 10 % (before: -22 / -27 %).
speed_tracking:
  enable: true             # false: the stroke is the command (paper)
  filter_time: 0.5         # [s] low-pass time constant of the estimated (and, the same, of the commanded) velocity
  integral_time: 2.0       # [s] c grows by dt / integral_time x the relative speed error along the command
  max_correction: 0.4      # [-] c <= this: stroke at most 1.4 x command; the integral stops at the bound
  max_reduction: 0.0       # [-] c >= -this: stroke at least (1 - this) x command. 0: never shorter than the command,
                           # because an estimate above the command is slip (the feet slide back, FK over-reads):
                           # with 0.4 the walk preset slowed from 0.042 to 0.039 m/s at 0.05 (estimate 0.053)
  min_speed: 0.03          # [m/s] below this command speed nothing is integrated
  stance_margin: 0.1       # [-] fraction of each stance, at touchdown and at lift-off, not used in the estimate
  slip_gate: 0.1           # [m/s] stance feet whose velocity estimates differ by more: sample dropped (slip)
# Gait period by commanded speed |v|: Table 1's period up to speed_low, then shorter, linearly, reaching
# period_ratio x period at speed_high and above (applied at a cycle boundary). Needed above about 0.2 m/s: there
# the feet slip and the loop alone cannot see it (0.25 m/s: 0.19 m/s with the loop alone, 0.23 with the schedule).
period_schedule:
  enable: true             # false: the period is `period` at every speed
  speed_low: 0.15          # [m/s] at or below: `period` (Table 1)
  speed_high: 0.30         # [m/s] at or above: period_ratio x period
  period_ratio: 0.8        # [-] (0.1 - 1]

# --- identical runs in the simulator (README "Identical runs") ------------------------------------
lockstep: false            # true in the simulator's lockstep (sim.launch sets it): each /joint_states waits
                           # (held, not blocking) for the /imu/data of the same stamp; off on the robot
lockstep_imu_wait: 0.4     # [s, wall clock] longest hold; then the cycle runs with the latest /imu/data (counted in
                           # diagnostics); below the simulator's lockstep_timeout (0.5 s). Trials raise both
                           # (1.5 s, 2 s): on a loaded machine 0.2 s passed once in a trial
lockstep_cmd_gap: 0.0      # [s] lockstep: also hold a cycle (same bound) while the cmd_vel_stamped stream is at most
                           # this far behind it (0: never). assist_lockstep.yaml sets 0.1 for the simulator's
                           # stamped force chain (80 Hz stream): its commands then never arrive after their cycle
lockstep_imu_lag: 0.0033    # [s] the /imu/data of a /joint_states stamped t is stamped t minus this: sim.yaml's
                           # imu/filter_delay rounded to control periods (imu/stamp_subtract_filter_delay; 0 if false)

# --- command conditioning -----------------------------------------------------------------------
cmd_timeout: 0.5           # [s] no /cmd_vel for this long: stop and return the feet to the nominal stance
                           # (cmd_vel_stamped: counted from the command's stamp)
limits:
  max_forward: 0.3         # [m/s] vx <= this
  max_backward: 0.2        # [m/s] vx >= -this
  max_lateral: 0.1         # [m/s] |vy| <= this
  max_yaw_rate: 1.0        # [rad/s] |wz| <= this (command)
  max_yaw_rate_demand: 1.5 # [rad/s] |omega_d| <= this after heading correction
  max_linear_acc: 0.5      # [m/s^2] per axis
  max_angular_acc: 2.0     # [rad/s^2]

# --- stand up / sit down ------------------------------------------------------------------------
stand_up_duration: 1.5     # [s] from the measured pose to the nominal stance (on start and on ~stand_up)
sit_down_duration: 1.5     # [s] from the nominal stance to the sit pose
sit_body_height: 0.07      # [m] body height when sat (the body box bottom is 0.05 m below base_link)

# --- outputs --------------------------------------------------------------------------------------
odom_frame: odom
base_frame: base_link
publish_tf: true           # broadcast odom -> base_link
marker_rate: 10.0          # [Hz] rviz markers on /gait/markers (0: off)
