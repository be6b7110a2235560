// Stamped velocity commands (geometry_msgs/TwistStamped on cmd_vel_stamped) applied by their stamp, not by
// their arrival: a command stamped s takes effect at the first control cycle whose stamp is >= s, so a
// trial driver can send a whole command profile ahead of time and get the same trial every run.
#pragma once

#include <cstddef>
#include <map>
#include <vector>

namespace quadruped_gait
{
struct StampedCommand
{
  double stamp = 0.0;  // [s] the cycle stamp from which it applies (and from which its timeout counts)
  double vx = 0.0;     // [m/s]
  double vy = 0.0;     // [m/s]
  double wz = 0.0;     // [rad/s]
};

class CommandSchedule
{
public:
  // Queues a command. Returns false (and queues nothing) if a value is not finite. A command whose stamp is
  // not after the last cycle already run (`last_cycle`) is late: it is queued all the same (it applies at
  // the next cycle) and counted. Several commands with one stamp apply in arrival order.
  bool add(const StampedCommand& cmd, double last_cycle);
  // Removes and returns, oldest stamp first, every command with stamp <= t (the cycle about to run).
  std::vector<StampedCommand> due(double t);
  // Drops every queued command (the timeline restarted: a simulator reset).
  void clear()
  {
    queue_.clear();
  }
  std::size_t pending() const
  {
    return queue_.size();
  }
  std::size_t received() const
  {
    return received_;
  }
  std::size_t late() const
  {
    return late_;
  }
  std::size_t rejected() const
  {
    return rejected_;
  }

private:
  std::multimap<double, StampedCommand> queue_;
  std::size_t received_ = 0;
  std::size_t late_ = 0;
  std::size_t rejected_ = 0;
};
}  // namespace quadruped_gait
