// Joint <-> servo mapping (ID, direction, zero offset), joint-limit clamping, current -> torque, and the
// calibration maths (ROS-free).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace quadruped_dynamixel
{
// The 12 joints of docs/architecture.md, The robot, in /joint_states order.
const std::vector<std::string>& defaultJointNames();

struct JointMapping
{
  std::string name;
  int id = 0;              // servo ID (0-252)
  int direction = 1;       // +1: joint angle grows with the servo's position, -1: opposite
  double zero_offset = 0;  // [rad] joint angle when the servo is at its centre (2048)
  double lower = 0;        // [rad] joint limits (URDF)
  double upper = 0;        // [rad]
};

// Validates a mapping: unique names, IDs in 0..252 and unique, direction +-1, finite offset, lower < upper.
// Throws std::invalid_argument naming the joint.
void validateMapping(const std::vector<JointMapping>& joints);

// q = direction * (ticks - 2048) / (4096 / 2 pi) + zero_offset
double ticksToJoint(const JointMapping& j, std::int32_t ticks);
// Inverse of ticksToJoint after clamping q to [lower, upper]; NaN/inf gives the centre of the limits.
std::int32_t jointToTicks(const JointMapping& j, double q);
double clampToLimits(const JointMapping& j, double q);
// Servo velocity units (0.229 rpm) -> joint rad/s, with the direction.
double velocityToJoint(const JointMapping& j, std::int32_t units);
// Present Current units (2.69 mA, signed: positive turns the servo towards positive positions) ->
// joint torque [N m] through the datasheet's torque constant, with the direction.
double currentToEffort(const JointMapping& j, std::int16_t units);
// Joint speed [rad/s] -> Profile Velocity units (0.229 rpm), at least 1 (0 would mean "no profile").
std::uint32_t profileVelocityUnits(double rad_per_s);

// Calibration of one joint from two readings: `ticks_ref` with the joint at the known angle `q_ref`
// and `ticks_moved` after moving the joint by hand in its positive direction (right-hand rule about
// the URDF axis). The move must be at least `min_move_ticks` (else std::runtime_error).
struct CalibrationResult
{
  int direction;
  double zero_offset;
};
CalibrationResult calibrateJoint(std::int32_t ticks_ref, std::int32_t ticks_moved, double q_ref,
                                 std::int32_t min_move_ticks = 50);
}  // namespace quadruped_dynamixel
