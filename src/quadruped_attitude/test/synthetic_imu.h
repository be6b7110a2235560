// Synthetic MPU-9250 streams for the tests and the benchmark: true orientation integrated from a
// commanded body rate, gyro with white noise (0.01 deg/s/sqrt(Hz)) and a random-walk bias,
// accelerometer with white noise (300 ug/sqrt(Hz)) plus optional body acceleration, magnetometer
// with white noise and optional disturbance. ENU world, FLU body.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cmath>
#include <random>

namespace quadruped_attitude
{
namespace test
{
struct ImuNoise
{
  double gyro_density = 0.01 * M_PI / 180.0;                           // [rad/s/sqrt(Hz)] MPU-9250 datasheet
  double accel_density = 300e-6 * 9.80665;                             // [m/s^2/sqrt(Hz)] MPU-9250 datasheet
  double gyro_bias_walk = 1.0e-5;                                      // [rad/s^2/sqrt(Hz)] bias random walk
  double mag_sigma = 0.3e-6;                                           // [T] per sample (AK8963 16-bit: 0.15 uT/LSB)
  Eigen::Vector3d initial_bias = Eigen::Vector3d(0.02, -0.015, 0.03);  // [rad/s] ~ 1-2 deg/s
};

class SyntheticImu
{
public:
  SyntheticImu(double rate_hz, const ImuNoise& noise, unsigned seed, const Eigen::Quaterniond& q0)
    : dt_(1.0 / rate_hz), noise_(noise), rng_(seed), q_(q0.normalized()), bias_(noise.initial_bias)
  {
  }

  // Advance one sample with body rate omega [rad/s] and extra body acceleration [m/s^2].
  void step(const Eigen::Vector3d& omega, const Eigen::Vector3d& body_accel = Eigen::Vector3d::Zero())
  {
    t_ += dt_;
    const Eigen::Vector3d th = omega * dt_;
    if (th.norm() > 0.0)
    {
      q_ = (q_ * Eigen::Quaterniond(Eigen::AngleAxisd(th.norm(), th.normalized()))).normalized();
    }
    bias_ += noise_.gyro_bias_walk * std::sqrt(dt_) * gauss();
    const double sg = noise_.gyro_density / std::sqrt(dt_);
    const double sa = noise_.accel_density / std::sqrt(dt_);
    gyro_ = omega + bias_ + sg * gauss();
    accel_ = q_.conjugate() * Eigen::Vector3d(0.0, 0.0, gravity) + body_accel + sa * gauss();
    Eigen::Vector3d field = field_world;
    if (mag_disturbance_yaw != 0.0)
    {
      field = Eigen::AngleAxisd(mag_disturbance_yaw, Eigen::Vector3d::UnitZ()) * field;
    }
    field += mag_disturbance_add;
    mag_ = q_.conjugate() * field + noise_.mag_sigma * gauss();
  }

  double t() const
  {
    return t_;
  }
  double dt() const
  {
    return dt_;
  }
  const Eigen::Quaterniond& q() const
  {
    return q_;
  }
  const Eigen::Vector3d& gyro() const
  {
    return gyro_;
  }
  const Eigen::Vector3d& accel() const
  {
    return accel_;
  }
  const Eigen::Vector3d& mag() const
  {
    return mag_;
  }
  const Eigen::Vector3d& bias() const
  {
    return bias_;
  }

  double gravity = 9.80665;
  // 48 uT, dip 50 deg, pointing north (+y) and down: a mid-latitude field.
  Eigen::Vector3d field_world =
      48e-6 * Eigen::Vector3d(0.0, std::cos(50.0 * M_PI / 180.0), -std::sin(50.0 * M_PI / 180.0));
  double mag_disturbance_yaw = 0.0;                               // [rad] rotation of the field about world z
  Eigen::Vector3d mag_disturbance_add = Eigen::Vector3d::Zero();  // [T] added field (world)

private:
  Eigen::Vector3d gauss()
  {
    return Eigen::Vector3d(n_(rng_), n_(rng_), n_(rng_));
  }

  double dt_;
  ImuNoise noise_;
  std::mt19937 rng_;
  std::normal_distribution<double> n_{0.0, 1.0};
  double t_ = 0.0;
  Eigen::Quaterniond q_;
  Eigen::Vector3d bias_;
  Eigen::Vector3d gyro_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d mag_ = Eigen::Vector3d::Zero();
};

}  // namespace test
}  // namespace quadruped_attitude
