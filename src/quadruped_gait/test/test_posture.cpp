// Posture and sway control (posture.h): level and slope references, the COM shift toward the support line,
// bounds, NaN inputs, reset; and its use by the GaitController.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "quadruped_gait/posture.h"
#include "test_helpers.h"

namespace quadruped_gait
{
namespace
{
constexpr double kDeg = M_PI / 180.0;
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

PostureParams postureParams(PostureMode mode)
{
  PostureParams p;
  p.enable = true;
  p.mode = mode;
  p.attitude_gain = 1.0;
  p.attitude_integral_gain = 0.0;
  p.max_correction = 0.2;
  p.max_rate = 100.0;  // no rate limit in the static cases
  p.ground_time_constant = 0.5;
  p.com_gain = 0.0;
  p.com_time_constant = 0.05;
  p.max_shift = 0.015;
  p.max_offset = 0.05;
  return p;
}

// Four feet at the nominal stance in base_link, all in stance, phase 0.
PostureInput standing()
{
  PostureInput in;
  const double x[kLegs] = {0.09, 0.09, -0.09, -0.09};
  const double y[kLegs] = {-0.09, 0.09, -0.09, 0.09};
  for (std::size_t i = 0; i < kLegs; ++i)
  {
    in.planned[i] = Eigen::Vector3d(x[i], y[i], -0.14);
    in.measured[i] = in.planned[i];
    in.in_stance[i] = true;
    in.phase[i] = 0.0;
  }
  in.attitude_valid = true;
  in.active = true;
  return in;
}

// The measured stance feet of a body with attitude (roll, pitch) standing on ground of slope (ground_roll,
// ground_pitch) (as a parallel body's attitude): the feet lie in that plane, seen from the body.
void setGround(PostureInput& in, double roll, double pitch, double ground_roll, double ground_pitch)
{
  const Eigen::Matrix3d body =
      (Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) * Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
          .toRotationMatrix();
  const Eigen::Vector3d normal = Eigen::AngleAxisd(ground_pitch, Eigen::Vector3d::UnitY()) *
                                 (Eigen::AngleAxisd(ground_roll, Eigen::Vector3d::UnitX()) * Eigen::Vector3d::UnitZ());
  const Eigen::Vector3d n_body = body.transpose() * normal;
  for (std::size_t i = 0; i < kLegs; ++i)
  {
    // Plane through (0, 0, -0.14) in base_link with normal n_body: z from x, y.
    Eigen::Vector3d& f = in.measured[i];
    f.z() = -0.14 - (n_body.x() * f.x() + n_body.y() * f.y()) / n_body.z();
  }
  in.roll = roll;
  in.pitch = pitch;
}

std::array<Eigen::Vector3d, kLegs> run(Posture& posture, const PostureInput& in, double& t, int cycles)
{
  std::array<Eigen::Vector3d, kLegs> out{};
  for (int k = 0; k < cycles; ++k, t += test::kDt)
    out = posture.update(t, in);
  return out;
}

TEST(Posture, DisabledOrInactiveGivesZero)
{
  PostureParams p = postureParams(PostureMode::kLevel);
  p.enable = false;
  Posture off(p);
  PostureInput in = standing();
  setGround(in, 5 * kDeg, 3 * kDeg, 0.0, 0.0);
  for (const Eigen::Vector3d& d : off.update(0.0, in))
    EXPECT_EQ(d, Eigen::Vector3d::Zero());
  Posture on(postureParams(PostureMode::kLevel));
  in.active = false;
  for (const Eigen::Vector3d& d : on.update(0.0, in))
    EXPECT_EQ(d, Eigen::Vector3d::Zero());
}

TEST(Posture, LevelModeTurnsFeetAgainstBodyTiltOnFlatGround)
{
  // Body rolled 4 deg (left side up) and pitched 3 deg (nose down) on flat ground: level mode lowers the right and
  // front feet (extends those legs) and raises the left and rear ones by the rotation of the feet by the error.
  Posture posture(postureParams(PostureMode::kLevel));
  PostureInput in = standing();
  const double roll = 4 * kDeg;
  const double pitch = 3 * kDeg;
  setGround(in, roll, pitch, 0.0, 0.0);
  double t = 0.0;
  const auto out = run(posture, in, t, 10);
  const Eigen::Matrix3d rot =
      (Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()))
          .toRotationMatrix();
  for (std::size_t i = 0; i < kLegs; ++i)
  {
    const Eigen::Vector3d expected = rot * in.planned[i] - in.planned[i];
    EXPECT_NEAR((out[i] - expected).norm(), 0.0, 1e-12) << "leg " << i;
    // Small angles: dz = y e_roll - x e_pitch (+ z (cos - 1) terms of 0.5 mm here).
    EXPECT_NEAR(out[i].z(), in.planned[i].y() * roll - in.planned[i].x() * pitch, 1e-3);
  }
  EXPECT_LT(out[0].z(), 0.0);  // fr: front right goes down
  EXPECT_GT(out[3].z(), 0.0);  // bl: rear left goes up
  EXPECT_NEAR(posture.referenceRoll(), 0.0, 1e-12);
  EXPECT_NEAR(posture.correction().x(), roll, 1e-12);
  EXPECT_NEAR(posture.correction().y(), pitch, 1e-12);
}

TEST(Posture, GroundSlopeEstimatedFromStanceFeet)
{
  // Level body on a ground rising 5 deg forward and 2 deg to the left: a body parallel to it is pitched nose up
  // (-5 deg) and rolled left side up (+2 deg).
  Posture posture(postureParams(PostureMode::kSlope));
  PostureInput in = standing();
  setGround(in, 0.0, 0.0, 2 * kDeg, -5 * kDeg);
  double t = 0.0;
  run(posture, in, t, 1);
  ASSERT_TRUE(posture.groundKnown());
  EXPECT_NEAR(posture.groundRoll(), 2 * kDeg, 1e-9);
  EXPECT_NEAR(posture.groundPitch(), -5 * kDeg, 1e-9);
  // The same ground seen from a tilted body gives the same slope.
  Posture tilted(postureParams(PostureMode::kSlope));
  setGround(in, -3 * kDeg, 4 * kDeg, 2 * kDeg, -5 * kDeg);
  run(tilted, in, t, 1);
  EXPECT_NEAR(tilted.groundRoll(), 2 * kDeg, 1e-9);
  EXPECT_NEAR(tilted.groundPitch(), -5 * kDeg, 1e-9);
}

TEST(Posture, SlopeModeKeepsBodyParallelToGround)
{
  // On a 5 deg uphill a level body is off by 5 deg in slope mode (it should pitch nose up): the front feet go down
  // in base_link (the front legs extend); a body already parallel gets no correction; level mode levels it instead.
  const double slope = -5 * kDeg;
  Posture posture(postureParams(PostureMode::kSlope));
  PostureInput in = standing();
  setGround(in, 0.0, 0.0, 0.0, slope);
  double t = 0.0;
  auto out = run(posture, in, t, 5);
  EXPECT_NEAR(posture.referencePitch(), slope, 1e-9);
  EXPECT_NEAR(posture.correction().y(), -slope, 1e-9);
  EXPECT_LT(out[0].z(), -0.004);  // fr down by about 0.09 tan 5 deg = 7.9 mm
  EXPECT_NEAR(out[0].z(), -0.09 * (-slope), 1e-3);
  EXPECT_NEAR(out[2].z(), 0.09 * (-slope), 1e-3);  // br up

  Posture parallel(postureParams(PostureMode::kSlope));
  setGround(in, 0.0, slope, 0.0, slope);
  out = run(parallel, in, t, 5);
  for (const Eigen::Vector3d& d : out)
    EXPECT_NEAR(d.norm(), 0.0, 1e-9);

  Posture level(postureParams(PostureMode::kLevel));
  out = run(level, in, t, 5);
  EXPECT_NEAR(level.correction().y(), slope, 1e-12);  // turns the nose back down to level
  EXPECT_GT(out[0].z(), 0.004);                       // the front legs shorten
}

TEST(Posture, GroundEstimateLowPassedAndNeedsThreeFeet)
{
  Posture posture(postureParams(PostureMode::kSlope));
  PostureInput in = standing();
  setGround(in, 0.0, 0.0, 0.0, 0.0);
  double t = 0.0;
  run(posture, in, t, 1);
  // Only a diagonal pair in stance: the plane is unknown, the estimate is kept.
  in.in_stance = {true, false, false, true};
  setGround(in, 0.0, 0.0, 0.0, -5 * kDeg);
  run(posture, in, t, 10);
  EXPECT_NEAR(posture.groundPitch(), 0.0, 1e-12);
  // Four feet again: first-order approach with ground_time_constant (0.5 s).
  in.in_stance = {true, true, true, true};
  run(posture, in, t, static_cast<int>(std::round(0.5 / test::kDt)));
  EXPECT_NEAR(posture.groundPitch(), -5 * kDeg * (1.0 - std::exp(-1.0)), 0.3 * kDeg);
}

TEST(Posture, IntegralGrowsWithSteadyErrorBounded)
{
  // kp 0.5 answers half the error at once; ki adds ki e per second while the error stays (it would remove a
  // steady error in closed loop), bounded by max_correction. (The first cycle has dt 0: no correction yet.)
  PostureParams p = postureParams(PostureMode::kLevel);
  p.attitude_gain = 0.5;
  p.attitude_integral_gain = 2.0;
  Posture posture(p);
  PostureInput in = standing();
  setGround(in, 0.0, 3 * kDeg, 0.0, 0.0);
  double t = 0.0;
  run(posture, in, t, 2);
  EXPECT_NEAR(posture.correction().y(), 1.5 * kDeg + 2.0 * test::kDt * 3 * kDeg, 1e-9);
  run(posture, in, t, 300);
  EXPECT_GT(posture.correction().y(), 3 * kDeg);  // the integral keeps growing while the (unchanged) error stays
  run(posture, in, t, 3000);
  EXPECT_NEAR(posture.correction().y(), p.max_correction, 1e-12);
}

TEST(Posture, OutputBounded)
{
  // A huge tilt: u clamped to max_correction, each foot's offset to max_offset; the COM shift to max_shift.
  PostureParams p = postureParams(PostureMode::kLevel);
  p.max_correction = 0.1;
  p.max_offset = 0.01;
  p.attitude_gain = 5.0;
  Posture posture(p);
  PostureInput in = standing();
  setGround(in, 0.4, -0.4, 0.0, 0.0);
  double t = 0.0;
  const auto out = run(posture, in, t, 20);
  EXPECT_NEAR(posture.correction().x(), 0.1, 1e-12);
  EXPECT_NEAR(posture.correction().y(), -0.1, 1e-12);
  for (const Eigen::Vector3d& d : out)
    EXPECT_LE(d.norm(), 0.01 + 1e-12);

  // Rate limit: one cycle moves u by max_rate dt at most.
  PostureParams r = postureParams(PostureMode::kLevel);
  r.max_rate = 1.0;
  Posture slow(r);
  setGround(in, 0.1, 0.0, 0.0, 0.0);
  slow.update(0.0, in);
  slow.update(0.01, in);
  EXPECT_NEAR(slow.correction().x(), 0.01, 1e-12);
}

TEST(Posture, ComShiftTowardSupportLine)
{
  // Trot, fr + bl in stance, both 2 cm ahead of nominal (just touched down at 0.15 m/s): the support line passes
  // beside the COM; com_gain 1 shifts the body onto its nearest point, i.e. every foot by minus that point.
  PostureParams p = postureParams(PostureMode::kLevel);
  p.attitude_gain = 0.0;
  p.com_gain = 1.0;
  p.com_time_constant = 0.01;
  p.max_shift = 0.05;
  Posture posture(p);
  PostureInput in = standing();
  in.attitude_valid = false;
  in.in_stance = {true, false, false, true};
  in.phase = {0.05, 0.55, 0.55, 0.05};
  in.planned[0].x() += 0.02;
  in.planned[3].x() += 0.02;
  Eigen::Vector2d target;
  ASSERT_TRUE(Posture::supportTarget(in.planned, in.in_stance, in.phase, target));
  // Line through (0.11, -0.09) and (-0.07, 0.09): the nearest point to the origin is (0.01, 0.01).
  EXPECT_NEAR(target.x(), 0.01, 1e-12);
  EXPECT_NEAR(target.y(), 0.01, 1e-12);
  double t = 0.0;
  auto out = run(posture, in, t, 100);
  for (const Eigen::Vector3d& d : out)
  {
    EXPECT_NEAR(d.x(), -0.01, 1e-9);
    EXPECT_NEAR(d.y(), -0.01, 1e-9);
    EXPECT_NEAR(d.z(), 0.0, 1e-12);
  }
  // Four-foot overlap: the pair that just touched down (lowest phase) carries the body next.
  in.in_stance = {true, true, true, true};
  in.phase = {0.58, 0.01, 0.01, 0.58};
  ASSERT_TRUE(Posture::supportTarget(in.planned, in.in_stance, in.phase, target));
  // fl (0.09, 0.09) and br (-0.09, -0.09): the line passes through the origin.
  EXPECT_NEAR(target.norm(), 0.0, 1e-12);
  // Standing (all phases equal): no line, no shift.
  in.phase = {0.0, 0.0, 0.0, 0.0};
  EXPECT_FALSE(Posture::supportTarget(in.planned, in.in_stance, in.phase, target));
  // Limited to max_shift.
  PostureParams q = p;
  q.max_shift = 0.005;
  Posture limited(q);
  in.in_stance = {true, false, false, true};
  in.phase = {0.05, 0.55, 0.55, 0.05};
  run(limited, in, t, 100);
  EXPECT_NEAR(limited.comShift().norm(), 0.005, 1e-9);
}

TEST(Posture, NanInputIgnoredSafely)
{
  Posture posture(postureParams(PostureMode::kSlope));
  PostureInput in = standing();
  setGround(in, 0.0, 0.0, 0.0, -4 * kDeg);
  double t = 0.0;
  run(posture, in, t, 5);
  const double ground = posture.groundPitch();
  // NaN attitude: counted, no correction (it fades out), nothing NaN.
  PostureInput bad = in;
  bad.roll = kNan;
  auto out = run(posture, bad, t, 1000);
  EXPECT_EQ(posture.rejectedInputs(), 1000u);
  EXPECT_NEAR(posture.correction().norm(), 0.0, 1e-12);
  for (const Eigen::Vector3d& d : out)
    EXPECT_TRUE(d.allFinite());
  // NaN measured feet: the ground estimate is kept (three feet left would still fit; two do not).
  bad = in;
  bad.measured[0].z() = kNan;
  bad.measured[1].x() = kNan;
  setGround(bad, 0.0, 0.0, 0.0, 0.0);
  bad.measured[0].z() = kNan;
  bad.measured[1].x() = kNan;
  out = run(posture, bad, t, 100);
  EXPECT_NEAR(posture.groundPitch(), ground, 1e-12);
  for (const Eigen::Vector3d& d : out)
    EXPECT_TRUE(d.allFinite());
  // NaN planned target of one leg: that leg gets no offset.
  bad = in;
  bad.planned[2].y() = kNan;
  out = run(posture, bad, t, 1);
  EXPECT_EQ(out[2], Eigen::Vector3d::Zero());
  EXPECT_TRUE(out[0].allFinite());
  // Non-finite time: treated as inactive.
  for (const Eigen::Vector3d& d : posture.update(kNan, in))
    EXPECT_EQ(d, Eigen::Vector3d::Zero());
}

TEST(Posture, ResetForgetsState)
{
  PostureParams p = postureParams(PostureMode::kSlope);
  p.attitude_integral_gain = 1.0;
  p.com_gain = 0.5;
  Posture posture(p);
  PostureInput in = standing();
  setGround(in, 2 * kDeg, 0.0, 0.0, -5 * kDeg);
  in.in_stance = {true, false, false, true};
  in.phase = {0.05, 0.55, 0.55, 0.05};
  in.planned[0].x() += 0.02;
  in.planned[3].x() += 0.02;
  double t = 0.0;
  in.in_stance = {true, true, true, true};
  run(posture, in, t, 50);
  in.in_stance = {true, false, false, true};
  run(posture, in, t, 50);
  EXPECT_TRUE(posture.groundKnown());
  EXPECT_GT(posture.correction().norm(), 0.0);
  EXPECT_GT(posture.comShift().norm(), 0.0);
  posture.reset();
  EXPECT_FALSE(posture.groundKnown());
  EXPECT_EQ(posture.correction(), Eigen::Vector2d::Zero());
  EXPECT_EQ(posture.comShift(), Eigen::Vector2d::Zero());
  EXPECT_EQ(posture.groundPitch(), 0.0);
}

TEST(Posture, BadParametersRejected)
{
  EXPECT_EQ(parsePostureMode("level"), PostureMode::kLevel);
  EXPECT_EQ(parsePostureMode("slope"), PostureMode::kSlope);
  EXPECT_THROW(parsePostureMode("flat"), std::invalid_argument);
  PostureParams p = postureParams(PostureMode::kLevel);
  p.attitude_gain = -1.0;
  EXPECT_THROW(Posture{p}, std::invalid_argument);
  p = postureParams(PostureMode::kLevel);
  p.com_gain = 1.5;
  EXPECT_THROW(Posture{p}, std::invalid_argument);
  p = postureParams(PostureMode::kLevel);
  p.ground_time_constant = kNan;
  EXPECT_THROW(Posture{p}, std::invalid_argument);
  p = postureParams(PostureMode::kLevel);
  p.max_offset = -0.01;
  try
  {
    Posture bad(p);
    FAIL() << "accepted a negative max_offset";
  }
  catch (const std::invalid_argument& e)
  {
    EXPECT_NE(std::string(e.what()).find("posture/max_offset"), std::string::npos) << e.what();
  }
}

// In the controller: off, the targets are bit-identical to the plan; on, a tilted IMU moves them.
TEST(Posture, GaitControllerAppliesOffsets)
{
  GaitParams p = test::params();
  GaitController plain(p, test::identityFk());
  p.posture = postureParams(PostureMode::kLevel);
  GaitController with(p, test::identityFk());
  LegJoints q;
  for (std::size_t i = 0; i < kLegs; ++i)
    q[i] = plain.nominalFoot(i);
  // 3 deg roll (left side up): quaternion about x.
  const double r = 3 * kDeg;
  double t = 0.0;
  std::optional<FootTargets> a;
  std::optional<FootTargets> b;
  for (int k = 0; k < 600; ++k, t += test::kDt)
  {
    plain.setImuOrientation(t, std::cos(r / 2), std::sin(r / 2), 0.0, 0.0);
    with.setImuOrientation(t, std::cos(r / 2), std::sin(r / 2), 0.0, 0.0);
    a = plain.update(t, &q);
    b = with.update(t, &q);
  }
  ASSERT_TRUE(a && b);
  ASSERT_EQ(with.mode(), Mode::kStanding);
  for (std::size_t i = 0; i < kLegs; ++i)
  {
    const double dz = b->position[i].z() - a->position[i].z();
    EXPECT_NEAR(dz, a->position[i].y() * r, 3e-4) << "leg " << i;
  }
  // posture and attitude/gain together are refused (both steer the same feet).
  p.attitude_gain = 1.0;
  EXPECT_THROW(GaitController(p, test::identityFk()), std::invalid_argument);
}
}  // namespace
}  // namespace quadruped_gait
