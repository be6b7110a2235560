// Unit tests of the command mux: priorities, timeouts, e-stop, bad input, clock jumps.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "quadruped_assist/command_mux.h"

using quadruped_assist::Command;
using quadruped_assist::CommandMux;
using quadruped_assist::MuxInput;

namespace
{
CommandMux makeMux()
{
  // As in assist.yaml: teleop over follower over demo.
  return CommandMux({{"follower", 50, 0.3}, {"teleop", 100, 0.5}, {"demo", 10, 1.0}});
}
}  // namespace

TEST(CommandMux, PrioritiesAndTimeouts)
{
  CommandMux mux = makeMux();
  EXPECT_EQ(mux.select(0.0).name(), "none");
  EXPECT_TRUE(mux.select(0.0).command.isZero());
  ASSERT_TRUE(mux.set(2, 1.0, Command{0.1, 0.0, 0.0}));  // demo
  EXPECT_EQ(mux.select(1.0).name(), "demo");
  EXPECT_DOUBLE_EQ(mux.select(1.0).command.vx, 0.1);
  ASSERT_TRUE(mux.set(0, 1.1, Command{0.2, 0.0, 0.0}));  // follower beats demo
  EXPECT_EQ(mux.select(1.1).name(), "follower");
  EXPECT_DOUBLE_EQ(mux.select(1.1).command.vx, 0.2);
  ASSERT_TRUE(mux.set(1, 1.2, Command{0.0, 0.0, 0.5}));  // teleop beats both
  EXPECT_EQ(mux.select(1.2).name(), "teleop");
  EXPECT_DOUBLE_EQ(mux.select(1.2).command.wz, 0.5);
  EXPECT_EQ(mux.select(1.2).index, 1);
  // The follower goes silent: at 1.4 it is 0.3 s old (still valid), at 1.41 it has timed out.
  EXPECT_EQ(mux.select(1.7).name(), "teleop");  // teleop: exactly its 0.5 s timeout
  EXPECT_EQ(mux.select(1.71).name(), "demo");   // teleop and follower timed out, demo 0.71 s old
  EXPECT_EQ(mux.select(2.01).name(), "none");   // demo timed out too
  EXPECT_TRUE(mux.select(2.01).command.isZero());
  ASSERT_TRUE(mux.set(0, 2.1, Command{0.15, 0.0, 0.0}));
  EXPECT_EQ(mux.select(2.4).name(), "follower");
  EXPECT_EQ(mux.select(2.41).name(), "none");
}

TEST(CommandMux, EstopOverridesEverything)
{
  CommandMux mux = makeMux();
  ASSERT_TRUE(mux.set(1, 1.0, Command{0.3, 0.1, 0.2}));
  mux.setEstop(true);
  auto s = mux.select(1.0);
  EXPECT_TRUE(s.estop);
  EXPECT_EQ(s.index, -1);
  EXPECT_EQ(s.name(), "estop");
  EXPECT_TRUE(s.command.isZero());
  ASSERT_TRUE(mux.set(1, 1.1, Command{0.3, 0.1, 0.2}));  // still zero while latched
  EXPECT_TRUE(mux.select(1.1).command.isZero());
  mux.setEstop(false);
  EXPECT_EQ(mux.select(1.1).name(), "teleop");
  EXPECT_DOUBLE_EQ(mux.select(1.1).command.vx, 0.3);
}

TEST(CommandMux, RejectsBadCommandsWithoutRefreshing)
{
  CommandMux mux = makeMux();
  ASSERT_TRUE(mux.set(0, 1.0, Command{0.2, 0.0, 0.0}));
  EXPECT_FALSE(mux.set(0, 1.2, Command{std::nan(""), 0.0, 0.0}));
  EXPECT_FALSE(mux.set(0, 1.2, Command{0.0, std::numeric_limits<double>::infinity(), 0.0}));
  EXPECT_FALSE(mux.set(7, 1.2, Command{}));
  EXPECT_EQ(mux.rejected(), 3u);
  EXPECT_DOUBLE_EQ(mux.select(1.2).command.vx, 0.2);  // the last valid command
  EXPECT_EQ(mux.select(1.31).name(), "none");         // and it still times out from t = 1.0
}

TEST(CommandMux, ClockJumpBackDropsInputs)
{
  CommandMux mux = makeMux();
  ASSERT_TRUE(mux.set(1, 100.0, Command{0.3, 0.0, 0.0}));
  EXPECT_EQ(mux.select(1.0).name(), "none");  // sim reset: a command "from the future" is stale
  EXPECT_EQ(mux.select(100.1).name(), "none");
}

