// Helpers shared by the core gtests: the robot's URDF and nominal stance from quadruped_description.
#pragma once

#include <Eigen/Core>

#include <algorithm>
#include <cctype>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include <yaml-cpp/yaml.h>

namespace quadruped_ik_test
{
inline std::string readFile(const std::string& path)
{
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline std::string urdf()
{
  static const std::string xml = readFile(URDF_PATH);
  return xml;
}

// nominal_stance.yaml: a flat "joint: angle" map [rad].
inline std::map<std::string, double> nominalStance()
{
  return YAML::LoadFile(STANCE_PATH).as<std::map<std::string, double>>();
}

inline bool withinLimits(const Eigen::Vector3d& q, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi)
{
  return q.allFinite() && (q.array() >= lo.array()).all() && (q.array() <= hi.array()).all();
}
}  // namespace quadruped_ik_test
