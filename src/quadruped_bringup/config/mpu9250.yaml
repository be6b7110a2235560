# mpu9250_node (quadruped_attitude): MPU-9250 + AK8963 over Linux i2c-dev. Private namespace.
# Every parameter is listed with its unit and meaning. Defaults are written once, in the code:
# Mpu9250Config (quadruped_attitude/mpu9250.h) for the chip, Mpu9250Ros (mpu9250_ros.h) for the node.
# Uncomment a key only to run the robot with another value; attitude.launch sets i2c_device if given.
# i2c_device: [-] i2c-dev adapter of the UP board header (/dev/i2c-1); "sim": simulated register map
# address: [-] 7-bit I2C address (0x68: AD0 low, 0x69: AD0 high)
# frame_id: [-] frame of /imu/data_raw and /imu/mag (URDF)
# accel_range: [g] full scale: 2, 4, 8, 16 (walking impacts stay below 4 g)
# gyro_range: [deg/s] full scale: 250, 500, 1000, 2000
# sample_rate: [Hz] 1 kHz / (1 + SMPLRT_DIV); at least 200
# dlpf_hz: [Hz] gyro DLPF bandwidth 184, 92, 41, 20, 10, 5 (group delay 3.9 ms at 92)
# stamp_subtract_filter_delay: [-] stamp = data-ready time - DLPF group delay (sample time)
# use_mag: [-] read the AK8963 (bypass mode) and publish /imu/mag
# mag_rate: [Hz] AK8963 continuous mode: 8 or 100
# max_retries: [-] attempts per I2C transfer before the device is re-initialised
# reconnect_period: [s] retry period while the device cannot be opened or initialised
# mounting_rpy: [rad] rotation of the chip axes in imu_link (roll, pitch, yaw)
# Covariances published with the data.
# gyro_noise_density: [rad/s/sqrt(Hz)] MPU-9250 datasheet 0.01 deg/s/sqrt(Hz)
# accel_noise_density: [m/s^2/sqrt(Hz)] MPU-9250 datasheet 300 ug/sqrt(Hz)
# mag_noise: [T] AK8963 per-sample noise
# Calibration in imu_link (written by `rosrun quadruped_attitude calibrate_imu`; record with
# apply_calibration false). gyro = raw - gyro_bias; accel = accel_scale * (raw - accel_bias);
# mag = mag_soft_iron * (raw - mag_hard_iron).
# apply_calibration: [-] apply the calibration below
# This robot's calibration (identity until calibrate_imu has been run):
calibration:
  gyro_bias: [0.0, 0.0, 0.0]       # [rad/s]
  accel_bias: [0.0, 0.0, 0.0]      # [m/s^2]
  accel_scale: [1.0, 1.0, 1.0]     # [-]
  mag_hard_iron: [0.0, 0.0, 0.0]   # [T]
  mag_soft_iron: [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]  # [-] 3x3 row-major
