#include <gtest/gtest.h>

#include <stdexcept>

#include "quadruped_gait/phase_generator.h"
#include "test_helpers.h"

using quadruped_gait::GaitPattern;
using quadruped_gait::PhaseGenerator;
using quadruped_gait::wrapUnit;
using quadruped_gait::test::trot;
using quadruped_gait::test::walk;

TEST(PhaseGenerator, PhaseWrapsEveryPeriod)
{
  PhaseGenerator g(0.5, trot());
  g.start(10.0);
  g.update(10.125);
  EXPECT_NEAR(g.phase(), 0.25, 1e-12);
  EXPECT_TRUE(g.update(10.6));  // boundary crossed
  EXPECT_NEAR(g.phase(), 0.2, 1e-9);
  EXPECT_FALSE(g.update(10.7));
  EXPECT_NEAR(g.phase(), 0.4, 1e-9);
  // A long gap skips whole cycles and stays in [0, 1).
  g.update(20.05);
  EXPECT_NEAR(g.phase(), 0.1, 1e-9);
  EXPECT_GE(g.phase(), 0.0);
  EXPECT_LT(g.phase(), 1.0);
}

TEST(PhaseGenerator, OffsetsAndStance)
{
  PhaseGenerator g(0.5, trot());
  g.start(0.0);
  g.update(0.2);  // phi = 0.4
  EXPECT_NEAR(g.legPhase(0), 0.4, 1e-12);
  EXPECT_NEAR(g.legPhase(1), 0.9, 1e-12);
  EXPECT_NEAR(g.legPhase(2), 0.9, 1e-12);
  EXPECT_NEAR(g.legPhase(3), 0.4, 1e-12);
  EXPECT_TRUE(g.inStance(0));
  EXPECT_FALSE(g.inStance(1));
  EXPECT_FALSE(g.inStance(2));
  EXPECT_TRUE(g.inStance(3));
  EXPECT_NEAR(g.swingPhase(1), (0.9 - 0.6) / 0.4, 1e-12);  // eq. 4
  g.update(0.35);                                          // phi = 0.7: fl, br wrap to 0.2 (eq. 2)
  EXPECT_NEAR(g.legPhase(1), 0.2, 1e-12);
  EXPECT_TRUE(g.inStance(1));
  EXPECT_FALSE(g.inStance(0));
  EXPECT_NEAR(g.swingDuration(), 0.2, 1e-12);  // eq. 5
}

TEST(PhaseGenerator, WrapUnit)
{
  EXPECT_DOUBLE_EQ(wrapUnit(1.0), 0.0);
  EXPECT_NEAR(wrapUnit(1.25), 0.25, 1e-12);
  EXPECT_NEAR(wrapUnit(-0.25), 0.75, 1e-12);
  EXPECT_LT(wrapUnit(-1e-18), 1.0);
}

TEST(PhaseGenerator, ChangesWaitForCycleBoundary)
{
  PhaseGenerator g(0.5, trot());
  g.start(0.0);
  g.update(0.1);
  g.requestPeriod(1.0);
  g.requestPattern(walk());
  g.update(0.4);
  EXPECT_DOUBLE_EQ(g.period(), 0.5);
  EXPECT_EQ(g.pattern().name, "trot");
  EXPECT_NEAR(g.phase(), 0.8, 1e-12);
  EXPECT_TRUE(g.update(0.6));  // boundary at 0.5, new period from there
  EXPECT_DOUBLE_EQ(g.period(), 1.0);
  EXPECT_EQ(g.pattern().name, "walk");
  EXPECT_NEAR(g.phase(), 0.1, 1e-12);
  EXPECT_NEAR(g.legPhase(2), 0.85, 1e-12);
}

TEST(PhaseGenerator, TimeGoingBackRestarts)
{
  PhaseGenerator g(0.5, trot());
  g.start(5.0);
  g.update(5.2);
  g.update(1.0);
  EXPECT_DOUBLE_EQ(g.phase(), 0.0);
  g.update(1.1);
  EXPECT_NEAR(g.phase(), 0.2, 1e-12);
}

TEST(PhaseGenerator, RejectsBadPatterns)
{
  GaitPattern p = trot();
  p.duty_factor = 1.0;
  EXPECT_THROW(PhaseGenerator(0.5, p), std::invalid_argument);
  p = trot();
  p.offsets[2] = 1.0;
  EXPECT_THROW(PhaseGenerator(0.5, p), std::invalid_argument);
  p.offsets[2] = std::nan("");
  EXPECT_THROW(PhaseGenerator(0.5, p), std::invalid_argument);
  EXPECT_THROW(PhaseGenerator(0.0, trot()), std::invalid_argument);
  EXPECT_THROW(PhaseGenerator(std::numeric_limits<double>::infinity(), trot()), std::invalid_argument);
}
