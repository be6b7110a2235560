#include "quadruped_ik/ik_cycle.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace quadruped_ik
{
IkCycle::IkCycle(LegKinematics kinematics, const IkCycleOptions& options)
  : kin_(std::move(kinematics)), options_(options)
{
  if (!(options_.reseed_after >= 0.0))
    throw std::invalid_argument("IkCycle: reseed_after must be >= 0 s");
  for (std::size_t leg = 0; leg < kLegCount; ++leg)
  {
    for (const auto& n : kin_.jointNames(leg))
      joint_names_.push_back(n);
    // Before any measurement: the middle of the joint ranges, which lies on the knee branch the
    // URDF limits allow (a straight knee would be a singular seed).
    seed_[leg] = kin_.midRange(leg);
    measured_[leg] = seed_[leg];
  }
}

bool IkCycle::setMeasured(const std::vector<std::string>& names, const std::vector<double>& positions)
{
  if (names.size() != positions.size())
  {
    ++counters_.bad_joint_states;
    return false;
  }
  // /joint_states arrives at 300 Hz with the same name list every time: rebuild the joint -> index
  // table only when the list changes. The last duplicate of a name wins.
  if (names != measured_names_)
  {
    measured_names_ = names;
    for (auto& leg : measured_index_)
      leg.fill(-1);
    for (std::size_t i = 0; i < names.size(); ++i)
      for (std::size_t leg = 0; leg < kLegCount; ++leg)
        for (std::size_t j = 0; j < kJointsPerLeg; ++j)
          if (names[i] == kin_.jointNames(leg)[j])
            measured_index_[leg][j] = static_cast<int>(i);
  }
  std::array<Eigen::Vector3d, kLegCount> m;
  for (std::size_t leg = 0; leg < kLegCount; ++leg)
  {
    for (std::size_t j = 0; j < kJointsPerLeg; ++j)
    {
      const int index = measured_index_[leg][j];
      if (index < 0 || !std::isfinite(positions[index]))
      {
        ++counters_.bad_joint_states;
        return false;
      }
      m[leg](j) = positions[index];
    }
  }
  measured_ = m;
  have_measured_ = true;
  return true;
}

IkCycleResult IkCycle::solve(const std::vector<std::string>& names, const std::vector<Eigen::Vector3d>& targets,
                             double t, const std::string& frame_id)
{
  ++counters_.cycles;
  IkCycleResult out;
  auto reject = [&](const std::string& why) {
    ++counters_.failed;
    ++counters_.bad_input;
    out.ok = false;
    out.error = why;
    return out;
  };
  if (!std::isfinite(t))
    return reject("stamp is not finite");
  if (!frame_id.empty() && frame_id != kin_.options().base_link)
    return reject("foot targets in frame '" + frame_id + "', expected '" + kin_.options().base_link + "'");
  if (names.size() != kLegCount || targets.size() != kLegCount)
    return reject("expected 4 named foot targets, got " + std::to_string(names.size()) + " names and " +
                  std::to_string(targets.size()) + " positions");
  std::array<int, kLegCount> slot;
  slot.fill(-1);
  for (std::size_t i = 0; i < kLegCount; ++i)
  {
    std::size_t leg;
    try
    {
      leg = LegKinematics::legIndex(names[i]);
    }
    catch (const std::invalid_argument&)
    {
      return reject("unknown leg name '" + names[i] + "'");
    }
    if (slot[leg] >= 0)
      return reject("leg '" + names[i] + "' given twice");
    slot[leg] = static_cast<int>(i);
    if (!targets[i].allFinite())
      return reject("foot target of leg '" + names[i] + "' is not finite");
  }

  // Warm start from the previous solution unless it is stale (or time went backwards: sim reset).
  const bool stale = willReseed(t);
  last_reseeded_ = stale && have_measured_;
  if (last_reseeded_)
    ++counters_.reseeds;
  const std::array<Eigen::Vector3d, kLegCount>& start = last_reseeded_ ? measured_ : seed_;

  std::size_t unreachable = 0;
  for (std::size_t leg = 0; leg < kLegCount; ++leg)
  {
    out.q[leg] = start[leg];
    out.legs[leg] = kin_.inverse(leg, targets[static_cast<std::size_t>(slot[leg])], out.q[leg]);
    if (!out.legs[leg].reached)
      ++unreachable;
  }
  if (unreachable > 0)
  {
    // The message is built only when a cycle fails: this runs at 300 Hz.
    std::ostringstream failures;
    for (std::size_t leg = 0, listed = 0; leg < kLegCount; ++leg)
      if (!out.legs[leg].reached)
        failures << (listed++ > 0 ? ", " : "") << kLegNames[leg] << " (" << out.legs[leg].error * 1e3 << " mm short)";
    ++counters_.failed;
    ++counters_.unreachable;
    counters_.unreachable_legs += unreachable;
    out.ok = false;
    out.error = "unreachable: " + failures.str();
    return out;
  }
  seed_ = out.q;
  have_solution_ = true;
  t_solution_ = t;
  ++counters_.published;
  out.ok = true;
  return out;
}
bool IkCycle::willReseed(double t) const
{
  return !have_solution_ || t < t_solution_ || t - t_solution_ > options_.reseed_after;
}
}  // namespace quadruped_ik
