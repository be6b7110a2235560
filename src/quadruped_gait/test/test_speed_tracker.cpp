// Speed tracking (outer loop on the stance stroke) and the period schedule: the core alone on a synthetic plant
// whose stance feet move g times the stroke (a gain error), and inside GaitController on a plant whose measured
// feet cover g times the commanded excursion from the nominal stance.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "quadruped_gait/gait_controller.h"
#include "quadruped_gait/speed_tracker.h"
#include "test_helpers.h"

using namespace quadruped_gait;  // NOLINT
using test::kDt;

namespace
{
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

SpeedTrackingParams trackingParams()
{
  SpeedTrackingParams p;
  p.enable = true;
  p.filter_time = 0.5;
  p.integral_time = 2.0;
  p.max_correction = 0.4;
  p.max_reduction = 0.2;
  p.min_speed = 0.03;
  p.stance_margin = 0.1;
  p.slip_gate = 0.1;
  return p;
}

// Two diagonal stance feet on the ground; the body moves g times the stroke the tracker asks for and turns at w.
struct Plant
{
  double gain = 1.0;
  double w = 0.0;
  std::array<Eigen::Vector3d, kLegs> feet{Eigen::Vector3d(0.09, -0.09, -0.14), Eigen::Vector3d(0.09, 0.09, -0.14),
                                          Eigen::Vector3d(-0.09, -0.09, -0.14), Eigen::Vector3d(-0.09, 0.09, -0.14)};
  std::array<bool, kLegs> use{true, false, false, true};  // fr, bl

  void step(SpeedTracker& tracker, const Eigen::Vector2d& cmd, double dt)
  {
    const Eigen::Vector2d v = gain * tracker.stroke(cmd);
    for (Eigen::Vector3d& p : feet)
    {
      // A foot fixed on the ground seen from the moving, turning body: p' = -v - w x p.
      const Eigen::Vector2d dp = -v - w * Eigen::Vector2d(-p.y(), p.x());
      p.head<2>() += dp * dt;
    }
    tracker.update(dt, cmd, w, feet, use);
  }
  void run(SpeedTracker& tracker, const Eigen::Vector2d& cmd, double seconds)
  {
    for (int k = 0; k < static_cast<int>(seconds / kDt); ++k)
      step(tracker, cmd, kDt);
  }
};
}  // namespace

TEST(SpeedTracker, ConvergesOnAPlantWithAGainError)
{
  SpeedTracker tracker(trackingParams());
  Plant plant;
  plant.gain = 0.85;  // the robot does 85 % of its stroke
  const Eigen::Vector2d cmd(0.2, 0.0);
  plant.run(tracker, cmd, 30.0);
  EXPECT_NEAR(tracker.correction(), 1.0 / 0.85 - 1.0, 1e-3);
  EXPECT_NEAR(tracker.estimate().x(), 0.2, 1e-3);  // the body now does the command
  EXPECT_NEAR((plant.gain * tracker.stroke(cmd)).x(), 0.2, 2e-4);
  EXPECT_FALSE(tracker.saturated());
  EXPECT_EQ(tracker.rejectedSamples(), 0u);
}

TEST(SpeedTracker, ConvergesSidewaysAndBackwards)
{
  for (const Eigen::Vector2d& cmd :
       {Eigen::Vector2d(-0.1, 0.0), Eigen::Vector2d(0.0, 0.05), Eigen::Vector2d(0.1, 0.05)})
  {
    SpeedTracker tracker(trackingParams());
    Plant plant;
    plant.gain = 0.9;
    plant.run(tracker, cmd, 30.0);
    EXPECT_NEAR(tracker.correction(), 1.0 / 0.9 - 1.0, 1e-3) << cmd.transpose();
  }
}

TEST(SpeedTracker, TurningIsNotASpeedError)
{
  // A turn moves the feet in base_link (w x p) although the body does not translate: no correction.
  SpeedTracker tracker(trackingParams());
  Plant plant;
  plant.w = 0.5;
  plant.run(tracker, Eigen::Vector2d(0.1, 0.0), 10.0);
  // Uncompensated, w |p| = 0.064 m/s per foot would read as a 64 % error; what is left is the plant's Euler step.
  EXPECT_NEAR(tracker.correction(), 0.0, 2e-3);
}

TEST(SpeedTracker, OvershootLowersTheStroke)
{
  SpeedTracker tracker(trackingParams());
  Plant plant;
  plant.gain = 1.1;
  plant.run(tracker, Eigen::Vector2d(0.15, 0.0), 30.0);
  EXPECT_NEAR(tracker.correction(), 1.0 / 1.1 - 1.0, 1e-3);
}

