#include "quadruped_assist/command_mux.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

#include "quadruped_common/validate.h"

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

void validate(const MuxConfig& config)
{
  quadruped_common::requireNonNegative(config.twist_delay, "twist_delay");
  quadruped_common::requireNonNegative(config.max_lead, "max_lead");
  if (config.stamped && config.max_lead < config.twist_delay)
    throw std::invalid_argument("max_lead must be >= twist_delay (the mux would reject its own plain inputs)");
}

CommandMux::CommandMux(std::vector<MuxInput> inputs, const MuxConfig& config)
  : inputs_(std::move(inputs)), config_(config), slots_(inputs_.size())
{
  validate(inputs_);
  validate(config_);
  for (std::size_t i = 0; i < inputs_.size(); ++i)
    order_.push_back(i);
  std::sort(order_.begin(), order_.end(), [this](std::size_t a, std::size_t b) {
    return inputs_[a].priority > inputs_[b].priority;
  });
}

void CommandMux::noteTime(double t)
{
  if (have_time_ && t < newest_ - lead())
  {
    // The clock went back (a new timeline): no command of the old one may be selected in it. Commands
    // already timed in the new one (at most max_lead after t: a stamped command that overtook the clock) stay.
    for (Slot& slot : slots_)
      if (slot.t > t + lead())
        slot.valid = false;
    ++clock_resets_;
    newest_ = t;
    return;
  }
  newest_ = have_time_ ? std::max(newest_, t) : t;
  have_time_ = true;
}

bool CommandMux::set(std::size_t index, double t, const Command& c, double now)
{
  if (index >= slots_.size() || !std::isfinite(t) || !std::isfinite(now) || !std::isfinite(c.vx) ||
      !std::isfinite(c.vy) || !std::isfinite(c.wz) || t > now + lead())
  {
    ++rejected_;
    return false;
  }
  noteTime(now);
  slots_[index] = Slot{c, t, true};
  return true;
}

MuxSelection CommandMux::select(double t)
{
  MuxSelection s;
  if (std::isfinite(t))
    noteTime(t);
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
    if (slot.t > t + lead())
    {
      slot.valid = false;  // further in the future of t than any command may be: the clock went back
      continue;
    }
    if (t - slot.t <= inputs_[i].timeout)  // a command timed after t (scheduled) is fresh
    {
      s.index = static_cast<int>(i);
      s.command = slot.command;
      s.stamp = slot.t;
      s.name_ = &inputs_[i].name;
      return s;
    }
  }
  return s;
}
}  // namespace quadruped_assist
