// Parameter helpers for the ROS wrappers (header-only; the cores stay ROS-free): read once at start,
// fail with the parameter's full name, and warn about keys nobody reads (YAML typos).
#pragma once

#include <ros/ros.h>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace quadruped_common
{
// Publisher queue of the per-cycle streams (/joint_states, /imu/data_raw, /imu/data, /gait/state, /odom, ...).
// A subscriber beside the lockstep loop (leg odometry, a recorder, a test) may lag it by a second at
// real_time_factor 0; a message dropped at the publisher would change what it computes. The queue only fills
// for a lagging connection (about 1 MB at most); subscribers that want the newest sample keep a short queue.
constexpr std::uint32_t kStreamQueue = 1000;

// The value of a parameter the node cannot run without; throws std::runtime_error naming it and `hint`
// (e.g. "load quadruped_bringup/config/gait.yaml").
template <typename T>
T required(const ros::NodeHandle& nh, const std::string& name, const std::string& hint = std::string())
{
  T value;
  if (!nh.getParam(name, value))
    throw std::runtime_error("parameter " + nh.resolveName(name) + " is missing" +
                             (hint.empty() ? std::string() : " (" + hint + ")"));
  return value;
}

// Overwrite `value` (holding the documented default) if the parameter is set.
template <typename T>
void optional(const ros::NodeHandle& nh, const std::string& name, T& value)
{
  T v;
  if (nh.getParam(name, v))
    value = v;
}

// The parameter's value, or `fallback` (the documented default) if it is unset.
template <typename T>
T paramOr(const ros::NodeHandle& nh, const std::string& name, const T& fallback)
{
  T value = fallback;
  optional(nh, name, value);
  return value;
}

// A list of exactly `size` numbers; `value` keeps its default if the parameter is unset. Throws
// std::runtime_error for another length.
inline void optionalVector(const ros::NodeHandle& nh, const std::string& name, std::size_t size,
                           std::vector<double>& value)
{
  std::vector<double> v;
  if (!nh.getParam(name, v))
    return;
  if (v.size() != size)
    throw std::runtime_error("parameter " + nh.resolveName(name) + " must be a list of " + std::to_string(size) +
                             " numbers, got " + std::to_string(v.size()));
  value = v;
}

// Warn (once, at start) about every parameter under `nh`'s namespace that is not in `known`. An entry
// ending in '/' accepts everything below it ("calibration/"). Returns the unknown keys.
inline std::vector<std::string> warnUnknownParams(const ros::NodeHandle& nh, const std::vector<std::string>& known)
{
  std::vector<std::string> names, unknown;
  ros::param::getParamNames(names);
  const std::string prefix = nh.getNamespace() + "/";
  for (const std::string& n : names)
  {
    if (n.compare(0, prefix.size(), prefix) != 0)
      continue;
    const std::string key = n.substr(prefix.size());
    bool ok = false;
    for (const std::string& k : known)
      ok = ok || key == k || (!k.empty() && k.back() == '/' && key.compare(0, k.size(), k) == 0);
    if (!ok)
    {
      unknown.push_back(key);
      ROS_WARN("%s: unknown parameter %s ignored (typo?)", nh.getNamespace().c_str(), n.c_str());
    }
  }
  return unknown;
}
}  // namespace quadruped_common
