// Joint mapping, limits, current -> torque and calibration maths.
#include "quadruped_dynamixel/joint_mapping.h"
#include "quadruped_dynamixel/xm430.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using namespace quadruped_dynamixel;

namespace
{
JointMapping joint(int dir, double offset)
{
  JointMapping j;
  j.name = "fr_knee";
  j.id = 3;
  j.direction = dir;
  j.zero_offset = offset;
  j.lower = -2.6;
  j.upper = 0.0;
  return j;
}
}  // namespace

TEST(Mapping, TicksRoundTripBothDirections)
{
  for (int dir : {1, -1})
  {
    const JointMapping j = joint(dir, -1.2);
    for (double q : {-2.5, -1.2, -0.3, 0.0})
    {
      const std::int32_t t = jointToTicks(j, q);
      EXPECT_NEAR(ticksToJoint(j, t), q, 0.5 / xm430::kTicksPerRad + 1e-12);
    }
    EXPECT_EQ(jointToTicks(j, -1.2), 2048);  // the offset is the joint angle at the centre
  }
  // Direction -1: a larger joint angle is a smaller servo position.
  EXPECT_LT(jointToTicks(joint(-1, -1.2), -1.0), 2048);
  EXPECT_GT(jointToTicks(joint(1, -1.2), -1.0), 2048);
  EXPECT_EQ(jointToTicks(joint(1, 0.0), -M_PI / 2), 2048 - 1024);
}

TEST(Mapping, ClampAndBadInput)
{
  const JointMapping j = joint(1, 0.0);
  EXPECT_DOUBLE_EQ(clampToLimits(j, 1.0), 0.0);
  EXPECT_DOUBLE_EQ(clampToLimits(j, -3.0), -2.6);
  EXPECT_DOUBLE_EQ(clampToLimits(j, std::numeric_limits<double>::quiet_NaN()), -1.3);
  EXPECT_EQ(jointToTicks(j, 5.0), 2048);
}

TEST(Mapping, CurrentToTorqueAndVelocity)
{
  // 2.3 A (855 units of 2.69 mA) is the stall current: 3.0 N m.
  const JointMapping j = joint(1, 0.0);
  EXPECT_NEAR(currentToEffort(j, 855), 3.0, 0.01);
  EXPECT_NEAR(currentToEffort(joint(-1, 0.0), 855), -3.0, 0.01);
  EXPECT_NEAR(xm430::kTorqueConstant, 1.304, 0.001);
  // 77 rpm no-load: 336 units of 0.229 rpm = 8.06 rad/s.
  EXPECT_NEAR(velocityToJoint(j, 336), 8.06, 0.01);
  EXPECT_EQ(profileVelocityUnits(8.06), 336u);
  EXPECT_EQ(profileVelocityUnits(0.0), 1u);  // never 0 (= no profile)
}

TEST(Mapping, Validate)
{
  std::vector<JointMapping> js;
  for (std::size_t i = 0; i < defaultJointNames().size(); ++i)
  {
    JointMapping j = joint(1, 0.0);
    j.name = defaultJointNames()[i];
    j.id = static_cast<int>(i + 1);
    js.push_back(j);
  }
  EXPECT_NO_THROW(validateMapping(js));
  auto bad = js;
  bad[4].id = 1;
  EXPECT_THROW(validateMapping(bad), std::invalid_argument);
  bad = js;
  bad[0].direction = 0;
  EXPECT_THROW(validateMapping(bad), std::invalid_argument);
  bad = js;
  bad[0].zero_offset = std::numeric_limits<double>::infinity();
  EXPECT_THROW(validateMapping(bad), std::invalid_argument);
  bad = js;
  bad[0].id = 253;
  EXPECT_THROW(validateMapping(bad), std::invalid_argument);
}

TEST(Calibration, DirectionAndOffset)
{
  // Servo mounted reversed, joint at q_ref = -1.0 rad reads 2500; moving the joint positive lowers the ticks.
  const CalibrationResult r = calibrateJoint(2500, 2300, -1.0);
  EXPECT_EQ(r.direction, -1);
  JointMapping j = joint(r.direction, r.zero_offset);
  EXPECT_NEAR(ticksToJoint(j, 2500), -1.0, 1e-12);
  EXPECT_GT(ticksToJoint(j, 2300), -1.0);
  const CalibrationResult f = calibrateJoint(1000, 1200, 0.5);
  EXPECT_EQ(f.direction, 1);
  EXPECT_NEAR(ticksToJoint(joint(1, f.zero_offset), 1000), 0.5, 1e-12);
  EXPECT_THROW(calibrateJoint(1000, 1010, 0.0), std::runtime_error);  // not moved enough
}
