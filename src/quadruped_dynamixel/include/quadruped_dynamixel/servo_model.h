// Pluggable servo motion model of the bus emulator (ROS-free): goal in, present position, velocity and
// current out, per tick. sim_node can implement it with ODE joints; FirstOrderServoModel is standalone.
#pragma once

#include <vector>

namespace quadruped_dynamixel
{
struct ServoInput
{
  bool torque_enabled = false;
  double goal = 0.0;              // [rad] servo angle from its centre (ticks 2048)
  double profile_velocity = 0.0;  // [rad/s] 0 = no profile (full speed)
};

struct ServoOutput
{
  double position = 0.0;  // [rad] from the centre
  double velocity = 0.0;  // [rad/s]
  double current = 0.0;   // [A] signed like Present Current
};

class ServoMotionModel
{
public:
  virtual ~ServoMotionModel() = default;
  // Called once before the first step with the servos' starting state (out has one entry per servo).
  virtual void reset(std::vector<ServoOutput>& out) = 0;
  // Advances every servo by dt [s]: `in` and `out` have one entry per servo, `out` holds the previous state.
  virtual void step(double dt, const std::vector<ServoInput>& in, std::vector<ServoOutput>& out) = 0;
};

// First-order position servo: velocity = gain * (goal - position), saturated at the XM430's no-load speed
// (8.06 rad/s) or the profile velocity; current proportional to the position error, saturated at the
// stall current (2.3 A). Torque off: the servo stays where it is (no gravity or back-driving).
class FirstOrderServoModel : public ServoMotionModel
{
public:
  struct Options
  {
    double gain = 30.0;             // [1/s] position loop bandwidth
    double max_speed = 8.06;        // [rad/s]
    double current_per_rad = 10.0;  // [A/rad] stand-in for the load a position error causes
    double stall_current = 2.3;     // [A]
    std::vector<double> initial;    // [rad] starting positions (missing entries: 0)
  };
  explicit FirstOrderServoModel(const Options& o);
  void reset(std::vector<ServoOutput>& out) override;
  void step(double dt, const std::vector<ServoInput>& in, std::vector<ServoOutput>& out) override;

private:
  Options o_;
};
}  // namespace quadruped_dynamixel
