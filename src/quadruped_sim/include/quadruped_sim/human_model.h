// ROS-free model of the worker at the handle (not a sensor: it pushes the robot, the load cell measures
// it). The worker walks its own path (straight, or a straight lead-in, an arc of given radius and angle
// and a straight exit) with a speed profile; the hand holds the handle through a horizontal translational
// spring-damper and a rotational grip (stiffness + damping about the vertical). It also holds the handle's
// dead-man button, optionally releasing it (and halting) at a given time. Takes time and the handle's state as
// arguments; allocates nothing after construction.
#pragma once

#include <Eigen/Core>

#include <string>
#include <vector>

namespace quadruped_sim
{
// The worker at the handle. Defaults documented here; quadruped_bringup/config/sim.yaml may set them.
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
  enum class Path
  {
    kStraight,
    kArc
  };
  Mode mode = Mode::kOff;
  double constant_force = 10.0;  // [N] along loadcell_link +x (constant mode)
  double stiffness = 300.0;      // [N/m] arm spring (walker)
  double damping = 30.0;         // [N s/m] arm damper (walker)
  double max_force = 80.0;       // [N] the worker never pushes harder than this
  double grip_stiffness = 5.0;   // [N m/rad] rotational grip about the vertical, hand heading to handle heading
  double grip_damping = 0.5;     // [N m s/rad] rotational grip damping
  double max_torque = 10.0;      // [N m] the grip never twists harder than this
  Profile profile = Profile::kConstant;
  double start_time = 1.0;          // [s] the walker starts walking
  double speed = 0.15;              // [m/s] constant speed, or final speed of the ramp
  double ramp_time = 5.0;           // [s] ramp duration
  std::vector<double> step_times;   // [s] steps profile: speed changes to step_speeds[i] at step_times[i]
  std::vector<double> step_speeds;  // [m/s]
  Path path = Path::kStraight;
  double turn_distance = 0.5;                         // [m] arc path: distance walked straight before the arc
  double turn_radius = 1.0;                           // [m] arc radius (> 0)
  double turn_angle = 1.5707963267948966;             // [rad] arc angle, > 0 turns left (counter-clockwise)
  double button_release_time = -1.0;                  // [s] the worker lets go of the button and halts (hand stays on
                                                      // the handle); < 0: never
  static Mode parseMode(const std::string& s);        // off, constant, walker
  static Profile parseProfile(const std::string& s);  // constant, steps, ramp
  static Path parsePath(const std::string& s);        // straight, arc
};

// Planar wrench of the hand on the handle, world axes.
struct HandWrench
{
  Eigen::Vector3d force = Eigen::Vector3d::Zero();  // [N] horizontal (z = 0)
  double torque_z = 0.0;                            // [N m] about the world vertical
};

// A pose on the worker's path.
struct PathPoint
{
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // [m] world
  double heading = 0.0;                                // [rad] tangent direction, world yaw
};

class HumanModel
{
public:
  explicit HumanModel(const HumanConfig& config);  // throws std::invalid_argument on bad values
  // Start with the hand on the handle (world position, handle yaw) and no force; the path starts there.
  void reset(const Eigen::Vector3d& handle_world, double handle_yaw);
  double walkSpeed(double t) const;  // [m/s] at time t
  // Point of the path after walking distance s [m] from its start (s < 0 clamps to the start).
  PathPoint pathPoint(double s) const;
  bool buttonHeld(double t) const;
  // Wrench the hand applies to the handle after advancing by dt to time t. handle_vel [m/s] and
  // handle_yaw_rate [rad/s] are the handle's world velocities.
  HandWrench update(double t, double dt, const Eigen::Vector3d& handle_world, double handle_yaw,
                    const Eigen::Vector3d& handle_vel, double handle_yaw_rate, const Eigen::Vector3d& loadcell_x_world);
  const Eigen::Vector3d& handPosition() const
  {
    return hand_.position;
  }
  double handHeading() const
  {
    return hand_.heading;
  }
  double distance() const
  {
    return s_;
  }
  const HumanConfig& config() const
  {
    return c_;
  }

private:
  HumanConfig c_;
  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();
  double heading0_ = 0.0;
  double s_ = 0.0;  // [m] distance walked
  PathPoint hand_;
};
}  // namespace quadruped_sim
