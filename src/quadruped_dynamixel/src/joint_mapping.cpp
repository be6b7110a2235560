#include "quadruped_dynamixel/joint_mapping.h"

#include "quadruped_dynamixel/xm430.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

namespace quadruped_dynamixel
{
const std::vector<std::string>& defaultJointNames()
{
  static const std::vector<std::string> names = {"fr_hip_roll",  "fr_hip_pitch", "fr_knee",      "fl_hip_roll",
                                                 "fl_hip_pitch", "fl_knee",      "br_hip_roll",  "br_hip_pitch",
                                                 "br_knee",      "bl_hip_roll",  "bl_hip_pitch", "bl_knee"};
  return names;
}

void validateMapping(const std::vector<JointMapping>& joints)
{
  std::set<std::string> names;
  std::set<int> ids;
  if (joints.empty())
    throw std::invalid_argument("joint mapping is empty");
  for (const auto& j : joints)
  {
    const std::string who = "joint " + j.name + ": ";
    if (!names.insert(j.name).second)
      throw std::invalid_argument(who + "listed twice");
    if (j.id < 0 || j.id > 252)
      throw std::invalid_argument(who + "id " + std::to_string(j.id) + " out of 0..252");
    if (!ids.insert(j.id).second)
      throw std::invalid_argument(who + "id " + std::to_string(j.id) + " used by another joint");
    if (j.direction != 1 && j.direction != -1)
      throw std::invalid_argument(who + "direction must be 1 or -1");
    if (!std::isfinite(j.zero_offset) || std::abs(j.zero_offset) > 2 * M_PI)
      throw std::invalid_argument(who + "zero_offset must be finite, within +-2 pi rad");
    if (!std::isfinite(j.lower) || !std::isfinite(j.upper) || !(j.lower < j.upper))
      throw std::invalid_argument(who + "joint limits must be finite with lower < upper");
  }
}

double ticksToJoint(const JointMapping& j, std::int32_t ticks)
{
  return j.direction * static_cast<double>(ticks - xm430::kCentreTicks) / xm430::kTicksPerRad + j.zero_offset;
}

double clampToLimits(const JointMapping& j, double q)
{
  if (!std::isfinite(q))
    return 0.5 * (j.lower + j.upper);
  return std::min(std::max(q, j.lower), j.upper);
}

std::int32_t jointToTicks(const JointMapping& j, double q)
{
  const double servo = j.direction * (clampToLimits(j, q) - j.zero_offset);
  return xm430::kCentreTicks + static_cast<std::int32_t>(std::lround(servo * xm430::kTicksPerRad));
}

double velocityToJoint(const JointMapping& j, std::int32_t units)
{
  return j.direction * units * xm430::kRadPerSecPerVelUnit;
}

double currentToEffort(const JointMapping& j, std::int16_t units)
{
  return j.direction * units * xm430::kAmpsPerCurrentUnit * xm430::kTorqueConstant;
}

std::uint32_t profileVelocityUnits(double rad_per_s)
{
  if (!std::isfinite(rad_per_s) || rad_per_s <= 0)
    return 1;
  const double u = std::round(rad_per_s / xm430::kRadPerSecPerVelUnit);
  return static_cast<std::uint32_t>(std::min(std::max(u, 1.0), 32767.0));
}

CalibrationResult calibrateJoint(std::int32_t ticks_ref, std::int32_t ticks_moved, double q_ref,
                                 std::int32_t min_move_ticks)
{
  const std::int32_t d = ticks_moved - ticks_ref;
  if (std::abs(d) < min_move_ticks)
    throw std::runtime_error("joint moved " + std::to_string(d) + " ticks, need at least " +
                             std::to_string(min_move_ticks) + ": move it further in its positive direction");
  CalibrationResult r;
  r.direction = d > 0 ? 1 : -1;
  r.zero_offset = q_ref - r.direction * static_cast<double>(ticks_ref - xm430::kCentreTicks) / xm430::kTicksPerRad;
  return r;
}
}  // namespace quadruped_dynamixel
