#include <gtest/gtest.h>

#include <cmath>

#include "quadruped_gait/foot_trajectory.h"

using namespace quadruped_gait;  // NOLINT

namespace
{
SwingPlan plan(const Eigen::Vector2d& v, double w)
{
  SwingPlan p;
  p.p0 = {0.05, -0.09, -0.14};
  p.pd = touchdownPoint({0.09, -0.09, -0.14}, v, w, 0.15);
  p.v = v;
  p.w = w;
  p.duration = 0.2;
  p.ground_z = -0.14;
  p.step_height = 0.03;
  return p;
}

// Velocity of the foot relative to the ground, expressed in the body frame: dp/dt + v + w x p.
Eigen::Vector2d groundVelocity(const SwingPlan& pl, double s)
{
  const double h = 1e-6;
  const double s0 = std::max(0.0, s - h);
  const double s1 = std::min(1.0, s + h);
  const Eigen::Vector3d a = swingPosition(pl, s0);
  const Eigen::Vector3d b = swingPosition(pl, s1);
  const Eigen::Vector2d dp = (b - a).head<2>() / ((s1 - s0) * pl.duration);
  const Eigen::Vector3d p = swingPosition(pl, s);
  return dp + pl.v + Eigen::Vector2d(-pl.w * p.y(), pl.w * p.x());
}

double verticalVelocity(const SwingPlan& pl, double s)
{
  const double h = 1e-6;
  const double s0 = std::max(0.0, s - h);
  const double s1 = std::min(1.0, s + h);
  return (swingPosition(pl, s1).z() - swingPosition(pl, s0).z()) / ((s1 - s0) * pl.duration);
}
}  // namespace

TEST(Swing, StartsAtP0EndsAtTouchdownApexAtStepHeight)
{
  for (double w : {0.0, 0.5, -0.7})
  {
    const SwingPlan pl = plan({0.1, 0.03}, w);
    EXPECT_LT((swingPosition(pl, 0.0) - pl.p0).norm(), 1e-12) << "w " << w;
    EXPECT_LT((swingPosition(pl, 1.0) - pl.pd).norm(), 1e-12) << "w " << w;
    EXPECT_NEAR(swingPosition(pl, 0.5).z(), pl.ground_z + pl.step_height, 1e-12);
    double zmax = -1.0;
    for (int k = 0; k <= 1000; ++k)
    {
      zmax = std::max(zmax, swingPosition(pl, k / 1000.0).z());
    }
    EXPECT_NEAR(zmax, pl.ground_z + pl.step_height, 1e-9);
  }
}

TEST(Swing, ZeroGroundRelativeVelocityAtBothEnds)
{
  for (double w : {0.0, 0.5, -0.5})
  {
    const SwingPlan pl = plan({0.2, -0.05}, w);
    EXPECT_LT(groundVelocity(pl, 0.0).norm(), 1e-4) << "lift-off, w " << w;
    EXPECT_LT(groundVelocity(pl, 1.0).norm(), 1e-4) << "touchdown, w " << w;
    EXPECT_NEAR(verticalVelocity(pl, 0.0), 0.0, 1e-4);
    EXPECT_NEAR(verticalVelocity(pl, 1.0), 0.0, 1e-4);
    // ... and it does move in between (the test can fail).
    EXPECT_GT(groundVelocity(pl, 0.5).norm(), 0.1);
  }
}

TEST(Swing, MatchesPaperEquationsWithoutYaw)
{
  const Eigen::Vector2d v(0.15, 0.02);
  const SwingPlan pl = plan(v, 0.0);
  // eq. (6)(7): A = (p_d + V T_sw - p0)/2, p = p0 + A (1 - cos pi s) - V T_sw s.
  const Eigen::Vector2d a = (pl.pd.head<2>() + v * pl.duration - pl.p0.head<2>()) / 2.0;
  for (double s : {0.1, 0.3, 0.77})
  {
    const Eigen::Vector2d expected = pl.p0.head<2>() + a * (1.0 - std::cos(M_PI * s)) - v * pl.duration * s;
    EXPECT_LT((swingPosition(pl, s).head<2>() - expected).norm(), 1e-12);
    // eq. (8) when p0 is on the ground.
    SwingPlan flat = pl;
    flat.p0.z() = flat.ground_z;
    EXPECT_NEAR(swingPosition(flat, s).z(), 0.015 * (1.0 - std::cos(2.0 * M_PI * s)) - 0.14, 1e-12);
  }
}

