// IMU calibration applied by mpu9250_node in imu_link (after the mounting rotation):
//   gyro  = gyro_raw - gyro_bias
//   accel = accel_scale .* (accel_raw - accel_bias)
//   mag   = mag_soft_iron * (mag_raw - mag_hard_iron)
// The values come from the calibration YAML written by the calibrate_imu tool.
#pragma once

#include <Eigen/Core>

namespace quadruped_attitude
{
struct ImuCalibration
{
  Eigen::Vector3d gyro_bias = Eigen::Vector3d::Zero();          // [rad/s]
  Eigen::Vector3d accel_bias = Eigen::Vector3d::Zero();         // [m/s^2]
  Eigen::Vector3d accel_scale = Eigen::Vector3d::Ones();        // [-]
  Eigen::Vector3d mag_hard_iron = Eigen::Vector3d::Zero();      // [T]
  Eigen::Matrix3d mag_soft_iron = Eigen::Matrix3d::Identity();  // [-]

  void apply(Eigen::Vector3d* gyro, Eigen::Vector3d* accel, Eigen::Vector3d* mag) const;
};

// Throws std::invalid_argument if a value is not finite or implausible (|gyro bias| > 0.5 rad/s,
// |accel bias| > 3 m/s^2, scale outside 0.8..1.2, |hard iron| > 1 mT, soft iron singular or its
// condition number above 5): a garbled file must not silently distort the data.
void validate(const ImuCalibration& c);

}  // namespace quadruped_attitude
