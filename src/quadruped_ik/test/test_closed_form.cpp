// The closed-form leg (geometry read from the KDL chain) against KDL: same FK, same IK solutions.
#include "quadruped_ik/closed_form_leg.h"
#include "quadruped_ik/leg_kinematics.h"
#include "test_util.h"

#include <gtest/gtest.h>
#include <urdf_model/model.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

using quadruped_ik::ClosedFormLeg;
using quadruped_ik::IkResult;
using quadruped_ik::kLegCount;
using quadruped_ik::kLegNames;
using quadruped_ik::LegKinematics;

namespace
{
class ClosedFormTest : public ::testing::Test
{
protected:
  ClosedFormTest() : kin_(quadruped_ik_test::urdf())
  {
    for (std::size_t leg = 0; leg < kLegCount; ++leg)
      legs_.emplace_back(kin_.chain(leg), kin_.lowerLimits(leg), kin_.upperLimits(leg));
  }
  Eigen::Vector3d randomQ(std::size_t leg, std::mt19937& rng) const
  {
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const Eigen::Vector3d lo = kin_.lowerLimits(leg), hi = kin_.upperLimits(leg);
    return lo + (hi - lo).cwiseProduct(Eigen::Vector3d(u(rng), u(rng), u(rng)));
  }
  LegKinematics kin_;
  std::vector<ClosedFormLeg> legs_;
};

TEST_F(ClosedFormTest, GeometryComesFromTheUrdf)
{
  const auto model = urdf::parseURDF(quadruped_ik_test::urdf());
  for (std::size_t leg = 0; leg < kLegCount; ++leg)
  {
    const auto& names = kin_.jointNames(leg);
    const auto roll = model->getJoint(names[0])->parent_to_joint_origin_transform.position;
    const auto pitch = model->getJoint(names[1])->parent_to_joint_origin_transform.position;
    const auto knee = model->getJoint(names[2])->parent_to_joint_origin_transform.position;
    const auto foot =
        model->getJoint(std::string(kLegNames[leg]) + "_foot_joint")->parent_to_joint_origin_transform.position;
    EXPECT_DOUBLE_EQ(legs_[leg].rollOrigin().x(), roll.x);
    EXPECT_DOUBLE_EQ(legs_[leg].rollOrigin().y(), roll.y);
    EXPECT_DOUBLE_EQ(legs_[leg].lateralOffset(), pitch.y);
    EXPECT_DOUBLE_EQ(legs_[leg].thighLength(), std::abs(knee.z));
    EXPECT_DOUBLE_EQ(legs_[leg].shankLength(), std::abs(foot.z));
  }
}

TEST_F(ClosedFormTest, ForwardMatchesKdl)
{
  std::mt19937 rng(1);
  for (std::size_t leg = 0; leg < kLegCount; ++leg)
    for (int i = 0; i < 500; ++i)
    {
      const Eigen::Vector3d q = randomQ(leg, rng);
      EXPECT_LT((legs_[leg].forward(q) - kin_.forward(leg, q)).norm(), 1e-12) << q.transpose();
    }
}

TEST_F(ClosedFormTest, InverseAgreesWithKdl)
{
  std::mt19937 rng(2);
  for (std::size_t leg = 0; leg < kLegCount; ++leg)
  {
    int solved = 0;
    for (int i = 0; i < 500; ++i)
    {
      const Eigen::Vector3d q_true = randomQ(leg, rng);
      const Eigen::Vector3d target = kin_.forward(leg, q_true);
      const std::vector<Eigen::Vector3d> all = legs_[leg].solutions(target);
      ASSERT_FALSE(all.empty()) << q_true.transpose();
      for (const auto& s : all)
        EXPECT_LT((kin_.forward(leg, s) - target).norm(), 1e-9) << s.transpose();
      // Warm (seeded near the answer): both land on the same solution. Folded knees allow a second
      // one (foot above the roll axis; the two meet when the foot is level with the roll axis), so
      // the seed decides, as it does in the control loop.
      const Eigen::Vector3d seed = q_true + Eigen::Vector3d(1e-3, -1e-3, 1e-3);
      Eigen::Vector3d q_cf = Eigen::Vector3d::Zero();
      ASSERT_TRUE(legs_[leg].inverse(target, seed, q_cf));
      EXPECT_LT((q_true - q_cf).norm(), 1e-7) << kLegNames[leg] << " q_true " << q_true.transpose();
      Eigen::Vector3d q_kdl = seed;
      const auto rk = kin_.inverse(leg, target, q_kdl);
      ASSERT_TRUE(rk.reached) << kLegNames[leg] << " q_true " << q_true.transpose() << " q_kdl " << q_kdl.transpose()
                              << " err " << rk.error;
      EXPECT_LT((kin_.forward(leg, q_kdl) - legs_[leg].forward(q_cf)).norm(), 1e-6);
      // Joint-space agreement: near the straight knee a 1e-6 m reach tolerance allows a large joint
      // difference (the Jacobian is nearly singular), so compare angles only away from it.
      const bool well_conditioned = std::abs(q_true(2)) > 0.05;
      if (well_conditioned)
      {
        EXPECT_LT((q_kdl - q_cf).norm(), 1e-4) << kLegNames[leg] << " q_true " << q_true.transpose();
      }
      // Cold: whatever KDL finds is one of the exact solutions.
      q_kdl = kin_.midRange(leg);
      ASSERT_TRUE(kin_.inverse(leg, target, q_kdl).reached);
      double nearest = 1e9;
      for (const auto& s : all)
        nearest = std::min(nearest, (s - q_kdl).norm());
      if (well_conditioned)
      {
        EXPECT_LT(nearest, 1e-4) << kLegNames[leg] << " q_true " << q_true.transpose() << " q_kdl "
                                 << q_kdl.transpose();
      }
      ++solved;
    }
    EXPECT_EQ(solved, 500);
  }
}

TEST_F(ClosedFormTest, UnreachableAndNonFinite)
{
  Eigen::Vector3d q = Eigen::Vector3d::Constant(7.0);
  for (std::size_t leg = 0; leg < kLegCount; ++leg)
  {
    EXPECT_FALSE(legs_[leg].inverse(Eigen::Vector3d(1, 0, 0), kin_.midRange(leg), q));
    EXPECT_FALSE(legs_[leg].inverse(legs_[leg].rollOrigin(), kin_.midRange(leg), q));
    EXPECT_EQ(q, Eigen::Vector3d::Constant(7.0));  // unchanged on failure
    Eigen::Vector3d q_kdl = kin_.midRange(leg);
    EXPECT_FALSE(kin_.inverse(leg, Eigen::Vector3d(1, 0, 0), q_kdl).reached);
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(legs_[0].inverse(Eigen::Vector3d(nan, 0, 0), Eigen::Vector3d::Zero(), q), std::invalid_argument);
  EXPECT_THROW(legs_[0].forward(Eigen::Vector3d(0, nan, 0)), std::invalid_argument);
}
}  // namespace
