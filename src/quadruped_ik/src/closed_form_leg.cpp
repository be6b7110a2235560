// Closed-form leg IK. In-plane rotations are written with complex numbers: a rotation by angle a
// about y maps (x, z) as z + i x -> (z + i x) e^{ia}; about x it maps (y, z) as y + i z -> (y + i z) e^{ia}.
#include "quadruped_ik/closed_form_leg.h"

#include <kdl/chain.hpp>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace quadruped_ik
{
namespace
{
using Cplx = std::complex<double>;
constexpr double kGeomEps = 1e-12;  // tolerance for "is exactly an axis / the identity" [-]
constexpr double kLimitEps = 1e-9;  // [rad] a solution this far past a limit is clamped onto it

Eigen::Vector3d toEigen(const KDL::Vector& v)
{
  return Eigen::Vector3d(v.x(), v.y(), v.z());
}

// +1 / -1 if `axis` is +-unit(index), otherwise throws.
double axisSign(const KDL::Vector& axis, int index, const std::string& joint)
{
  Eigen::Vector3d a = toEigen(axis);
  Eigen::Vector3d unit = Eigen::Vector3d::Unit(index);
  if ((a - unit).norm() < kGeomEps)
    return 1.0;
  if ((a + unit).norm() < kGeomEps)
    return -1.0;
  throw std::invalid_argument("ClosedFormLeg: joint " + joint + " axis is not +-" + "xyz"[index] +
                              " (the closed form needs roll about x, pitch and knee about y)");
}

double wrap(double a)
{
  return std::remainder(a, 2.0 * M_PI);
}
}  // namespace

ClosedFormLeg::ClosedFormLeg(const KDL::Chain& chain, const Eigen::Vector3d& lower, const Eigen::Vector3d& upper)
  : lower_(lower), upper_(upper)
{
  // Walk the chain: translations accumulate in the current joint's child frame; each revolute
  // joint closes one stage (before roll, roll->pitch, pitch->knee, knee->foot).
  Eigen::Vector3d acc = Eigen::Vector3d::Zero();
  std::array<Eigen::Vector3d, 3> joint_origin;
  int joint = 0;
  for (const auto& seg : chain.segments)
  {
    const KDL::Frame& tip = seg.getFrameToTip();
    double r, p, y;
    tip.M.GetRPY(r, p, y);
    if (std::abs(r) > kGeomEps || std::abs(p) > kGeomEps || std::abs(y) > kGeomEps)
      throw std::invalid_argument("ClosedFormLeg: segment " + seg.getName() + " has a rotated origin");
    acc += toEigen(tip.p);
    if (seg.getJoint().getType() == KDL::Joint::None)
      continue;
    if (joint >= 3)
      throw std::invalid_argument("ClosedFormLeg: chain has more than 3 joints");
    sign_[joint] = axisSign(seg.getJoint().JointAxis(), joint == 0 ? 0 : 1, seg.getJoint().getName());
    joint_origin[joint] = acc;
    acc.setZero();
    ++joint;
  }
  if (joint != 3)
    throw std::invalid_argument("ClosedFormLeg: chain has " + std::to_string(joint) + " joints, expected 3");
  roll_origin_ = joint_origin[0];
  pitch_offset_ = joint_origin[1];
  const Eigen::Vector3d& thigh = joint_origin[2];
  const Eigen::Vector3d& shank = acc;
  lateral_ = pitch_offset_.y() + thigh.y() + shank.y();
  thigh_ = Cplx(thigh.z(), thigh.x());
  shank_ = Cplx(shank.z(), shank.x());
  if (std::abs(thigh_) < kGeomEps || std::abs(shank_) < kGeomEps)
    throw std::invalid_argument("ClosedFormLeg: thigh or shank of zero length");
}

Eigen::Vector3d ClosedFormLeg::forward(const Eigen::Vector3d& q) const
{
  if (!q.allFinite())
    throw std::invalid_argument("ClosedFormLeg: joint angles not finite");
  const Cplx w = std::polar(1.0, sign_[1] * q(1)) * (thigh_ + std::polar(1.0, sign_[2] * q(2)) * shank_);
  const double vx = pitch_offset_.x() + w.imag();
  const Cplx yz = Cplx(lateral_, pitch_offset_.z() + w.real()) * std::polar(1.0, sign_[0] * q(0));
  return roll_origin_ + Eigen::Vector3d(vx, yz.real(), yz.imag());
}

std::vector<Eigen::Vector3d> ClosedFormLeg::solutions(const Eigen::Vector3d& target) const
{
  if (!target.allFinite())
    throw std::invalid_argument("ClosedFormLeg: target not finite");
  std::vector<Eigen::Vector3d> out;
  const Eigen::Vector3d p = target - roll_origin_;
  const double h2 = p.y() * p.y() + p.z() * p.z() - lateral_ * lateral_;
  if (h2 < -kGeomEps)
    return out;  // closer to the roll axis than the lateral offset
  const double h = std::sqrt(std::max(h2, 0.0));
  const double l1 = std::abs(thigh_), l2 = std::abs(shank_);
  const double delta = std::arg(shank_) - std::arg(thigh_);
  for (const double vz : {-h, h})  // foot below / above the roll axis in the roll frame
  {
    const double q0 = std::arg(Cplx(p.y(), p.z())) - std::arg(Cplx(lateral_, vz));
    const Cplx w(vz - pitch_offset_.z(), p.x() - pitch_offset_.x());
    double c = (std::norm(w) - l1 * l1 - l2 * l2) / (2.0 * l1 * l2);
    if (std::abs(c) > 1.0 + kGeomEps || std::abs(w) < kGeomEps)
      continue;
    c = std::max(-1.0, std::min(1.0, c));
    for (const double branch : {1.0, -1.0})  // the two knee bends
    {
      const double q2 = branch * std::acos(c) - delta;
      const double q1 = std::arg(w) - std::arg(thigh_ + std::polar(1.0, q2) * shank_);
      const Eigen::Vector3d cand(wrap(sign_[0] * q0), wrap(sign_[1] * q1), wrap(sign_[2] * q2));
      if (((cand - lower_).array() < -kLimitEps).any() || ((cand - upper_).array() > kLimitEps).any())
        continue;
      out.push_back(cand.cwiseMax(lower_).cwiseMin(upper_));
    }
  }
  return out;
}

bool ClosedFormLeg::inverse(const Eigen::Vector3d& target, const Eigen::Vector3d& seed, Eigen::Vector3d& q) const
{
  if (!seed.allFinite())
    throw std::invalid_argument("ClosedFormLeg: seed not finite");
  bool found = false;
  double best = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3d& cand : solutions(target))
  {
    const double d = (cand - seed).squaredNorm();
    if (d < best)
    {
      best = d;
      q = cand;
      found = true;
    }
  }
  return found;
}
}  // namespace quadruped_ik
