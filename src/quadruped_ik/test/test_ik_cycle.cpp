// IkCycle: the node's per-cycle logic without ROS (leg mapping, bad input, warm start, reseeding).
#include "quadruped_ik/ik_cycle.h"
#include "test_util.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <string>
#include <vector>

using quadruped_ik::IkCycle;
using quadruped_ik::IkCycleResult;
using quadruped_ik::kLegCount;
using quadruped_ik::kLegNames;
using quadruped_ik::LegKinematics;

namespace
{
class IkCycleTest : public ::testing::Test
{
protected:
  IkCycleTest() : cycle_(LegKinematics(quadruped_ik_test::urdf()))
  {
    const auto stance = quadruped_ik_test::nominalStance();
    for (std::size_t leg = 0; leg < kLegCount; ++leg)
    {
      Eigen::Vector3d q;
      for (int j = 0; j < 3; ++j)
        q(j) = stance.at(cycle_.kinematics().jointNames(leg)[static_cast<std::size_t>(j)]);
      nominal_q_[leg] = q;
      nominal_[leg] = cycle_.kinematics().forward(leg, q);
    }
  }
  // Nominal targets in the order bl, fr, br, fl (the message order must not matter).
  void shuffled(std::vector<std::string>& names, std::vector<Eigen::Vector3d>& targets) const
  {
    names = {"bl", "fr", "br", "fl"};
    targets.clear();
    for (const auto& n : names)
      targets.push_back(nominal_[LegKinematics::legIndex(n)]);
  }
  void measuredNominal(std::vector<std::string>& names, std::vector<double>& pos) const
  {
    names.clear();
    pos.clear();
    for (std::size_t leg = 0; leg < kLegCount; ++leg)
      for (int j = 0; j < 3; ++j)
      {
        names.push_back(cycle_.kinematics().jointNames(leg)[static_cast<std::size_t>(j)]);
        pos.push_back(nominal_q_[leg](j));
      }
  }
  IkCycle cycle_;
  std::array<Eigen::Vector3d, kLegCount> nominal_, nominal_q_;
};

TEST_F(IkCycleTest, JointNamesInCommandOrder)
{
  const std::vector<std::string> expected = {"fr_hip_roll",  "fr_hip_pitch", "fr_knee",      "fl_hip_roll",
                                             "fl_hip_pitch", "fl_knee",      "br_hip_roll",  "br_hip_pitch",
                                             "br_knee",      "bl_hip_roll",  "bl_hip_pitch", "bl_knee"};
  EXPECT_EQ(cycle_.jointNames(), expected);
}

TEST_F(IkCycleTest, ShuffledTargetsAreMappedByName)
{
  std::vector<std::string> names;
  std::vector<Eigen::Vector3d> targets;
  shuffled(names, targets);
  const IkCycleResult r = cycle_.solve(names, targets, 1.0);
  ASSERT_TRUE(r.ok) << r.error;
  for (std::size_t leg = 0; leg < kLegCount; ++leg)
  {
    EXPECT_LT((cycle_.kinematics().forward(leg, r.q[leg]) - nominal_[leg]).norm(), 1e-6) << kLegNames[leg];
    EXPECT_LT((r.q[leg] - nominal_q_[leg]).norm(), 1e-5);
  }
  EXPECT_EQ(cycle_.counters().published, 1u);
  EXPECT_EQ(cycle_.counters().failed, 0u);
}

TEST_F(IkCycleTest, BadInputFailsTheCycleAndKeepsTheWarmStart)
{
  std::vector<std::string> names;
  std::vector<Eigen::Vector3d> targets;
  shuffled(names, targets);
  ASSERT_TRUE(cycle_.solve(names, targets, 1.0).ok);

  auto expectBad = [&](std::vector<std::string> n, std::vector<Eigen::Vector3d> t, const std::string& what) {
    const auto before = cycle_.counters().bad_input;
    const IkCycleResult r = cycle_.solve(n, t, 1.001);
    EXPECT_FALSE(r.ok) << what;
    EXPECT_FALSE(r.error.empty()) << what;
    EXPECT_EQ(cycle_.counters().bad_input, before + 1) << what;
  };
  auto n = names;
  auto t = targets;
  n[1] = "bl";
  expectBad(n, t, "duplicate leg");
  n = names;
  n[0] = "xx";
  expectBad(n, t, "unknown leg");
  expectBad({"fr", "fl", "br"}, {t[0], t[1], t[2]}, "three legs");
  expectBad(names, {t[0], t[1], t[2]}, "fewer positions than names");
  t[2].y() = std::numeric_limits<double>::quiet_NaN();
  expectBad(names, t, "NaN target");
  t = targets;
  t[3].z() = -std::numeric_limits<double>::infinity();
  expectBad(names, t, "inf target");
  EXPECT_FALSE(cycle_.solve(names, targets, std::numeric_limits<double>::quiet_NaN()).ok);
  const IkCycleResult odom = cycle_.solve(names, targets, 1.001, "odom");
  EXPECT_FALSE(odom.ok);
  EXPECT_NE(odom.error.find("odom"), std::string::npos);
  EXPECT_TRUE(cycle_.solve(names, targets, 1.0015, "base_link").ok);
  EXPECT_EQ(cycle_.counters().failed, 8u);
  EXPECT_EQ(cycle_.counters().bad_input, 8u);
  EXPECT_EQ(cycle_.counters().published, 2u);

  // The next good cycle is still a warm start from the published solution.
  const IkCycleResult r = cycle_.solve(names, targets, 1.002);
  EXPECT_TRUE(r.ok);
  for (const auto& leg : r.legs)
    EXPECT_LE(leg.iterations, 1);
}

TEST_F(IkCycleTest, OneUnreachableLegIsAnsweredWithItsNearestReachableSolution)
{
  std::vector<std::string> names;
  std::vector<Eigen::Vector3d> targets;
  shuffled(names, targets);
  const Eigen::Vector3d far_below(0.0, 0.0, -1.0);
  targets[2] = far_below;  // br, far below its reach
  const IkCycleResult r = cycle_.solve(names, targets, 1.0);
  EXPECT_TRUE(r.ok) << r.error;  // published: the lockstep joint source is answered every cycle
  EXPECT_FALSE(r.reached);
  EXPECT_NE(r.error.find("br"), std::string::npos) << r.error;
  EXPECT_EQ(cycle_.counters().unreachable, 1u);
  EXPECT_EQ(cycle_.counters().unreachable_legs, 1u);
  EXPECT_EQ(cycle_.counters().published, 1u);
  EXPECT_EQ(cycle_.counters().failed, 0u);
  const std::size_t br = LegKinematics::legIndex("br");
  const LegKinematics& kin = cycle_.kinematics();
  for (std::size_t leg = 0; leg < kLegCount; ++leg)
  {
    ASSERT_TRUE(r.q[leg].allFinite());
    EXPECT_TRUE(((r.q[leg] - kin.lowerLimits(leg)).array() >= 0.0).all()) << kLegNames[leg];
    EXPECT_TRUE(((kin.upperLimits(leg) - r.q[leg]).array() >= 0.0).all()) << kLegNames[leg];
    EXPECT_EQ(r.legs[leg].reached, leg != br) << kLegNames[leg];
  }
  // The other legs are exact; br is as close as the leg gets: no joint configuration sampled over the
  // limit box is closer to the target.
  for (std::size_t leg = 0; leg < kLegCount; ++leg)
  {
    if (leg != br)
    {
      EXPECT_LT((kin.forward(leg, r.q[leg]) - nominal_[leg]).norm(), 1e-6);
    }
  }
  const double achieved = (kin.forward(br, r.q[br]) - far_below).norm();
  EXPECT_NEAR(achieved, r.legs[br].error, 1e-9);
  double best_sampled = std::numeric_limits<double>::infinity();
  const Eigen::Vector3d lo = kin.lowerLimits(br), hi = kin.upperLimits(br);
  for (int a = 0; a <= 10; ++a)
    for (int b = 0; b <= 10; ++b)
      for (int c = 0; c <= 10; ++c)
      {
        const Eigen::Vector3d q = lo + (hi - lo).cwiseProduct(Eigen::Vector3d(a, b, c) / 10.0);
        best_sampled = std::min(best_sampled, (kin.forward(br, q) - far_below).norm());
      }
  EXPECT_LE(achieved, best_sampled + 1e-9);
  EXPECT_GT(achieved, 0.5);  // the leg is about 0.2 m long: the target really is out of reach

  // The next cycle with reachable targets is answered exactly again.
  shuffled(names, targets);
  const IkCycleResult next = cycle_.solve(names, targets, 1.0033);
  EXPECT_TRUE(next.ok);
  EXPECT_TRUE(next.reached);
  EXPECT_TRUE(next.error.empty());
  EXPECT_EQ(cycle_.counters().unreachable, 1u);
  EXPECT_EQ(cycle_.counters().published, 2u);
}

TEST_F(IkCycleTest, SeedsFromMeasuredAnglesWhenNoRecentSolution)
{
  std::vector<std::string> jn;
  std::vector<double> jp;
  measuredNominal(jn, jp);
  // Incomplete or non-finite measurements are ignored.
  EXPECT_FALSE(cycle_.setMeasured({jn.begin(), jn.end() - 1}, {jp.begin(), jp.end() - 1}));
  auto bad = jp;
  bad[4] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(cycle_.setMeasured(jn, bad));
  EXPECT_FALSE(cycle_.setMeasured(jn, {1.0}));
  EXPECT_EQ(cycle_.counters().bad_joint_states, 3u);
  // Extra joints are fine.
  jn.push_back("head_pan");
  jp.push_back(0.3);
  ASSERT_TRUE(cycle_.setMeasured(jn, jp));

  std::vector<std::string> names;
  std::vector<Eigen::Vector3d> targets;
  shuffled(names, targets);
  IkCycleResult r = cycle_.solve(names, targets, 10.0);
  ASSERT_TRUE(r.ok);
  EXPECT_TRUE(cycle_.lastSeededFromMeasurement());
  for (const auto& leg : r.legs)
    EXPECT_LE(leg.iterations, 1);  // the measured pose already is the answer
  r = cycle_.solve(names, targets, 10.0033);
  EXPECT_FALSE(cycle_.lastSeededFromMeasurement());  // warm start from the previous cycle
  r = cycle_.solve(names, targets, 11.0);            // gap > reseed_after (0.5 s)
  EXPECT_TRUE(cycle_.lastSeededFromMeasurement());
  r = cycle_.solve(names, targets, 11.0033);
  EXPECT_FALSE(cycle_.lastSeededFromMeasurement());
  r = cycle_.solve(names, targets, 2.0);  // time went backwards (simulator reset)
  EXPECT_TRUE(cycle_.lastSeededFromMeasurement());
  EXPECT_EQ(cycle_.counters().reseeds, 3u);
}
}  // namespace
