// Touchdown detection with synthetic joint torques: a linear "leg" p = A q (so J = A, not the identity) on
// ground whose height under each foot the test chooses; a foot at or below its ground carries kLoad, and the
// torques are what that load gives through the statics, tau = -J^T f.
#include <gtest/gtest.h>

#include <Eigen/LU>

#include <cmath>
#include <limits>

#include "quadruped_gait/gait_controller.h"
#include "test_helpers.h"

using namespace quadruped_gait;  // NOLINT
using test::kDt;

namespace
{
constexpr double kLoad = 12.0;  // [N] weight on a foot on the ground

Eigen::Matrix3d legMatrix()
{
  Eigen::Matrix3d a;
  a << 1.0, 0.2, 0.0, 0.0, 1.0, 0.1, 0.3, 0.0, 1.0;
  return a;
}

GaitParams touchdownParams(bool enable)
{
  GaitParams p = test::params();
  p.touchdown.enable = enable;
  p.touchdown.load_threshold = 4.0;
  p.touchdown.max_extra_reach = 0.03;
  p.touchdown.extend_speed = 0.2;
  p.touchdown.return_rate = 0.0;  // held as found (TouchdownReturn tests the return)
  return p;
}

// Closed loop with perfect servos: the measured joints are A^-1 of the last targets.
class TerrainLoop
{
public:
  explicit TerrainLoop(const GaitParams& p)
    : gait(p, [](std::size_t, const Eigen::Vector3d& q) {
        return Eigen::Vector3d(legMatrix() * q);
      })
  {
    for (std::size_t i = 0; i < kLegs; ++i)
    {
      feet[i] = Eigen::Vector3d(p.nominal_xy[i].x(), p.nominal_xy[i].y(), -(p.body_height - p.foot_radius));
      ground[i] = feet[i].z();
    }
  }
  FootTargets step(double vx)
  {
    t += kDt;
    gait.setCommand(t, vx, 0.0, 0.0);
    LegJoints q, tau;
    for (std::size_t i = 0; i < kLegs; ++i)
    {
      q[i] = legMatrix().inverse() * feet[i];
      const double f = feet[i].z() <= ground[i] + 1e-9 ? kLoad : 0.0;
      tau[i] = -legMatrix().transpose() * Eigen::Vector3d(0.0, 0.0, f);
    }
    const auto out = gait.update(t, &q, send_effort ? &tau : nullptr);
    EXPECT_TRUE(out.has_value());
    feet = out->position;
    return *out;
  }
  void run(double duration, double vx)
  {
    const double end = t + duration;
    while (t < end)
      step(vx);
  }
  GaitController gait;
  std::array<Eigen::Vector3d, kLegs> feet;
  std::array<double, kLegs> ground{};  // [m] ground height under each foot, base_link z
  bool send_effort = true;
  double t = 10.0;
};
}  // namespace

TEST(Touchdown, LoadIsTheVerticalGroundReactionThroughTheJacobian)
{
  TerrainLoop l(touchdownParams(true));
  l.run(1.5, 0.0);  // standing: every foot on its ground
  for (std::size_t i = 0; i < kLegs; ++i)
    EXPECT_NEAR(l.gait.footLoads()[i], kLoad, 1e-6);
  l.send_effort = false;
  l.step(0.0);
  for (std::size_t i = 0; i < kLegs; ++i)
    EXPECT_TRUE(std::isnan(l.gait.footLoads()[i]));
}

TEST(Touchdown, OffByDefaultAndWithoutTorquesTheTargetsAreThePlan)
{
  EXPECT_FALSE(GaitParams().touchdown.enable);
  TerrainLoop off(touchdownParams(false));
  TerrainLoop plain(touchdownParams(false));
  TerrainLoop no_effort(touchdownParams(true));
  plain.send_effort = false;
  no_effort.send_effort = false;
  for (TerrainLoop* l : {&off, &plain, &no_effort})
    l->ground[0] += 0.02;  // a step under fr: ignored
  for (int k = 0; k < 900; ++k)
  {
    const FootTargets a = off.step(0.1), b = plain.step(0.1), c = no_effort.step(0.1);
    for (std::size_t i = 0; i < kLegs; ++i)
    {
      ASSERT_EQ(a.position[i], b.position[i]);
      ASSERT_EQ(a.position[i], c.position[i]);
    }
  }
  EXPECT_EQ(off.gait.earlyTouchdowns(), 0u);
  EXPECT_EQ(no_effort.gait.lateTouchdowns(), 0u);
}

