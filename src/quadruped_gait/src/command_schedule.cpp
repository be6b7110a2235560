#include "quadruped_gait/command_schedule.h"

#include <cmath>

namespace quadruped_gait
{
bool CommandSchedule::add(const StampedCommand& cmd, double last_cycle)
{
  if (!std::isfinite(cmd.stamp) || !std::isfinite(cmd.vx) || !std::isfinite(cmd.vy) || !std::isfinite(cmd.wz))
  {
    ++rejected_;
    return false;
  }
  ++received_;
  if (cmd.stamp <= last_cycle)
  {
    ++late_;
  }
  queue_.emplace(cmd.stamp, cmd);  // equal keys keep insertion order
  return true;
}

std::vector<StampedCommand> CommandSchedule::due(double t)
{
  std::vector<StampedCommand> out;
  const auto end = queue_.upper_bound(t);
  for (auto it = queue_.begin(); it != end; ++it)
  {
    out.push_back(it->second);
  }
  queue_.erase(queue_.begin(), end);
  return out;
}
}  // namespace quadruped_gait
