// The actuator model, ROS- and ODE-free: XM430-W210-R servos in position mode, as the implicit hinge motor
// rows of docs/architecture.md, Simulator. Per joint: a P-law velocity target saturated at the no-load speed, reached
// with at most the stall torque, and a row CFM 1/b that gives the DC motor's torque-speed line. Commands
// reach the motors after a latency (a fixed ring, no allocation per step). The Simulator applies row()
// to each ODE hinge every substep.
#pragma once

#include "quadruped_sim/robot_model.h"

#include <array>
#include <cstdint>
#include <vector>

namespace quadruped_sim
{
struct ServoConfig
{
  double position_gain = 37.0;        // [1/s] velocity command per rad of position error
  double back_emf_damping = -1.0;     // [N m s/rad] motor-row CFM = 1/b; < 0: URDF <dynamics damping>; 0: off
  double max_torque = -1.0;           // [N m] < 0: URDF <limit effort>
  double max_velocity = -1.0;         // [rad/s] < 0: URDF <limit velocity>
  double latency = 0.0033;            // [s] from command to motor
  int position_resolution = 4096;     // steps per turn in /joint_states (0: no quantisation)
  double velocity_resolution = 0.0;   // [rad/s] /joint_states velocity step (0: none)
  bool velocity_feedforward = false;  // add the commanded velocity to the servo's velocity command
  // /joint_states effort as the XM430's Present Current reports it: rounded to whole current units (2.69 mA)
  // through the datasheet torque constant (quadruped_dynamixel/xm430.h), i.e. steps of 3.51 mN m.
  bool current_quantisation = false;
  double current_noise_std = 0.0;  // [current units] white noise added before rounding (needs quantisation on)
};

// One hinge motor row: ODE's dParamVel, dParamFMax and dParamCFM.
struct MotorRow
{
  double velocity = 0.0;    // [rad/s]
  double max_torque = 0.0;  // [N m] 0: limp
  double cfm = 0.0;         // [rad/s per N m]
};

struct ServoCounters
{
  std::uint64_t commands = 0;
  std::uint64_t clamped = 0;           // command values outside the joint limits, clamped
  std::uint64_t non_finite = 0;        // NaN/inf command values, replaced by the previous target
  std::uint64_t latency_overflow = 0;  // commands dropped because the latency queue was full
};

class ServoModel
{
public:
  static constexpr int kQueue = 64;  // latency ring: pending commands

  // Limits, speed, torque and damping default to the joints' URDF values. Throws std::invalid_argument on
  // a non-finite or negative value, or a latency beyond the ring (kQueue - 2 control periods).
  ServoModel(const ServoConfig& config, const std::vector<JointSpec>& joints, std::int64_t control_period_ns);

  // Targets = `initial` (joint order, inside the limits or std::invalid_argument), queue empty, torque on.
  void reset(const std::vector<double>& initial);

  // Targets [rad] (velocity optional: null or empty) queued at now_ns, active after the latency. Out-of-limit
  // values are clamped, NaN/inf keep the previous target; both counted. Returns the number of values changed.
  // Throws std::invalid_argument for a size mismatch.
  int setCommand(const std::vector<double>& position, const std::vector<double>* velocity, std::int64_t now_ns);

  // Torque off: every row limp. Torque on: hold the joints where they are (`q`), like Torque Enable.
  void setTorqueEnabled(bool on, const std::vector<double>& q);
  bool torqueEnabled() const
  {
    return torque_on_;
  }

  // Commands whose latency has elapsed by now_ns become the active targets.
  void advance(std::int64_t now_ns);

  // The motor row of joint i at angle q [rad] and rate w [rad/s].
  MotorRow row(std::size_t i, double q, double w) const;

  const std::vector<double>& targets() const
  {
    return target_active_;
  }
  double lower(std::size_t i) const
  {
    return lower_[i];
  }
  double upper(std::size_t i) const
  {
    return upper_[i];
  }
  double maxVelocity(std::size_t i) const
  {
    return vmax_[i];
  }
  double maxTorque(std::size_t i) const
  {
    return tmax_[i];
  }
  const ServoCounters& counters() const
  {
    return counters_;
  }
  const ServoConfig& config() const
  {
    return c_;
  }

private:
  ServoConfig c_;
  std::int64_t latency_ns_ = 0;
  std::vector<std::string> names_;
  std::vector<double> kp_, vmax_, tmax_, cfm_, lower_, upper_;
  std::vector<double> target_cmd_, vel_cmd_, target_active_, vel_active_;
  std::vector<double> queue_pos_, queue_vel_;
  std::array<std::int64_t, kQueue> queue_time_{};
  int queue_head_ = 0;
  int queue_size_ = 0;
  bool torque_on_ = true;
  ServoCounters counters_;
};
}  // namespace quadruped_sim
