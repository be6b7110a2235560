// Helpers shared by the core gtests: the robot's URDF and nominal stance from quadruped_description.
#pragma once

#include <Eigen/Core>

#include <algorithm>
#include <cctype>
#include <map>
#include <string>

#include <quadruped_common/files.h>
#include <yaml-cpp/yaml.h>

namespace quadruped_ik_test
{
inline std::string urdf()
{
  static const std::string xml = quadruped_common::readTextFile(URDF_PATH);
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