TEST(SpeedTracker, NoReductionAllowedKeepsTheCommandAsTheFloor)
{
  // The shipped setting (max_reduction 0): an over-reading estimate (slip) cannot shorten the stroke.
  SpeedTrackingParams p = trackingParams();
  p.max_reduction = 0.0;
  SpeedTracker tracker(p);
  Plant plant;
  plant.gain = 1.3;
  plant.run(tracker, Eigen::Vector2d(0.05, 0.0), 20.0);
  EXPECT_EQ(tracker.correction(), 0.0);
  EXPECT_TRUE(tracker.saturated());
  plant.gain = 0.9;  // and it corrects upwards as soon as the filtered estimate falls below the command
  plant.run(tracker, Eigen::Vector2d(0.05, 0.0), 2.0);
  EXPECT_GT(tracker.correction(), 0.0);
  EXPECT_FALSE(tracker.saturated());
}

TEST(SpeedTracker, BoundedAndNoWindup)
{
  SpeedTracker tracker(trackingParams());
  Plant plant;
  plant.gain = 0.5;  // would need c = 1: beyond the bound
  const Eigen::Vector2d cmd(0.2, 0.0);
  plant.run(tracker, cmd, 60.0);
  EXPECT_DOUBLE_EQ(tracker.correction(), 0.4);
  EXPECT_TRUE(tracker.saturated());
  // The plant recovers (slip over, say): the gain leaves the bound at once instead of unwinding a minute of
  // integral, and settles where it should.
  plant.gain = 0.95;
  plant.run(tracker, cmd, 1.0);
  EXPECT_LT(tracker.correction(), 0.4);
  plant.run(tracker, cmd, 40.0);
  EXPECT_NEAR(tracker.correction(), 1.0 / 0.95 - 1.0, 1e-3);
}

TEST(SpeedTracker, FeetThatDoNotMoveAtAllCannotDriveTheStrokePastTheBound)
{
  // Stance feet measured motionless (stuck reading, or the body dragged): the error is 100 %, clipped, and the
  // correction stops at its bound.
  SpeedTracker tracker(trackingParams());
  Plant plant;
  plant.gain = 0.0;
  plant.run(tracker, Eigen::Vector2d(0.3, 0.0), 30.0);
  EXPECT_DOUBLE_EQ(tracker.correction(), 0.4);
  EXPECT_TRUE(std::isfinite(tracker.estimate().x()));
}

TEST(SpeedTracker, ResetForgetsEverything)
{
  SpeedTracker tracker(trackingParams());
  Plant plant;
  plant.gain = 0.85;
  plant.run(tracker, Eigen::Vector2d(0.2, 0.0), 10.0);
  ASSERT_GT(tracker.correction(), 0.05);
  tracker.reset();
  EXPECT_EQ(tracker.correction(), 0.0);
  EXPECT_FALSE(tracker.estimateValid());
  EXPECT_EQ(tracker.estimate(), Eigen::Vector2d::Zero());
  EXPECT_EQ(tracker.stroke(Eigen::Vector2d(0.2, 0.1)), Eigen::Vector2d(0.2, 0.1));
}

TEST(SpeedTracker, NaNInputsLearnNothing)
{
  SpeedTracker tracker(trackingParams());
  Plant plant;
  plant.gain = 0.85;
  const Eigen::Vector2d cmd(0.2, 0.0);
  plant.run(tracker, cmd, 5.0);
  const double c = tracker.correction();
  const Eigen::Vector2d est = tracker.estimate();
  std::array<Eigen::Vector3d, kLegs> nan_feet;
  nan_feet.fill(Eigen::Vector3d(kNaN, 0.0, 0.0));
  tracker.update(kDt, cmd, 0.0, nan_feet, plant.use);  // unknown feet: no sample
  EXPECT_EQ(tracker.correction(), c);
  tracker.update(kNaN, cmd, 0.0, plant.feet, plant.use);
  tracker.update(kDt, Eigen::Vector2d(kNaN, 0.0), 0.0, plant.feet, plant.use);
  tracker.update(kDt, cmd, std::numeric_limits<double>::infinity(), plant.feet, plant.use);
  EXPECT_EQ(tracker.rejectedSamples(), 3u);
  EXPECT_EQ(tracker.correction(), c);
  EXPECT_EQ(tracker.estimate(), est);
  // One foot NaN, the other fine: the fine one alone keeps the estimate going, without a jump.
  plant.feet[0].x() = kNaN;
  plant.run(tracker, cmd, 0.5);
  EXPECT_TRUE(std::isfinite(tracker.correction()));
  EXPECT_GT(tracker.correction(), c);
  EXPECT_TRUE(tracker.estimate().allFinite());
}

