// ROS-free logic of ik_node for one control cycle: map named foot targets to the four legs, solve
// IK for all of them warm-started from the previous cycle (or from the measured joint angles),
// and decide whether the cycle may be published. Every well-formed cycle is answered: a leg whose
// target is out of reach gets the nearest reachable, limit-respecting solution (flagged, counted),
// because a cycle without /joint_commands stalls the lockstep simulator for its wall-clock timeout
// (docs/architecture.md, "Control cycle"). Only malformed or non-finite input goes unanswered: there
// is no target to be near to.
#pragma once

#include "quadruped_ik/leg_kinematics.h"

#include <quadruped_common/joint_index.h>

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace quadruped_ik
{
struct IkCycleOptions
{
  // [s] if the previous solution is older than this (controller paused, sim reset), seed the
  // next solve from the measured joint angles instead of the previous solution.
  double reseed_after = 0.5;
};

struct IkCycleResult
{
  bool ok = false;                           // true: `q` may be published (well-formed input)
  bool reached = false;                      // true: every leg reached its target (ok and no fallback)
  std::array<Eigen::Vector3d, kLegCount> q;  // per leg, kLegNames order [rad]
  std::array<IkResult, kLegCount> legs;
  std::string error;  // why the input was rejected, or which legs fell short (empty when reached)
};

struct IkCycleCounters
{
  std::uint64_t cycles = 0;       // foot-target messages handled
  std::uint64_t published = 0;    // cycles answered (every leg reached, or nearest reachable for some)
  std::uint64_t failed = 0;       // cycles not answered (== bad_input)
  std::uint64_t bad_input = 0;    // malformed or non-finite foot targets
  std::uint64_t unreachable = 0;  // published cycles with at least one leg at its nearest reachable point
  std::uint64_t unreachable_legs = 0;
  std::uint64_t bad_joint_states = 0;  // measured joint states ignored (incomplete, non-finite)
  std::uint64_t reseeds = 0;           // solves seeded from the measured joint angles
};

class IkCycle
{
public:
  explicit IkCycle(LegKinematics kinematics, const IkCycleOptions& options = IkCycleOptions());

  // The 12 joint names in command order: legs fr, fl, br, bl, each root to tip.
  const std::vector<std::string>& jointNames() const
  {
    return joint_names_;
  }
  const LegKinematics& kinematics() const
  {
    return kin_;
  }

  // Measured joint angles (any order, any extra joints). Returns false and keeps the previous
  // measurement if one of the 12 leg joints is missing or not finite, or the arrays differ in size.
  bool setMeasured(const std::vector<std::string>& names, const std::vector<double>& positions);

  // Solve one cycle. `names` and `targets` (m) must hold each of fr, fl, br, bl exactly once, in
  // any order; `frame_id` must be empty or the chains' base link; `t` [s] is the cycle's stamp.
  // A published solution (reached or nearest reachable) becomes the next warm start; on rejected
  // input the warm start stays the last published solution. Never throws for bad input: it is
  // reported in the result.
  IkCycleResult solve(const std::vector<std::string>& names, const std::vector<Eigen::Vector3d>& targets, double t,
                      const std::string& frame_id = std::string());

  // True if a solve at stamp t would start from the measured joint angles (no fresh previous solution).
  bool willReseed(double t) const;

  const IkCycleCounters& counters() const
  {
    return counters_;
  }
  // True if the last solve started from measured angles rather than a previous solution.
  bool lastSeededFromMeasurement() const
  {
    return last_reseeded_;
  }

private:
  LegKinematics kin_;
  IkCycleOptions options_;
  std::vector<std::string> joint_names_;
  std::array<Eigen::Vector3d, kLegCount> seed_;  // previous solution (or initial seed)
  bool have_solution_ = false;
  double t_solution_ = 0.0;
  std::array<Eigen::Vector3d, kLegCount> measured_;
  bool have_measured_ = false;
  quadruped_common::JointIndex measured_index_;  // the 12 leg joints in /joint_states
  std::vector<double> measured_buffer_;          // gathered positions, command order
  bool last_reseeded_ = false;
  IkCycleCounters counters_;
};
}  // namespace quadruped_ik
