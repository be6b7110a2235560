// Closed-form 3-DoF leg IK (hip roll about x, then hip pitch and knee about y, with the lateral
// offset between the roll and pitch axes), kept as a cross-check of the KDL solver and as the
// benchmark's reference. The geometry is read from the KDL chain (itself from the URDF) at
// construction: no dimension is written here.
#pragma once

#include <Eigen/Core>

#include <array>
#include <complex>
#include <vector>

namespace KDL
{
class Chain;
}

namespace quadruped_ik
{
class ClosedFormLeg
{
public:
  // Throws std::invalid_argument if the chain is not of the supported form: three revolute joints
  // with axes +-x, +-y, +-y (in their parent frames), every fixed transform a pure translation.
  ClosedFormLeg(const KDL::Chain& chain, const Eigen::Vector3d& lower, const Eigen::Vector3d& upper);

  // Foot position in the chain's base frame [m] for joint angles q [rad].
  Eigen::Vector3d forward(const Eigen::Vector3d& q) const;

  // Of the (up to 4) exact solutions, the one within the limits closest to `seed`, written to q.
  // Returns false (q unchanged) if the target is out of reach or no solution is within the limits.
  // Throws std::invalid_argument on NaN/inf input.
  bool inverse(const Eigen::Vector3d& target, const Eigen::Vector3d& seed, Eigen::Vector3d& q) const;

  // Every exact solution within the limits (empty if none). Throws std::invalid_argument on NaN/inf.
  std::vector<Eigen::Vector3d> solutions(const Eigen::Vector3d& target) const;

  // Geometry extracted from the chain (base frame of the chain, zero angles).
  const Eigen::Vector3d& rollOrigin() const
  {
    return roll_origin_;
  }
  double lateralOffset() const
  {
    return lateral_;
  }
  double thighLength() const
  {
    return std::abs(thigh_);
  }
  double shankLength() const
  {
    return std::abs(shank_);
  }

private:
  Eigen::Vector3d roll_origin_;   // roll joint origin in the base frame
  Eigen::Vector3d pitch_offset_;  // pitch joint origin in the roll child frame
  double lateral_;                // y of the foot in the roll child frame (constant)
  std::complex<double> thigh_;    // pitch origin -> knee origin, in-plane, as z + i x
  std::complex<double> shank_;    // knee origin -> foot, in-plane, as z + i x
  std::array<double, 3> sign_;    // +1 / -1: direction of each joint axis
  Eigen::Vector3d lower_, upper_;
};
}  // namespace quadruped_ik
