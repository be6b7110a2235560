#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "quadruped_gait/gait_controller.h"
#include "test_helpers.h"

using namespace quadruped_gait;  // NOLINT
using test::kDt;

namespace
{
// Runs the controller in closed loop with perfect servos (measured joints = last targets).
class Loop
{
public:
  explicit Loop(const GaitParams& p = test::params()) : gait(p, test::identityFk())
  {
    for (std::size_t i = 0; i < kLegs; ++i)
    {
      joints[i] = Eigen::Vector3d(0.0, 0.0, -0.05);  // a crouched start pose
    }
  }
  FootTargets step()
  {
    t += kDt;
    if (imu_yaw)
    {
      gait.setImuOrientation(t, std::cos(*imu_yaw / 2), 0.0, 0.0, std::sin(*imu_yaw / 2));
    }
    const auto out = gait.update(t, &joints);
    EXPECT_TRUE(out.has_value());
    for (std::size_t i = 0; i < kLegs; ++i)
    {
      joints[i] = out->position[i];
    }
    return *out;
  }
  void run(double duration, double vx = 0.0, double vy = 0.0, double wz = 0.0, bool send = true)
  {
    const double end = t + duration;
    while (t < end)
    {
      if (send)
      {
        gait.setCommand(t, vx, vy, wz);
      }
      step();
    }
  }
  void standUp()
  {
    run(gait.params().stand_up_duration + 0.1, 0.0, 0.0, 0.0, false);
    ASSERT_EQ(gait.mode(), Mode::kStanding);
  }
  GaitController gait;
  LegJoints joints;
  double t = 100.0;
  std::optional<double> imu_yaw;  // fed every cycle when set
};

bool allAtNominal(const GaitController& g, const FootTargets& f)
{
  for (std::size_t i = 0; i < kLegs; ++i)
  {
    if (!f.in_stance[i] || (f.position[i] - g.nominalFoot(i)).norm() > 1e-9)
    {
      return false;
    }
  }
  return true;
}
}  // namespace

TEST(GaitController, WaitsForJointsThenStandsUpFromMeasuredPose)
{
  Loop l;
  EXPECT_FALSE(l.gait.update(1.0, nullptr).has_value());
  const FootTargets first = l.step();
  for (std::size_t i = 0; i < kLegs; ++i)
  {
    EXPECT_LT((first.position[i] - Eigen::Vector3d(0.0, 0.0, -0.05)).norm(), 1e-3);  // starts where it is
  }
  EXPECT_EQ(l.gait.mode(), Mode::kStandingUp);
  l.run(0.5, 0, 0, 0, false);
  EXPECT_EQ(l.gait.mode(), Mode::kStandingUp);
  l.run(0.6, 0, 0, 0, false);
  EXPECT_EQ(l.gait.mode(), Mode::kStanding);
  const FootTargets f = l.step();
  EXPECT_TRUE(allAtNominal(l.gait, f));
  EXPECT_NEAR(f.position[1].z(), -0.14, 1e-12);  // -(h - r)
  EXPECT_NEAR(f.position[1].x(), 0.09, 1e-12);
  EXPECT_NEAR(f.position[1].y(), 0.09, 1e-12);
}

TEST(GaitController, ZeroCommandStandsWithAllFeetDown)
{
  Loop l;
  l.standUp();
  l.run(2.0, 0.0, 0.0, 0.0);
  EXPECT_EQ(l.gait.mode(), Mode::kStanding);
  EXPECT_TRUE(allAtNominal(l.gait, l.step()));
  EXPECT_NEAR(l.gait.odometry().position().norm(), 0.0, 1e-12);
}