TEST(Touchdown, PaperEquation3WithoutYaw)
{
  const Eigen::Vector3d pini(0.09, 0.09, -0.14);
  const Eigen::Vector2d v(0.2, -0.05);
  const double beta = 0.6;
  const double period = 0.5;
  const Eigen::Vector3d pd = touchdownPoint(pini, v, 0.0, beta * period / 2.0);
  EXPECT_NEAR(pd.x(), 0.09 + beta / 2.0 * period * 0.2, 1e-12);
  EXPECT_NEAR(pd.y(), 0.09 - beta / 2.0 * period * 0.05, 1e-12);
  EXPECT_DOUBLE_EQ(pd.z(), -0.14);
}

TEST(Stance, DisplacementPerStanceAndMidStanceAtNominal)
{
  // A foot landing at the touchdown point passes the nominal point at mid-stance and travels
  // v * beta * T backwards over the stance.
  const int n = 90;  // even, so that mid-stance falls on a step
  const double dt = 0.3 / n;
  for (double w : {0.0, 0.4, -0.4})
  {
    const Eigen::Vector3d nominal(0.09, -0.09, -0.14);
    const Eigen::Vector2d v(0.1, 0.02);
    const double tau = n * dt / 2.0;
    Eigen::Vector3d p = touchdownPoint(nominal, v, w, tau);
    const Eigen::Vector3d start = p;
    for (int k = 0; k < n / 2; ++k)
    {
      p = stanceStep(p, v, w, dt);
    }
    EXPECT_LT((p - nominal).norm(), 2e-4) << "mid-stance, w " << w;
    for (int k = n / 2; k < n; ++k)
    {
      p = stanceStep(p, v, w, dt);
    }
    if (w == 0.0)
    {
      EXPECT_LT(((start - p).head<2>() - v * n * dt).norm(), 1e-12);
    }
    // End of stance is symmetric to the touchdown about the nominal point.
    const Eigen::Vector3d end_expected = touchdownPoint(nominal, -v, -w, tau);
    EXPECT_LT((p - end_expected).norm(), 3e-4) << "w " << w;
  }
}

TEST(Stance, PositiveYawRateTurnsBodyCounterClockwise)
{
  // Integrate the body pose in the world while the foot is pushed by the stance update: the foot must
  // stay fixed on the ground and the body yaw must grow (REP-103: +z counter-clockwise from above).
  const double dt = 0.0033;
  const double w = 0.5;
  const Eigen::Vector2d v(0.1, 0.0);
  Eigen::Vector3d p(0.09, -0.09, -0.14);
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  double yaw = 0.0;
  const Eigen::Vector2d world0 = c + rotateZ(yaw, p.head<2>());
  for (int k = 0; k < 100; ++k)
  {
    p = stanceStep(p, v, w, dt);
    c += rotateZ(yaw, v * dt);  // body moves with v in its own frame ...
    yaw += w * dt;              // ... and turns counter-clockwise
  }
  const Eigen::Vector2d world1 = c + rotateZ(yaw, p.head<2>());
  EXPECT_LT((world1 - world0).norm(), 1e-12);
  // Seen from the body a foot ahead of the centre moves to the right (clockwise) when turning left.
  Eigen::Vector3d ahead(0.1, 0.0, -0.14);
  ahead = stanceStep(ahead, Eigen::Vector2d::Zero(), w, dt);
  EXPECT_LT(ahead.y(), 0.0);
}
