// ROS-free core of force_follower: handle wrench samples (stamped) -> body velocity command, with the
// safety state machine (dead-man button, stale and missing force, overload and ADC saturation
// latches, e-stop). Time is always an argument [s]; the node passes message stamps / ROS time.
#pragma once

#include <cstdint>
#include <string>

#include "quadruped_assist/filters.h"

namespace quadruped_assist
{
enum class FollowerMode
{
  kProportional,  // eq. (12) exactly: vx = K_f f (the paper's baseline)
  kAdmittance,    // M dv/dt + D v = f_eff on the push axis (default)
  kPlanar         // the same admittance on push, lateral force and yaw torque (three-axis handle)
};
FollowerMode followerModeFromString(const std::string& name);  // throws std::invalid_argument
const char* followerModeName(FollowerMode mode);

struct AxisConfig
{
  AdmittanceConfig admittance;
  double deadband = 1.0;    // [N] or [N m] subtracted from |f|
  double hysteresis = 0.5;  // [N] or [N m] extra |f| needed to engage
  double limit = 50.0;      // f_max [N] or [N m]: beyond it the follower stops and latches
};

struct FollowerConfig
{
  FollowerMode mode = FollowerMode::kAdmittance;
  AxisConfig push;  // force.x -> vx; admittance.gain is K_f (Table 1: 0.02 m/(s N))
  // force.y -> vy (planar): 0.01 m/(s N), 20 kg (0.2 s), +-0.1 m/s, 0.3 / 0.6 m/s^2; 1.5 N dead-band
  AxisConfig lateral{AdmittanceConfig{0.01, 20.0, 0.1, 0.1, 0.3, 0.6}, 1.5, 0.5, 50.0};
  // torque.z -> wz (planar): 0.2 rad/(s N m), 1 kg m^2 (0.2 s), +-0.5 rad/s, 1 / 2 rad/s^2; 0.2 N m
  AxisConfig yaw{AdmittanceConfig{0.2, 1.0, 0.5, 0.5, 1.0, 2.0}, 0.2, 0.1, 10.0};
  SwayFilterConfig sway;
  double gait_period = 0.5;       // T [s] until /gait/state says otherwise
  double sample_period = 0.0125;  // nominal force sample period [s] (HX711 at 80 SPS)
  double stale_periods = 2.0;     // a force older than this many sample periods ramps the command down
  double timeout_periods = 3.0;   // none for max(min_timeout, this many periods): zero, latched
  double min_timeout = 0.25;      // [s]
  bool require_button = true;     // motion only while the handle button is held
  bool turn_input = true;         // merge /assist/turn (yaw rate) into the command
  double max_turn_rate = 0.5;     // [rad/s] clamp of the turn input
  double turn_timeout = 0.5;      // [s] a turn input older than this counts as zero
  double max_yaw_rate = 0.6;      // [rad/s] clamp of the merged yaw rate (turn input + planar yaw)
  double clock_jump_back = 1.0;   // [s] a sample this much older than the last one: clock reset
  // [s] the stamped command (assist/cmd_vel_stamped) carries stamp = force stamp + command_delay: the
  // time it takes effect at the gait (0: as soon as it arrives; the gait applies a late command at its next
  // cycle). In lockstep a few control periods make every command arrive before its cycle (reproducible).
  double command_delay = 0.0;
};
void validate(const FollowerConfig& c);  // throws std::invalid_argument naming the parameter

struct Wrench
{
  double fx = 0.0;  // push along +x of loadcell_link [N]
  double fy = 0.0;  // lateral, +y left [N]
  double tz = 0.0;  // yaw torque, counter-clockwise seen from above [N m]
};

struct Command
{
  double vx = 0.0, vy = 0.0, wz = 0.0;  // base_link [m/s, rad/s]
  bool isZero() const
  {
    return vx == 0.0 && vy == 0.0 && wz == 0.0;
  }
};

// What the follower does now; the first that applies wins (table in README.md).
enum class FollowerState
{
  kFault,      // overload (|f| > f_max) or ADC saturation: latched until reset()
  kEstop,      // /estop true; then re-arm
  kRearm,      // no force yet, force timed out, after an e-stop or a reset: zero until the force
               // is inside the dead-band (hands off), so the robot never lurches on resumption
  kButtonOff,  // dead-man button released: zero
  kStale,      // newest sample older than stale_periods: command ramps to zero
  kFollowing
};
const char* followerStateName(FollowerState state);

enum class SampleResult
{
  kAccepted,
  kNonFinite,   // NaN/inf in the used components: ignored (as if missing: staleness runs on)
  kOutOfOrder,  // stamp not after the previous one: ignored
};

struct FollowerCounters
{
  std::uint64_t accepted = 0, non_finite = 0, out_of_order = 0, clock_resets = 0;
  std::uint64_t faults = 0, timeouts = 0, retunes = 0, rejected_turn = 0, rejected_period = 0;
};

class ForceFollower
{
public:
  explicit ForceFollower(const FollowerConfig& config);  // validates; throws std::invalid_argument

  // One force sample stamped t [s]. `saturated`: the ADC reported a clipped sample.
  SampleResult addForce(double t, const Wrench& w, bool saturated);
  void setButton(bool held);
  void setEstop(bool active);
  // Yaw-rate input [rad/s] at t. Returns false (ignored) if non-finite.
  bool setTurn(double t, double wz);
  // Gait period T [s] from /gait/state; retunes the sway filter. Returns false if not finite and > 0.
  bool setGaitPeriod(double period);
  // The command at time t (call it after each sample and from a timer). Latches a timeout.
  Command command(double t);
  // Clears a fault latch when the newest force is back within f_max and not saturated; then re-arm.
  bool reset(std::string& message);

  FollowerState state() const
  {
    return state_;
  }
  // Why the follower is latched or stopped ("" while following).
  const std::string& reason() const
  {
    return reason_;
  }
  bool latched() const
  {
    return fault_ || rearm_;
  }
  // Age of the newest accepted sample at time t [s] (infinity before the first).
  double forceAge(double t) const;
  double sampleInterval() const
  {
    return sample_interval_;
  }
  double timeout() const
  {
    return timeout_;
  }
  double staleAfter() const
  {
    return stale_after_;
  }
  const SwayFilter& swayFilter() const
  {
    return filter_[0];
  }
  const Wrench& filteredForce() const
  {
    return filtered_;
  }
  const FollowerCounters& counters() const
  {
    return counters_;
  }
  const FollowerConfig& config() const
  {
    return config_;
  }

private:
  static constexpr int kAxes = 3;
  void stopMotion();
  void retune();
  bool insideDeadband(const Wrench& w) const;

  FollowerConfig config_;
  double stale_after_, timeout_;
  SwayFilter filter_[kAxes];
  Deadband deadband_[kAxes];
  Admittance admittance_[kAxes];
  Wrench filtered_;
  double t_last_ = 0.0;
  bool have_sample_ = false;
  double sample_interval_;  // running estimate of the sample period [s]
  double gait_period_;
  bool button_ = false, estop_ = false, fault_ = false, rearm_ = true;
  std::string fault_reason_, rearm_reason_ = "no force yet", reason_ = "no force yet";
  Wrench last_raw_;
  bool last_saturated_ = false;
  double turn_ = 0.0, t_turn_ = 0.0;
  bool have_turn_ = false;
  FollowerState state_ = FollowerState::kRearm;
  FollowerCounters counters_;
};
}  // namespace quadruped_assist
