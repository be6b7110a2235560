#include "quadruped_sim/human_model.h"

#include <quadruped_common/angles.h>
#include <quadruped_common/validate.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace quadruped_sim
{
using quadruped_common::requireFinite;
using quadruped_common::requireInRange;
using quadruped_common::requireNonNegative;
using quadruped_common::requirePositive;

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

HumanConfig::Path HumanConfig::parsePath(const std::string& s)
{
  if (s == "straight")
    return Path::kStraight;
  if (s == "arc")
    return Path::kArc;
  throw std::invalid_argument("human/path: '" + s + "' is not one of straight, arc");
}

HumanModel::HumanModel(const HumanConfig& c) : c_(c)
{
  if (!std::isfinite(c.constant_force) || std::abs(c.constant_force) > c.max_force)
    throw std::invalid_argument("human/constant_force must be finite and within human/max_force");
  requireNonNegative(c.stiffness, "human/stiffness");
  requireNonNegative(c.damping, "human/damping");
  requireNonNegative(c.max_force, "human/max_force");
  requireNonNegative(c.grip_stiffness, "human/grip_stiffness");
  requireNonNegative(c.grip_damping, "human/grip_damping");
  requireNonNegative(c.max_torque, "human/max_torque");
  requireNonNegative(c.turn_distance, "human/turn_distance");
  requirePositive(c.turn_radius, "human/turn_radius");
  requireInRange(c.turn_angle, -2.0 * M_PI, 2.0 * M_PI, "human/turn_angle");
  requireFinite(c.button_release_time, "human/button_release_time");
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

void HumanModel::reset(const Eigen::Vector3d& handle_world, double handle_yaw)
{
  origin_ = handle_world;
  heading0_ = handle_yaw;
  s_ = 0.0;
  hand_.position = handle_world;
  hand_.heading = handle_yaw;
}

PathPoint HumanModel::pathPoint(double s) const
{
  s = std::max(0.0, s);
  const Eigen::Vector3d u(std::cos(heading0_), std::sin(heading0_), 0.0);
  PathPoint p;
  if (c_.path == HumanConfig::Path::kStraight || s <= c_.turn_distance)
  {
    p.position = origin_ + s * u;
    p.heading = heading0_;
    return p;
  }
  // Arc about a centre on the turning side (left for turn_angle > 0), tangent to the lead-in.
  const double sign = c_.turn_angle >= 0.0 ? 1.0 : -1.0;
  const double r = c_.turn_radius;
  const double arc_length = r * std::abs(c_.turn_angle);
  const Eigen::Vector3d n(-u.y(), u.x(), 0.0);  // left normal
  const Eigen::Vector3d centre = origin_ + c_.turn_distance * u + sign * r * n;
  const double phi = sign * std::min(s - c_.turn_distance, arc_length) / r;
  const Eigen::Vector3d r0 = -sign * r * n;  // centre to the arc start
  const Eigen::Vector3d rot(std::cos(phi) * r0.x() - std::sin(phi) * r0.y(),
                            std::sin(phi) * r0.x() + std::cos(phi) * r0.y(), 0.0);
  p.position = centre + rot;
  p.heading = heading0_ + phi;
  const double after = s - c_.turn_distance - arc_length;
  if (after > 0.0)
    p.position += after * Eigen::Vector3d(std::cos(p.heading), std::sin(p.heading), 0.0);
  return p;
}

bool HumanModel::buttonHeld(double t) const
{
  if (c_.mode == HumanConfig::Mode::kOff)
    return false;
  return c_.button_release_time < 0.0 || t < c_.button_release_time;
}

double HumanModel::walkSpeed(double t) const
{
  // The worker halts when letting go of the button (the hand stays on the handle).
  if (t < c_.start_time || (c_.button_release_time >= 0.0 && t >= c_.button_release_time))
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

HandWrench HumanModel::update(double t, double dt, const Eigen::Vector3d& handle_world, double handle_yaw,
                              const Eigen::Vector3d& handle_vel, double handle_yaw_rate,
                              const Eigen::Vector3d& loadcell_x_world)
{
  HandWrench w;
  switch (c_.mode)
  {
    case HumanConfig::Mode::kOff:
      return w;
    case HumanConfig::Mode::kConstant:
      w.force = c_.constant_force * loadcell_x_world;
      return w;
    case HumanConfig::Mode::kWalker:
      break;
  }
  const double v = walkSpeed(t);
  s_ += dt * v;
  hand_ = pathPoint(s_);
  const Eigen::Vector3d hand_vel = v * Eigen::Vector3d(std::cos(hand_.heading), std::sin(hand_.heading), 0.0);
  // Yaw rate of the hand: v times the path curvature (on the arc only).
  const bool on_arc = c_.path == HumanConfig::Path::kArc && s_ > c_.turn_distance &&
                      s_ < c_.turn_distance + c_.turn_radius * std::abs(c_.turn_angle);
  const double hand_yaw_rate = on_arc ? v * (c_.turn_angle >= 0.0 ? 1.0 : -1.0) / c_.turn_radius : 0.0;
  // Horizontal spring-damper from the hand to the handle (the arm carries no vertical load here).
  w.force = c_.stiffness * (hand_.position - handle_world) + c_.damping * (hand_vel - handle_vel);
  w.force.z() = 0.0;
  const double n = w.force.norm();
  if (n > c_.max_force)
    w.force *= c_.max_force / n;
  // Grip: the wrist twists the handle towards the walking direction.
  w.torque_z = c_.grip_stiffness * quadruped_common::wrapAngle(hand_.heading - handle_yaw) +
               c_.grip_damping * (hand_yaw_rate - handle_yaw_rate);
  w.torque_z = std::clamp(w.torque_z, -c_.max_torque, c_.max_torque);
  return w;
}
}  // namespace quadruped_sim
