#include "quadruped_sim/sensor_models.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace quadruped_sim
{
namespace
{
void requireNonNegative(double v, const char* name)
{
  if (!std::isfinite(v) || v < 0.0)
    throw std::invalid_argument(std::string(name) + " must be finite and >= 0, got " + std::to_string(v));
}
}  // namespace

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
}

void LoadCellModel::reset()
{
  n_.reset();
  next_sample_ = 0.0;
  value_ = 0.0;
  fresh_ = false;
}

double LoadCellModel::update(double t, double true_force, Rng& rng)
{
  fresh_ = t + 1e-12 >= next_sample_;
  if (fresh_)
  {
    value_ = true_force + c_.noise_std * n_(rng);
    // Keep the sample grid fixed (no drift) but never schedule in the past after a long gap.
    next_sample_ = std::max(next_sample_ + 1.0 / c_.rate, t);
  }
  return value_;
}

HumanConfig::Mode HumanConfig::parseMode(const std::string& s)
{
  if (s == "off")
    return Mode::kOff;
  if (s == "constant")
    return Mode::kConstant;
  if (s == "walker")
    return Mode::kWalker;
  throw std::invalid_argument("human/mode: '" + s + "' is not one of off, constant, walker");
}

HumanConfig::Profile HumanConfig::parseProfile(const std::string& s)
{
  if (s == "constant")
    return Profile::kConstant;
  if (s == "steps")
    return Profile::kSteps;
  if (s == "ramp")
    return Profile::kRamp;
  throw std::invalid_argument("human/profile: '" + s + "' is not one of constant, steps, ramp");
}

HumanModel::HumanModel(const HumanConfig& c) : c_(c)
{
  if (!std::isfinite(c.constant_force) || std::abs(c.constant_force) > c.max_force)
    throw std::invalid_argument("human/constant_force must be finite and within human/max_force");
  requireNonNegative(c.stiffness, "human/stiffness");
  requireNonNegative(c.damping, "human/damping");
  requireNonNegative(c.max_force, "human/max_force");
  requireNonNegative(c.start_time, "human/start_time");
  requireNonNegative(c.ramp_time, "human/ramp_time");
  if (!std::isfinite(c.speed) || std::abs(c.speed) > 3.0)
    throw std::invalid_argument("human/speed must be finite and within +/-3 m/s");
  if (c.step_times.size() != c.step_speeds.size())
    throw std::invalid_argument("human/step_times and human/step_speeds must have the same length");
  for (std::size_t i = 0; i < c.step_times.size(); ++i)
  {
    if (!std::isfinite(c.step_times[i]) || (i > 0 && c.step_times[i] < c.step_times[i - 1]))
      throw std::invalid_argument("human/step_times must be finite and ascending");
    if (!std::isfinite(c.step_speeds[i]) || std::abs(c.step_speeds[i]) > 3.0)
      throw std::invalid_argument("human/step_speeds must be finite and within +/-3 m/s");
  }
}

void HumanModel::reset(const Eigen::Vector3d& handle_world)
{
  hand_ = handle_world;
}

double HumanModel::walkSpeed(double t) const
{
  if (t < c_.start_time)
    return 0.0;
  switch (c_.profile)
  {
    case HumanConfig::Profile::kConstant:
      return c_.speed;
    case HumanConfig::Profile::kRamp:
      return c_.ramp_time <= 0.0 ? c_.speed : c_.speed * std::min(1.0, (t - c_.start_time) / c_.ramp_time);
    case HumanConfig::Profile::kSteps:
    {
      double v = 0.0;
      for (std::size_t i = 0; i < c_.step_times.size() && t >= c_.step_times[i]; ++i)
        v = c_.step_speeds[i];
      return v;
    }
  }
  return 0.0;
}

Eigen::Vector3d HumanModel::update(double t, double dt, const Eigen::Vector3d& handle_world,
                                   const Eigen::Vector3d& handle_vel, const Eigen::Vector3d& forward,
                                   const Eigen::Vector3d& loadcell_x_world)
{
  switch (c_.mode)
  {
    case HumanConfig::Mode::kOff:
      return Eigen::Vector3d::Zero();
    case HumanConfig::Mode::kConstant:
      return c_.constant_force * loadcell_x_world;
    case HumanConfig::Mode::kWalker:
      break;
  }
  const double v = walkSpeed(t);
  const Eigen::Vector3d hand_vel = v * forward;
  hand_ += dt * hand_vel;
  // Horizontal spring-damper from the hand to the handle (the arm carries no vertical load here).
  Eigen::Vector3d f = c_.stiffness * (hand_ - handle_world) + c_.damping * (hand_vel - handle_vel);
  f.z() = 0.0;
  const double n = f.norm();
  if (n > c_.max_force)
    f *= c_.max_force / n;
  return f;
}
}  // namespace quadruped_sim
