// The ROS-free walking controller: pattern generator, foot trajectories, command conditioning,
// heading correction, stand-up / sit-down and gait odometry. One update() per control cycle with the
// time and the measured joint angles of that cycle; returns the four foot targets (centres of the foot
// spheres) in base_link.
#pragma once

#include <Eigen/Core>

#include <array>
#include <functional>
#include <optional>
#include <string>

#include "quadruped_gait/command_filter.h"
#include "quadruped_gait/foot_trajectory.h"
#include "quadruped_gait/heading.h"
#include "quadruped_gait/phase_generator.h"
#include "quadruped_gait/posture.h"
#include "quadruped_gait/speed_tracker.h"

namespace quadruped_gait
{
// Foot position in base_link of leg `leg` for its joint angles q (hip_roll, hip_pitch, knee) [rad].
using ForwardKinematics = std::function<Eigen::Vector3d(std::size_t leg, const Eigen::Vector3d& q)>;
using LegJoints = std::array<Eigen::Vector3d, kLegs>;

// Touchdown detection from the measured joint torques (off by default). The load of a foot is the vertical
// (base_link z) ground reaction -J^-T tau of its leg, J from the FK. A swing foot loaded above load_threshold
// in the second half of its swing stops descending there and holds that height, on the ground, until its
// next lift-off (an early stance: the ground is higher than planned). A foot that reaches its planned
// touchdown without load keeps descending at extend_speed, at most max_extra_reach below the plan, until
// loaded, and holds the height reached (the ground is lower than planned). A held height returns to the
// planned one at return_rate while the foot stands: the body regains its height over the new ground level,
// and the servo sag (stance feet give a little, so the ground looks a few mm higher at every touchdown) cannot
// ratchet the body down step after step (measured in the simulator with return_rate 0: body 6 cm low).
struct TouchdownParams
{
  bool enable = false;
  double load_threshold = 4.0;   // [N] vertical ground reaction that counts as contact
  double max_extra_reach = 0.0;  // [m] how far below the planned touchdown a foot may search; 0: no search
  double extend_speed = 0.2;     // [m/s] descent of a foot searching for the ground
  double return_rate = 0.05;     // [m/s] a held foot height moves back to the planned one; 0: held as found
};

struct GaitParams
{
  double period = 0.0;                              // T [s]
  GaitPattern pattern;                              // offsets and duty factor
  double step_height = 0.0;                         // Delta h [m]
  double body_height = 0.0;                         // h: base_link above the ground [m]
  double foot_radius = 0.0;                         // radius of the foot sphere [m]; stance foot z = -(h - r)
  std::array<Eigen::Vector2d, kLegs> nominal_xy{};  // nominal stance foot x, y in base_link [m]
  double heading_gain = 0.0;                        // K_theta [1/s]
  bool heading_correction = true;
  double imu_timeout = 0.0;  // [s] older IMU data: open loop
  double cmd_timeout = 0.0;  // [s] no /cmd_vel for this long: stop
  VelocityLimits limits;
  double max_yaw_rate_demand = 0.0;  // |omega_d| limit after heading correction [rad/s]
  double stand_up_duration = 0.0;    // [s]
  double sit_down_duration = 0.0;    // [s]
  double sit_body_height = 0.0;      // body height when sat [m]
  double body_height_rate = 0.0;     // max rate of body height changes [m/s]
  double max_dt = 0.0;               // longer gaps between cycles are clamped to this [s]
  // Servo lag compensation: while walking the target sent is p + tau dp/dt, the inverse of a first-order
  // servo lag tau, so that the real foot follows the planned trajectory (touchdown with zero
  // ground-relative velocity) rather than a smoothed, delayed copy [s]; 0: off.
  double servo_lag_compensation = 0.0;
  // Swing ends at the height the foot had at lift-off (FK of the measured joints) instead of the
  // nominal -(h - r): loaded stance legs give a little (servo compliance), so the ground is closer to
  // the body than commanded and a swing to the nominal height would touch down early and scuff.
  bool touchdown_at_liftoff_height = false;
  // Lift-off point p0 of a swing: true = FK of the measured joints (paper section 3.2), false = the
  // last commanded target (continuous command; the measured foot lags the command by the servo lag).
  bool liftoff_from_measured = true;
  // Body attitude damping from the IMU roll/pitch: the foot targets are tilted against the deviation of
  // the body attitude from its low-passed value (so a steady slope is kept, the sway of a diagonal
  // stance is not): dz_i = gain (y_i e_roll - x_i e_pitch), clamped to max_offset. gain 0: off.
  double attitude_gain = 0.0;            // [-] 1 = cancel the measured deviation geometrically
  double attitude_reference_time = 1.0;  // [s] time constant of the reference (terrain) attitude
  double attitude_max_offset = 0.0;      // [m] limit of dz_i
  TouchdownParams touchdown;
  SpeedTrackingParams speed_tracking;    // outer loop on the stance stroke (speed_tracker.h)
  PeriodScheduleParams period_schedule;  // shorter period at high speed (speed_tracker.h)
  PostureParams posture;                 // posture and sway control (posture.h); excludes attitude_gain > 0
};
// Throws std::invalid_argument naming the bad parameter.
void validateParams(const GaitParams& params);

enum class Mode
{
  kWaiting,     // no measured joints yet: no targets
  kStandingUp,  // interpolating from the measured pose to the nominal stance
  kStanding,    // all feet down at the nominal stance
  kWalking,
  kStopping,  // zero command: stepping until every foot is back at the nominal stance
  kSitting,
  kSat
};
const char* modeName(Mode mode);  // names of quadruped_msgs/GaitState.mode

struct FootTargets
{
  std::array<Eigen::Vector3d, kLegs> position{};  // base_link [m]
  std::array<bool, kLegs> in_stance{};
  std::array<double, kLegs> phase{};  // phi_i in [0, 1)
};

class GaitController
{
public:
  GaitController(const GaitParams& params, ForwardKinematics fk);

