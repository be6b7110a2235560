// ROS-free leg kinematics of the quadruped: four KDL chains base_link -> <leg>_foot built from the
// URDF with kdl_parser. Forward kinematics for measured joints, inverse kinematics for targets.
// (API agreed between quadruped_ik and its users, quadruped_gait among them; the implementation
// lives in src/leg_kinematics.cpp.)
#pragma once

#include <Eigen/Core>

#include <array>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace KDL
{
class Chain;
}

namespace quadruped_ik
{
// Leg order used everywhere in the stack (docs/architecture.md, "Frames and names").
constexpr std::array<const char*, 4> kLegNames = {"fr", "fl", "br", "bl"};
constexpr std::size_t kLegCount = 4;
constexpr std::size_t kJointsPerLeg = 3;  // hip_roll, hip_pitch, knee

struct IkOptions
{
  std::string base_link = "base_link";
  std::string foot_suffix = "_foot";  // tip frame of leg L is L + foot_suffix
  int max_iterations = 100;           // per solver stage (Newton, then descent) of one solve
  double tolerance = 1e-9;            // solver stop criterion (KDL "eps")
  double reach_tolerance = 1e-6;      // [m] a solution within this of the target counts as reached
};

struct IkResult
{
  bool reached = false;  // false: target out of reach or outside the joint limits; q is the nearest found
  double error = 0.0;    // [m] distance between FK(q) and the target
  int iterations = 0;    // Newton + descent iterations of this solve, restarts included
};

// Not thread-safe: forward() and inverse() reuse solver workspaces; use one instance per thread.
// A leg index >= kLegCount throws std::out_of_range.
class LegKinematics
{
public:
  // Throws std::invalid_argument (naming what is wrong) if the URDF does not parse or a chain
  // base_link -> <leg>_foot with three revolute joints is missing.
  explicit LegKinematics(const std::string& urdf_xml, const IkOptions& options = IkOptions());
  ~LegKinematics();
  LegKinematics(LegKinematics&&) noexcept;
  LegKinematics& operator=(LegKinematics&&) noexcept;

  // Joint names of leg `leg` (index into kLegNames), root to tip.
  const std::array<std::string, kJointsPerLeg>& jointNames(std::size_t leg) const;
  Eigen::Vector3d lowerLimits(std::size_t leg) const;  // [rad]
  Eigen::Vector3d upperLimits(std::size_t leg) const;  // [rad]

  // Foot position in base_link [m] for joint angles q [rad]. Throws std::invalid_argument on NaN/inf.
  Eigen::Vector3d forward(std::size_t leg, const Eigen::Vector3d& q) const;

  // Joint angles that put the foot at `target` (base_link, m), within the joint limits, starting
  // from `q` (warm start: pass the previous solution) and writing the result back to `q`.
  // Never produces NaN: an unreachable target leaves the nearest reachable solution found and
  // reached = false. Throws std::invalid_argument on NaN/inf in target or seed (q is left unchanged).
  IkResult inverse(std::size_t leg, const Eigen::Vector3d& target, Eigen::Vector3d& q) const;

  // --- additions beyond the agreed API ---
  // Index of leg `name` in kLegNames; throws std::invalid_argument for an unknown name.
  static std::size_t legIndex(const std::string& name);
  // The KDL chain base_link -> <leg>_foot (e.g. for the closed-form cross-check).
  const KDL::Chain& chain(std::size_t leg) const;
  // Midpoint of the joint limits: a seed on the knee branch the limits allow.
  Eigen::Vector3d midRange(std::size_t leg) const;
  const IkOptions& options() const;
  // Radius [m] of the sphere collision of the four foot links (<leg> + foot_suffix), the offset between
  // a foot frame and the ground. Throws std::invalid_argument if a foot has no sphere or the four differ.
  double footRadius() const;
  // Foot positions in base_link [m] for named joint angles [rad] (e.g. the nominal stance of
  // quadruped_description/config/nominal_stance.yaml); extra names are ignored. Throws
  // std::invalid_argument naming the first leg joint that is missing or not finite.
  std::array<Eigen::Vector3d, kLegCount> footPositions(const std::map<std::string, double>& joint_angles) const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};
}  // namespace quadruped_ik