TEST(GaitController, WalksForwardWithStanceFeetMovingBack)
{
  Loop l;
  l.standUp();
  l.run(2.0, 0.1);
  ASSERT_EQ(l.gait.mode(), Mode::kWalking);
  EXPECT_NEAR(l.gait.command().v.x(), 0.1, 1e-12);
  // Over one cycle every stance foot moves backwards at vx, and each leg swings once.
  std::array<int, kLegs> swings{};
  FootTargets prev = l.step();
  double max_jump = 0.0;
  for (int k = 0; k < static_cast<int>(0.5 / kDt); ++k)
  {
    l.gait.setCommand(l.t, 0.1, 0.0, 0.0);
    const FootTargets f = l.step();
    for (std::size_t i = 0; i < kLegs; ++i)
    {
      if (f.in_stance[i] && prev.in_stance[i])
      {
        EXPECT_NEAR(f.position[i].x() - prev.position[i].x(), -0.1 * kDt, 1e-9);
        EXPECT_NEAR(f.position[i].y(), prev.position[i].y(), 1e-12);
        EXPECT_NEAR(f.position[i].z(), -0.14, 1e-12);
      }
      if (prev.in_stance[i] && !f.in_stance[i])
      {
        ++swings[i];
      }
      max_jump = std::max(max_jump, (f.position[i] - prev.position[i]).norm());
    }
    prev = f;
  }
  for (int s : swings)
  {
    EXPECT_EQ(s, 1);
  }
  EXPECT_LT(max_jump, 0.004);  // continuous targets (peak swing speed ~ 1 m/s)
  // Diagonal pairs move together (trot).
  EXPECT_EQ(prev.in_stance[0], prev.in_stance[3]);
  EXPECT_EQ(prev.in_stance[1], prev.in_stance[2]);
  // Stance feet straddle the nominal point: touchdown ahead, lift-off behind by v beta T / 2.
  EXPECT_GT(l.gait.odometry().position().x(), 0.2);
}

TEST(GaitController, TouchdownPointFollowsCommand)
{
  Loop l;
  l.standUp();
  l.run(2.0, 0.2);
  // Record the position at each touchdown of leg fr.
  bool was_stance = true;
  int touchdowns = 0;
  for (int k = 0; k < 400; ++k)
  {
    l.gait.setCommand(l.t, 0.2, 0.0, 0.0);
    const FootTargets f = l.step();
    if (!was_stance && f.in_stance[0])
    {
      ++touchdowns;
      // Landed half a stance ahead of nominal (less the few ms of stance already run this cycle).
      EXPECT_NEAR(f.position[0].x(), 0.09 + 0.2 * 0.15, 0.2 * kDt + 1e-9);
    }
    was_stance = f.in_stance[0];
  }
  EXPECT_GE(touchdowns, 2);
}

TEST(GaitController, TimeoutStopsAndReturnsFeetToNominal)
{
  Loop l;
  l.standUp();
  l.run(1.0, 0.1, 0.05, 0.3);
  ASSERT_EQ(l.gait.mode(), Mode::kWalking);
  l.run(0.45, 0, 0, 0, false);  // no command, still within the 0.5 s timeout
  EXPECT_EQ(l.gait.mode(), Mode::kWalking);
  l.run(0.1, 0, 0, 0, false);
  EXPECT_EQ(l.gait.mode(), Mode::kStopping);
  l.run(1.5, 0, 0, 0, false);
  EXPECT_EQ(l.gait.mode(), Mode::kStanding);
  EXPECT_TRUE(allAtNominal(l.gait, l.step()));
}

TEST(GaitController, NonFiniteCommandHoldsLastValidThenTimesOut)
{
  Loop l;
  l.standUp();
  l.run(1.0, 0.1);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int k = 0; k < 50; ++k)
  {
    EXPECT_FALSE(l.gait.setCommand(l.t, nan, 0.0, 0.0));
    EXPECT_FALSE(l.gait.setCommand(l.t, 0.0, 0.0, std::numeric_limits<double>::infinity()));
    l.step();
  }
  EXPECT_NEAR(l.gait.command().v.x(), 0.1, 1e-12);  // held
  EXPECT_EQ(l.gait.rejectedCommands(), 100u);
  for (int k = 0; k < 600; ++k)
  {
    l.gait.setCommand(l.t, nan, nan, nan);
    l.step();
  }
  EXPECT_EQ(l.gait.mode(), Mode::kStanding);  // NaN stream is like no command
}

TEST(GaitController, DisableStopsWalking)
{
  Loop l;
  l.standUp();
  l.run(1.0, 0.1);
  l.gait.setWalkingEnabled(false);
  l.run(1.5, 0.1);
  EXPECT_EQ(l.gait.mode(), Mode::kStanding);
  l.gait.setWalkingEnabled(true);
  l.run(0.5, 0.1);
  EXPECT_EQ(l.gait.mode(), Mode::kWalking);
}