TEST(SpeedTracker, DisagreeingStanceFeetAreASlipAndDropped)
{
  SpeedTracker tracker(trackingParams());
  Plant plant;
  plant.gain = 0.85;
  const Eigen::Vector2d cmd(0.2, 0.0);
  plant.run(tracker, cmd, 5.0);
  const double c = tracker.correction();
  // fr slides back at 0.5 m/s relative to bl for 0.2 s.
  for (int k = 0; k < 60; ++k)
  {
    plant.feet[0].x() -= 0.5 * kDt;
    plant.step(tracker, cmd, kDt);
  }
  EXPECT_EQ(tracker.correction(), c);
  EXPECT_EQ(tracker.rejectedSamples(), 60u);
}

TEST(SpeedTracker, NothingIntegratedBelowMinSpeedOrWhenDisabled)
{
  SpeedTracker slow(trackingParams());
  Plant plant;
  plant.gain = 0.5;
  plant.run(slow, Eigen::Vector2d(0.02, 0.0), 10.0);
  EXPECT_EQ(slow.correction(), 0.0);

  SpeedTrackingParams off = trackingParams();
  off.enable = false;
  SpeedTracker disabled(off);
  Plant plant2;
  plant2.gain = 0.5;
  plant2.run(disabled, Eigen::Vector2d(0.2, 0.0), 10.0);
  EXPECT_EQ(disabled.correction(), 0.0);
  EXPECT_EQ(disabled.stroke(Eigen::Vector2d(0.2, 0.0)), Eigen::Vector2d(0.2, 0.0));
  EXPECT_NEAR(disabled.estimate().x(), 0.1, 1e-3);  // the estimate still runs (diagnostics)
}

TEST(SpeedTracker, BadParametersRejected)
{
  auto bad = [](auto change) {
    SpeedTrackingParams p = trackingParams();
    change(p);
    return p;
  };
  EXPECT_THROW(SpeedTracker(bad([](SpeedTrackingParams& p) {
                 p.filter_time = 0.0;
               })),
               std::invalid_argument);
  EXPECT_THROW(SpeedTracker(bad([](SpeedTrackingParams& p) {
                 p.integral_time = kNaN;
               })),
               std::invalid_argument);
  EXPECT_THROW(SpeedTracker(bad([](SpeedTrackingParams& p) {
                 p.max_correction = 1.5;
               })),
               std::invalid_argument);
  EXPECT_THROW(SpeedTracker(bad([](SpeedTrackingParams& p) {
                 p.min_speed = -0.1;
               })),
               std::invalid_argument);
  EXPECT_THROW(SpeedTracker(bad([](SpeedTrackingParams& p) {
                 p.stance_margin = 0.5;
               })),
               std::invalid_argument);
  EXPECT_THROW(SpeedTracker(bad([](SpeedTrackingParams& p) {
                 p.slip_gate = 0.0;
               })),
               std::invalid_argument);
}

TEST(PeriodSchedule, TableOnePeriodAtLowSpeedShorterAtHighSpeed)
{
  PeriodScheduleParams p;
  p.enable = true;
  p.speed_low = 0.15;
  p.speed_high = 0.30;
  p.period_ratio = 0.8;
  EXPECT_EQ(scheduledPeriod(p, 0.5, 0.0), 0.5);
  EXPECT_EQ(scheduledPeriod(p, 0.5, 0.10), 0.5);
  EXPECT_EQ(scheduledPeriod(p, 0.5, 0.15), 0.5);
  EXPECT_NEAR(scheduledPeriod(p, 0.5, 0.225), 0.45, 1e-12);
  EXPECT_NEAR(scheduledPeriod(p, 0.5, 0.30), 0.4, 1e-12);
  EXPECT_NEAR(scheduledPeriod(p, 0.5, 1.0), 0.4, 1e-12);
  EXPECT_EQ(scheduledPeriod(p, 0.5, kNaN), 0.5);
  p.enable = false;
  EXPECT_EQ(scheduledPeriod(p, 0.5, 0.3), 0.5);
  p.speed_high = 0.1;
  EXPECT_THROW(validatePeriodScheduleParams(p), std::invalid_argument);
  p.speed_high = 0.3;
  p.period_ratio = 0.0;
  EXPECT_THROW(validatePeriodScheduleParams(p), std::invalid_argument);
}

