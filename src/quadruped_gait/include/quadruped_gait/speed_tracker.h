// Speed tracking (issue 13): a slow outer loop on the stance stroke, and a gait period schedule by speed.
//
// The trot undershoots its command (servo lag and compliance shorten the real stroke): the body velocity is
// estimated from the stance feet (FK of the measured joints, each foot fixed on the ground: v = -dp/dt - w x p),
// low-passed, and compared with the command low-passed the same way (same lag, so a ramp of the command is no
// error). The relative error along the command is integrated into a stroke gain c: the stance feet are driven
// at (1 + c) times the commanded velocity (eqs. 3 and 9 with that velocity). c is bounded (-max_reduction <= c <=
// max_correction, the integral stops at a bound: anti-windup), frozen while the estimate is unusable, and reset on
// stop.
//
// Slip: a stance foot that slides moves in base_link as its servos put it, so the kinematic estimate reads the
// stroke, not the ground: a slip shared by all stance feet reads as "tracking" and the loop does not raise the
// stroke to chase it (no wind-up on ice; it also cannot correct a slip-caused loss). Slip makes the estimate
// over-read, never under-read, so an estimate above the command is not trusted to shorten the stroke unless
// max_reduction > 0. Stance feet that disagree with each other by more than slip_gate (one slides, one grips) are
// not a valid measurement: that cycle's sample is dropped and counted.
//
// ROS-free; inputs of this cycle only (deterministic in lockstep).
#pragma once

#include <Eigen/Core>

#include <array>
#include <cstddef>

#include "quadruped_gait/phase_generator.h"

namespace quadruped_gait
{
struct SpeedTrackingParams
{
  bool enable = false;
  double filter_time = 0.5;     // [s] time constant of the low-pass on the estimated and the commanded velocity
  double integral_time = 2.0;   // [s] c grows by dt / integral_time times the relative speed error
  double max_correction = 0.3;  // [-] c <= this: stroke speed at most (1 + max_correction) x command
  double max_reduction = 0.0;   // [-] c >= -this: stroke speed at least (1 - max_reduction) x command
  double min_speed = 0.03;      // [m/s] below this (filtered) command speed the error is not integrated
  double stance_margin = 0.1;   // [-] fraction of the stance at each end not used (touchdown / lift-off transients)
  double slip_gate = 0.1;       // [m/s] stance feet whose velocities differ by more: the sample is dropped
};
// Throws std::invalid_argument naming the bad parameter (YAML key under speed_tracking/).
void validateSpeedTrackingParams(const SpeedTrackingParams& params);

class SpeedTracker
{
public:
  explicit SpeedTracker(const SpeedTrackingParams& params);

  // One control cycle. dt [s] since the last cycle; v_cmd: the commanded body velocity of this cycle [m/s]
  // (x, y in base_link); w: the yaw rate the stance feet are driven at [rad/s]; feet: FK of the measured joints
  // (base_link, [m]; a non-finite entry is unknown); use[i]: foot i is in the usable part of its stance.
  // Non-finite dt, v_cmd or w: nothing is learnt this cycle (counted).
  void update(double dt, const Eigen::Vector2d& v_cmd, double w, const std::array<Eigen::Vector3d, kLegs>& feet,
              const std::array<bool, kLegs>& use);
  // The stroke velocity for the command: (1 + c) v_cmd when enabled, v_cmd otherwise.
  Eigen::Vector2d stroke(const Eigen::Vector2d& v_cmd) const;
  // Back to c = 0 and no estimate (stop, restart).
  void reset();

  const SpeedTrackingParams& params() const
  {
    return params_;
  }
  void setEnabled(bool enabled);
  double correction() const
  {
    return c_;
  }
  // Low-passed estimated body velocity [m/s] (base_link x, y); valid once a sample was taken since the reset.
  const Eigen::Vector2d& estimate() const
  {
    return v_est_;
  }
  bool estimateValid() const
  {
    return have_est_;
  }
  std::size_t rejectedSamples() const
  {
    return rejected_;
  }
  // The last integration step was stopped by a bound (anti-windup active).
  bool saturated() const
  {
    return clamped_;
  }

private:
  SpeedTrackingParams params_;
  std::array<Eigen::Vector3d, kLegs> prev_{};
  std::array<bool, kLegs> have_prev_{};
  Eigen::Vector2d v_est_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d v_cmd_f_ = Eigen::Vector2d::Zero();
  bool have_est_ = false;
  double c_ = 0.0;
  bool clamped_ = false;
  std::size_t rejected_ = 0;
};

// Gait period by commanded speed: Table 1's period up to speed_low, then linearly shorter, reaching
// period_ratio x the base period at speed_high and above. Disabled: the base period at every speed.
struct PeriodScheduleParams
{
  bool enable = false;
  double speed_low = 0.15;    // [m/s] at or below: the base period (Table 1's T)
  double speed_high = 0.30;   // [m/s] at or above: period_ratio x the base period
  double period_ratio = 0.8;  // [-] in (0, 1]
};
void validatePeriodScheduleParams(const PeriodScheduleParams& params);
// The period for base period `base` [s] at translational command speed `speed` [m/s] (non-finite: base).
double scheduledPeriod(const PeriodScheduleParams& params, double base, double speed);
}  // namespace quadruped_gait
