#include "quadruped_ik/ik_cycle.h"

#include <quadruped_common/validate.h>

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace quadruped_ik
{
IkCycle::IkCycle(LegKinematics kinematics, const IkCycleOptions& options)
  : kin_(std::move(kinematics)), options_(options)
{
  quadruped_common::requireNonNegative(options_.reseed_after, "IkCycle: reseed_after [s]");
  for (std::size_t leg = 0; leg < kLegCount; ++leg)
  {
    for (const auto& n : kin_.jointNames(leg))
      joint_names_.push_back(n);
    // Before any measurement: the middle of the joint ranges, which lies on the knee branch the
    // URDF limits allow (a straight knee would be a singular seed).
    seed_[leg] = kin_.midRange(leg);
    measured_[leg] = seed_[leg];
  }
  measured_index_ = quadruped_common::JointIndex(joint_names_);
}

bool IkCycle::setMeasured(const std::vector<std::string>& names, const std::vector<double>& positions)
{
  // A missing leg joint, a short array or a non-finite angle: keep the previous measurement.
  if (names.size() != positions.size() || !measured_index_.update(names) ||
      !measured_index_.gather(positions, measured_buffer_))
  {
    ++counters_.bad_joint_states;
    return false;
  }
  for (double v : measured_buffer_)
    if (!std::isfinite(v))
    {
      ++counters_.bad_joint_states;
      return false;
    }
  for (std::size_t leg = 0; leg < kLegCount; ++leg)
    for (std::size_t j = 0; j < kJointsPerLeg; ++j)
      measured_[leg](static_cast<Eigen::Index>(j)) = measured_buffer_[leg * kJointsPerLeg + j];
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
  // Published either way: every leg's q is within the joint limits and, for a leg that fell short,
  // the nearest reachable point found (LegKinematics::inverse).
  if (unreachable > 0)
  {
    // The message is built only when a leg falls short: this runs at 300 Hz.
    std::ostringstream failures;
    for (std::size_t leg = 0, listed = 0; leg < kLegCount; ++leg)
      if (!out.legs[leg].reached)
        failures << (listed++ > 0 ? ", " : "") << kLegNames[leg] << " (" << out.legs[leg].error * 1e3 << " mm short)";
    ++counters_.unreachable;
    counters_.unreachable_legs += unreachable;
    out.error = "unreachable, nearest reachable published: " + failures.str();
  }
  seed_ = out.q;
  have_solution_ = true;
  t_solution_ = t;
  ++counters_.published;
  out.ok = true;
  out.reached = unreachable == 0;
  return out;
}
bool IkCycle::willReseed(double t) const
{
  return !have_solution_ || t < t_solution_ || t - t_solution_ > options_.reseed_after;
}
}  // namespace quadruped_ik
