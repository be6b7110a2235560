# attitude_node (quadruped_attitude): error-state Kalman filter on orientation and gyro bias.
# Loaded into the node's private namespace. World ENU, body FLU (REP-103); yaw by the paper's eq. (10).
#
# Every parameter is listed with its unit and meaning. Defaults are written once, in the code:
# the filter's in AttitudeFilterParams (quadruped_attitude/attitude_filter.h), the node's
# (expected_rate, stale_timeout, frame_id) in AttitudeRos (quadruped_attitude/attitude_ros.h). Set a key
# here (uncomment it) only to run the robot with a value other than the default; attitude.launch sets
# use_mag and expected_rate from its arguments when they are given.

# --- inputs and diagnostics
# use_mag: [-] use /imu/mag for yaw (indoors and near motors the field is disturbed)
# expected_rate: [Hz] rate of /imu/data_raw (diagnostics frequency check, +-20 %); sim: its IMU rate
# stale_timeout: [s] no /imu/data_raw for this long: "still waiting for data" / stale
# frame_id: [-] output frame; empty keeps the input's (imu_link)

# --- process model
# gravity: [m/s^2] magnitude of g
# gyro_noise_density: [rad/s/sqrt(Hz)] gyro white noise (MPU-9250: 0.01 deg/s/sqrt(Hz))
# gyro_bias_random_walk: [rad/s^2/sqrt(Hz)] gyro bias drift

# --- accelerometer (gravity direction) update
# accel_noise_sigma: [m/s^2] per sample: sensor noise plus unmodelled walking acceleration
# accel_adaptive_gain: [-] sigma grows by this times | |a| - g | (down-weights accelerations)
# accel_reject_threshold: [m/s^2] | |a| - g | above this: no gravity update for that sample

# --- start
# init_duration: [s] samples averaged for the start (tilt from the accelerometer)
# initial_tilt_sigma: [rad] roll/pitch sigma after the start
# initial_yaw_sigma: [rad] yaw sigma at start without magnetometer (yaw := 0 at start)
# initial_yaw_sigma_mag: [rad] yaw sigma at start from the magnetometer
# initial_bias_sigma: [rad/s] gyro bias sigma if the start window was not still (bias := 0)
# max_initial_bias: [rad/s] a larger mean rate in the start window is motion, not bias
# max_dt: [s] longer gaps between samples are not integrated

# --- rest detection (gyro bias learned only at rest, frozen otherwise)
# rest_window: [s] block length; a block counts as rest only if the next block is still too
# rest_gyro_variance: [rad^2/s^2] max summed per-axis gyro variance in a block
# rest_accel_variance: [m^2/s^4] max summed per-axis accelerometer variance in a block
# rest_gyro_rate: [rad/s] max |mean rate - bias| (+ 3 sigma of the bias): a slow turn is not rest
# rest_accel_deviation: [m/s^2] max | |mean accel| - g |

# --- magnetometer (yaw only; used if use_mag)
# mag_yaw_sigma: [rad] yaw measurement sigma per sample
# magnetic_declination: [rad] east positive; 0: yaw 0 = magnetic east
# mag_reference_norm: [T] expected |B| (e.g. 48e-6); <= 0: taken from the start window
# mag_reference_dip: [rad] expected dip (down positive); used only if mag_reference_norm > 0
# mag_norm_tolerance: [-] relative deviation of |B| from the reference allowed
# mag_dip_tolerance: [rad] deviation of the dip from the reference allowed (5 deg)
# mag_innovation_gate: [sigma] larger yaw innovations are rejected as disturbance
# mag_reject_timeout: [s] consistently rejected this long: trust the magnetometer again
# mag_reacquire_yaw_sigma: [rad] yaw sigma set when re-acquiring