TEST(GaitController, SitDownAndStandUpServices)
{
  Loop l;
  std::string why;
  EXPECT_FALSE(l.gait.requestSitDown(why));  // no joints yet
  l.standUp();
  l.run(0.5, 0.1);
  ASSERT_EQ(l.gait.mode(), Mode::kWalking);
  EXPECT_TRUE(l.gait.requestSitDown(why));
  l.run(1.0, 0.1);  // stops first although commanded
  l.run(1.5, 0.1);
  EXPECT_EQ(l.gait.mode(), Mode::kSat);
  FootTargets f = l.step();
  for (std::size_t i = 0; i < kLegs; ++i)
  {
    EXPECT_NEAR(f.position[i].z(), -(0.07 - 0.01), 1e-12);
  }
  l.run(1.0, 0.1);
  EXPECT_EQ(l.gait.mode(), Mode::kSat);  // a command does not wake it up
  EXPECT_TRUE(l.gait.requestStandUp(why));
  l.step();
  EXPECT_EQ(l.gait.mode(), Mode::kStandingUp);
  l.run(1.1, 0.0);
  EXPECT_EQ(l.gait.mode(), Mode::kStanding);
  EXPECT_TRUE(allAtNominal(l.gait, l.step()));
}

TEST(GaitController, PeriodAndStepHeightChangeAtCycleBoundary)
{
  Loop l;
  l.standUp();
  l.run(0.6, 0.1);  // walking, phase about 0.2
  ASSERT_EQ(l.gait.mode(), Mode::kWalking);
  const double before = l.gait.phaseGenerator().phase();
  l.gait.setPeriod(0.8);
  l.gait.setStepHeight(0.05);
  l.step();
  EXPECT_DOUBLE_EQ(l.gait.phaseGenerator().period(), 0.5);
  EXPECT_DOUBLE_EQ(l.gait.stepHeight(), 0.03);
  EXPECT_GT(l.gait.phaseGenerator().phase(), before);
  l.run(0.5 * (1.0 - before) + 0.01, 0.1);
  EXPECT_DOUBLE_EQ(l.gait.phaseGenerator().period(), 0.8);
  EXPECT_DOUBLE_EQ(l.gait.stepHeight(), 0.05);
  // A new gait pattern too; the walk keeps three feet down.
  l.gait.setPattern(test::walk());
  l.run(0.85, 0.1);
  EXPECT_EQ(l.gait.phaseGenerator().pattern().name, "walk");
  for (int k = 0; k < 200; ++k)
  {
    const FootTargets f = l.step();
    EXPECT_GE(f.in_stance[0] + f.in_stance[1] + f.in_stance[2] + f.in_stance[3], 3);
  }
}

TEST(GaitController, HeadingCorrectionTurnsBackToReference)
{
  Loop l;
  l.standUp();
  l.imu_yaw = 0.3;
  l.run(1.0, 0.1);
  ASSERT_TRUE(l.gait.heading().active());
  EXPECT_NEAR(l.gait.yawRateDemand(), 0.0, 1e-12);
  EXPECT_NEAR(l.gait.heading().thetaRef(), 0.3, 1e-12);  // reference starts at the heading of the start
  // The body was pushed 0.2 rad clockwise: omega_d = K_theta * 0.2 counter-clockwise.
  l.imu_yaw = 0.1;
  l.gait.setCommand(l.t, 0.1, 0.0, 0.0);
  l.step();
  EXPECT_NEAR(l.gait.yawRateDemand(), 2.0 * 0.2, 1e-9);
  // IMU goes silent: open loop after the timeout.
  l.imu_yaw.reset();
  l.run(0.25, 0.1);
  EXPECT_FALSE(l.gait.heading().active());
  EXPECT_NEAR(l.gait.yawRateDemand(), 0.0, 1e-12);
  EXPECT_FALSE(l.gait.setImuOrientation(l.t, 0.0, 0.0, 0.0, 0.0));  // not a rotation
}

TEST(GaitController, TurningCommandGivesCounterClockwiseOdometry)
{
  Loop l;
  l.standUp();
  l.run(3.0, 0.0, 0.0, 0.5);
  EXPECT_EQ(l.gait.mode(), Mode::kWalking);
  EXPECT_GT(l.gait.odometry().yaw(), 1.0);
  EXPECT_NEAR(l.gait.yawRateDemand(), 0.5, 1e-12);
}

