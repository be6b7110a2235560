#include "quadruped_common/joint_index.h"

#include <utility>

namespace quadruped_common
{
JointIndex::JointIndex(std::vector<std::string> wanted)
  : wanted_(std::move(wanted)), index_(wanted_.size(), -1), missing_(wanted_.size())
{
}

bool JointIndex::update(const std::vector<std::string>& names)
{
  if (built_ && names == names_)
    return missing_ == 0;
  names_ = names;
  built_ = true;
  missing_ = 0;
  std::size_t used = 0;
  for (std::size_t i = 0; i < wanted_.size(); ++i)
  {
    index_[i] = -1;
    for (std::size_t k = 0; k < names.size(); ++k)
    {
      if (names[k] == wanted_[i])
      {
        index_[i] = static_cast<int>(k);
        ++used;
        break;
      }
    }
    if (index_[i] < 0)
      ++missing_;
  }
  unknown_ = names.size() - used;
  return missing_ == 0;
}

bool JointIndex::gather(const std::vector<double>& values, std::vector<double>& out) const
{
  out.resize(wanted_.size(), 0.0);
  bool all = true;
  for (std::size_t i = 0; i < wanted_.size(); ++i)
  {
    const int k = index_[i];
    if (k < 0 || static_cast<std::size_t>(k) >= values.size())
    {
      all = false;
      continue;
    }
    out[i] = values[static_cast<std::size_t>(k)];
  }
  return all;
}
}  // namespace quadruped_common