TEST(CommandMux, ValidatesInputs)
{
  EXPECT_THROW(CommandMux({}), std::invalid_argument);
  EXPECT_THROW(CommandMux({{"a", 1, 0.5}, {"a", 2, 0.5}}), std::invalid_argument);
  EXPECT_THROW(CommandMux({{"a", 1, 0.5}, {"b", 1, 0.5}}), std::invalid_argument);
  EXPECT_THROW(CommandMux({{"a", 1, 0.0}}), std::invalid_argument);
  EXPECT_THROW(CommandMux({{"estop", 1, 0.5}}), std::invalid_argument);
  EXPECT_THROW(CommandMux({{"", 1, 0.5}}), std::invalid_argument);
  EXPECT_NO_THROW(CommandMux({{"a", 1, 0.5}}));
}

namespace
{
quadruped_assist::MuxConfig stampedConfig()
{
  quadruped_assist::MuxConfig c;  // as assist.yaml with stamped: true
  c.stamped = true;
  c.twist_delay = 0.02;
  c.max_lead = 0.5;
  return c;
}
}  // namespace

TEST(CommandMuxStamped, SelectsByStampNotArrival)
{
  CommandMux mux({{"follower", 50, 0.3}, {"teleop", 100, 0.5}}, stampedConfig());
  // The follower's command takes effect at 1.02 (force stamp 1.0 + command_delay); it arrives at 1.001.
  ASSERT_TRUE(mux.set(0, 1.02, Command{0.2, 0.0, 0.0}, 1.001));
  auto s = mux.select(1.02);
  EXPECT_EQ(s.name(), "follower");
  EXPECT_DOUBLE_EQ(s.stamp, 1.02);
  EXPECT_DOUBLE_EQ(mux.outputStamp(s, 1.001), 1.02);  // the output carries the selected command's stamp
  // Selected at now (the idle timer), a command scheduled 20 ms ahead is fresh, not absent.
  EXPECT_EQ(mux.select(1.001).name(), "follower");
  // The follower times out 0.3 s after its stamp, not after its arrival.
  EXPECT_EQ(mux.select(1.315).name(), "follower");
  EXPECT_EQ(mux.select(1.33).name(), "none");
  // A higher-priority command scheduled ahead (teleop stamped 1.5, received at 1.1) wins already: its input is
  // alive, and a slot holds only the newest command.
  ASSERT_TRUE(mux.set(1, 1.5, Command{0.0, 0.0, 0.4}, 1.1));
  EXPECT_EQ(mux.select(1.3).name(), "teleop");
  EXPECT_DOUBLE_EQ(mux.select(1.3).stamp, 1.5);
  EXPECT_EQ(mux.select(1.5).name(), "teleop");
  EXPECT_DOUBLE_EQ(mux.select(1.5).stamp, 1.5);
  EXPECT_EQ(mux.select(2.0).name(), "teleop");  // 0.5 s after its stamp
  EXPECT_EQ(mux.select(2.01).name(), "none");
}

TEST(CommandMuxStamped, PlainInputsAndZerosAreTimedAfterNow)
{
  CommandMux plain({{"a", 1, 0.5}});
  EXPECT_DOUBLE_EQ(plain.plainTime(3.0), 3.0);
  CommandMux mux({{"teleop", 100, 0.5}, {"follower", 50, 0.3}}, stampedConfig());
  EXPECT_DOUBLE_EQ(mux.plainTime(3.0), 3.02);  // a keyboard Twist at now 3.0 takes effect at 3.02
  auto none = mux.select(3.0);
  EXPECT_EQ(none.name(), "none");
  EXPECT_DOUBLE_EQ(mux.outputStamp(none, 3.0), 3.02);  // the idle zero: as late as a plain command
  mux.setEstop(true);
  auto estop = mux.select(3.0);
  EXPECT_TRUE(estop.estop);
  EXPECT_TRUE(estop.command.isZero());
  EXPECT_DOUBLE_EQ(mux.outputStamp(estop, 3.0), 3.0);  // the e-stop zero: as soon as possible
  ASSERT_TRUE(mux.set(1, 3.02, Command{0.2, 0.0, 0.0}, 3.0));
  EXPECT_TRUE(mux.select(3.02).command.isZero());  // still zero while latched
  mux.setEstop(false);
  EXPECT_EQ(mux.select(3.02).name(), "follower");
}