  // Inputs (t [s], same clock as update()). Return false if rejected (non-finite).
  bool setCommand(double t, double vx, double vy, double wz);
  bool setImuOrientation(double t, double qw, double qx, double qy, double qz);

  // One control cycle at time t. `measured`: joint angles of this cycle (nullptr if unknown; then
  // lift-off uses the last target instead of FK). `effort`: joint torques [N m] of this cycle, same order
  // (nullptr if unknown: touchdown detection then plans as if it were off). Returns nullopt only while no
  // joints were ever seen.
  std::optional<FootTargets> update(double t, const LegJoints* measured, const LegJoints* effort = nullptr);

  // Services. Return false with a reason when the request cannot be honoured now.
  bool requestSitDown(std::string& reason);
  bool requestStandUp(std::string& reason);
  void setWalkingEnabled(bool enabled)
  {
    walking_enabled_ = enabled;
  }
  bool walkingEnabled() const
  {
    return walking_enabled_;
  }

  // Live tuning. Period, pattern (duty factor) and step height take effect at the next cycle
  // boundary; the body height is ramped at body_height_rate; the gain applies at once.
  void setPeriod(double period);
  void setPattern(const GaitPattern& pattern);
  void setDutyFactor(double beta);
  void setStepHeight(double step_height);
  void setBodyHeight(double body_height);
  void setHeadingGain(double gain);
  void setHeadingCorrection(bool enabled);
  void setPostureEnabled(bool enabled);  // at once; the posture state starts over

