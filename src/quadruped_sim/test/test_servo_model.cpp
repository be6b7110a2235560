// The actuator model alone (no ODE): the XM430 position-mode law, limits, latency, torque enable.
#include "quadruped_sim/servo_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

using quadruped_sim::JointSpec;
using quadruped_sim::MotorRow;
using quadruped_sim::ServoConfig;
using quadruped_sim::ServoModel;

namespace
{
constexpr std::int64_t kPeriod = 3300000;  // [ns]

// Two joints with the URDF's XM430 values.
std::vector<JointSpec> joints()
{
  JointSpec j;
  j.lower = -1.0;
  j.upper = 1.0;
  j.effort = 3.0;
  j.velocity = 8.06;
  j.damping = 0.37;
  std::vector<JointSpec> v(2, j);
  v[0].name = "a";
  v[1].name = "b";
  return v;
}
}  // namespace

TEST(ServoModel, PositionLawSaturatesAtTheNoLoadSpeed)
{
  ServoModel s(ServoConfig(), joints(), kPeriod);
  s.reset({0.0, 0.0});
  const MotorRow small = s.row(0, -0.1, 0.0);  // 0.1 rad short of the goal
  EXPECT_NEAR(small.velocity, 37.0 * 0.1, 1e-12);
  EXPECT_DOUBLE_EQ(small.max_torque, 3.0);
  EXPECT_NEAR(small.cfm, 1.0 / 0.37, 1e-12);
  EXPECT_DOUBLE_EQ(s.row(0, -0.9, 0.0).velocity, 8.06);  // saturated
  // Already at the no-load speed in the commanded direction: the row turns rigid at that speed.
  const MotorRow fast = s.row(0, -0.9, 8.5);
  EXPECT_DOUBLE_EQ(fast.velocity, 8.06);
  EXPECT_DOUBLE_EQ(fast.cfm, 0.0);
}

TEST(ServoModel, StaticComplianceIsTheReadmeFigure)
{
  // At rest the row's torque is b (v - 0) = b Kp e: 2 N m deflect the joint by 2 / (0.37 * 37) = 0.146 rad.
  ServoModel s(ServoConfig(), joints(), kPeriod);
  s.reset({0.0, 0.0});
  const double e = 0.147;
  const MotorRow r = s.row(0, -e, 0.0);
  EXPECT_NEAR(r.velocity / r.cfm, 2.0, 0.02);
}

TEST(ServoModel, CommandsArriveAfterTheLatency)
{
  ServoConfig c;
  c.latency = 0.01;
  ServoModel s(c, joints(), kPeriod);
  s.reset({0.0, 0.0});
  s.setCommand({0.5, -0.5}, nullptr, 0);
  s.advance(9999999);
  EXPECT_DOUBLE_EQ(s.targets()[0], 0.0);
  s.advance(10000000);
  EXPECT_DOUBLE_EQ(s.targets()[0], 0.5);
  EXPECT_DOUBLE_EQ(s.targets()[1], -0.5);
}

TEST(ServoModel, BadValuesAreClampedOrKeptAndCounted)
{
  ServoConfig c;
  c.latency = 0.0;
  ServoModel s(c, joints(), kPeriod);
  s.reset({0.2, 0.0});
  const std::vector<double> vel = {NAN, 100.0};
  EXPECT_EQ(s.setCommand({NAN, 5.0}, &vel, 0), 3);
  s.advance(0);
  EXPECT_DOUBLE_EQ(s.targets()[0], 0.2);  // NaN keeps the previous target
  EXPECT_DOUBLE_EQ(s.targets()[1], 1.0);  // clamped to the upper limit
  EXPECT_EQ(s.counters().non_finite, 2u);
  EXPECT_EQ(s.counters().clamped, 1u);
  EXPECT_THROW(s.setCommand({0.0}, nullptr, 0), std::invalid_argument);
  EXPECT_THROW(s.reset({2.0, 0.0}), std::invalid_argument);
}

TEST(ServoModel, TorqueOffIsLimpAndOnHoldsWhereItIs)
{
  ServoModel s(ServoConfig(), joints(), kPeriod);
  s.reset({0.0, 0.0});
  s.setTorqueEnabled(false, {0.0, 0.0});
  EXPECT_DOUBLE_EQ(s.row(0, 0.5, 0.0).max_torque, 0.0);
  s.setTorqueEnabled(true, {0.3, -0.2});
  EXPECT_DOUBLE_EQ(s.targets()[0], 0.3);
  EXPECT_DOUBLE_EQ(s.row(0, 0.3, 0.0).velocity, 0.0);
}

TEST(ServoModel, InvalidConfigurationThrows)
{
  ServoConfig c;
  c.position_gain = 0.0;
  EXPECT_THROW(ServoModel(c, joints(), kPeriod), std::invalid_argument);
  c = ServoConfig();
  c.latency = 1.0;  // beyond the 62-period ring
  EXPECT_THROW(ServoModel(c, joints(), kPeriod), std::invalid_argument);
  c = ServoConfig();
  c.max_torque = NAN;
  EXPECT_THROW(ServoModel(c, joints(), kPeriod), std::invalid_argument);
}
