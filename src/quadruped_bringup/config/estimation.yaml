# leg_odometry_node (quadruped_estimation): leg odometry fused with the IMU in a Kalman filter on
# position, velocity and accelerometer bias (world = odom frame). Loaded into the node's private namespace.
# Defaults of the core are documented in quadruped_estimation/include/quadruped_estimation/leg_odometry.h.

# --- frames and topics
odom_frame: odom               # [-] frame_id of /odom and parent of the tf
base_frame: base_link          # [-] child_frame_id of /odom; also the root of the leg chains in the URDF
imu_frame: imu_link            # [-] frame of /imu/data; its pose in base_frame is read from robot_description
publish_tf: true               # [-] broadcast tf odom -> base_link (the one publisher of it: gait_node's is off)
expected_rate: 300.0           # [Hz] /joint_states rate (diagnostics frequency check, +-20 %)
contact_timeout: 0.05          # [s] /gait/state older than this (vs. the joint stamp): no stance feet known
input_timeout: 1.0             # [s, wall clock] a /joint_states sample waits for its /gait/state and /imu/data (they
                               # come on separate connections and may lag by hundreds of samples) unless that input
                               # has been silent this long: then it is processed without them (counted in diagnostics)
imu_lag: 0.005                 # [s] a /joint_states sample at t waits for the /imu/data stamped >= t - imu_lag (the
                               # simulator and mpu9250_node stamp one DLPF delay, 0.0033 s, early; + half a period), so
                               # results do not depend on which connection delivers first; a stale IMU is not waited for

# --- process model
gravity: 9.80665               # [m/s^2] magnitude of g
accel_noise: 0.5               # [m/s^2/sqrt(Hz)] acceleration noise: sensor, walking vibration, tilt error
accel_bias_walk: 0.01          # [m/s^3/sqrt(Hz)] random walk of the (world-frame) accelerometer bias
position_noise: 0.0            # [m/sqrt(s)] extra position random walk
stale_accel_noise: 2.0         # [m/s^2/sqrt(Hz)] acceleration noise while the IMU is stale (constant velocity)
imu_timeout: 0.05              # [s] IMU older than this: stale (attitude held, acceleration not used)
max_dt: 0.1                    # [s] a longer prediction step is cut to this (data gap)
max_measurement_lag: 0.02      # [s] joint_states older than the filter by more are dropped
reset_on_time_jump: 1.0        # [s] a stamp this far back (sim reset, bag loop) resets the filter

# --- leg velocity measurement (v_b = -(J dq + w x p) per stance foot)
joint_velocity_noise: 0.03     # [rad/s] std of a measured joint velocity (XM430 unit 0.024 rad/s)
gyro_noise: 0.01               # [rad/s] std of the IMU angular rate per sample (bias removed)
foot_velocity_noise: 0.02      # [m/s] std per axis of a non-slipping stance foot's motion (rolling, compliance)
transition_fraction: 0.15      # [-] first/last fraction of each stance counted as touchdown/lift-off
transition_inflation: 10.0     # [-] velocity std multiplied by this during a transition
soft_gate: 7.81                # [-] innovation d^2 (chi-square, 3 dof, 95 %) above this: noise inflated by d^2/soft_gate
reject_gate: 16.27             # [-] d^2 above this (99.9 %): the foot slips, its measurement is rejected
max_reject_time: 0.3           # [s] every stance foot rejected this long: velocity restarted from the legs
min_stance_feet: 1             # [-] fewer stance feet: prediction only in that cycle
# Touchdown detection from /joint_states effort: ground reaction F = -J^-T tau, vertical part F_z (world).
contact_force_min: 4.0         # [N] a scheduled stance foot with less load is not on the ground: skipped (0: off)
contact_force_full: 10.0       # [N] below this load the foot's velocity std grows by contact_force_full / F_z

# --- start
initial_velocity_sigma: 0.05   # [m/s] velocity std at start (velocity := mean of the stance feet)
initial_bias_sigma: 0.2        # [m/s^2] accelerometer bias std at start
initial_height_sigma: 0.01     # [m] z std at start (z := body height above the mean stance foot)