TEST(CommandMuxStamped, RejectsCommandsTooFarAhead)
{
  CommandMux mux({{"follower", 50, 0.3}}, stampedConfig());
  EXPECT_FALSE(mux.set(0, 10.6, Command{0.2, 0.0, 0.0}, 10.0));  // 0.6 s ahead > max_lead 0.5
  EXPECT_FALSE(mux.set(0, std::nan(""), Command{0.2, 0.0, 0.0}, 10.0));
  EXPECT_FALSE(mux.set(0, 10.0, Command{0.2, 0.0, 0.0}, std::nan("")));
  EXPECT_EQ(mux.rejected(), 3u);
  EXPECT_EQ(mux.select(10.0).name(), "none");
  EXPECT_TRUE(mux.set(0, 10.5, Command{0.2, 0.0, 0.0}, 10.0));  // exactly max_lead: accepted
  // A late stamped command (stamped before now) is a normal command, not a clock reset.
  EXPECT_TRUE(mux.set(0, 10.3, Command{0.1, 0.0, 0.0}, 10.4));
  EXPECT_EQ(mux.clockResets(), 0u);
  EXPECT_DOUBLE_EQ(mux.select(10.4).command.vx, 0.1);
}

TEST(CommandMuxStamped, ClockResetDropsTheOldTimeline)
{
  CommandMux mux({{"teleop", 100, 0.5}, {"follower", 50, 0.3}}, stampedConfig());
  ASSERT_TRUE(mux.set(0, 30.02, Command{0.0, 0.0, 0.3}, 30.0));
  ASSERT_TRUE(mux.set(1, 30.03, Command{0.2, 0.0, 0.0}, 30.01));
  EXPECT_EQ(mux.select(30.03).name(), "teleop");
  // /sim/reset: the first follower command of the new timeline overtakes the mux's /clock (still 30.01).
  ASSERT_TRUE(mux.set(1, 0.02, Command{0.05, 0.0, 0.0}, 30.01));
  auto s = mux.select(0.02);  // a selection at the new timeline's time: a reset
  EXPECT_EQ(mux.clockResets(), 1u);
  EXPECT_EQ(s.name(), "follower");  // the old teleop command is gone; the new follower command stays
  EXPECT_DOUBLE_EQ(s.command.vx, 0.05);
  EXPECT_EQ(mux.select(0.0).name(), "follower");  // the /clock catches up: no second reset
  EXPECT_EQ(mux.clockResets(), 1u);
  // The new timeline reaches the old stamps: nothing of the old one comes back.
  EXPECT_EQ(mux.select(30.03).name(), "none");
}

TEST(CommandMuxStamped, UnstampedIgnoresLead)
{
  // Not stamped: max_lead does not apply (inputs are timed on arrival; any step back is a reset).
  quadruped_assist::MuxConfig c = stampedConfig();
  c.stamped = false;
  CommandMux mux({{"a", 1, 0.5}}, c);
  EXPECT_DOUBLE_EQ(mux.plainTime(2.0), 2.0);
  EXPECT_FALSE(mux.set(0, 2.1, Command{0.1, 0.0, 0.0}, 2.0));  // timed after its arrival: rejected
  ASSERT_TRUE(mux.set(0, 2.0, Command{0.1, 0.0, 0.0}));
  EXPECT_EQ(mux.select(1.99).name(), "none");  // the clock went back 10 ms
  EXPECT_EQ(mux.clockResets(), 1u);
}

TEST(CommandMuxStamped, ValidatesConfig)
{
  quadruped_assist::MuxConfig c = stampedConfig();
  EXPECT_NO_THROW(CommandMux({{"a", 1, 0.5}}, c));
  c.max_lead = 0.01;  // below twist_delay: its own plain inputs would be rejected
  EXPECT_THROW(CommandMux({{"a", 1, 0.5}}, c), std::invalid_argument);
  c = stampedConfig();
  c.twist_delay = -0.01;
  EXPECT_THROW(CommandMux({{"a", 1, 0.5}}, c), std::invalid_argument);
  c = stampedConfig();
  c.max_lead = std::numeric_limits<double>::infinity();
  EXPECT_THROW(CommandMux({{"a", 1, 0.5}}, c), std::invalid_argument);
  c = stampedConfig();
  c.twist_delay = std::nan("");
  EXPECT_THROW(CommandMux({{"a", 1, 0.5}}, c), std::invalid_argument);
}
