// Helpers shared by the core gtests: the URDF and nominal stance of quadruped_description.
#pragma once

#include "quadruped_sim/robot_model.h"
#include "quadruped_sim/simulator.h"

#include <algorithm>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include <yaml-cpp/yaml.h>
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

// nominal_stance.yaml: a flat "joint: angle" map [rad].
inline std::map<std::string, double> readStance()
{
  return YAML::LoadFile(STANCE_PATH).as<std::map<std::string, double>>();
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
