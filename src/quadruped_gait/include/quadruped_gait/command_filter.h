// Velocity command conditioning between /cmd_vel and the gait: rejects non-finite commands (the last
// valid one is held and still times out), clamps to the velocity limits, limits the acceleration
// and drops the command to zero when none has arrived for `timeout` seconds.
#pragma once

#include <Eigen/Core>

#include <cstddef>

namespace quadruped_gait
{
struct VelocityLimits
{
  double max_forward = 0.0;      // vx <= max_forward [m/s]
  double max_backward = 0.0;     // vx >= -max_backward [m/s]
  double max_lateral = 0.0;      // |vy| [m/s]
  double max_yaw_rate = 0.0;     // |wz| [rad/s]
  double max_linear_acc = 0.0;   // per axis [m/s^2]
  double max_angular_acc = 0.0;  // [rad/s^2]
};
void validateLimits(const VelocityLimits& limits);  // throws std::invalid_argument

struct PlanarTwist
{
  Eigen::Vector2d v = Eigen::Vector2d::Zero();  // [m/s] base_link
  double w = 0.0;                               // [rad/s]
  bool isZero() const
  {
    return v.x() == 0.0 && v.y() == 0.0 && w == 0.0;
  }
};

class CommandFilter
{
public:
  CommandFilter(const VelocityLimits& limits, double timeout);

  // Returns false (and changes nothing) if any component is NaN or infinite.
  bool setCommand(double t, double vx, double vy, double wz);
  // Target after clamping, zero when timed out (or never received) at time t.
  PlanarTwist target(double t) const;
  bool timedOut(double t) const;
  // Advances the acceleration-limited output to time t towards target(t), or towards zero when
  // allow_motion is false.
  const PlanarTwist& update(double t, bool allow_motion);
  const PlanarTwist& output() const
  {
    return out_;
  }
  void resetOutput()
  {
    out_ = PlanarTwist();
  }
  std::size_t rejected() const
  {
    return rejected_;
  }
  void setLimits(const VelocityLimits& limits);
  const VelocityLimits& limits() const
  {
    return limits_;
  }

private:
  VelocityLimits limits_;
  double timeout_;
  PlanarTwist cmd_;
  double t_cmd_ = 0.0;
  bool have_cmd_ = false;
  PlanarTwist out_;
  double t_last_ = 0.0;
  bool have_last_ = false;
  std::size_t rejected_ = 0;
};
}  // namespace quadruped_gait
