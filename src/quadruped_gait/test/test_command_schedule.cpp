#include <gtest/gtest.h>

#include <limits>

#include "quadruped_gait/command_schedule.h"

using quadruped_gait::CommandSchedule;
using quadruped_gait::StampedCommand;

namespace
{
StampedCommand cmd(double stamp, double vx)
{
  StampedCommand c;
  c.stamp = stamp;
  c.vx = vx;
  return c;
}
}  // namespace

TEST(CommandSchedule, AppliesByStampNotByArrival)
{
  CommandSchedule s;
  // A profile sent ahead of time, out of order: each command becomes due at its stamp.
  ASSERT_TRUE(s.add(cmd(2.0, 0.2), 0.0));
  ASSERT_TRUE(s.add(cmd(1.0, 0.1), 0.0));
  ASSERT_TRUE(s.add(cmd(3.0, 0.0), 0.0));
  EXPECT_TRUE(s.due(0.9999).empty());
  const auto a = s.due(1.0);  // the first cycle with stamp >= 1.0
  ASSERT_EQ(a.size(), 1u);
  EXPECT_DOUBLE_EQ(a[0].vx, 0.1);
  EXPECT_TRUE(s.due(1.5).empty());
  const auto b = s.due(10.0);  // a gap: both due, oldest first
  ASSERT_EQ(b.size(), 2u);
  EXPECT_DOUBLE_EQ(b[0].stamp, 2.0);
  EXPECT_DOUBLE_EQ(b[1].stamp, 3.0);
  EXPECT_EQ(s.pending(), 0u);
  EXPECT_EQ(s.received(), 3u);
  EXPECT_EQ(s.late(), 0u);
}

TEST(CommandSchedule, SameStampKeepsArrivalOrder)
{
  CommandSchedule s;
  s.add(cmd(1.0, 0.1), 0.0);
  s.add(cmd(1.0, 0.2), 0.0);
  const auto d = s.due(1.0);
  ASSERT_EQ(d.size(), 2u);
  EXPECT_DOUBLE_EQ(d[0].vx, 0.1);
  EXPECT_DOUBLE_EQ(d[1].vx, 0.2);
}

TEST(CommandSchedule, LateCommandIsCountedAndAppliesNext)
{
  CommandSchedule s;
  ASSERT_TRUE(s.add(cmd(0.5, 0.1), 1.0));  // stamp before the last cycle run
  EXPECT_EQ(s.late(), 1u);
  EXPECT_EQ(s.due(1.0033).size(), 1u);
}

TEST(CommandSchedule, RejectsNonFinite)
{
  CommandSchedule s;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(s.add(cmd(nan, 0.1), 0.0));
  EXPECT_FALSE(s.add(cmd(1.0, std::numeric_limits<double>::infinity()), 0.0));
  EXPECT_EQ(s.rejected(), 2u);
  EXPECT_EQ(s.pending(), 0u);
}

TEST(CommandSchedule, ClearDropsPending)
{
  CommandSchedule s;
  s.add(cmd(5.0, 0.1), 0.0);
  s.clear();
  EXPECT_TRUE(s.due(10.0).empty());
}