// Ground 2 cm higher under fr: its swing stops where the load appears and the foot then stays on that
// ground (moving back with the body) until it lifts off again.
TEST(Touchdown, EarlyContactHoldsTheHeightUntilLiftOff)
{
  TerrainLoop l(touchdownParams(true));
  l.run(1.5, 0.0);
  ASSERT_EQ(l.gait.mode(), Mode::kStanding);
  const double nominal_z = l.gait.nominalFoot(0).z();
  l.ground[0] = nominal_z + 0.02;
  l.run(1.0, 0.1);
  ASSERT_GT(l.gait.earlyTouchdowns(), 0u);
  int held_cycles = 0, early_cycles = 0;
  FootTargets prev = l.step(0.1);
  for (int k = 0; k < static_cast<int>(1.0 / kDt); ++k)
  {
    const FootTargets f = l.step(0.1);
    const double off = l.gait.touchdownOffset(0);
    if (f.in_stance[0] && prev.in_stance[0])
    {
      // On the ground: the height it found (within one cycle's descent), x moving back at v dt.
      EXPECT_NEAR(f.position[0].z(), nominal_z + off, 1e-12);
      EXPECT_NEAR(off, 0.02, 0.004);
      EXPECT_LE(f.position[0].z(), l.ground[0] + 1e-9);
      EXPECT_NEAR(f.position[0].x() - prev.position[0].x(), -0.1 * kDt, 1e-9);
      ++held_cycles;
      if (!l.gait.phaseGenerator().inStance(0))
        ++early_cycles;  // standing while the schedule still says swing
    }
    // Never pushed through the ground by more than one cycle's descent.
    EXPECT_GT(f.position[0].z(), l.ground[0] - 0.004);
    prev = f;
  }
  EXPECT_GT(held_cycles, static_cast<int>(0.5 / kDt));
  EXPECT_GT(early_cycles, 5);
  // The other legs, on their planned ground, stand at the nominal height (within one cycle of search: the
  // last swing target is a hair above the ground).
  EXPECT_LT(std::abs(l.gait.touchdownOffset(3)), 0.2 * kDt + 1e-9);
}

// A load in the first half of the swing (e.g. the foot brushing an edge on the way up) is not a touchdown.
TEST(Touchdown, LoadInTheFirstHalfOfTheSwingIsIgnored)
{
  TerrainLoop l(touchdownParams(true));
  TerrainLoop ref(touchdownParams(false));
  for (TerrainLoop* x : {&l, &ref})
    x->run(1.5, 0.0);
  l.ground[0] = 1.0;  // fr always loaded
  bool compared = false;
  for (int k = 0; k < 600; ++k)
  {
    const FootTargets f = l.step(0.1), g = ref.step(0.1);
    if (!l.gait.swingPlan(0) || l.gait.earlyTouchdowns() > 0)
      continue;  // the first swing only: after a contact the two runs differ
    const double s = l.gait.phaseGenerator().swingPhase(0);
    if (s < 0.49 && l.gait.touchdownOffset(0) == 0.0)
    {
      EXPECT_EQ(f.position[0], g.position[0]) << s;
      compared = true;
    }
  }
  EXPECT_TRUE(compared);
  EXPECT_GT(l.gait.earlyTouchdowns(), 0u);
}

// Ground lower than planned: the foot keeps descending after its planned touchdown until loaded, at most
// max_extra_reach below the plan.
TEST(Touchdown, MissingGroundIsSearchedUpToMaxExtraReach)
{
  for (const double drop : {0.015, 0.05})
  {
    TerrainLoop l(touchdownParams(true));
    l.run(1.5, 0.0);
    const double nominal_z = l.gait.nominalFoot(0).z();
    l.ground[0] = nominal_z - drop;
    l.run(1.0, 0.1);
    EXPECT_GT(l.gait.lateTouchdowns(), 0u);
    double lowest = 0.0;
    for (int k = 0; k < static_cast<int>(1.0 / kDt); ++k)
    {
      const FootTargets f = l.step(0.1);
      lowest = std::min(lowest, f.position[0].z());
      EXPECT_GE(f.position[0].z(), nominal_z - 0.03 - 1e-12);
    }
    const double expected = drop > 0.03 ? nominal_z - 0.03 : l.ground[0];
    EXPECT_NEAR(lowest, expected, 0.2 * kDt + 1e-9) << drop;
    EXPECT_LT(std::abs(l.gait.touchdownOffset(3)), 0.2 * kDt + 1e-9);  // planned ground: one cycle at most
  }
}

// With return_rate the held height of a foot on higher ground moves back to the plan while it stands (the body
// rises over the step), at return_rate per second and never past the plan.
TEST(Touchdown, HeldHeightReturnsToThePlanAtReturnRate)
{
  GaitParams p = touchdownParams(true);
  p.touchdown.return_rate = 0.05;
  TerrainLoop l(p);
  l.run(1.5, 0.0);
  const double nominal_z = l.gait.nominalFoot(0).z();
  l.ground[0] = nominal_z + 0.02;
  double prev_off = 0.0;
  int returning = 0;
  for (int k = 0; k < static_cast<int>(2.0 / kDt); ++k)
  {
    l.step(0.1);
    const double off = l.gait.touchdownOffset(0);
    if (off > 0.0 && prev_off > 0.0 && off < prev_off)
    {
      EXPECT_NEAR(prev_off - off, 0.05 * kDt, 1e-9);
      ++returning;
    }
    EXPECT_GE(off, 0.0);
    prev_off = off;
  }
  EXPECT_GT(returning, 50);
}

TEST(Touchdown, RejectsBadParameters)
{
  for (int k = 0; k < 4; ++k)
  {
    GaitParams p = touchdownParams(true);
    if (k == 0)
      p.touchdown.load_threshold = 0.0;
    if (k == 1)
      p.touchdown.max_extra_reach = -0.01;
    if (k == 2)
      p.touchdown.extend_speed = std::numeric_limits<double>::quiet_NaN();
    if (k == 3)
      p.touchdown.return_rate = -0.01;
    EXPECT_THROW(GaitController(p, test::identityFk()), std::invalid_argument) << k;
  }
}
