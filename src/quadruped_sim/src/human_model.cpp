#include "quadruped_sim/human_model.h"

#include <quadruped_common/validate.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace quadruped_sim
{
using quadruped_common::requireNonNegative;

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
