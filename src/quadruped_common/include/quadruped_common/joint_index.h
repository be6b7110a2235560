// Where each of a fixed list of joints sits in a sensor_msgs/JointState-like name[] array. Senders keep
// one order, so the lookup is rebuilt only when the names change (one vector compare per message).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace quadruped_common
{
class JointIndex
{
public:
  // `wanted`: the joints the caller needs, in the caller's order (e.g. /joint_states order of the robot).
  explicit JointIndex(std::vector<std::string> wanted = {});

  const std::vector<std::string>& wanted() const
  {
    return wanted_;
  }
  std::size_t size() const
  {
    return wanted_.size();
  }

  // Map a message's name[] (any order, extra names allowed). Rebuilds only when `names` differ from the
  // last call's. Returns true if every wanted joint is present.
  bool update(const std::vector<std::string>& names);

  // Index into the last mapped name[] of wanted joint i, or -1 if that message lacks it.
  int operator[](std::size_t i) const
  {
    return index_[i];
  }
  bool complete() const
  {
    return missing_ == 0;
  }
  // Wanted joints the last message lacks.
  std::size_t missing() const
  {
    return missing_;
  }
  // Entries of the last message that name no wanted joint (unknown or repeated names).
  std::size_t unknown() const
  {
    return unknown_;
  }

  // Copy the wanted joints' values out of `values` (parallel to the last mapped name[]) into `out`
  // (resized to size()). A joint the message lacks, or a `values` array too short for it, keeps out's
  // previous value (0 if out was empty). Returns true if every wanted joint got a value.
  bool gather(const std::vector<double>& values, std::vector<double>& out) const;

private:
  std::vector<std::string> wanted_;
  std::vector<std::string> names_;  // the name[] the index was built for
  std::vector<int> index_;
  std::size_t missing_ = 0;
  std::size_t unknown_ = 0;
  bool built_ = false;
};
}  // namespace quadruped_common
