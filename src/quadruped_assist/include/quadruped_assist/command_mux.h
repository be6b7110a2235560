// ROS-free velocity command mux (Debian has no twist_mux): named inputs with priorities and timeouts;
// the freshest-enough input of highest priority wins; the e-stop overrides everything with zero.
// Every time is an argument [s]: the arrival time of a plain command, or the stamp of a stamped one (the
// time it takes effect). The selection then depends only on those times, not on when messages arrive.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "quadruped_assist/force_follower.h"

namespace quadruped_assist
{
struct MuxInput
{
  std::string name;
  int priority = 0;      // higher wins
  double timeout = 0.5;  // [s] an input silent for longer is ignored
};
// Throws std::invalid_argument: no inputs, empty or duplicate names, equal priorities, timeout <= 0.
void validate(const std::vector<MuxInput>& inputs);

struct MuxConfig
{
  // Stamped mode (lockstep simulator): stamped inputs are timed by their stamp (the time they take effect),
  // the output carries the selected command's time (geometry_msgs/TwistStamped on cmd_vel_stamped), so the
  // selection and the cycle at which a command applies depend only on stamps. false: every input is timed
  // on arrival (ROS time now) and the output is a plain Twist on /cmd_vel (the robot).
  bool stamped = false;
  // [s] stamped mode: a plain (unstamped) input such as teleop from the keyboard, and the mux's own idle
  // zeros, are timed now + twist_delay: as late as a stamped command, so that they arrive before their cycle.
  double twist_delay = 0.0;
  // [s] stamped mode: how far a command's time may lie ahead of now (stamped commands take effect in the
  // future: force stamp + command_delay). A command further ahead is rejected (counted). A selection or
  // arrival time more than this before the newest time seen is a clock reset (simulator reset, bag loop):
  // every command timed more than max_lead after it is dropped, so no selection of the old timeline
  // survives. Not stamped: 0 is used (any step back of the clock is a reset). Must be >= twist_delay.
  double max_lead = 0.0;
};
void validate(const MuxConfig& config);  // throws std::invalid_argument naming the parameter

struct MuxSelection
{
  int index = -1;      // selected input, -1: none (or e-stop)
  Command command;     // zero unless an input is selected
  double stamp = 0.0;  // [s] time of the selected input's newest command (0 if none)
  bool estop = false;
  const std::string& name() const
  {
    return *name_;
  }
  const std::string* name_ = nullptr;  // "estop", "none" or the input's name (owned by the mux)
};

class CommandMux
{
public:
  explicit CommandMux(std::vector<MuxInput> inputs, const MuxConfig& config = MuxConfig());  // validates

  // A command from input `index` with time t [s] (its stamp, or its arrival), received at `now` [s].
  // Returns false (ignored) if non-finite, the index is out of range, or t is more than max_lead after now:
  // a bad message neither refreshes the input nor changes its command.
  bool set(std::size_t index, double t, const Command& command, double now);
  bool set(std::size_t index, double t, const Command& command)  // plain input: t is its arrival
  {
    return set(index, t, command, t);
  }
  void setEstop(bool active)
  {
    estop_ = active;
  }
  bool estop() const
  {
    return estop_;
  }
  // The winner at time t: the highest-priority input whose newest command is at most its timeout old (a
  // command timed after t, by at most max_lead, counts as fresh: it is scheduled, not stale).
  MuxSelection select(double t);
  // The time of a plain (unstamped) command that arrives at `now`: now, or now + twist_delay when stamped.
  double plainTime(double now) const
  {
    return config_.stamped ? now + config_.twist_delay : now;
  }
  // The stamp of the output for selection `s` made at `now`: the selected command's time; the e-stop's zero
  // at now (as soon as possible: the next cycle); the idle zero at plainTime(now).
  double outputStamp(const MuxSelection& s, double now) const
  {
    if (s.index >= 0)
      return s.stamp;
    return s.estop ? now : plainTime(now);
  }
  const MuxConfig& config() const
  {
    return config_;
  }
  const std::vector<MuxInput>& inputs() const
  {
    return inputs_;
  }
  std::uint64_t rejected() const
  {
    return rejected_;
  }
  std::uint64_t clockResets() const
  {
    return clock_resets_;
  }

private:
  struct Slot
  {
    Command command;
    double t = 0.0;
    bool valid = false;
  };
  // Notes a selection or arrival time t; a step back by more than max_lead is a clock reset.
  void noteTime(double t);

  double lead() const
  {
    return config_.stamped ? config_.max_lead : 0.0;
  }

  std::vector<MuxInput> inputs_;
  MuxConfig config_;
  std::vector<std::size_t> order_;  // input indices by decreasing priority
  std::vector<Slot> slots_;
  bool estop_ = false;
  bool have_time_ = false;
  double newest_ = 0.0;  // newest time seen (commands and selections) [s]
  std::uint64_t rejected_ = 0, clock_resets_ = 0;
  const std::string estop_name_ = "estop", none_name_ = "none";
};
}  // namespace quadruped_assist