  // State.
  Mode mode() const
  {
    return mode_;
  }
  const PhaseGenerator& phaseGenerator() const
  {
    return phase_;
  }
  const PlanarTwist& command() const
  {
    return filter_.output();
  }
  bool commandTimedOut(double t) const
  {
    return filter_.timedOut(t);
  }
  std::size_t rejectedCommands() const
  {
    return filter_.rejected();
  }
  double yawRateDemand() const
  {
    return omega_d_;
  }
  const HeadingController& heading() const
  {
    return heading_;
  }
  bool imuFresh(double t) const
  {
    return heading_.imuFresh(t);
  }
  const GaitOdometry& odometry() const
  {
    return odom_;
  }
  const GaitParams& params() const
  {
    return params_;
  }
  double stepHeight() const
  {
    return step_height_;
  }
  double bodyHeight() const
  {
    return body_height_;
  }
  Eigen::Vector3d nominalFoot(std::size_t leg) const;  // at the current body height
  Eigen::Vector3d sitFoot(std::size_t leg) const;
  // Swing path of a leg in swing (for visualisation); nullopt in stance.
  std::optional<SwingPlan> swingPlan(std::size_t leg) const;
  // Attitude damping offsets dz_i [m] of the last cycle.
  const std::array<double, kLegs>& attitudeOffsets() const
  {
    return attitude_dz_;
  }
  const Posture& posture() const
  {
    return posture_;
  }
  const std::optional<FootTargets>& lastTargets() const
  {
    return targets_;
  }
  // Vertical ground reaction [N] of each foot in the last cycle (NaN without joints and torques).
  const std::array<double, kLegs>& footLoads() const
  {
    return loads_;
  }
  // Touchdown detection counters since construction: early (loaded in swing), late (searched below the plan).
  std::size_t earlyTouchdowns() const
  {
    return early_touchdowns_;
  }
  std::size_t lateTouchdowns() const
  {
    return late_touchdowns_;
  }
  // Speed tracking: stroke gain, estimate, rejected samples.
  const SpeedTracker& speedTracker() const
  {
    return speed_;
  }
  // Height offset [m] of each foot's held contact from the planned stance height (0 without detection).
  double touchdownOffset(std::size_t leg) const;

private:
  struct Leg
  {
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    bool in_stance = true;
    Eigen::Vector3d p0 = Eigen::Vector3d::Zero();
    double entry = 0.0;  // swing phase at which this swing began (> 0 after a gait change)
    SwingPlan plan;
    // Touchdown detection: contact found, the foot height held [m] until lift-off; still searching downwards.
    bool contact = false;
    double hold_z = 0.0;
    bool searching = false;
  };

  void startInterpolation(double t, Mode mode, const LegJoints* measured);
  Eigen::Vector3d measuredFoot(std::size_t leg, const LegJoints* measured, const Eigen::Vector3d& fallback) const;
  void walkStep(double t, double dt, const LegJoints* measured, bool stopping);
  bool atNominal() const;
  // Pieces of update(), in the order it runs them:
  double advanceClock(double t);  // dt of this cycle (clamped to max_dt), body height ramp
  void stepMode(double t, double dt, const LegJoints* measured);  // the mode state machine
  void interpolate(double t);                                     // standing up / sitting down (cosine blend)
  void holdFeet(bool sat);  // standing or sat: feet at their nominal / sit positions
  void updateOdometry(double t, double dt, bool moving);
  bool updateAttitudeReference(double t, double dt);                 // true: apply attitude damping this cycle
  double attitudeDampingOffset(const Eigen::Vector3d& p) const;      // dz of a foot at p [m]
  Eigen::Vector3d servoLagOffset(std::size_t leg, double dt) const;  // tau dp/dt [m]
  void updateLoads(const LegJoints* measured, const LegJoints* effort);
  std::array<Eigen::Vector3d, kLegs> postureOffsets(double t, const LegJoints* measured);
  bool loaded(std::size_t leg) const;                              // load above the threshold (false when unknown)
  double returnToPlan(double z, double planned, double dt) const;  // held height one cycle closer to the plan
  void updateSpeedTracker(double dt, const LegJoints* measured, bool moving);  // after the cycle's step

  GaitParams params_;
  ForwardKinematics fk_;
  PhaseGenerator phase_;
  CommandFilter filter_;
  HeadingController heading_;
  GaitOdometry odom_;
  SpeedTracker speed_;
  Posture posture_;
  std::array<Leg, kLegs> legs_{};
  std::array<Eigen::Vector3d, kLegs> interp_from_{};
  std::array<Eigen::Vector3d, kLegs> planned_prev_{};
  // Roll and pitch from the IMU [rad], their time, and the low-passed reference.
  double roll_ = 0.0;
  double pitch_ = 0.0;
  double t_attitude_ = 0.0;
  bool have_attitude_ = false;
  double roll_ref_ = 0.0;
  double pitch_ref_ = 0.0;
  bool have_attitude_ref_ = false;
  bool have_planned_prev_ = false;
  std::array<double, kLegs> attitude_dz_{};
  Mode mode_ = Mode::kWaiting;
  double t_prev_ = 0.0;
  double t_mode_ = 0.0;
  double omega_d_ = 0.0;
  double step_height_;
  std::optional<double> pending_step_height_;
  double body_height_;  // current (ramped)
  double body_height_target_;
  bool walking_enabled_ = true;
  bool sit_requested_ = false;
  bool stand_requested_ = false;
  std::optional<FootTargets> targets_;
  std::array<double, kLegs> loads_{};
  std::size_t early_touchdowns_ = 0;
  std::size_t late_touchdowns_ = 0;
};
}  // namespace quadruped_gait
