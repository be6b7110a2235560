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
