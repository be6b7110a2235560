// ROS-free model of the worker's hand on the handle (not a sensor: it pushes the robot, the load cell
// measures it). Takes time and the handle's state as arguments; allocates nothing after construction.
#pragma once

#include <Eigen/Core>

#include <string>
#include <vector>

namespace quadruped_sim
{
// The worker's hand on the handle.
struct HumanConfig
{
  enum class Mode
  {
    kOff,
    kConstant,
    kWalker
  };
  enum class Profile
  {
    kConstant,
    kSteps,
    kRamp
  };
  Mode mode = Mode::kOff;
  double constant_force = 10.0;  // [N] along loadcell_link +x (constant mode)
  double stiffness = 300.0;      // [N/m] arm spring (walker)
  double damping = 30.0;         // [N s/m] arm damper (walker)
  double max_force = 80.0;       // [N] the worker never pushes harder than this
  Profile profile = Profile::kConstant;
  double start_time = 1.0;                      // [s] the walker starts walking
  double speed = 0.15;                          // [m/s] constant speed, or final speed of the ramp
  double ramp_time = 5.0;                       // [s] ramp duration
  std::vector<double> step_times;               // [s] steps profile: speed changes to step_speeds[i] at step_times[i]
  std::vector<double> step_speeds;              // [m/s]
  static Mode parseMode(const std::string& s);  // off, constant, walker
  static Profile parseProfile(const std::string& s);  // constant, steps, ramp
};

class HumanModel
{
public:
  explicit HumanModel(const HumanConfig& config);  // throws std::invalid_argument on bad values
  // Start with the hand on the handle (world position) and no force.
  void reset(const Eigen::Vector3d& handle_world);
  double walkSpeed(double t) const;  // [m/s] at time t
  // Force [N, world] the hand applies to the handle after advancing by dt to time t.
  // `forward` is the robot's horizontal heading (unit, world): the walker follows the robot's path.
  Eigen::Vector3d update(double t, double dt, const Eigen::Vector3d& handle_world, const Eigen::Vector3d& handle_vel,
                         const Eigen::Vector3d& forward, const Eigen::Vector3d& loadcell_x_world);
  const Eigen::Vector3d& handPosition() const
  {
    return hand_;
  }
  const HumanConfig& config() const
  {
    return c_;
  }

private:
  HumanConfig c_;
  Eigen::Vector3d hand_ = Eigen::Vector3d::Zero();
};
}  // namespace quadruped_sim