TEST(GaitController, RejectsBadParameters)
{
  GaitParams p = test::params();
  p.body_height = 0.005;
  EXPECT_THROW(GaitController(p, test::identityFk()), std::invalid_argument);
  p = test::params();
  p.limits.max_forward = std::nan("");
  EXPECT_THROW(GaitController(p, test::identityFk()), std::invalid_argument);
  p = test::params();
  p.pattern.duty_factor = 0.0;
  EXPECT_THROW(GaitController(p, test::identityFk()), std::invalid_argument);
  GaitController g(test::params(), test::identityFk());
  EXPECT_THROW(g.setPeriod(-1.0), std::invalid_argument);
  EXPECT_THROW(g.update(std::nan(""), nullptr), std::invalid_argument);
}

TEST(GaitController, NanJointReadingFallsBackToLastTarget)
{
  GaitController g(test::params(), [](std::size_t, const Eigen::Vector3d& q) {
    if (!q.allFinite())
    {
      throw std::invalid_argument("NaN joint");
    }
    return q;
  });
  LegJoints bad;
  for (auto& q : bad)
  {
    q = Eigen::Vector3d::Constant(std::nan(""));
  }
  const auto out = g.update(0.0, &bad);
  ASSERT_TRUE(out.has_value());
  for (std::size_t i = 0; i < kLegs; ++i)
  {
    EXPECT_TRUE(out->position[i].allFinite());
  }
}

TEST(GaitController, ServoLagCompensationLeadsTheFootByTauTimesVelocity)
{
  GaitParams p = test::params();
  Loop plain(p);
  p.servo_lag_compensation = 0.03;
  Loop comp(p);
  plain.standUp();
  comp.standUp();
  plain.run(1.0, 0.1);
  comp.run(1.0, 0.1);
  plain.gait.setCommand(plain.t, 0.1, 0.0, 0.0);
  comp.gait.setCommand(comp.t, 0.1, 0.0, 0.0);
  const FootTargets a = plain.step();
  const FootTargets b = comp.step();
  for (std::size_t i = 0; i < kLegs; ++i)
  {
    ASSERT_EQ(a.in_stance[i], b.in_stance[i]);
    if (a.in_stance[i])
    {
      // Stance foot moves at -v: the target leads by -v tau.
      // (1e-5: the two runs' swings started from slightly different measured feet.)
      EXPECT_NEAR(b.position[i].x() - a.position[i].x(), -0.1 * 0.03, 1e-5);
      EXPECT_NEAR(b.position[i].z(), a.position[i].z(), 1e-5);
    }
  }
  // Standing: no compensation (nothing moves).
  comp.run(2.0, 0.0, 0.0, 0.0, false);
  EXPECT_TRUE(allAtNominal(comp.gait, comp.step()));
}

TEST(GaitController, LiftOffFromMeasuredOrFromLastTarget)
{
  // FK that reports every foot 5 mm ahead of where it was commanded (a lagging servo).
  const ForwardKinematics lagging = [](std::size_t, const Eigen::Vector3d& q) {
    return Eigen::Vector3d(q.x() + 0.005, q.y(), q.z());
  };
  for (const bool measured : {true, false})
  {
    GaitParams p = test::params();
    p.liftoff_from_measured = measured;
    GaitController g(p, lagging);
    LegJoints joints;
    double t = 0.0;
    std::optional<FootTargets> prev;
    double liftoff_jump = 0.0;
    for (int k = 0; k < 1200; ++k)
    {
      t += kDt;
      g.setCommand(t, 0.1, 0.0, 0.0);
      if (prev)
      {
        joints = prev->position;
      }
      else
      {
        for (auto& q : joints)
        {
          q = Eigen::Vector3d(0.0, 0.0, -0.1);
        }
      }
      const auto out = g.update(t, &joints);
      if (prev && g.mode() == Mode::kWalking && prev->in_stance[0] && !out->in_stance[0])
      {
        liftoff_jump = std::max(liftoff_jump, std::abs(out->position[0].x() - prev->position[0].x()));
      }
      prev = out;
    }
    if (measured)
    {
      EXPECT_GT(liftoff_jump, 0.004);  // p0 = FK(measured): the target jumps to the measured foot
    }
    else
    {
      EXPECT_LT(liftoff_jump, 0.001);  // continuous command
    }
  }
}
