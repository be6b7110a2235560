#include "quadruped_sim/sensor_models.h"

#include <quadruped_common/validate.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace quadruped_sim
{
using quadruped_common::requireNonNegative;

ImuModel::ImuModel(const ImuConfig& c) : c_(c)
{
  requireNonNegative(c.gyro_noise_density, "imu/gyro_noise_density");
  requireNonNegative(c.accel_noise_density, "imu/accel_noise_density");
  requireNonNegative(c.gyro_bias_random_walk, "imu/gyro_bias_random_walk");
  requireNonNegative(c.accel_bias_random_walk, "imu/accel_bias_random_walk");
  requireNonNegative(c.gyro_bias_initial_std, "imu/gyro_bias_initial_std");
  requireNonNegative(c.accel_bias_initial_std, "imu/accel_bias_initial_std");
  requireNonNegative(c.filter_delay, "imu/filter_delay");
  requireNonNegative(c.mag_noise_std, "imu/mag_noise_std");
  if (!std::isfinite(c.mag_rate) || c.mag_rate <= 0.0)
    throw std::invalid_argument("imu/mag_rate must be > 0");
  if (!c.mag_field_world.allFinite())
    throw std::invalid_argument("imu/mag_field must be finite");
  gyro_lp_.setZero();
  accel_lp_.setZero();
  gyro_bias_.setZero();
  accel_bias_.setZero();
}

void ImuModel::reset(Rng& rng)
{
  n_.reset();
  primed_ = false;
  mag_due_ = 0.0;
  mag_fresh_ = false;
  for (int i = 0; i < 3; ++i)
  {
    gyro_bias_(i) = c_.gyro_bias_initial_std * n_(rng);
    accel_bias_(i) = c_.accel_bias_initial_std * n_(rng);
  }
  out_ = ImuSample();
}

double ImuModel::gyroStd(double dt) const
{
  return c_.gyro_noise_density / std::sqrt(dt);
}

double ImuModel::accelStd(double dt) const
{
  return c_.accel_noise_density / std::sqrt(dt);
}

const ImuSample& ImuModel::update(double dt, const Eigen::Vector3d& gyro, const Eigen::Vector3d& specific_force,
                                  const Eigen::Matrix3d& world_to_imu, Rng& rng)
{
  if (!primed_)
  {
    gyro_lp_ = gyro;
    accel_lp_ = specific_force;
    primed_ = true;
  }
  else
  {
    // First-order lag: group delay filter_delay at low frequency, like the MPU-9250 DLPF.
    const double a = dt / (c_.filter_delay + dt);
    gyro_lp_ += a * (gyro - gyro_lp_);
    accel_lp_ += a * (specific_force - accel_lp_);
  }
  const double sg = gyroStd(dt);
  const double sa = accelStd(dt);
  const double wg = c_.gyro_bias_random_walk * std::sqrt(dt);
  const double wa = c_.accel_bias_random_walk * std::sqrt(dt);
  for (int i = 0; i < 3; ++i)
  {
    gyro_bias_(i) += wg * n_(rng);
    accel_bias_(i) += wa * n_(rng);
    out_.angular_velocity(i) = gyro_lp_(i) + gyro_bias_(i) + sg * n_(rng);
    out_.linear_acceleration(i) = accel_lp_(i) + accel_bias_(i) + sa * n_(rng);
  }
  // The magnetometer has its own, slower sample clock; between samples the last value is held.
  mag_due_ -= dt;
  mag_fresh_ = mag_due_ <= 1e-12;
  if (mag_fresh_)
  {
    const Eigen::Vector3d mag = world_to_imu * c_.mag_field_world;
    for (int i = 0; i < 3; ++i)
      out_.magnetic_field(i) = mag(i) + c_.mag_noise_std * n_(rng);
    mag_due_ = std::max(mag_due_ + 1.0 / c_.mag_rate, 0.0);
  }
  return out_;
}

LoadCellModel::LoadCellModel(const LoadCellConfig& c) : c_(c)
{
  if (!std::isfinite(c.rate) || c.rate <= 0.0)
    throw std::invalid_argument("loadcell/rate must be > 0");
  requireNonNegative(c.noise_std, "loadcell/noise_std");
  requireNonNegative(c.torque_noise_std, "loadcell/torque_noise_std");
}

void LoadCellModel::reset()
{
  n_.reset();
  next_sample_ = 0.0;
  value_.setZero();
  fresh_ = false;
}

double LoadCellModel::update(double t, const Eigen::Vector3d& true_wrench, Rng& rng)
{
  fresh_ = t + 1e-12 >= next_sample_;
  if (fresh_)
  {
    // Force x drawn first: the one-axis noise sequence of earlier trials is kept.
    value_.x() = true_wrench.x() + c_.noise_std * n_(rng);
    value_.y() = true_wrench.y() + c_.noise_std * n_(rng);
    value_.z() = true_wrench.z() + c_.torque_noise_std * n_(rng);
    // Keep the sample grid fixed (no drift) but never schedule in the past after a long gap.
    next_sample_ = std::max(next_sample_ + 1.0 / c_.rate, t);
  }
  return value_.x();
}

}  // namespace quadruped_sim
