#include "quadruped_gait/speed_tracker.h"

#include <quadruped_common/validate.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace quadruped_gait
{
namespace
{
std::string key(const char* name)
{
  return std::string("gait parameter ") + name;
}
}  // namespace

void validateSpeedTrackingParams(const SpeedTrackingParams& p)
{
  quadruped_common::requirePositive(p.filter_time, key("speed_tracking/filter_time"));
  quadruped_common::requirePositive(p.integral_time, key("speed_tracking/integral_time"));
  quadruped_common::requireInRange(p.max_correction, 0.0, 0.9, key("speed_tracking/max_correction"));
  quadruped_common::requireInRange(p.max_reduction, 0.0, 0.9, key("speed_tracking/max_reduction"));
  quadruped_common::requirePositive(p.min_speed, key("speed_tracking/min_speed"));
  quadruped_common::requireInRange(p.stance_margin, 0.0, 0.45, key("speed_tracking/stance_margin"));
  quadruped_common::requirePositive(p.slip_gate, key("speed_tracking/slip_gate"));
}

SpeedTracker::SpeedTracker(const SpeedTrackingParams& params) : params_((validateSpeedTrackingParams(params), params))
{
}

void SpeedTracker::setEnabled(bool enabled)
{
  params_.enable = enabled;
  if (!enabled)
    reset();
}

void SpeedTracker::reset()
{
  have_prev_.fill(false);
  v_est_.setZero();
  v_cmd_f_.setZero();
  have_est_ = false;
  c_ = 0.0;
  clamped_ = false;
}

Eigen::Vector2d SpeedTracker::stroke(const Eigen::Vector2d& v_cmd) const
{
  return params_.enable ? Eigen::Vector2d((1.0 + c_) * v_cmd) : v_cmd;
}

void SpeedTracker::update(double dt, const Eigen::Vector2d& v_cmd, double w,
                          const std::array<Eigen::Vector3d, kLegs>& feet, const std::array<bool, kLegs>& use)
{
  if (!std::isfinite(dt) || !v_cmd.allFinite() || !std::isfinite(w))
  {
    ++rejected_;
    have_prev_.fill(false);  // the next difference would span this cycle
    return;
  }
  if (dt <= 0.0)
    return;  // repeated stamp: nothing moved
  // Body velocity seen from each stance foot, assumed fixed on the ground: p' = -v - w x p.
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(INFINITY);
  Eigen::Vector2d hi = Eigen::Vector2d::Constant(-INFINITY);
  int n = 0;
  for (std::size_t i = 0; i < kLegs; ++i)
  {
    const Eigen::Vector3d& p = feet[i];
    if (!use[i] || !p.allFinite())
    {
      have_prev_[i] = false;
      continue;
    }
    if (have_prev_[i])
    {
      const Eigen::Vector2d dp = (p - prev_[i]).head<2>() / dt;
      const Eigen::Vector3d mid = 0.5 * (p + prev_[i]);  // w x p over the step, second order
      const Eigen::Vector2d v = -dp - w * Eigen::Vector2d(-mid.y(), mid.x());
      sum += v;
      lo = lo.cwiseMin(v);
      hi = hi.cwiseMax(v);
      ++n;
    }
    prev_[i] = p;
    have_prev_[i] = true;
  }
  if (n == 0)
    return;  // no stance foot usable this cycle (change of pair): hold
  if ((hi - lo).maxCoeff() > params_.slip_gate)
  {
    ++rejected_;  // the stance feet disagree: at least one slides
    return;
  }
  // Both low-passes step only on sampled cycles, so they keep the same lag.
  const double a = std::min(1.0, dt / params_.filter_time);
  v_est_ += a * (sum / n - v_est_);
  v_cmd_f_ += a * (v_cmd - v_cmd_f_);
  have_est_ = true;
  const double speed = v_cmd_f_.norm();
  if (!params_.enable || speed < params_.min_speed || v_cmd.norm() < params_.min_speed)
    return;
  // Relative error along the command, clipped so one odd estimate cannot kick the integral.
  const double e = std::clamp((speed - v_est_.dot(v_cmd_f_) / speed) / speed, -1.0, 1.0);
  // Bounded integral: at the bound it stops growing (anti-windup) and leaves it as soon as the error turns.
  const double raw = c_ + dt / params_.integral_time * e;
  c_ = std::clamp(raw, -params_.max_reduction, params_.max_correction);
  clamped_ = c_ != raw;
}

void validatePeriodScheduleParams(const PeriodScheduleParams& p)
{
  quadruped_common::requireNonNegative(p.speed_low, key("period_schedule/speed_low"));
  quadruped_common::requirePositive(p.speed_high, key("period_schedule/speed_high"));
  if (p.speed_high <= p.speed_low)
    throw std::invalid_argument(key("period_schedule/speed_high") + " must exceed period_schedule/speed_low");
  quadruped_common::requireInRange(p.period_ratio, 0.1, 1.0, key("period_schedule/period_ratio"));
}

double scheduledPeriod(const PeriodScheduleParams& p, double base, double speed)
{
  if (!p.enable || !std::isfinite(speed))
    return base;
  const double s = std::clamp((speed - p.speed_low) / (p.speed_high - p.speed_low), 0.0, 1.0);
  return base * (1.0 - s * (1.0 - p.period_ratio));
}
}  // namespace quadruped_gait
