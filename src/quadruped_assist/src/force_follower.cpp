#include "quadruped_assist/force_follower.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "quadruped_common/validate.h"

namespace quadruped_assist
{
using quadruped_common::requireNonNegative;
using quadruped_common::requirePositive;

FollowerMode followerModeFromString(const std::string& name)
{
  if (name == "proportional")
    return FollowerMode::kProportional;
  if (name == "admittance")
    return FollowerMode::kAdmittance;
  if (name == "planar")
    return FollowerMode::kPlanar;
  throw std::invalid_argument("mode must be proportional, admittance or planar (got '" + name + "')");
}

const char* followerModeName(FollowerMode mode)
{
  switch (mode)
  {
    case FollowerMode::kProportional:
      return "proportional";
    case FollowerMode::kAdmittance:
      return "admittance";
    case FollowerMode::kPlanar:
      return "planar";
  }
  return "?";
}

const char* followerStateName(FollowerState state)
{
  switch (state)
  {
    case FollowerState::kFault:
      return "fault";
    case FollowerState::kEstop:
      return "estop";
    case FollowerState::kRearm:
      return "rearm";
    case FollowerState::kButtonOff:
      return "button_released";
    case FollowerState::kStale:
      return "stale";
    case FollowerState::kFollowing:
      return "following";
  }
  return "?";
}

namespace
{
void validateAxis(const AxisConfig& a, const std::string& ns)
{
  validate(a.admittance, ns + "/");
  requireNonNegative(a.deadband, ns + "/deadband");
  requireNonNegative(a.hysteresis, ns + "/hysteresis");
  requirePositive(a.limit, ns + "/f_max");
  if (a.limit <= a.deadband + a.hysteresis)
    throw std::invalid_argument(ns + "/f_max must exceed deadband + hysteresis");
}

AdmittanceConfig proportional(AdmittanceConfig c)
{
  // Eq. (12) exactly: no virtual mass, no rate limit (the speed limit stays as a safety clamp).
  c.mass = 0.0;
  c.max_accel = c.max_decel = 0.0;
  return c;
}

std::string format(const char* fmt, double a, double b)
{
  char buf[160];
  std::snprintf(buf, sizeof(buf), fmt, a, b);
  return buf;
}
}  // namespace

void validate(const FollowerConfig& c)
{
  validateAxis(c.push, "push");
  validateAxis(c.lateral, "lateral");
  validateAxis(c.yaw, "yaw");
  validate(c.sway);
  requirePositive(c.gait_period, "gait_period");
  requirePositive(c.sample_period, "sample_period");
  requirePositive(c.stale_periods, "stale_periods");
  requirePositive(c.timeout_periods, "timeout_periods");
  requireNonNegative(c.min_timeout, "min_timeout");
  if (std::max(c.min_timeout, c.timeout_periods * c.sample_period) <= c.stale_periods * c.sample_period)
    throw std::invalid_argument(
        "the force timeout max(min_timeout, timeout_periods * sample_period) must exceed "
        "stale_periods * sample_period");
  requireNonNegative(c.max_turn_rate, "turn/max_rate");
  requirePositive(c.turn_timeout, "turn/timeout");
  requireNonNegative(c.max_yaw_rate, "max_yaw_rate");
  requirePositive(c.clock_jump_back, "clock_jump_back");
  requireNonNegative(c.command_delay, "command_delay");
}

ForceFollower::ForceFollower(const FollowerConfig& config)
  : config_((validate(config), config)),
    stale_after_(config.stale_periods * config.sample_period),
    timeout_(std::max(config.min_timeout, config.timeout_periods * config.sample_period)),
    filter_{SwayFilter(config.sway), SwayFilter(config.sway), SwayFilter(config.sway)},
    deadband_{Deadband(config.push.deadband, config.push.hysteresis),
              Deadband(config.lateral.deadband, config.lateral.hysteresis),
              Deadband(config.yaw.deadband, config.yaw.hysteresis)},
    admittance_{Admittance(config.mode == FollowerMode::kProportional ? proportional(config.push.admittance)
                                                                      : config.push.admittance),
                Admittance(config.lateral.admittance), Admittance(config.yaw.admittance)},
    sample_interval_(config.sample_period),
    gait_period_(config.gait_period)
{
  retune();
}

void ForceFollower::retune()
{
  bool changed = false;
  for (SwayFilter& f : filter_)
    changed = f.tune(gait_period_, sample_interval_) || changed;
  if (changed)
    ++counters_.retunes;
}

bool ForceFollower::setGaitPeriod(double period)
{
  if (!std::isfinite(period) || !(period > 0.0))
  {
    ++counters_.rejected_period;
    return false;
  }
  gait_period_ = period;
  retune();
  return true;
}

void ForceFollower::stopMotion()
{
  for (int i = 0; i < kAxes; ++i)
  {
    admittance_[i].reset();
    deadband_[i].reset();
  }
}

bool ForceFollower::insideDeadband(const Wrench& w) const
{
  if (!deadband_[0].inside(w.fx))
    return false;
  return config_.mode != FollowerMode::kPlanar || (deadband_[1].inside(w.fy) && deadband_[2].inside(w.tz));
}

SampleResult ForceFollower::addForce(double t, const Wrench& w, bool saturated)
{
  const bool planar = config_.mode == FollowerMode::kPlanar;
  if (!std::isfinite(t) || !std::isfinite(w.fx) || (planar && (!std::isfinite(w.fy) || !std::isfinite(w.tz))))
  {
    ++counters_.non_finite;
    return SampleResult::kNonFinite;
  }
  if (have_sample_ && t <= t_last_)
  {
    if (t >= t_last_ - config_.clock_jump_back)
    {
      ++counters_.out_of_order;
      return SampleResult::kOutOfOrder;
    }
    // The clock went back (simulator reset, bag loop): a new run. Start over as freshly constructed, so
    // that nothing of the old timeline (admittance velocity, filter states, sample-period estimate, turn
    // input, latches) survives and the new run does not depend on the old one. Kept: the counters, the
    // button and e-stop inputs (their topics are latched/level, not timed) and the gait period.
    const FollowerCounters counters = counters_;
    const bool button = button_, estop = estop_;
    const double period = gait_period_;
    *this = ForceFollower(config_);
    counters_ = counters;
    ++counters_.clock_resets;
    button_ = button;
    estop_ = estop;
    gait_period_ = period;
    retune();
    rearm_reason_ = "clock jumped back";
  }
  const double dt = have_sample_ ? t - t_last_ : 0.0;
  const bool gap = !have_sample_ || dt >= timeout_;
  if (have_sample_ && gap && !rearm_)
  {
    // No command() call noticed the timeout (no timer ran): latch it here.
    rearm_ = true;
    rearm_reason_ = "force timed out";
    ++counters_.timeouts;
  }
  last_raw_ = w;
  last_saturated_ = saturated;
  ++counters_.accepted;

  if (!fault_)
  {
    const Wrench& l = w;
    if (saturated)
      fault_reason_ = "ADC saturated";
    else if (std::abs(l.fx) > config_.push.limit)
      fault_reason_ = format("overload: |force.x| %.1f N > f_max %.1f N", std::abs(l.fx), config_.push.limit);
    else if (planar && std::abs(l.fy) > config_.lateral.limit)
      fault_reason_ = format("overload: |force.y| %.1f N > f_max %.1f N", std::abs(l.fy), config_.lateral.limit);
    else if (planar && std::abs(l.tz) > config_.yaw.limit)
      fault_reason_ = format("overload: |torque.z| %.2f N m > %.2f N m", std::abs(l.tz), config_.yaw.limit);
    else
      fault_reason_.clear();
    if (!fault_reason_.empty())
    {
      fault_ = true;
      ++counters_.faults;
    }
  }

  const double raw[kAxes] = {w.fx, planar ? w.fy : 0.0, planar ? w.tz : 0.0};
  double filtered[kAxes];
  if (gap)
  {
    for (int i = 0; i < kAxes; ++i)
    {
      filter_[i].reset(raw[i]);  // no start-up transient after a gap
      filtered[i] = raw[i];
    }
  }
  else
  {
    // Running estimate of the sample period: the sway filter is designed for the real rate.
    sample_interval_ += 0.05 * (dt - sample_interval_);
    retune();
    for (int i = 0; i < kAxes; ++i)
      filtered[i] = filter_[i].step(raw[i]);
  }
  filtered_ = Wrench{filtered[0], filtered[1], filtered[2]};
  t_last_ = t;
  have_sample_ = true;

  // Hands off: the raw force and the filtered one (no sway-filter transient left) inside the dead-band.
  if (rearm_ && !estop_ && !fault_ && insideDeadband(w) && insideDeadband(filtered_))
    rearm_ = false;

  const bool may_move = !fault_ && !estop_ && !rearm_ && (button_ || !config_.require_button);
  if (!may_move)
  {
    stopMotion();
    return SampleResult::kAccepted;
  }
  if (config_.mode == FollowerMode::kProportional)
  {
    admittance_[0].step(w.fx, dt > 0.0 ? dt : sample_interval_);  // raw force: eq. (12), no filter
    return SampleResult::kAccepted;
  }
  const int axes = planar ? kAxes : 1;
  for (int i = 0; i < axes; ++i)
    admittance_[i].step(deadband_[i].apply(filtered[i]), dt > 0.0 ? dt : sample_interval_);
  return SampleResult::kAccepted;
}

void ForceFollower::setButton(bool held)
{
  button_ = held;
  if (!held && config_.require_button)
    stopMotion();
}

void ForceFollower::setEstop(bool active)
{
  if (active && !estop_)
  {
    rearm_ = true;
    rearm_reason_ = "after e-stop";
    stopMotion();
  }
  estop_ = active;
}

bool ForceFollower::setTurn(double t, double wz)
{
  if (!std::isfinite(t) || !std::isfinite(wz))
  {
    ++counters_.rejected_turn;
    return false;
  }
  turn_ = std::clamp(wz, -config_.max_turn_rate, config_.max_turn_rate);
  t_turn_ = t;
  have_turn_ = true;
  return true;
}

double ForceFollower::forceAge(double t) const
{
  return have_sample_ ? std::max(0.0, t - t_last_) : std::numeric_limits<double>::infinity();
}

Command ForceFollower::command(double t)
{
  const double age = forceAge(t);
  double scale = 1.0;
  if (fault_)
  {
    state_ = FollowerState::kFault;
    reason_ = fault_reason_ + " (latched until ~reset)";
  }
  else if (estop_)
  {
    state_ = FollowerState::kEstop;
    reason_ = "e-stop";
  }
  else
  {
    if (have_sample_ && age >= timeout_ && !rearm_)
    {
      rearm_ = true;
      rearm_reason_ = "force timed out";
      ++counters_.timeouts;
    }
    if (rearm_)
    {
      state_ = FollowerState::kRearm;
      reason_ = rearm_reason_ + ": waiting for the force inside the dead-band";
    }
    else if (config_.require_button && !button_)
    {
      state_ = FollowerState::kButtonOff;
      reason_ = "handle button released";
    }
    else if (age > stale_after_)
    {
      state_ = FollowerState::kStale;
      reason_ = "force stale: ramping down";
      scale = std::clamp((timeout_ - age) / (timeout_ - stale_after_), 0.0, 1.0);
    }
    else
    {
      state_ = FollowerState::kFollowing;
      reason_.clear();
    }
  }
  Command c;
  if (state_ != FollowerState::kFollowing && state_ != FollowerState::kStale)
  {
    stopMotion();
    return c;
  }
  c.vx = admittance_[0].velocity();
  if (config_.mode == FollowerMode::kPlanar)
  {
    c.vy = admittance_[1].velocity();
    c.wz = admittance_[2].velocity();
  }
  if (config_.turn_input && have_turn_ && t - t_turn_ <= config_.turn_timeout && t - t_turn_ >= -config_.turn_timeout)
    c.wz += turn_;
  c.wz = std::clamp(c.wz, -config_.max_yaw_rate, config_.max_yaw_rate);
  c.vx *= scale;
  c.vy *= scale;
  c.wz *= scale;
  return c;
}

bool ForceFollower::reset(std::string& message)
{
  if (!fault_)
  {
    message = "no fault latched";
    return true;
  }
  const bool planar = config_.mode == FollowerMode::kPlanar;
  if (last_saturated_ || std::abs(last_raw_.fx) > config_.push.limit ||
      (planar && (std::abs(last_raw_.fy) > config_.lateral.limit || std::abs(last_raw_.tz) > config_.yaw.limit)))
  {
    message = "not reset: the newest force sample is still saturated or beyond f_max";
    return false;
  }
  message = "fault cleared (" + fault_reason_ + "); moving again once the force is inside the dead-band";
  fault_ = false;
  fault_reason_.clear();
  rearm_ = true;
  rearm_reason_ = "after reset";
  stopMotion();
  return true;
}
}  // namespace quadruped_assist