namespace
{
// GaitController on a plant whose measured feet cover `gain` times the commanded excursion from the nominal stance
// (identity FK: the "joints" are the foot positions).
struct ControllerRun
{
  GaitController gait;
  double gain;
  double t = 0.0;
  LegJoints measured{};

  ControllerRun(const GaitParams& p, double g) : gait(p, test::identityFk()), gain(g)
  {
    for (std::size_t i = 0; i < kLegs; ++i)
      measured[i] = gait.nominalFoot(i);
  }
  void run(double seconds, double vx)
  {
    for (int k = 0; k < static_cast<int>(seconds / kDt); ++k, t += kDt)
    {
      gait.setCommand(t, vx, 0.0, 0.0);
      const auto out = gait.update(t, &measured);
      ASSERT_TRUE(out);
      for (std::size_t i = 0; i < kLegs; ++i)
      {
        const Eigen::Vector3d nominal = gait.nominalFoot(i);
        measured[i] = nominal + gain * (out->position[i] - nominal);
      }
    }
  }
};
}  // namespace

TEST(SpeedTracking, GaitControllerLearnsTheGainAndResetsOnStop)
{
  GaitParams p = test::params();
  p.heading_correction = false;
  p.speed_tracking = trackingParams();
  ControllerRun r(p, 0.85);
  r.run(2.0, 0.0);  // stand up
  r.run(30.0, 0.2);
  ASSERT_EQ(r.gait.mode(), Mode::kWalking);
  EXPECT_NEAR(r.gait.speedTracker().correction(), 1.0 / 0.85 - 1.0, 0.01);
  EXPECT_NEAR(r.gait.speedTracker().estimate().x(), 0.2, 0.01);
  // The stance targets now move at (1 + c) x 0.2 m/s.
  const auto before = *r.gait.lastTargets();
  r.run(kDt, 0.2);
  const auto after = *r.gait.lastTargets();
  for (std::size_t i = 0; i < kLegs; ++i)
  {
    const double phi = after.phase[i];
    if (phi > 0.05 && phi < 0.55)  // mid stance, both cycles
    {
      EXPECT_NEAR((before.position[i].x() - after.position[i].x()) / kDt,
                  (1.0 + r.gait.speedTracker().correction()) * 0.2, 1e-6);
    }
  }
  r.run(3.0, 0.0);  // stop
  EXPECT_EQ(r.gait.mode(), Mode::kStanding);
  EXPECT_EQ(r.gait.speedTracker().correction(), 0.0);
}

TEST(SpeedTracking, OffLeavesTheGaitAsBefore)
{
  GaitParams p = test::params();
  p.heading_correction = false;
  ControllerRun plain(p, 0.85);  // defaults: tracking and schedule off
  p.speed_tracking = trackingParams();
  p.speed_tracking.enable = false;
  ControllerRun off(p, 0.85);
  plain.run(2.0, 0.0);
  off.run(2.0, 0.0);
  for (int k = 0; k < 3000; ++k)
  {
    plain.run(kDt, 0.2);
    off.run(kDt, 0.2);
    for (std::size_t i = 0; i < kLegs; ++i)
      ASSERT_EQ(plain.gait.lastTargets()->position[i], off.gait.lastTargets()->position[i]);
  }
  EXPECT_EQ(off.gait.speedTracker().correction(), 0.0);
  EXPECT_EQ(off.gait.phaseGenerator().period(), 0.5);
}

TEST(SpeedTracking, PeriodScheduleShortensTheCycleAtSpeed)
{
  GaitParams p = test::params();
  p.heading_correction = false;
  p.period_schedule.enable = true;
  p.period_schedule.speed_low = 0.15;
  p.period_schedule.speed_high = 0.30;
  p.period_schedule.period_ratio = 0.8;
  ControllerRun r(p, 1.0);
  r.run(2.0, 0.0);
  r.run(3.0, 0.1);
  EXPECT_EQ(r.gait.phaseGenerator().period(), 0.5);  // Table 1 at 0.1 m/s
  r.run(3.0, 0.3);
  EXPECT_NEAR(r.gait.phaseGenerator().period(), 0.4, 1e-12);
  r.run(3.0, 0.1);
  EXPECT_EQ(r.gait.phaseGenerator().period(), 0.5);
}
