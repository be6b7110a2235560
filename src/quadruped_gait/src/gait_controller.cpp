#include "quadruped_gait/gait_controller.h"

#include <quadruped_common/angles.h>
#include <quadruped_common/validate.h>
#include <quadruped_ik/leg_statics.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace quadruped_gait
{
namespace
{
// The common validators, with the parameter named as the gait's YAML key.
void requireFinite(double x, const char* name)
{
  quadruped_common::requireFinite(x, std::string("gait parameter ") + name);
}
void requirePositive(double x, const char* name)
{
  quadruped_common::requirePositive(x, std::string("gait parameter ") + name);
}
void requireNonNegative(double x, const char* name)
{
  quadruped_common::requireNonNegative(x, std::string("gait parameter ") + name);
}
double cosineBlend(double s)
{
  s = std::clamp(s, 0.0, 1.0);
  return 0.5 * (1.0 - std::cos(M_PI * s));
}
}  // namespace

void validateParams(const GaitParams& p)
{
  validatePeriod(p.period);
  validatePattern(p.pattern);
  requireNonNegative(p.step_height, "step_height");
  requireNonNegative(p.foot_radius, "foot_radius");
  requirePositive(p.body_height, "body_height");
  if (p.body_height <= p.foot_radius)
  {
    throw std::invalid_argument("gait parameter body_height must exceed foot_radius");
  }
  for (std::size_t i = 0; i < kLegs; ++i)
  {
    requireFinite(p.nominal_xy[i].x(), "nominal_xy.x");
    requireFinite(p.nominal_xy[i].y(), "nominal_xy.y");
  }
  requireNonNegative(p.heading_gain, "heading_gain");
  requirePositive(p.imu_timeout, "imu_timeout");
  requirePositive(p.cmd_timeout, "cmd_timeout");
  validateLimits(p.limits);
  requireNonNegative(p.max_yaw_rate_demand, "max_yaw_rate_demand");
  requirePositive(p.stand_up_duration, "stand_up_duration");
  requirePositive(p.sit_down_duration, "sit_down_duration");
  requirePositive(p.sit_body_height, "sit_body_height");
  if (p.sit_body_height <= p.foot_radius)
  {
    throw std::invalid_argument("gait parameter sit_body_height must exceed foot_radius");
  }
  requirePositive(p.body_height_rate, "body_height_rate");
  requirePositive(p.max_dt, "max_dt");
  requireNonNegative(p.servo_lag_compensation, "servo_lag_compensation");
  requireNonNegative(p.attitude_gain, "attitude_gain");
  requirePositive(p.attitude_reference_time, "attitude_reference_time");
  requireNonNegative(p.attitude_max_offset, "attitude_max_offset");
  requirePositive(p.touchdown.load_threshold, "touchdown/load_threshold");
  requireNonNegative(p.touchdown.max_extra_reach, "touchdown/max_extra_reach");
  requirePositive(p.touchdown.extend_speed, "touchdown/extend_speed");
  requireNonNegative(p.touchdown.return_rate, "touchdown/return_rate");
  validateSpeedTrackingParams(p.speed_tracking);
  validatePeriodScheduleParams(p.period_schedule);
  validatePostureParams(p.posture);
  if (p.posture.enable && p.attitude_gain > 0.0)
  {
    throw std::invalid_argument("gait parameters posture/enable and attitude/gain > 0 exclude each other");
  }
}

const char* modeName(Mode mode)
{
  switch (mode)
  {
    case Mode::kWaiting:
      return "waiting";
    case Mode::kStandingUp:
      return "standing_up";
    case Mode::kStanding:
      return "standing";
    case Mode::kWalking:
      return "walking";
    case Mode::kStopping:
      return "stopping";
    case Mode::kSitting:
      return "sitting";
    case Mode::kSat:
      return "sat";
  }
  return "unknown";
}

GaitController::GaitController(const GaitParams& params, ForwardKinematics fk)
  : params_((validateParams(params), params)),
    fk_(std::move(fk)),
    phase_(params.period, params.pattern),
    filter_(params.limits, params.cmd_timeout),
    heading_(params.heading_gain, params.imu_timeout, params.heading_correction),
    speed_(params.speed_tracking),
    posture_(params.posture),
    step_height_(params.step_height),
    body_height_(params.body_height),
    body_height_target_(params.body_height)
{
  loads_.fill(std::numeric_limits<double>::quiet_NaN());
}

bool GaitController::setCommand(double t, double vx, double vy, double wz)
{
  return filter_.setCommand(t, vx, vy, wz);
}

bool GaitController::setImuOrientation(double t, double qw, double qx, double qy, double qz)
{
  const double n = std::sqrt(qw * qw + qx * qx + qy * qy + qz * qz);
  if (!std::isfinite(n) || n < 0.5 || n > 1.5)  // not a rotation (e.g. an all-zero "unknown" quaternion)
  {
    return false;
  }
  qw /= n;
  qx /= n;
  qy /= n;
  qz /= n;
  if (!heading_.setYaw(t, quadruped_common::yawFromQuaternion(qw, qx, qy, qz)))  // eq. (10)
  {
    return false;
  }
  // Roll and pitch (z-y-x convention), for the attitude damping.
  roll_ = quadruped_common::rollFromQuaternion(qw, qx, qy, qz);
  pitch_ = quadruped_common::pitchFromQuaternion(qw, qx, qy, qz);
  t_attitude_ = t;
  have_attitude_ = true;
  return true;
}

Eigen::Vector3d GaitController::nominalFoot(std::size_t leg) const
{
  const Eigen::Vector2d& xy = params_.nominal_xy.at(leg);
  return {xy.x(), xy.y(), -(body_height_ - params_.foot_radius)};
}

Eigen::Vector3d GaitController::sitFoot(std::size_t leg) const
{
  const Eigen::Vector2d& xy = params_.nominal_xy.at(leg);
  return {xy.x(), xy.y(), -(params_.sit_body_height - params_.foot_radius)};
}

void GaitController::setPeriod(double period)
{
  phase_.requestPeriod(period);
  params_.period = period;
}

void GaitController::setPattern(const GaitPattern& pattern)
{
  phase_.requestPattern(pattern);
  params_.pattern = pattern;
}

void GaitController::setDutyFactor(double beta)
{
  GaitPattern p = params_.pattern;
  p.duty_factor = beta;
  setPattern(p);
}

void GaitController::setStepHeight(double step_height)
{
  requireNonNegative(step_height, "step_height");
  params_.step_height = step_height;
  if (phase_.running())
  {
    pending_step_height_ = step_height;
  }
  else
  {
    step_height_ = step_height;
  }
}

void GaitController::setBodyHeight(double body_height)
{
  requirePositive(body_height, "body_height");
  if (body_height <= params_.foot_radius)
  {
    throw std::invalid_argument("gait parameter body_height must exceed foot_radius");
  }
  params_.body_height = body_height;
  body_height_target_ = body_height;
}

void GaitController::setHeadingGain(double gain)
{
  heading_.setGain(gain);
  params_.heading_gain = gain;
}

void GaitController::setHeadingCorrection(bool enabled)
{
  heading_.setEnabled(enabled);
  params_.heading_correction = enabled;
}

void GaitController::setPostureEnabled(bool enabled)
{
  PostureParams p = params_.posture;
  p.enable = enabled;
  if (enabled && params_.attitude_gain > 0.0)
  {
    throw std::invalid_argument("gait parameters posture/enable and attitude/gain > 0 exclude each other");
  }
  posture_ = Posture(p);
  params_.posture = p;
}

bool GaitController::requestSitDown(std::string& reason)
{
  switch (mode_)
  {
    case Mode::kWaiting:
      reason = "no joint states received yet";
      return false;
    case Mode::kSat:
    case Mode::kSitting:
      reason = "already sitting";
      return true;
    default:
      sit_requested_ = true;
      stand_requested_ = false;
      reason = (mode_ == Mode::kWalking || mode_ == Mode::kStopping) ? "stopping, then sitting down" : "sitting down";
      return true;
  }
}

bool GaitController::requestStandUp(std::string& reason)
{
  switch (mode_)
  {
    case Mode::kWaiting:
      reason = "no joint states received yet";
      return false;
    case Mode::kSat:
    case Mode::kSitting:
      stand_requested_ = true;
      reason = "standing up";
      return true;
    default:
      sit_requested_ = false;
      reason = "already standing";
      return true;
  }
}

std::optional<SwingPlan> GaitController::swingPlan(std::size_t leg) const
{
  const Leg& l = legs_.at(leg);
  if ((mode_ != Mode::kWalking && mode_ != Mode::kStopping) || l.in_stance)
  {
    return std::nullopt;
  }
  return l.plan;
}

Eigen::Vector3d GaitController::measuredFoot(std::size_t leg, const LegJoints* measured,
                                             const Eigen::Vector3d& fallback) const
{
  if (measured == nullptr || !fk_)
  {
    return fallback;
  }
  try
  {
    const Eigen::Vector3d p = fk_(leg, (*measured)[leg]);
    return p.allFinite() ? p : fallback;
  }
  catch (const std::invalid_argument&)
  {
    return fallback;  // NaN joint reading: keep the last target
  }
}

void GaitController::startInterpolation(double t, Mode mode, const LegJoints* measured)
{
  for (std::size_t i = 0; i < kLegs; ++i)
  {
    const Eigen::Vector3d fallback = targets_ ? targets_->position[i] : nominalFoot(i);
    interp_from_[i] = measuredFoot(i, measured, fallback);
  }
  mode_ = mode;
  t_mode_ = t;
  phase_.stop();
  for (Leg& l : legs_)
  {
    l.in_stance = true;
    l.contact = false;
    l.searching = false;
  }
}

bool GaitController::atNominal() const
{
  for (std::size_t i = 0; i < kLegs; ++i)
  {
    // A foot holding a detected contact is at its nominal x, y on the ground it found.
    Eigen::Vector3d goal = nominalFoot(i);
    goal.z() += touchdownOffset(i);
    if (!legs_[i].in_stance || (legs_[i].p - goal).norm() > 1e-6)
    {
      return false;
    }
  }
  return true;
}

void GaitController::walkStep(double t, double dt, const LegJoints* measured, bool stopping)
{
  const PlanarTwist& cmd = filter_.output();
  const double period = scheduledPeriod(params_.period_schedule, params_.period, cmd.v.norm());
  if (period != phase_.period())
    phase_.requestPeriod(period);  // at the next cycle boundary
  if (phase_.update(t) && pending_step_height_)
  {
    step_height_ = *pending_step_height_;
    pending_step_height_.reset();
  }
  const double omega = stopping ? cmd.w : heading_.update(t, dt, cmd.w);
  omega_d_ = std::clamp(omega, -params_.max_yaw_rate_demand, params_.max_yaw_rate_demand);
  const Eigen::Vector2d v = speed_.stroke(cmd.v);  // the command, corrected by the speed loop
  const double w = omega_d_;
  const double half_stance = 0.5 * phase_.stanceDuration();
  for (std::size_t i = 0; i < kLegs; ++i)
  {
    Leg& leg = legs_[i];
    const Eigen::Vector3d nominal = nominalFoot(i);
    const TouchdownParams& td = params_.touchdown;
    if (phase_.inStance(i))
    {
      if (!leg.in_stance && leg.contact)
      {
        leg.in_stance = true;  // touched down early: already standing where it landed
        leg.p = stanceStep(leg.p, v, w, dt);
      }
      else if (!leg.in_stance)
      {
        // Touchdown: start from the planned touchdown point, moved by the part of this cycle
        // already spent in stance.
        leg.in_stance = true;
        leg.p = stanceStep(touchdownPoint(nominal, v, w, half_stance), v, w, phase_.legPhase(i) * phase_.period());
        if (td.enable && td.max_extra_reach > 0.0 && std::isfinite(loads_[i]) && !loaded(i))
        {
          // No ground where planned: search below it.
          leg.searching = true;
          leg.hold_z = nominal.z();
          ++late_touchdowns_;
        }
      }
      else
      {
        leg.p = stanceStep(leg.p, v, w, dt);  // eq. (9)
      }
      if (leg.searching)
      {
        if (loaded(i))
        {
          leg.searching = false;
          leg.contact = true;
        }
        else
        {
          leg.hold_z = std::max(nominal.z() - td.max_extra_reach, leg.hold_z - td.extend_speed * dt);
        }
      }
      else if (leg.contact)
      {
        leg.hold_z = returnToPlan(leg.hold_z, nominal.z(), dt);
      }
      leg.p.z() = (leg.contact || leg.searching) ? leg.hold_z : nominal.z();
      continue;
    }
    const double s = phase_.swingPhase(i);
    if (leg.in_stance)
    {
      // Lift-off: p0 from FK of the measured joints (paper section 3.2).
      leg.in_stance = false;
      leg.p0 = params_.liftoff_from_measured ? measuredFoot(i, measured, leg.p) : leg.p;
      leg.entry = s;  // > 0 only right after a change of gait put the leg mid-swing
      leg.contact = false;
      leg.searching = false;
    }
    if (leg.contact)
    {
      leg.p = stanceStep(leg.p, v, w, dt);  // early stance: the foot stays where it touched the ground
      leg.hold_z = returnToPlan(leg.hold_z, nominal.z(), dt);
      leg.p.z() = leg.hold_z;
      continue;
    }
    const double remaining = 1.0 - leg.entry;
    SwingPlan& plan = leg.plan;
    plan.p0 = leg.p0;
    plan.pd = touchdownPoint(nominal, v, w, half_stance);  // eq. (3), follows the current command
    plan.v = v;
    plan.w = w;
    plan.duration = phase_.swingDuration() * remaining;
    plan.ground_z = params_.touchdown_at_liftoff_height ? leg.p0.z() : nominal.z();
    plan.step_height = step_height_;
    const double progress = remaining > 1e-9 ? (s - leg.entry) / remaining : 1.0;
    if (td.enable && progress >= 0.5 && loaded(i))
    {
      // Loaded in the second half of the swing: the ground is here, stop descending and stand.
      leg.contact = true;
      leg.hold_z = leg.p.z();
      ++early_touchdowns_;
      leg.p = stanceStep(leg.p, v, w, dt);
      continue;
    }
    leg.p = swingPosition(plan, progress);
  }
}

double GaitController::returnToPlan(double z, double planned, double dt) const
{
  const double step = params_.touchdown.return_rate * dt;
  return z + std::clamp(planned - z, -step, step);
}

double GaitController::touchdownOffset(std::size_t leg) const
{
  const Leg& l = legs_.at(leg);
  return (l.contact || l.searching) ? l.hold_z - nominalFoot(leg).z() : 0.0;
}

bool GaitController::loaded(std::size_t leg) const
{
  return loads_[leg] > params_.touchdown.load_threshold;  // false for NaN
}

void GaitController::updateLoads(const LegJoints* measured, const LegJoints* effort)
{
  loads_.fill(std::numeric_limits<double>::quiet_NaN());
  if (measured == nullptr || effort == nullptr || !fk_)
    return;
  constexpr double kH = 1e-6;  // [rad] central differences of the FK: J to ~1e-10 relative
  for (std::size_t i = 0; i < kLegs; ++i)
  {
    const Eigen::Vector3d& q = (*measured)[i];
    const Eigen::Vector3d& tau = (*effort)[i];
    if (!q.allFinite() || !tau.allFinite())
      continue;
    try
    {
      Eigen::Matrix3d J;
      for (int j = 0; j < 3; ++j)
      {
        Eigen::Vector3d dq = Eigen::Vector3d::Zero();
        dq[j] = kH;
        J.col(j) = (fk_(i, q + dq) - fk_(i, q - dq)) / (2.0 * kH);
      }
      const double f = quadruped_ik::groundReaction(J, tau).z();
      loads_[i] = std::isfinite(f) ? f : std::numeric_limits<double>::quiet_NaN();
    }
    catch (const std::invalid_argument&)
    {
      // FK refused the angles: load unknown this cycle.
    }
  }
}

double GaitController::advanceClock(double t)
{
  // A repeated or backward stamp advances nothing; a long gap (pause) counts as max_dt.
  const double dt = std::min(std::max(t - t_prev_, 0.0), params_.max_dt);
  t_prev_ = t;
  body_height_ +=
      std::clamp(body_height_target_ - body_height_, -params_.body_height_rate * dt, params_.body_height_rate * dt);
  return dt;
}

void GaitController::interpolate(double t)
{
  const bool up = mode_ == Mode::kStandingUp;
  const double s = (t - t_mode_) / (up ? params_.stand_up_duration : params_.sit_down_duration);
  const double b = cosineBlend(s);
  for (std::size_t i = 0; i < kLegs; ++i)
  {
    const Eigen::Vector3d goal = up ? nominalFoot(i) : sitFoot(i);
    legs_[i].p = interp_from_[i] + (goal - interp_from_[i]) * b;
    legs_[i].in_stance = true;
  }
  if (s >= 1.0)
    mode_ = up ? Mode::kStanding : Mode::kSat;
}

void GaitController::holdFeet(bool sat)
{
  for (std::size_t i = 0; i < kLegs; ++i)
  {
    legs_[i].p = sat ? sitFoot(i) : nominalFoot(i);
    if (!sat)
      legs_[i].p.z() += touchdownOffset(i);  // standing on the ground the feet found
    legs_[i].in_stance = true;
  }
}

void GaitController::stepMode(double t, double dt, const LegJoints* measured)
{
  if (stand_requested_ && (mode_ == Mode::kSat || mode_ == Mode::kSitting))
  {
    stand_requested_ = false;
    startInterpolation(t, Mode::kStandingUp, measured);
  }
  const bool may_walk = walking_enabled_ && !sit_requested_;
  const bool wants_motion = may_walk && !filter_.target(t).isZero();
  const bool legged = mode_ == Mode::kStanding || mode_ == Mode::kWalking || mode_ == Mode::kStopping;
  filter_.update(t, may_walk && legged);

  switch (mode_)
  {
    case Mode::kWaiting:
      break;
    case Mode::kStandingUp:
    case Mode::kSitting:
      interpolate(t);
      break;
    case Mode::kStanding:
      holdFeet(false);
      if (sit_requested_)
      {
        sit_requested_ = false;
        startInterpolation(t, Mode::kSitting, nullptr);
      }
      else if (wants_motion)
      {
        mode_ = Mode::kWalking;
        phase_.start(t);
        heading_.reset();
        walkStep(t, dt, measured, false);
      }
      break;
    case Mode::kWalking:
    case Mode::kStopping:
      if (wants_motion && mode_ == Mode::kStopping)
        heading_.reset();  // theta_ref did not follow while stopping
      mode_ = wants_motion ? Mode::kWalking : Mode::kStopping;
      walkStep(t, dt, measured, mode_ == Mode::kStopping);
      if (mode_ == Mode::kStopping && filter_.output().isZero() && atNominal())
      {
        mode_ = Mode::kStanding;
        phase_.stop();
      }
      break;
    case Mode::kSat:
      holdFeet(true);
      break;
  }
}

void GaitController::updateSpeedTracker(double dt, const LegJoints* measured, bool moving)
{
  if (!moving)
  {
    speed_.reset();  // standing (or sitting): the next walk starts from the plain command
    return;
  }
  if (!params_.speed_tracking.enable)
    return;
  // FK of the measured feet in the middle part of their stance (not at touchdown or lift-off).
  std::array<Eigen::Vector3d, kLegs> feet;
  std::array<bool, kLegs> use{};
  const double beta = phase_.pattern().duty_factor;
  const double margin = params_.speed_tracking.stance_margin * beta;
  for (std::size_t i = 0; i < kLegs; ++i)
  {
    feet[i] = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
    const double phi = phase_.legPhase(i);
    use[i] = phase_.running() && legs_[i].in_stance && phi >= margin && phi <= beta - margin;
    if (!use[i] || measured == nullptr || !fk_)
      continue;
    try
    {
      feet[i] = fk_(i, (*measured)[i]);
    }
    catch (const std::invalid_argument&)
    {
      // NaN joint reading: unknown foot (the tracker skips it)
    }
  }
  speed_.update(dt, filter_.output().v, omega_d_, feet, use);
}

void GaitController::updateOdometry(double t, double dt, bool moving)
{
  // Commanded-velocity dead reckoning with the IMU yaw when fresh (docs/architecture.md, "Frames").
  odom_.update(dt, moving ? filter_.output().v : Eigen::Vector2d::Zero(), omega_d_, heading_.yaw(t));
}

bool GaitController::updateAttitudeReference(double t, double dt)
{
  // Only with a fresh IMU: the reference follows the measured attitude with attitude_reference_time,
  // so a steady slope is kept and only the deviation (sway) is damped.
  const bool fresh = have_attitude_ && heading_.imuFresh(t);
  if (!fresh)
    return false;
  if (!have_attitude_ref_)
  {
    roll_ref_ = roll_;
    pitch_ref_ = pitch_;
    have_attitude_ref_ = true;
  }
  const double a = std::min(1.0, dt / params_.attitude_reference_time);
  roll_ref_ += a * (roll_ - roll_ref_);
  pitch_ref_ += a * (pitch_ - pitch_ref_);
  return params_.attitude_gain > 0.0 &&
         (mode_ == Mode::kWalking || mode_ == Mode::kStopping || mode_ == Mode::kStanding);
}

double GaitController::attitudeDampingOffset(const Eigen::Vector3d& p) const
{
  // dz_i = gain (y_i e_roll - x_i e_pitch): lower the feet on the side the body tilts down to.
  return std::clamp(
      params_.attitude_gain * (p.y() * quadruped_common::wrapAngle(roll_ - roll_ref_) - p.x() * (pitch_ - pitch_ref_)),
      -params_.attitude_max_offset, params_.attitude_max_offset);
}

std::array<Eigen::Vector3d, kLegs> GaitController::postureOffsets(double t, const LegJoints* measured)
{
  PostureInput in;
  const bool moving = mode_ == Mode::kWalking || mode_ == Mode::kStopping;
  in.active = params_.posture.enable && (moving || mode_ == Mode::kStanding);
  if (!in.active)
    return posture_.update(t, in);  // zeros, state reset
  in.attitude_valid = have_attitude_ && heading_.imuFresh(t);
  in.roll = roll_;
  in.pitch = pitch_;
  const Eigen::Vector3d unknown = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  for (std::size_t i = 0; i < kLegs; ++i)
  {
    in.measured[i] = measuredFoot(i, measured, unknown);
    in.planned[i] = legs_[i].p;
    in.in_stance[i] = legs_[i].in_stance || legs_[i].contact;
    in.phase[i] = moving ? phase_.legPhase(i) : 0.0;  // standing: no pair lifts next
  }
  return posture_.update(t, in);
}

Eigen::Vector3d GaitController::servoLagOffset(std::size_t leg, double dt) const
{
  // tau dp/dt: the inverse of a first-order servo lag tau, so the real foot follows the plan.
  return params_.servo_lag_compensation * (legs_[leg].p - planned_prev_[leg]) / dt;
}

std::optional<FootTargets> GaitController::update(double t, const LegJoints* measured, const LegJoints* effort)
{
  if (!std::isfinite(t))
    throw std::invalid_argument("gait update: time is not finite");
  if (mode_ == Mode::kWaiting)
  {
    if (measured == nullptr)
      return std::nullopt;  // nothing to stand up from yet
    t_prev_ = t;
    startInterpolation(t, Mode::kStandingUp, measured);
  }
  const double dt = advanceClock(t);
  if (params_.touchdown.enable)
    updateLoads(measured, effort);
  stepMode(t, dt, measured);
  const bool moving = mode_ == Mode::kWalking || mode_ == Mode::kStopping;
  if (!moving)
    omega_d_ = 0.0;
  updateOdometry(t, dt, moving);
  updateSpeedTracker(dt, measured, moving);
  const bool damp = updateAttitudeReference(t, dt);
  const bool compensate = moving && params_.servo_lag_compensation > 0.0 && have_planned_prev_ && dt > 0.0;
  const std::array<Eigen::Vector3d, kLegs> posture = postureOffsets(t, measured);

  FootTargets out;
  for (std::size_t i = 0; i < kLegs; ++i)
  {
    out.position[i] = legs_[i].p;
    if (compensate)
      out.position[i] += servoLagOffset(i, dt);
    attitude_dz_[i] = damp ? attitudeDampingOffset(legs_[i].p) : 0.0;
    out.position[i].z() += attitude_dz_[i];
    out.position[i] += posture[i];
    planned_prev_[i] = legs_[i].p;
    out.in_stance[i] = legs_[i].in_stance || legs_[i].contact;
    out.phase[i] = phase_.legPhase(i);
  }
  have_planned_prev_ = true;
  targets_ = out;
  return targets_;
}
}  // namespace quadruped_gait
