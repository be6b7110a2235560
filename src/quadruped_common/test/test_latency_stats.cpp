#include "quadruped_common/latency_stats.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

using quadruped_common::LatencyStats;

TEST(LatencyStats, NearestRankPercentiles)
{
  LatencyStats s(1000);
  EXPECT_TRUE(std::isnan(s.percentile(50.0)));
  for (int i = 100; i >= 1; --i)  // 1..100 in any order
    s.add(i * 1e-3);
  EXPECT_DOUBLE_EQ(s.percentile(50.0), 0.050);
  EXPECT_DOUBLE_EQ(s.percentile(99.0), 0.099);
  EXPECT_DOUBLE_EQ(s.percentile(100.0), 0.100);
  EXPECT_DOUBLE_EQ(s.percentile(0.0), 0.001);
  EXPECT_DOUBLE_EQ(s.max(), 0.100);
  EXPECT_EQ(s.total(), 100u);
}

TEST(LatencyStats, KeepsTheLastWindowAndRejectsNonFinite)
{
  LatencyStats s(10);
  for (int i = 0; i < 25; ++i)
    s.add(i);
  s.add(std::numeric_limits<double>::quiet_NaN());
  s.add(std::numeric_limits<double>::infinity());
  EXPECT_EQ(s.size(), 10u);
  EXPECT_EQ(s.total(), 25u);
  EXPECT_EQ(s.rejected(), 2u);
  EXPECT_DOUBLE_EQ(s.percentile(0.0), 15.0);  // 15..24 kept
  EXPECT_DOUBLE_EQ(s.max(), 24.0);
  s.clear();
  EXPECT_EQ(s.size(), 0u);
  EXPECT_THROW(LatencyStats(0), std::invalid_argument);
}
