// Shared fixtures: the 12-joint mapping with URDF-like limits, emulator options.
#pragma once

#include "quadruped_dynamixel/bus_emulator.h"
#include "quadruped_dynamixel/driver.h"

#include <memory>
#include <vector>

namespace quadruped_dynamixel
{
namespace test
{
inline std::vector<JointMapping> mapping()
{
  std::vector<JointMapping> js;
  const auto& names = defaultJointNames();
  for (std::size_t i = 0; i < names.size(); ++i)
  {
    JointMapping j;
    j.name = names[i];
    j.id = static_cast<int>(i + 1);
    j.direction = (i % 2 == 0) ? 1 : -1;
    j.zero_offset = 0.0;
    const int kind = static_cast<int>(i % 3);
    j.lower = kind == 0 ? -0.6 : (kind == 1 ? -1.6 : -2.6);
    j.upper = kind == 0 ? 0.6 : (kind == 1 ? 1.6 : 0.0);
    js.push_back(j);
  }
  return js;
}

// Servo-frame starting positions inside the limits above (knees bent).
inline std::vector<double> initialServoPositions()
{
  std::vector<double> p;
  const auto js = mapping();
  for (const auto& j : js)
  {
    const double q = j.name.find("knee") != std::string::npos ? -1.2 : 0.1;
    p.push_back(j.direction * (q - j.zero_offset));
  }
  return p;
}

inline std::unique_ptr<ServoMotionModel> model()
{
  FirstOrderServoModel::Options o;
  o.initial = initialServoPositions();
  return std::make_unique<FirstOrderServoModel>(o);
}
}  // namespace test
}  // namespace quadruped_dynamixel
