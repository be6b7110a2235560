// Helpers shared by the core gtests: the URDF and nominal stance of quadruped_description.
#pragma once

#include "quadruped_sim/robot_model.h"
#include "quadruped_sim/simulator.h"

#include <algorithm>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace quadruped_sim_test
{
inline std::string readFile(const std::string& path)
{
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline std::string urdfXml()
{
  return readFile(URDF_PATH);
}

// Flat "joint: angle" YAML (comments allowed); a line parser avoids a yaml-cpp dependency.
inline std::map<std::string, double> readStance()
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
    key.erase(std::remove_if(key.begin(), key.end(), ::isspace), key.end());
    out[key] = std::stod(line.substr(colon + 1));
  }
  return out;
}

inline std::vector<double> stance(const quadruped_sim::RobotModel& m)
{
  const auto s = readStance();
  std::vector<double> q(m.joints().size(), 0.0);
  for (std::size_t i = 0; i < q.size(); ++i)
    q[i] = s.at(m.joints()[i].name);
  return q;
}

inline quadruped_sim::SimConfig standingConfig(const quadruped_sim::RobotModel& m)
{
  quadruped_sim::SimConfig c;
  c.initial.joints = stance(m);
  return c;
}
}  // namespace quadruped_sim_test
