// LegKinematics (KDL chains from the URDF): FK against the nominal stance, IK round trips over the
// whole joint box (which maps onto the whole reachable workspace), limits, unreachable and
// non-finite input.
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
#include <string>
#include <vector>

using quadruped_ik::IkResult;
using quadruped_ik::kJointsPerLeg;
using quadruped_ik::kLegCount;
using quadruped_ik::kLegNames;
using quadruped_ik::LegKinematics;
using quadruped_ik_test::withinLimits;

namespace
{
const std::array<std::string, 3> kSuffix = {"_hip_roll", "_hip_pitch", "_knee"};

class LegKinematicsTest : public ::testing::Test
{
protected:
  LegKinematicsTest() : kin_(quadruped_ik_test::urdf())
  {
  }
  // Joint-space grid with n points per joint, limits included (or kept `margin` of each range away).
  std::vector<Eigen::Vector3d> grid(std::size_t leg, int n, double margin = 0.0) const
  {
    const Eigen::Vector3d range = kin_.upperLimits(leg) - kin_.lowerLimits(leg);
    const Eigen::Vector3d lo = kin_.lowerLimits(leg) + margin * range;
    const Eigen::Vector3d hi = kin_.upperLimits(leg) - margin * range;
    std::vector<Eigen::Vector3d> out;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        for (int k = 0; k < n; ++k)
        {
          const Eigen::Vector3d f(i, j, k);
          out.push_back(lo + (hi - lo).cwiseProduct(f / (n - 1)));
        }
    return out;
  }
  // Smallest distance from `target` to the foot over a dense joint grid: the reference for "nearest".
  double bruteForceDistance(std::size_t leg, const Eigen::Vector3d& target) const
  {
    double best = std::numeric_limits<double>::infinity();
    for (const auto& q : grid(leg, 41))
      best = std::min(best, (kin_.forward(leg, q) - target).norm());
    return best;
  }
  LegKinematics kin_;
};

TEST_F(LegKinematicsTest, JointNamesAndLimitsComeFromTheUrdf)
{
  const auto model = urdf::parseURDF(quadruped_ik_test::urdf());
  ASSERT_TRUE(model);
  for (std::size_t leg = 0; leg < kLegCount; ++leg)
  {
    for (std::size_t j = 0; j < kJointsPerLeg; ++j)
    {
      const std::string name = std::string(kLegNames[leg]) + kSuffix[j];
      EXPECT_EQ(kin_.jointNames(leg)[j], name);
      const auto joint = model->getJoint(name);
      ASSERT_TRUE(joint && joint->limits);
      EXPECT_EQ(kin_.lowerLimits(leg)(j), joint->limits->lower) << name;
      EXPECT_EQ(kin_.upperLimits(leg)(j), joint->limits->upper) << name;
    }
  }
  EXPECT_EQ(LegKinematics::legIndex("br"), 2u);
  EXPECT_THROW(LegKinematics::legIndex("xx"), std::invalid_argument);
}

TEST_F(LegKinematicsTest, NominalStanceFeetUnderTheHips)
{
  // nominal_stance.yaml: every foot directly below its hip pitch axis, 0.14 m below base_link.
  const auto stance = quadruped_ik_test::nominalStance();
  const auto model = urdf::parseURDF(quadruped_ik_test::urdf());
  for (std::size_t leg = 0; leg < kLegCount; ++leg)
  {
    Eigen::Vector3d q;
    for (std::size_t j = 0; j < kJointsPerLeg; ++j)
      q(j) = stance.at(kin_.jointNames(leg)[j]);
    const Eigen::Vector3d p = kin_.forward(leg, q);
    const auto roll = model->getJoint(kin_.jointNames(leg)[0])->parent_to_joint_origin_transform.position;
    const auto pitch = model->getJoint(kin_.jointNames(leg)[1])->parent_to_joint_origin_transform.position;
    EXPECT_NEAR(p.x(), roll.x, 1e-5) << kLegNames[leg];
    EXPECT_NEAR(p.y(), roll.y + pitch.y, 1e-5) << kLegNames[leg];
    EXPECT_NEAR(p.z(), -0.14, 1e-5) << kLegNames[leg];
  }
}

TEST_F(LegKinematicsTest, FootPositionsOfNamedAnglesAndFootRadiusFromTheUrdf)
{
  const auto stance = quadruped_ik_test::nominalStance();
  const auto feet = kin_.footPositions(stance);
  for (std::size_t leg = 0; leg < kLegCount; ++leg)
  {
    Eigen::Vector3d q;
    for (std::size_t j = 0; j < kJointsPerLeg; ++j)
      q(j) = stance.at(kin_.jointNames(leg)[j]);
    EXPECT_LT((feet[leg] - kin_.forward(leg, q)).norm(), 1e-12) << kLegNames[leg];
  }
  auto missing = stance;
  missing.erase("bl_knee");
  try
  {
    kin_.footPositions(missing);
    ADD_FAILURE() << "a missing joint was accepted";
  }
  catch (const std::invalid_argument& e)
  {
    EXPECT_NE(std::string(e.what()).find("bl_knee"), std::string::npos) << e.what();
  }
  auto nan = stance;
  nan["fr_hip_roll"] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(kin_.footPositions(nan), std::invalid_argument);

  const auto model = urdf::parseURDF(quadruped_ik_test::urdf());
  const auto sphere = std::static_pointer_cast<const urdf::Sphere>(model->getLink("fr_foot")->collision->geometry);
  EXPECT_DOUBLE_EQ(kin_.footRadius(), sphere->radius);
  // nominal_stance.yaml: foot centre 0.14 m below base_link with the body 0.15 m up: a 0.01 m sphere.
  EXPECT_NEAR(kin_.footRadius(), 0.01, 1e-12);
}

TEST(LegKinematicsConstruction, FootWithoutASphereHasNoRadius)
{
  std::string xml = quadruped_ik_test::urdf();
  // Drop br_foot's collision: the chains still build, the radius is refused with the link named.
  const std::size_t link = xml.find("<link name=\"br_foot\"");
  ASSERT_NE(link, std::string::npos);
  const std::size_t begin = xml.find("<collision", link), end = xml.find("</collision>", link);
  ASSERT_LT(begin, end);
  ASSERT_LT(end, xml.find("</link>", link));
  xml.erase(begin, end + std::string("</collision>").size() - begin);
  const LegKinematics kin(xml);
  try
  {
    kin.footRadius();
    ADD_FAILURE() << "a foot without a sphere gave a radius";
  }
  catch (const std::invalid_argument& e)
  {
    EXPECT_NE(std::string(e.what()).find("br_foot"), std::string::npos) << e.what();
  }
}

// The joint box maps onto the whole reachable workspace: a grid over it, limits included, is a
// grid of targets covering that workspace up to its boundary.
TEST_F(LegKinematicsTest, RoundTripOverTheWorkspaceWarmStart)
{
  for (std::size_t leg = 0; leg < kLegCount; ++leg)
  {
    const Eigen::Vector3d lo = kin_.lowerLimits(leg), hi = kin_.upperLimits(leg);
    double worst = 0.0;
    int count = 0;
    for (const Eigen::Vector3d& q_true : grid(leg, 11))
    {
      const Eigen::Vector3d target = kin_.forward(leg, q_true);
      // Seeded near the answer, as from the previous cycle (0.05 rad is more than a cycle's motion).
      Eigen::Vector3d q = q_true + Eigen::Vector3d(0.05, -0.05, 0.05);
      const IkResult r = kin_.inverse(leg, target, q);
      EXPECT_TRUE(r.reached) << kLegNames[leg] << " q_true " << q_true.transpose() << " err " << r.error;
      EXPECT_TRUE(withinLimits(q, lo, hi)) << q.transpose();
      const double e = (kin_.forward(leg, q) - target).norm();
      EXPECT_LT(e, 1e-6);
      EXPECT_NEAR(r.error, e, 1e-12);
      worst = std::max(worst, e);
      ++count;
    }
    EXPECT_EQ(count, 11 * 11 * 11);
    RecordProperty(std::string("worst_error_warm_") + kLegNames[leg], std::to_string(worst));
  }
}

// Cold start from the middle of the joint ranges (first cycle without a measurement), the same
// grid including the corners where hip pitch and straight knee are both on their limits.
TEST_F(LegKinematicsTest, RoundTripOverTheWorkspaceColdStart)
{
  for (std::size_t leg = 0; leg < kLegCount; ++leg)
  {
    const Eigen::Vector3d lo = kin_.lowerLimits(leg), hi = kin_.upperLimits(leg);
    double worst = 0.0;
    for (const Eigen::Vector3d& q_true : grid(leg, 11))
    {
      const Eigen::Vector3d target = kin_.forward(leg, q_true);
      Eigen::Vector3d q = kin_.midRange(leg);
      const IkResult r = kin_.inverse(leg, target, q);
      EXPECT_TRUE(r.reached) << kLegNames[leg] << " q_true " << q_true.transpose() << " err " << r.error;
      EXPECT_TRUE(withinLimits(q, lo, hi)) << q.transpose();
      const double e = (kin_.forward(leg, q) - target).norm();
      EXPECT_LT(e, 1e-6);
      worst = std::max(worst, e);
    }
    RecordProperty(std::string("worst_error_cold_") + kLegNames[leg], std::to_string(worst));
  }
}

TEST_F(LegKinematicsTest, WarmStartAlongATrajectoryNeedsFewIterations)
{
  // A stance-like sweep: 0.06 m along x at constant height, 1 mm per step.
  for (std::size_t leg = 0; leg < kLegCount; ++leg)
  {
    const Eigen::Vector3d lo = kin_.lowerLimits(leg), hi = kin_.upperLimits(leg);
    Eigen::Vector3d q = kin_.midRange(leg);
    const Eigen::Vector3d centre = kin_.forward(leg, q);
    const IkResult first = kin_.inverse(leg, centre + Eigen::Vector3d(0.03, 0, 0), q);
    ASSERT_TRUE(first.reached);
    for (int i = 0; i <= 60; ++i)
    {
      const Eigen::Vector3d target = centre + Eigen::Vector3d(0.03 - 0.001 * i, 0.0, 0.0);
      const IkResult r = kin_.inverse(leg, target, q);
      ASSERT_TRUE(r.reached) << i;
      EXPECT_LE(r.iterations, 5) << kLegNames[leg] << " step " << i;
      EXPECT_TRUE(withinLimits(q, lo, hi));
    }
  }
}

TEST_F(LegKinematicsTest, SeedOutsideLimitsOrSingularStillSolves)
{
  const auto stance = quadruped_ik_test::nominalStance();
  for (std::size_t leg = 0; leg < kLegCount; ++leg)
  {
    Eigen::Vector3d q_nom;
    for (std::size_t j = 0; j < kJointsPerLeg; ++j)
      q_nom(j) = stance.at(kin_.jointNames(leg)[j]);
    const Eigen::Vector3d target = kin_.forward(leg, q_nom);
    // All zeros: straight knee, exactly singular for the radial direction.
    Eigen::Vector3d q = Eigen::Vector3d::Zero();
    EXPECT_TRUE(kin_.inverse(leg, target, q).reached) << kLegNames[leg];
    EXPECT_LT((q - q_nom).norm(), 1e-5);
    // Far outside the limits (e.g. a garbage measured seed).
    q = Eigen::Vector3d(5.0, -5.0, 5.0);
    EXPECT_TRUE(kin_.inverse(leg, target, q).reached) << kLegNames[leg];
    EXPECT_TRUE(withinLimits(q, kin_.lowerLimits(leg), kin_.upperLimits(leg)));
  }
}

TEST_F(LegKinematicsTest, UnreachableTargetsGiveTheNearestReachablePoint)
{
  for (std::size_t leg = 0; leg < kLegCount; ++leg)
  {
    const Eigen::Vector3d lo = kin_.lowerLimits(leg), hi = kin_.upperLimits(leg);
    const Eigen::Vector3d hip = kin_.forward(leg, Eigen::Vector3d::Zero()) -
                                Eigen::Vector3d(0, 0, kin_.forward(leg, Eigen::Vector3d::Zero()).z());
    const std::vector<Eigen::Vector3d> targets = {
        Eigen::Vector3d(1.0, 0.0, 0.0),    // far ahead
        Eigen::Vector3d(0.0, 0.0, -1.0),   // far below
        hip + Eigen::Vector3d(0, 0, 0.3),  // above the body, out of reach
        Eigen::Vector3d(0.0, 0.0, 0.0),    // base_link origin, inside the body
        hip,                               // on the hip pitch axis: closer than the folded knee allows
    };
    for (const auto& target : targets)
    {
      const double nearest = bruteForceDistance(leg, target);
      ASSERT_GT(nearest, 1e-3) << "test target must be out of reach: " << target.transpose();
      const std::vector<Eigen::Vector3d> seeds = {kin_.midRange(leg), Eigen::Vector3d::Zero(), lo, hi};
      for (const Eigen::Vector3d& seed : seeds)
      {
        Eigen::Vector3d q = seed;
        const IkResult r = kin_.inverse(leg, target, q);
        EXPECT_FALSE(r.reached) << kLegNames[leg] << " target " << target.transpose();
        EXPECT_TRUE(withinLimits(q, lo, hi)) << q.transpose();
        EXPECT_TRUE(std::isfinite(r.error));
        EXPECT_NEAR(r.error, (kin_.forward(leg, q) - target).norm(), 1e-12);
        // Nearest: not farther than the dense grid's best (41^3 samples) by more than 2 mm.
        EXPECT_GE(r.error, nearest - 2e-3) << kLegNames[leg] << " target " << target.transpose();
        EXPECT_LE(r.error, nearest + 2e-3) << kLegNames[leg] << " target " << target.transpose() << " seed "
                                           << seed.transpose() << " q " << q.transpose();
      }
    }
  }
}

TEST_F(LegKinematicsTest, RandomTargetsAndSeedsNeverGiveNaNOrLeaveTheLimits)
{
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> box(-0.5, 0.5), angle(-4.0, 4.0);
  int reached = 0;
  for (int i = 0; i < 2000; ++i)
  {
    const std::size_t leg = static_cast<std::size_t>(i) % kLegCount;
    const Eigen::Vector3d target(box(rng), box(rng), box(rng));
    Eigen::Vector3d q(angle(rng), angle(rng), angle(rng));
    const IkResult r = kin_.inverse(leg, target, q);
    ASSERT_TRUE(withinLimits(q, kin_.lowerLimits(leg), kin_.upperLimits(leg))) << q.transpose();
    ASSERT_TRUE(std::isfinite(r.error));
    EXPECT_NEAR(r.error, (kin_.forward(leg, q) - target).norm(), 1e-12);
    EXPECT_EQ(r.reached, r.error <= kin_.options().reach_tolerance);
    reached += r.reached;
  }
  EXPECT_GT(reached, 0);  // the box contains reachable targets too
}

TEST_F(LegKinematicsTest, NonFiniteInputIsRejected)
{
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const Eigen::Vector3d ok_target = kin_.forward(0, kin_.midRange(0));
  for (const Eigen::Vector3d& bad :
       {Eigen::Vector3d(nan, 0, 0), Eigen::Vector3d(0, inf, 0), Eigen::Vector3d(0, 0, -inf)})
  {
    Eigen::Vector3d q = kin_.midRange(0);
    const Eigen::Vector3d before = q;
    EXPECT_THROW(kin_.inverse(0, bad, q), std::invalid_argument);
    EXPECT_EQ(q, before);
    Eigen::Vector3d bad_seed = bad;
    EXPECT_THROW(kin_.inverse(0, ok_target, bad_seed), std::invalid_argument);
    EXPECT_FALSE(bad_seed.allFinite());  // left unchanged
    EXPECT_THROW(kin_.forward(0, bad), std::invalid_argument);
  }
  Eigen::Vector3d q = kin_.midRange(0);
  EXPECT_THROW(kin_.inverse(kLegCount, ok_target, q), std::out_of_range);
  EXPECT_THROW(kin_.forward(kLegCount, q), std::out_of_range);
}

TEST(LegKinematicsConstruction, BadDescriptionsAreRejected)
{
  EXPECT_THROW(LegKinematics("not xml"), std::invalid_argument);
  quadruped_ik::IkOptions wrong_tip;
  wrong_tip.foot_suffix = "_toe";
  EXPECT_THROW(LegKinematics(quadruped_ik_test::urdf(), wrong_tip), std::invalid_argument);
  quadruped_ik::IkOptions wrong_base;
  wrong_base.base_link = "world";
  EXPECT_THROW(LegKinematics(quadruped_ik_test::urdf(), wrong_base), std::invalid_argument);
  quadruped_ik::IkOptions bad_tol;
  bad_tol.tolerance = -1.0;
  EXPECT_THROW(LegKinematics(quadruped_ik_test::urdf(), bad_tol), std::invalid_argument);
  // A moved-from-and-back instance still works (the KDL solvers reference the chains).
  LegKinematics a(quadruped_ik_test::urdf());
  LegKinematics b(std::move(a));
  Eigen::Vector3d q = b.midRange(1);
  EXPECT_TRUE(b.inverse(1, b.forward(1, b.midRange(1)) + Eigen::Vector3d(0.01, 0, 0), q).reached);
}
}  // namespace
