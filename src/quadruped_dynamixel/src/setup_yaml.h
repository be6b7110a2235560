// Reading the mapping of quadruped_bringup/config/dynamixel.yaml in the tools (yaml-cpp).
#pragma once

#include <yaml-cpp/yaml.h>

#include <stdexcept>
#include <string>

namespace quadruped_dynamixel
{
struct SetupTarget
{
  int id;
  int baud;
};

// The YAML is the node's private namespace: baud, mapping/<joint>/{id, direction, zero_offset}.
inline YAML::Node loadConfig(const std::string& path)
{
  YAML::Node y = YAML::LoadFile(path);
  if (!y["mapping"] || !y["baud"])
    throw std::runtime_error(path + ": no 'mapping' or 'baud' (expected quadruped_bringup/config/dynamixel.yaml)");
  return y;
}

inline SetupTarget loadTarget(const std::string& path, const std::string& joint)
{
  const YAML::Node y = loadConfig(path);
  if (!y["mapping"][joint])
    throw std::runtime_error(path + ": no mapping for joint '" + joint + "'");
  return {y["mapping"][joint]["id"].as<int>(), y["baud"].as<int>()};
}
}  // namespace quadruped_dynamixel
