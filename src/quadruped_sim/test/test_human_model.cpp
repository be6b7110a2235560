// HumanModel alone (no ODE, no ROS): path geometry (straight and arc), the wrench of the translational
// spring-damper and the rotational grip, the force and torque limits, the button schedule, bad values.
#include "quadruped_sim/human_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

using quadruped_sim::HandWrench;
using quadruped_sim::HumanConfig;
using quadruped_sim::HumanModel;
using quadruped_sim::PathPoint;

namespace
{
HumanConfig walker()
{
  HumanConfig c;
  c.mode = HumanConfig::Mode::kWalker;
  c.start_time = 0.0;
  c.speed = 0.1;
  return c;
}
}  // namespace

TEST(HumanPath, StraightAlongTheInitialHeading)
{
  HumanModel h(walker());
  h.reset(Eigen::Vector3d(1.0, 2.0, 0.3), M_PI / 2);
  const PathPoint p = h.pathPoint(0.5);
  EXPECT_NEAR(p.position.x(), 1.0, 1e-12);
  EXPECT_NEAR(p.position.y(), 2.5, 1e-12);
  EXPECT_NEAR(p.position.z(), 0.3, 1e-12);
  EXPECT_NEAR(p.heading, M_PI / 2, 1e-12);
  EXPECT_NEAR(h.pathPoint(-1.0).position.y(), 2.0, 1e-12);  // before the start: the start
}

TEST(HumanPath, LeftArcOfRadiusAndAngle)
{
  HumanConfig c = walker();
  c.path = HumanConfig::Path::kArc;
  c.turn_distance = 0.5;
  c.turn_radius = 1.0;
  c.turn_angle = M_PI / 2;
  HumanModel h(c);
  h.reset(Eigen::Vector3d::Zero(), 0.0);
  // Lead-in, then the arc about (0.5, 1): every arc point is 1 m from it, heading along the tangent.
  EXPECT_NEAR(h.pathPoint(0.5).position.x(), 0.5, 1e-12);
  for (double s = 0.5; s <= 0.5 + M_PI / 2; s += 0.1)
  {
    const PathPoint p = h.pathPoint(s);
    EXPECT_NEAR((p.position - Eigen::Vector3d(0.5, 1.0, 0.0)).norm(), 1.0, 1e-12) << s;
    EXPECT_NEAR(p.heading, s - 0.5, 1e-12) << s;
  }
  const PathPoint end = h.pathPoint(0.5 + M_PI / 2);
  EXPECT_NEAR(end.position.x(), 1.5, 1e-12);
  EXPECT_NEAR(end.position.y(), 1.0, 1e-12);
  EXPECT_NEAR(end.heading, M_PI / 2, 1e-12);
  // Exit straight along the final heading (+y).
  const PathPoint after = h.pathPoint(0.5 + M_PI / 2 + 0.3);
  EXPECT_NEAR(after.position.x(), 1.5, 1e-12);
  EXPECT_NEAR(after.position.y(), 1.3, 1e-12);
}

TEST(HumanPath, RightArcMirrors)
{
  HumanConfig c = walker();
  c.path = HumanConfig::Path::kArc;
  c.turn_distance = 0.0;
  c.turn_radius = 2.0;
  c.turn_angle = -M_PI;
  HumanModel h(c);
  h.reset(Eigen::Vector3d::Zero(), 0.0);
  const PathPoint half = h.pathPoint(M_PI);  // a quarter of the circle about (0, -2)
  EXPECT_NEAR(half.position.x(), 2.0, 1e-12);
  EXPECT_NEAR(half.position.y(), -2.0, 1e-12);
  EXPECT_NEAR(half.heading, -M_PI / 2, 1e-12);
  const PathPoint end = h.pathPoint(2.0 * M_PI);
  EXPECT_NEAR(end.position.x(), 0.0, 1e-12);
  EXPECT_NEAR(end.position.y(), -4.0, 1e-12);
}

