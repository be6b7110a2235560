#include "quadruped_gait/command_filter.h"

#include <quadruped_common/validate.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace quadruped_gait
{
namespace
{
void requireNonNegative(double x, const char* name)
{
  quadruped_common::requireNonNegative(x, std::string("velocity limit ") + name);
}

double approach(double from, double to, double max_step)
{
  return from + std::clamp(to - from, -max_step, max_step);
}
}  // namespace

void validateLimits(const VelocityLimits& l)
{
  requireNonNegative(l.max_forward, "max_forward");
  requireNonNegative(l.max_backward, "max_backward");
  requireNonNegative(l.max_lateral, "max_lateral");
  requireNonNegative(l.max_yaw_rate, "max_yaw_rate");
  requireNonNegative(l.max_linear_acc, "max_linear_acc");
  requireNonNegative(l.max_angular_acc, "max_angular_acc");
}

CommandFilter::CommandFilter(const VelocityLimits& limits, double timeout) : limits_(limits), timeout_(timeout)
{
  validateLimits(limits);
  quadruped_common::requirePositive(timeout, "command timeout [s]");
}

void CommandFilter::setLimits(const VelocityLimits& limits)
{
  validateLimits(limits);
  limits_ = limits;
}

bool CommandFilter::setCommand(double t, double vx, double vy, double wz)
{
  if (!std::isfinite(t) || !std::isfinite(vx) || !std::isfinite(vy) || !std::isfinite(wz))
  {
    ++rejected_;
    return false;
  }
  cmd_.v = {std::clamp(vx, -limits_.max_backward, limits_.max_forward),
            std::clamp(vy, -limits_.max_lateral, limits_.max_lateral)};
  cmd_.w = std::clamp(wz, -limits_.max_yaw_rate, limits_.max_yaw_rate);
  t_cmd_ = t;
  have_cmd_ = true;
  return true;
}

bool CommandFilter::timedOut(double t) const
{
  // Commands are timed on arrival, updates by their /joint_states stamp, so a command a little newer than
  // the update is normal (it arrived while that /joint_states waited in the queue). Only a jump back by
  // more than the timeout (simulator reset) makes the command stale; after a smaller jump back the command
  // is held until t passes its arrival time plus the timeout.
  return !have_cmd_ || t - t_cmd_ > timeout_ || t_cmd_ - t > timeout_;
}

PlanarTwist CommandFilter::target(double t) const
{
  return timedOut(t) ? PlanarTwist() : cmd_;
}

const PlanarTwist& CommandFilter::update(double t, bool allow_motion)
{
  double dt = have_last_ ? t - t_last_ : 0.0;
  if (!(dt > 0.0))  // first call, time standing still or going backwards
  {
    dt = 0.0;
  }
  t_last_ = t;
  have_last_ = true;
  const PlanarTwist goal = allow_motion ? target(t) : PlanarTwist();
  const double dv = limits_.max_linear_acc * dt;
  out_.v.x() = approach(out_.v.x(), goal.v.x(), dv);
  out_.v.y() = approach(out_.v.y(), goal.v.y(), dv);
  out_.w = approach(out_.w, goal.w, limits_.max_angular_acc * dt);
  return out_;
}
}  // namespace quadruped_gait
