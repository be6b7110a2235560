# State of the gait pattern generator and heading controller, once per control cycle (gait_node).
Header header                      # stamp: the stamp of the /joint_states this cycle answers
string gait                        # name of the active gait preset: trot, walk, pace, ...
string mode                        # standing_up, standing, walking, stopping, sitting, sat
float64 period                     # gait period T [s]
float64 duty_factor                # stance fraction of the cycle beta, in (0, 1)
float64 phase                      # reference oscillator phase phi in [0, 1) (eq. 1)
string[] leg_name                  # fr, fl, br, bl
bool[] in_stance                   # per leg: true while in stance (phi_i < beta)
float64[] leg_phase                # per leg phase phi_i in [0, 1) (eq. 2)
geometry_msgs/Twist cmd_vel        # body velocity command after limits, base_link [m/s, rad/s]
float64 yaw_rate_demand            # omega_d fed to the stance update (eq. 9, 11) [rad/s]
float64 heading_ref                # theta_ref, integral of the commanded yaw rate [rad]
float64 heading                    # theta, measured yaw (eq. 10) [rad]
bool heading_correction_active     # false while the IMU is off, disabled or stale (open loop)