TEST(HumanWrench, SpringDamperAndGrip)
{
  HumanConfig c = walker();
  c.stiffness = 200.0;
  c.damping = 20.0;
  c.grip_stiffness = 4.0;
  c.grip_damping = 0.5;
  HumanModel h(c);
  h.reset(Eigen::Vector3d::Zero(), 0.0);
  // 1 s at 0.1 m/s with the handle held still at the origin, twisted by 0.1 rad and turning at 0.2 rad/s.
  HandWrench w;
  for (int k = 0; k < 100; ++k)
    w = h.update(0.01 * (k + 1), 0.01, Eigen::Vector3d::Zero(), 0.1, Eigen::Vector3d::Zero(), 0.2,
                 Eigen::Vector3d::UnitX());
  EXPECT_NEAR(h.distance(), 0.1, 1e-12);
  EXPECT_NEAR(w.force.x(), 200.0 * 0.1 + 20.0 * 0.1, 1e-9);
  EXPECT_NEAR(w.force.y(), 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(w.force.z(), 0.0);
  EXPECT_NEAR(w.torque_z, 4.0 * (0.0 - 0.1) + 0.5 * (0.0 - 0.2), 1e-12);
  // A handle lagging to the right (-y) of the hand is pulled left (+y); a handle moving with the hand
  // feels no damping; vertical offsets carry no force.
  w = h.update(1.01, 0.0, Eigen::Vector3d(h.handPosition().x(), -0.05, 0.2), 0.0, Eigen::Vector3d(0.1, 0.0, 0.0), 0.0,
               Eigen::Vector3d::UnitX());
  EXPECT_NEAR(w.force.x(), 0.0, 1e-9);
  EXPECT_NEAR(w.force.y(), 10.0, 1e-9);
  EXPECT_DOUBLE_EQ(w.force.z(), 0.0);
  EXPECT_NEAR(w.torque_z, 0.0, 1e-12);
}

TEST(HumanWrench, GripFollowsTheArcAndLimitsHold)
{
  HumanConfig c = walker();
  c.path = HumanConfig::Path::kArc;
  c.turn_distance = 0.0;
  c.turn_radius = 0.5;
  c.turn_angle = M_PI;
  c.grip_stiffness = 5.0;
  c.grip_damping = 1.0;
  c.max_force = 30.0;
  c.max_torque = 2.0;
  HumanModel h(c);
  h.reset(Eigen::Vector3d::Zero(), 0.0);
  // Handle held still: the hand walks 0.05 m of the arc (heading 0.1 rad, yaw rate 0.2 rad/s).
  HandWrench w;
  for (int k = 0; k < 50; ++k)
    w = h.update(0.01 * (k + 1), 0.01, Eigen::Vector3d::Zero(), 0.0, Eigen::Vector3d::Zero(), 0.0,
                 Eigen::Vector3d::UnitX());
  EXPECT_NEAR(h.handHeading(), 0.1, 1e-9);
  EXPECT_NEAR(w.torque_z, 5.0 * 0.1 + 1.0 * 0.2, 1e-9);
  EXPECT_GT(w.force.y(), 0.0);  // the hand has moved left of the handle
  // Far away: the force saturates at max_force along the spring direction, the torque at max_torque.
  w = h.update(0.6, 0.0, Eigen::Vector3d(-5.0, 0.0, 0.0), 3.0, Eigen::Vector3d::Zero(), 0.0, Eigen::Vector3d::UnitX());
  EXPECT_NEAR(w.force.norm(), 30.0, 1e-9);
  EXPECT_GT(w.force.x(), 0.0);
  EXPECT_NEAR(w.torque_z, -2.0, 1e-12);
}

TEST(HumanButton, HeldUntilTheReleaseTime)
{
  HumanConfig c = walker();
  HumanModel never(c);
  EXPECT_TRUE(never.buttonHeld(0.0));
  EXPECT_TRUE(never.buttonHeld(1e6));
  c.button_release_time = 3.0;
  HumanModel h(c);
  EXPECT_TRUE(h.buttonHeld(2.999));
  EXPECT_FALSE(h.buttonHeld(3.0));
  EXPECT_FALSE(h.buttonHeld(10.0));
  EXPECT_DOUBLE_EQ(h.walkSpeed(2.9), 0.1);
  EXPECT_DOUBLE_EQ(h.walkSpeed(3.0), 0.0);  // and halts
  c.mode = HumanConfig::Mode::kOff;         // nobody at the handle
  EXPECT_FALSE(HumanModel(c).buttonHeld(0.0));
}

TEST(HumanConfigCheck, BadValuesThrow)
{
  const auto bad = [](auto edit) {
    HumanConfig c = walker();
    edit(c);
    EXPECT_THROW(HumanModel h(c), std::invalid_argument);
  };
  bad([](HumanConfig& c) {
    c.turn_radius = 0.0;
  });
  bad([](HumanConfig& c) {
    c.turn_radius = NAN;
  });
  bad([](HumanConfig& c) {
    c.turn_angle = 7.0;
  });
  bad([](HumanConfig& c) {
    c.turn_distance = -0.1;
  });
  bad([](HumanConfig& c) {
    c.grip_stiffness = -1.0;
  });
  bad([](HumanConfig& c) {
    c.grip_damping = INFINITY;
  });
  bad([](HumanConfig& c) {
    c.max_torque = -1.0;
  });
  bad([](HumanConfig& c) {
    c.button_release_time = NAN;
  });
  EXPECT_EQ(HumanConfig::parsePath("arc"), HumanConfig::Path::kArc);
  EXPECT_THROW(HumanConfig::parsePath("circle"), std::invalid_argument);
}
