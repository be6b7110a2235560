// Helpers shared by the core gtests: the robot's URDF and nominal stance from quadruped_description.
#pragma once

#include <Eigen/Core>

#include <algorithm>
#include <cctype>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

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

// nominal_stance.yaml is a flat "joint: angle" map; a line parser avoids a yaml-cpp dependency.
inline std::map<std::string, double> nominalStance()
{
  std::map<std::string, double> out;
  std::ifstream in(STANCE_PATH);
  std::string line;
  while (std::getline(in, line))
  {
    line = line.substr(0, line.find('#'));
    const auto colon = line.find(':');
    if (colon == std::string::npos)
      continue;
    std::string key = line.substr(0, colon);
    key.erase(std::remove_if(key.begin(), key.end(),
                             [](unsigned char c) {
                               return std::isspace(c);
                             }),
              key.end());
    out[key] = std::stod(line.substr(colon + 1));
  }
  return out;
}

inline bool withinLimits(const Eigen::Vector3d& q, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi)
{
  return q.allFinite() && (q.array() >= lo.array()).all() && (q.array() <= hi.array()).all();
}
}  // namespace quadruped_ik_test
