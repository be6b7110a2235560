// The adapter between the bus emulator and the simulator (no ODE, no pty): servo <-> joint mapping, profile,
// torque hand-over, present current from effort, and the load-cell frames' counts.
#include "quadruped_sim/emulated_hardware.h"

#include <quadruped_dynamixel/xm430.h>
#include <quadruped_loadcell/lc_frame.h>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

using quadruped_dynamixel::ServoInput;
using quadruped_dynamixel::ServoOutput;
using quadruped_sim::ServoChannel;
using quadruped_sim::ServoLink;

namespace
{
// Two servos: ID 5 drives joint 1 reversed with an offset, ID 2 drives joint 0 straight.
std::vector<ServoChannel> channels()
{
  ServoChannel a;
  a.id = 5;
  a.joint = 1;
  a.direction = -1.0;
  a.zero_offset = 0.2;
  ServoChannel b;
  b.id = 2;
  b.joint = 0;
  return {a, b};
}

ServoInput on(double goal, double profile = 0.0)
{
  ServoInput i;
  i.torque_enabled = true;
  i.goal = goal;
  i.profile_velocity = profile;
  return i;
}
}  // namespace

TEST(ServoLink, HoldsInitialPoseUntilTheBusEnablesTorque)
{
  ServoLink link(channels(), {0.3, -0.5});
  std::vector<ServoOutput> out(2);
  link.present(out);
  // Present position is the servo angle of the initial joints: -(-0.5 - 0.2) and 0.3.
  EXPECT_NEAR(out[0].position, 0.7, 1e-12);
  EXPECT_NEAR(out[1].position, 0.3, 1e-12);
  link.exchange(0.001, {ServoInput(), ServoInput()}, out);  // torque off, goal 0: ignored
  std::vector<double> t;
  bool torque = false;
  link.targets(t, torque);
  EXPECT_TRUE(torque);
  EXPECT_NEAR(t[0], 0.3, 1e-12);
  EXPECT_NEAR(t[1], -0.5, 1e-12);
}

TEST(ServoLink, GoalsBecomeJointTargetsThroughTheMapping)
{
  ServoLink link(channels(), {0.0, 0.0});
  std::vector<ServoOutput> out;
  link.exchange(0.001, {on(0.5), on(-0.1)}, out);
  std::vector<double> t;
  bool torque = false;
  link.targets(t, torque);
  EXPECT_TRUE(torque);
  EXPECT_NEAR(t[1], -0.5 + 0.2, 1e-12);
  EXPECT_NEAR(t[0], -0.1, 1e-12);
  // Non-finite goal: the target stays.
  link.exchange(0.001, {on(std::numeric_limits<double>::quiet_NaN()), on(-0.1)}, out);
  link.targets(t, torque);
  EXPECT_NEAR(t[1], -0.3, 1e-12);
}

TEST(ServoLink, ProfileVelocityLimitsTheTarget)
{
  ServoLink link(channels(), {0.0, 0.0});
  std::vector<ServoOutput> out;
  // Servo 2 (joint 0) starts at 0; goal 1 rad at 0.5 rad/s: 10 ticks of 1 ms move it 5 mrad.
  for (int k = 0; k < 10; ++k)
    link.exchange(0.001, {on(0.2), on(1.0, 0.5)}, out);
  std::vector<double> t;
  bool torque = false;
  link.targets(t, torque);
  EXPECT_NEAR(t[0], 0.005, 1e-9);
}

TEST(ServoLink, TorqueOffOnEveryServoMakesTheRobotLimp)
{
  ServoLink link(channels(), {0.0, 0.0});
  std::vector<ServoOutput> out;
  link.exchange(0.001, {on(0.2), on(0.0)}, out);
  ServoInput off;
  link.exchange(0.001, {off, on(0.0)}, out);
  std::vector<double> t;
  bool torque = false;
  link.targets(t, torque);
  EXPECT_TRUE(torque);  // one servo still on
  link.exchange(0.001, {off, off}, out);
  link.targets(t, torque);
  EXPECT_FALSE(torque);
}

TEST(ServoLink, PresentStateFromTheJoints)
{
  ServoLink link(channels(), {0.0, 0.0});
  link.setState({0.1, 0.4}, {1.0, 2.0}, {0.5, -1.3});
  std::vector<ServoOutput> out;
  link.exchange(0.001, {ServoInput(), ServoInput()}, out);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_NEAR(out[0].position, -(0.4 - 0.2), 1e-12);
  EXPECT_NEAR(out[0].velocity, -2.0, 1e-12);
  EXPECT_NEAR(out[0].current, 1.3 / quadruped_dynamixel::xm430::kTorqueConstant, 1e-12);
  EXPECT_NEAR(out[1].position, 0.1, 1e-12);
  EXPECT_NEAR(out[1].current, 0.5 / quadruped_dynamixel::xm430::kTorqueConstant, 1e-12);
}

TEST(ServoLink, RejectsBadChannels)
{
  auto c = channels();
  c[0].joint = 2;
  EXPECT_THROW(ServoLink(c, {0.0, 0.0}), std::invalid_argument);
  c = channels();
  c[1].direction = 0.5;
  EXPECT_THROW(ServoLink(c, {0.0, 0.0}), std::invalid_argument);
}

TEST(LoadCellFrames, CountsInvertTheBridgeCalibration)
{
  quadruped_sim::LoadCellCalibration c;
  c.scale = 1e-4;
  c.offset = 1000.0;
  c.sign = -1.0;
  bool sat = true;
  const std::int32_t counts = quadruped_sim::forceToCounts(12.5, c, &sat);
  EXPECT_FALSE(sat);
  // loadcell_bridge: force = sign * scale * (counts - offset)
  EXPECT_NEAR(c.sign * c.scale * (counts - c.offset), 12.5, 1e-4);
  EXPECT_EQ(quadruped_sim::forceToCounts(-1e6, c, &sat), LC_RAW_MAX);
  EXPECT_TRUE(sat);
  EXPECT_EQ(quadruped_sim::forceToCounts(std::nan(""), c, &sat), 1000);
}

TEST(LoadCellFrames, FramesDecodeWithTheFirmwareDecoder)
{
  std::vector<std::uint8_t> bytes;
  quadruped_sim::encodeLoadCellSample(65535, 123456789u, -4242, LC_FLAG_RATE_80, bytes);
  quadruped_sim::encodeLoadCellSample(0, 123469289u, 77, LC_FLAG_RATE_80, bytes);
  ASSERT_EQ(bytes.size(), 2 * LC_SAMPLE_FRAME);
  lc_decoder_t d;
  lc_decoder_init(&d);
  std::vector<lc_sample_t> got;
  for (std::uint8_t b : bytes)
  {
    lc_decoder_put(&d, b);
    lc_frame_t f;
    while (lc_decoder_poll(&d, &f) == LC_POLL_FRAME)
    {
      lc_sample_t s;
      ASSERT_TRUE(lc_sample_unpack(&f, &s));
      got.push_back(s);
    }
  }
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0].seq, 65535);
  EXPECT_EQ(got[0].time_us, 123456789u);
  EXPECT_EQ(got[0].raw, -4242);
  EXPECT_EQ(got[1].seq, 0);
  EXPECT_EQ(got[1].raw, 77);
  EXPECT_EQ(got[1].flags, LC_FLAG_RATE_80);
}
