// ROS-free velocity command mux (Debian has no twist_mux): named inputs with priorities and timeouts;
// the freshest-enough input of highest priority wins; the e-stop overrides everything with zero.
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

struct MuxSelection
{
  int index = -1;   // selected input, -1: none (or e-stop)
  Command command;  // zero unless an input is selected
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
  explicit CommandMux(std::vector<MuxInput> inputs);  // validates

  // A command from input `index` received at t [s]. Returns false (ignored) if non-finite or the
  // index is out of range: a bad message neither refreshes the input nor changes its command.
  bool set(std::size_t index, double t, const Command& command);
  void setEstop(bool active)
  {
    estop_ = active;
  }
  bool estop() const
  {
    return estop_;
  }
  // The winner at time t: the highest-priority input whose newest command is at most its timeout
  // old. A command stamped after t (the clock went back) is dropped.
  MuxSelection select(double t);
  const std::vector<MuxInput>& inputs() const
  {
    return inputs_;
  }
  std::uint64_t rejected() const
  {
    return rejected_;
  }

private:
  struct Slot
  {
    Command command;
    double t = 0.0;
    bool valid = false;
  };
  std::vector<MuxInput> inputs_;
  std::vector<std::size_t> order_;  // input indices by decreasing priority
  std::vector<Slot> slots_;
  bool estop_ = false;
  std::uint64_t rejected_ = 0;
  const std::string estop_name_ = "estop", none_name_ = "none";
};
}  // namespace quadruped_assist
