#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "quadruped_gait/command_filter.h"
#include "quadruped_gait/heading.h"
#include "test_helpers.h"

using namespace quadruped_gait;  // NOLINT

namespace
{
CommandFilter filter()
{
  return CommandFilter(test::params().limits, 0.5);
}
}  // namespace

TEST(CommandFilter, ClampsToVelocityLimits)
{
  CommandFilter f = filter();
  ASSERT_TRUE(f.setCommand(0.0, 5.0, -5.0, 9.0));
  const PlanarTwist t = f.target(0.1);
  EXPECT_DOUBLE_EQ(t.v.x(), 0.3);
  EXPECT_DOUBLE_EQ(t.v.y(), -0.1);
  EXPECT_DOUBLE_EQ(t.w, 1.0);
  f.setCommand(0.2, -5.0, 0.0, -9.0);
  EXPECT_DOUBLE_EQ(f.target(0.2).v.x(), -0.2);
  EXPECT_DOUBLE_EQ(f.target(0.2).w, -1.0);
}

TEST(CommandFilter, LimitsAcceleration)
{
  CommandFilter f = filter();
  f.update(0.0, true);
  f.setCommand(0.0, 0.3, 0.0, 1.0);
  f.update(0.1, true);
  EXPECT_NEAR(f.output().v.x(), 0.05, 1e-12);  // 0.5 m/s^2 * 0.1 s
  EXPECT_NEAR(f.output().w, 0.2, 1e-12);       // 2 rad/s^2 * 0.1 s
  f.setCommand(0.1, 0.3, 0.0, 1.0);
  f.update(0.4, true);
  EXPECT_NEAR(f.output().v.x(), 0.2, 1e-12);
  f.setCommand(0.4, 0.3, 0.0, 1.0);
  f.update(0.8, true);
  EXPECT_NEAR(f.output().v.x(), 0.3, 1e-12);
  EXPECT_NEAR(f.output().w, 1.0, 1e-12);
  // Not allowed to move: ramps down, not a step.
  f.setCommand(0.8, 0.3, 0.0, 1.0);
  f.update(0.9, false);
  EXPECT_NEAR(f.output().v.x(), 0.25, 1e-12);
}

TEST(CommandFilter, TimeoutStops)
{
  CommandFilter f = filter();
  EXPECT_TRUE(f.timedOut(0.0));  // nothing received yet
  f.setCommand(1.0, 0.1, 0.0, 0.0);
  EXPECT_FALSE(f.timedOut(1.4));
  EXPECT_DOUBLE_EQ(f.target(1.4).v.x(), 0.1);
  EXPECT_TRUE(f.timedOut(1.51));
  EXPECT_TRUE(f.target(1.51).isZero());
  EXPECT_TRUE(f.timedOut(0.2));  // time jumped back (simulator reset): stale
  // An update stamped a little before the command's arrival (queued /joint_states) keeps the command.
  f.setCommand(2.0, 0.1, 0.0, 0.0);
  EXPECT_FALSE(f.timedOut(1.99));
  EXPECT_DOUBLE_EQ(f.target(1.99).v.x(), 0.1);
}

TEST(CommandFilter, RejectsNonFiniteAndHoldsLastValid)
{
  CommandFilter f = filter();
  f.setCommand(0.0, 0.1, 0.0, 0.2);
  EXPECT_FALSE(f.setCommand(0.1, std::nan(""), 0.0, 0.0));
  EXPECT_FALSE(f.setCommand(0.2, 0.1, std::numeric_limits<double>::infinity(), 0.0));
  EXPECT_FALSE(f.setCommand(0.3, 0.1, 0.0, -std::numeric_limits<double>::infinity()));
  EXPECT_EQ(f.rejected(), 3u);
  EXPECT_DOUBLE_EQ(f.target(0.3).v.x(), 0.1);
  EXPECT_DOUBLE_EQ(f.target(0.3).w, 0.2);
  // The rejected messages do not refresh the timeout.
  EXPECT_TRUE(f.timedOut(0.55));
}

