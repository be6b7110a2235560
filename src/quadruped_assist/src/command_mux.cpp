#include "quadruped_assist/command_mux.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

namespace quadruped_assist
{
void validate(const std::vector<MuxInput>& inputs)
{
  if (inputs.empty())
    throw std::invalid_argument("mux: at least one input is needed");
  std::set<std::string> names;
  std::set<int> priorities;
  for (const MuxInput& in : inputs)
  {
    if (in.name.empty() || in.name == "estop" || in.name == "none")
      throw std::invalid_argument("mux: input names must be non-empty and not 'estop' or 'none'");
    if (!names.insert(in.name).second)
      throw std::invalid_argument("mux: duplicate input name '" + in.name + "'");
    if (!priorities.insert(in.priority).second)
      throw std::invalid_argument("mux: input '" + in.name + "' shares its priority with another input");
    if (!std::isfinite(in.timeout) || !(in.timeout > 0.0))
      throw std::invalid_argument("mux: input '" + in.name + "' timeout must be finite and > 0 s");
  }
}

CommandMux::CommandMux(std::vector<MuxInput> inputs) : inputs_(std::move(inputs)), slots_(inputs_.size())
{
  validate(inputs_);
  for (std::size_t i = 0; i < inputs_.size(); ++i)
    order_.push_back(i);
  std::sort(order_.begin(), order_.end(), [this](std::size_t a, std::size_t b) {
    return inputs_[a].priority > inputs_[b].priority;
  });
}

bool CommandMux::set(std::size_t index, double t, const Command& c)
{
  if (index >= slots_.size() || !std::isfinite(t) || !std::isfinite(c.vx) || !std::isfinite(c.vy) ||
      !std::isfinite(c.wz))
  {
    ++rejected_;
    return false;
  }
  slots_[index] = Slot{c, t, true};
  return true;
}

MuxSelection CommandMux::select(double t)
{
  MuxSelection s;
  if (estop_)
  {
    s.estop = true;
    s.name_ = &estop_name_;
    return s;
  }
  s.name_ = &none_name_;
  for (std::size_t i : order_)
  {
    Slot& slot = slots_[i];
    if (!slot.valid)
      continue;
    if (slot.t > t)
    {
      slot.valid = false;  // stamped in the future of t: the clock went back
      continue;
    }
    if (t - slot.t <= inputs_[i].timeout)
    {
      s.index = static_cast<int>(i);
      s.command = slot.command;
      s.name_ = &inputs_[i].name;
      return s;
    }
  }
  return s;
}
}  // namespace quadruped_assist