// yawFromQuaternion (eq. 10) and wrapAngle are tested with quadruped_common (test/test_angles.cpp).

TEST(Heading, FeedForwardAndCorrection)
{
  HeadingController h(2.0, 0.2, true);
  h.setYaw(0.0, 0.1);
  h.reset();
  // On target: omega_d is the command itself (feed-forward).
  EXPECT_NEAR(h.update(0.0, 0.0, 0.5), 0.5, 1e-12);
  EXPECT_TRUE(h.active());
  // Robot lags the reference by 0.1 rad: omega_d = omega_cmd + K * 0.1.
  h.setYaw(0.01, 0.1);
  EXPECT_NEAR(h.update(0.01, 0.2, 0.5), 0.5 + 2.0 * 0.1, 1e-12);
  EXPECT_NEAR(h.thetaRef(), 0.2, 1e-12);
}

TEST(Heading, ErrorWrapsAcrossPi)
{
  HeadingController h(2.0, 0.2, true);
  h.setYaw(0.0, 3.1);
  h.reset();
  h.update(0.0, 0.0, 0.0);
  h.setYaw(0.001, -3.1);  // turned a little past +pi: 0.083 rad too far counter-clockwise
  const double w = h.update(0.001, 0.0, 0.0);
  EXPECT_NEAR(w, 2.0 * (3.1 - (2 * M_PI - 3.1)), 1e-9);
  EXPECT_LT(w, 0.0);
  EXPECT_GT(w, -0.2);  // not the 12 rad/s of an unwrapped error
}

TEST(Heading, OpenLoopWhenImuStaleOrDisabled)
{
  HeadingController h(2.0, 0.2, true);
  EXPECT_NEAR(h.update(0.0, 0.01, 0.3), 0.3, 1e-12);  // no IMU at all
  EXPECT_FALSE(h.active());
  h.setYaw(1.0, 0.5);
  h.reset();
  h.update(1.0, 0.0, 0.0);
  EXPECT_TRUE(h.active());
  EXPECT_NEAR(h.update(1.25, 0.1, 0.3), 0.3, 1e-12);  // 0.25 s old
  EXPECT_FALSE(h.active());
  EXPECT_FALSE(h.setYaw(1.3, std::nan("")));
  EXPECT_FALSE(h.imuFresh(1.3));
  h.setYaw(1.3, 0.5);
  h.setEnabled(false);
  EXPECT_NEAR(h.update(1.3, 0.0, 0.3), 0.3, 1e-12);
  h.setEnabled(true);
  EXPECT_NEAR(h.update(1.3, 0.0, 0.3), 0.3, 1e-12);  // re-synchronised: no jump after the outage
  EXPECT_TRUE(h.active());
}

TEST(Odometry, IntegratesCommandAndFollowsImuYaw)
{
  GaitOdometry o;
  for (int k = 0; k < 100; ++k)
  {
    o.update(0.01, {0.1, 0.0}, 0.0, std::nullopt);
  }
  EXPECT_NEAR(o.position().x(), 0.1, 1e-12);
  EXPECT_NEAR(o.position().y(), 0.0, 1e-12);
  // IMU appears with yaw 2.0: odom yaw stays continuous and then follows IMU changes.
  o.update(0.01, {0.0, 0.0}, 0.0, 2.0);
  EXPECT_NEAR(o.yaw(), 0.0, 1e-12);
  o.update(0.01, {0.0, 0.0}, 0.0, 2.0 + M_PI / 2);
  EXPECT_NEAR(o.yaw(), M_PI / 2, 1e-12);
  for (int k = 0; k < 100; ++k)
  {
    o.update(0.01, {0.1, 0.0}, 5.0, 2.0 + M_PI / 2);  // the demand is ignored while the IMU is fresh
  }
  EXPECT_NEAR(o.position().x(), 0.1, 1e-9);
  EXPECT_NEAR(o.position().y(), 0.1, 1e-9);
  EXPECT_NEAR(o.yaw(), M_PI / 2, 1e-12);
}
