// Unit tests of the attitude filter on synthetic MPU-9250 streams (no ROS).
#include <gtest/gtest.h>
#include <Eigen/Eigenvalues>

#include <cmath>
#include <limits>

#include "quadruped_attitude/attitude_filter.h"
#include "synthetic_imu.h"

using quadruped_attitude::AttitudeFilter;
using quadruped_attitude::AttitudeFilterParams;
using quadruped_attitude::pitchFromQuaternion;
using quadruped_attitude::quaternionFromRpy;
using quadruped_attitude::rollFromQuaternion;
using quadruped_attitude::UpdateResult;
using quadruped_attitude::wrapAngle;
using quadruped_attitude::yawFromQuaternion;
using quadruped_attitude::test::ImuNoise;
using quadruped_attitude::test::SyntheticImu;

namespace
{
constexpr double kDeg = M_PI / 180.0;
constexpr double kRate = 200.0;  // [Hz] default MPU-9250 node rate

double headingError(const AttitudeFilter& f, const SyntheticImu& imu)
{
  return std::abs(wrapAngle(yawFromQuaternion(f.orientation()) - yawFromQuaternion(imu.q())));
}

double tiltError(const AttitudeFilter& f, const SyntheticImu& imu)
{
  // Angle between estimated and true world-up in the body frame.
  const Eigen::Vector3d up_est = f.orientation().conjugate() * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d up_true = imu.q().conjugate() * Eigen::Vector3d::UnitZ();
  return std::acos(std::min(1.0, up_est.dot(up_true)));
}

// Feed one IMU sample, and a magnetometer sample every second IMU sample (AK8963 at 100 Hz).
void feed(AttitudeFilter& f, const SyntheticImu& imu, int k)
{
  f.update(imu.t(), imu.gyro(), imu.accel());
  if (k % 2 == 0)
  {
    f.updateMag(imu.t(), imu.mag());
  }
}

// Run `seconds` with constant body rate; returns the worst heading error seen.
double run(AttitudeFilter& f, SyntheticImu& imu, double seconds, const Eigen::Vector3d& omega,
           const Eigen::Vector3d& body_accel = Eigen::Vector3d::Zero())
{
  double worst = 0.0;
  const int n = static_cast<int>(std::lround(seconds * kRate));
  for (int k = 0; k < n; ++k)
  {
    imu.step(omega, body_accel);
    feed(f, imu, k);
    if (f.initialised())
    {
      worst = std::max(worst, headingError(f, imu));
    }
  }
  return worst;
}
}  // namespace

TEST(YawFormula, MatchesEquation10AndRep103)
{
  for (double yaw = -3.1; yaw <= 3.1; yaw += 0.2)
  {
    for (double tilt : {-0.4, 0.0, 0.3})
    {
      const Eigen::Quaterniond q = quaternionFromRpy(tilt, -0.5 * tilt, yaw);
      const double zw = q.w(), zx = q.x(), zy = q.y(), zz = q.z();
      const double eq10 = std::atan2(2.0 * (zw * zz + zx * zy), 1.0 - 2.0 * (zy * zy + zz * zz));
      EXPECT_NEAR(yawFromQuaternion(q), eq10, 1e-12);
      EXPECT_NEAR(wrapAngle(yawFromQuaternion(q) - yaw), 0.0, 1e-9) << "yaw " << yaw;
      const Eigen::Matrix3d R = q.toRotationMatrix();
      EXPECT_NEAR(yawFromQuaternion(q), std::atan2(R(1, 0), R(0, 0)), 1e-9);
      EXPECT_NEAR(rollFromQuaternion(q), tilt, 1e-9);
      EXPECT_NEAR(pitchFromQuaternion(q), -0.5 * tilt, 1e-9);
    }
  }
  // REP-103: a positive rotation about +z turns the body x axis from east (+x) towards north (+y).
  const Eigen::Quaterniond q(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()));
  EXPECT_GT((q * Eigen::Vector3d::UnitX()).y(), 0.0);
  EXPECT_NEAR(yawFromQuaternion(q), 0.3, 1e-12);
  // The q and -q describe the same rotation.
  EXPECT_NEAR(yawFromQuaternion(Eigen::Quaterniond(-q.coeffs())), 0.3, 1e-12);
  EXPECT_NEAR(wrapAngle(M_PI), M_PI, 1e-15);
  EXPECT_NEAR(wrapAngle(-M_PI), M_PI, 1e-15);
  EXPECT_NEAR(wrapAngle(3.0 * M_PI / 2.0), -M_PI / 2.0, 1e-12);
}

TEST(AttitudeFilter, StaticSignsFromRawAccelAndMag)
{
  const double g = 9.80665;
  const double a = 0.3;
  AttitudeFilterParams p;
  p.use_mag = true;
  struct Case
  {
    Eigen::Vector3d accel, mag;
    double roll, pitch, yaw;
  };
  // Accelerometer specific force (REP-145: +g on the up axis). Roll +a lifts the left (+y) side:
  // the up axis leans towards +y. Pitch +a dips the nose: the up axis leans towards -x.
  // Field (ENU) = (0, Bh, -Bz); facing north (yaw +90 deg) the field points along body +x.
  const double bh = 30e-6, bz = 40e-6;
  const Case cases[] = {
      {{0.0, g * std::sin(a), g * std::cos(a)},
       {0.0, bh * std::cos(a) - bz * std::sin(a), -bh * std::sin(a) - bz * std::cos(a)},
       a,
       0.0,
       0.0},
      {{-g * std::sin(a), 0.0, g * std::cos(a)}, {bz * std::sin(a), bh, -bz * std::cos(a)}, 0.0, a, 0.0},
      {{0.0, 0.0, g}, {bh, 0.0, -bz}, 0.0, 0.0, M_PI / 2.0},
      {{0.0, 0.0, g}, {-bh, 0.0, -bz}, 0.0, 0.0, -M_PI / 2.0},
      {{0.0, 0.0, g}, {0.0, -bh, -bz}, 0.0, 0.0, M_PI},
  };
  for (const Case& c : cases)
  {
    AttitudeFilter f(p);
    for (int k = 0; k < 400; ++k)
    {
      const double t = k / kRate;
      f.update(t, Eigen::Vector3d::Zero(), c.accel);
      f.updateMag(t, c.mag);
    }
    ASSERT_TRUE(f.initialised());
    EXPECT_NEAR(rollFromQuaternion(f.orientation()), c.roll, 1e-3);
    EXPECT_NEAR(pitchFromQuaternion(f.orientation()), c.pitch, 1e-3);
    EXPECT_NEAR(wrapAngle(yawFromQuaternion(f.orientation()) - c.yaw), 0.0, 1e-3);
  }
}

TEST(AttitudeFilter, GyroSignIntegratesCounterClockwise)
{
  AttitudeFilter f;
  SyntheticImu imu(kRate, ImuNoise(), 1, Eigen::Quaterniond::Identity());
  run(f, imu, 2.0, Eigen::Vector3d::Zero());
  ASSERT_TRUE(f.initialised());
  run(f, imu, 2.0, Eigen::Vector3d(0.0, 0.0, 0.25));
  EXPECT_NEAR(yawFromQuaternion(f.orientation()), 0.5, 0.5 * kDeg);
  run(f, imu, 1.0, Eigen::Vector3d(0.2, 0.0, 0.0));  // roll right-hand about x
  EXPECT_GT(rollFromQuaternion(f.orientation()), 0.15);
}

TEST(AttitudeFilter, StaticOrientationsWithNoise)
{
  for (double roll : {-0.5, 0.0, 0.4})
  {
    for (double pitch : {-0.3, 0.0, 0.6})
    {
      for (double yaw : {-2.5, 0.0, 1.0, 3.0})
      {
        AttitudeFilterParams p;
        p.use_mag = true;
        AttitudeFilter f(p);
        SyntheticImu imu(kRate, ImuNoise(), 7, quaternionFromRpy(roll, pitch, yaw));
        run(f, imu, 10.0, Eigen::Vector3d::Zero());
        EXPECT_LT(tiltError(f, imu), 0.2 * kDeg) << roll << " " << pitch << " " << yaw;
        EXPECT_LT(headingError(f, imu), 0.5 * kDeg) << roll << " " << pitch << " " << yaw;
        EXPECT_NEAR(rollFromQuaternion(f.orientation()), roll, 0.2 * kDeg);
        EXPECT_NEAR(pitchFromQuaternion(f.orientation()), pitch, 0.2 * kDeg);
        // The bias is learned at rest.
        EXPECT_LT((f.gyroBias() - imu.bias()).norm(), 0.05 * kDeg);
      }
    }
  }
}

TEST(AttitudeFilter, ConvergesFrom90DegreeWrongTilt)
{
  AttitudeFilter f;
  const Eigen::Quaterniond truth = quaternionFromRpy(0.2, -0.1, 0.7);
  SyntheticImu imu(kRate, ImuNoise(), 3, truth);
  const Eigen::Quaterniond wrong = truth * Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2.0, Eigen::Vector3d::UnitX()));
  f.initialise(0.0, wrong, Eigen::Vector3d::Zero(), M_PI / 2.0, 0.02);
  ASSERT_GT(tiltError(f, imu), 80.0 * kDeg);
  run(f, imu, 5.0, Eigen::Vector3d::Zero());
  EXPECT_LT(tiltError(f, imu), 1.0 * kDeg);
  run(f, imu, 10.0, Eigen::Vector3d::Zero());
  EXPECT_LT(tiltError(f, imu), 0.2 * kDeg);
}

TEST(AttitudeFilter, ConvergesFrom90DegreeWrongHeadingWithMag)
{
  AttitudeFilterParams p;
  p.use_mag = true;
  p.mag_reference_norm = 48e-6;
  p.mag_reference_dip = 50.0 * kDeg;
  AttitudeFilter f(p);
  const Eigen::Quaterniond truth = quaternionFromRpy(0.1, 0.2, -1.0);
  SyntheticImu imu(kRate, ImuNoise(), 4, truth);
  const Eigen::Quaterniond wrong = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2.0, Eigen::Vector3d::UnitZ())) * truth;
  f.initialise(0.0, wrong, Eigen::Vector3d::Zero(), M_PI / 2.0, 0.02);
  ASSERT_NEAR(headingError(f, imu), M_PI / 2.0, 1e-6);
  run(f, imu, 10.0, Eigen::Vector3d::Zero());
  EXPECT_LT(headingError(f, imu), 2.0 * kDeg);
  EXPECT_LT(tiltError(f, imu), 0.5 * kDeg);
}

// The paper's RTIMULib learns a slow turn as gyro bias. Ours must not: rest 20 s, turn at 0.1 rad/s
// for 10 s (magnetometer off), rest 120 s. The heading must stay within 1 degree of the truth.
TEST(AttitudeFilter, SlowTurnIsNotLearnedAsBias)
{
  for (unsigned seed : {11u, 12u, 13u})
  {
    AttitudeFilter f;
    SyntheticImu imu(kRate, ImuNoise(), seed, Eigen::Quaterniond::Identity());
    run(f, imu, 20.0, Eigen::Vector3d::Zero());
    ASSERT_TRUE(f.initialised());
    const double bias_before = f.gyroBias().z();
    const double worst_turn = run(f, imu, 10.0, Eigen::Vector3d(0.0, 0.0, 0.1));
    EXPECT_NEAR(f.gyroBias().z(), bias_before, 1e-9) << "bias must be frozen while turning";
    EXPECT_FALSE(f.status().at_rest);
    const double worst_after = run(f, imu, 120.0, Eigen::Vector3d::Zero());
    EXPECT_NEAR(yawFromQuaternion(imu.q()), 1.0, 1e-6);
    const double final_err = headingError(f, imu);
    RecordProperty("heading_error_deg_seed_" + std::to_string(seed), std::to_string(final_err / kDeg));
    std::printf("slow turn seed %u: heading error during turn max %.3f deg, 120 s later %.3f deg (max %.3f)\n", seed,
                worst_turn / kDeg, final_err / kDeg, worst_after / kDeg);
    EXPECT_LT(final_err, 1.0 * kDeg);
    EXPECT_LT(worst_after, 1.0 * kDeg);
  }
}

// The simulator's (and an uncalibrated chip's) zero-rate offset reaches 5 deg/s. Started while
// turning (no still start window), the filter still learns it at the first rest.
TEST(AttitudeFilter, LargeUncalibratedBiasLearnedAtFirstRest)
{
  ImuNoise noise;
  noise.initial_bias = Eigen::Vector3d(0.08, -0.06, 0.087);  // ~5 deg/s
  AttitudeFilter f;
  SyntheticImu imu(kRate, noise, 17, Eigen::Quaterniond::Identity());
  run(f, imu, 3.0, Eigen::Vector3d(0.0, 0.0, 0.3));
  ASSERT_TRUE(f.initialised());
  EXPECT_LT(f.gyroBias().norm(), 1e-9);  // not still at start: bias unknown
  run(f, imu, 20.0, Eigen::Vector3d::Zero());
  EXPECT_LT((f.gyroBias() - imu.bias()).norm(), 0.01 * kDeg);
  EXPECT_LT(tiltError(f, imu), 0.2 * kDeg);
  // Still at start: taken from the start window directly.
  AttitudeFilter g;
  SyntheticImu imu2(kRate, noise, 18, Eigen::Quaterniond::Identity());
  run(g, imu2, 1.0, Eigen::Vector3d::Zero());
  EXPECT_LT((g.gyroBias() - imu2.bias()).norm(), 0.05 * kDeg);
}

// Negative control: a rest detector on variance alone (rate gate opened) learns the steady turn as
// bias, as the paper's RTIMULib does; the same scenario then fails by far. Shows the test can fail.
TEST(AttitudeFilter, VarianceOnlyRestDetectionLearnsTheTurn)
{
  AttitudeFilterParams p;
  p.rest_gyro_rate = 1.0;
  AttitudeFilter f(p);
  SyntheticImu imu(kRate, ImuNoise(), 11, Eigen::Quaterniond::Identity());
  run(f, imu, 20.0, Eigen::Vector3d::Zero());
  run(f, imu, 10.0, Eigen::Vector3d(0.0, 0.0, 0.1));
  EXPECT_GT(std::abs(f.gyroBias().z() - imu.bias().z()), 0.02);
  run(f, imu, 120.0, Eigen::Vector3d::Zero());
  EXPECT_GT(headingError(f, imu), 5.0 * kDeg);
}

// Same while walking: body vibration on the accelerometer, still no bias learned while moving.
TEST(AttitudeFilter, SlowTurnWhileWalking)
{
  AttitudeFilter f;
  SyntheticImu imu(kRate, ImuNoise(), 21, Eigen::Quaterniond::Identity());
  run(f, imu, 20.0, Eigen::Vector3d::Zero());
  const double bias_before = f.gyroBias().z();
  // Trot at 2 Hz: vertical and lateral body accelerations of about 1 m/s^2, small roll rocking.
  for (int k = 0; k < 10 * kRate; ++k)
  {
    const double t = k / kRate;
    const Eigen::Vector3d omega(0.05 * std::sin(2.0 * M_PI * 2.0 * t), 0.0, 0.1);
    const Eigen::Vector3d acc(0.3 * std::sin(2.0 * M_PI * 4.0 * t), 0.8 * std::sin(2.0 * M_PI * 2.0 * t),
                              1.0 * std::sin(2.0 * M_PI * 4.0 * t));
    imu.step(omega, acc);
    feed(f, imu, k);
    EXPECT_LT(tiltError(f, imu), 1.0 * kDeg);
  }
  EXPECT_NEAR(f.gyroBias().z(), bias_before, 1e-9);
  run(f, imu, 120.0, Eigen::Vector3d::Zero());
  EXPECT_LT(headingError(f, imu), 1.0 * kDeg);
  EXPECT_LT(tiltError(f, imu), 0.2 * kDeg);
}

// The sim trial on a synthetic stream: 5 s standing, then 60 s of trot (2 Hz body rocking,
// 1-1.5 m/s^2 body accelerations, 6 m/s^2 footfall impacts every 0.25 s) with turns of +-0.3 rad/s,
// magnetometer off, uncalibrated bias ~1-2 deg/s. Heading RMS <= 2 deg, roll/pitch RMS <= 1 deg.
TEST(AttitudeFilter, TrotWithTurnsAccuracy)
{
  AttitudeFilter f;
  SyntheticImu imu(kRate, ImuNoise(), 111, Eigen::Quaterniond::Identity());
  run(f, imu, 5.0, Eigen::Vector3d::Zero());
  double sum_h = 0.0, sum_r = 0.0, sum_p = 0.0, worst_h = 0.0;
  int n = 0;
  for (int k = 0; k < 60 * kRate; ++k)
  {
    const double t = k / kRate;
    const double w = 2.0 * M_PI * 2.0;
    const double phase = std::fmod(t, 20.0);
    const double wz = phase < 5.0 ? 0.0 : phase < 10.0 ? 0.3 : phase < 15.0 ? 0.0 : -0.3;
    // Roll +-2 deg at 2 Hz, pitch +-1 deg at 4 Hz (as body rates).
    const Eigen::Vector3d omega(2.0 * kDeg * w * std::cos(w * t), 1.0 * kDeg * 2.0 * w * std::cos(2.0 * w * t), wz);
    Eigen::Vector3d acc(0.5 * std::sin(2.0 * w * t), 1.0 * std::sin(w * t), 1.5 * std::sin(2.0 * w * t));
    if (std::fmod(t, 0.25) < 0.01)
    {
      acc.z() += 6.0;  // footfall
    }
    imu.step(omega, acc);
    feed(f, imu, k);
    const double eh = headingError(f, imu);
    const double er = wrapAngle(rollFromQuaternion(f.orientation()) - rollFromQuaternion(imu.q()));
    const double ep = wrapAngle(pitchFromQuaternion(f.orientation()) - pitchFromQuaternion(imu.q()));
    sum_h += eh * eh;
    sum_r += er * er;
    sum_p += ep * ep;
    worst_h = std::max(worst_h, eh);
    ++n;
  }
  const double rms_h = std::sqrt(sum_h / n), rms_r = std::sqrt(sum_r / n), rms_p = std::sqrt(sum_p / n);
  std::printf("trot with turns 60 s: heading RMS %.3f deg (max %.3f), roll RMS %.3f deg, pitch RMS %.3f deg\n",
              rms_h / kDeg, worst_h / kDeg, rms_r / kDeg, rms_p / kDeg);
  EXPECT_LT(rms_h, 2.0 * kDeg);
  EXPECT_LT(rms_r, 1.0 * kDeg);
  EXPECT_LT(rms_p, 1.0 * kDeg);
}

// 30 degree magnetic disturbance for 10 s with use_mag: heading deviation at most 2 degrees. The
// pure rotation keeps norm and dip (only the innovation gate can see it); the added field changes both.
TEST(AttitudeFilter, MagneticDisturbanceRejected)
{
  for (int variant = 0; variant < 2; ++variant)
  {
    AttitudeFilterParams p;
    p.use_mag = true;
    AttitudeFilter f(p);
    SyntheticImu imu(kRate, ImuNoise(), 31 + variant, quaternionFromRpy(0.05, -0.03, 0.8));
    run(f, imu, 20.0, Eigen::Vector3d::Zero());
    ASSERT_LT(headingError(f, imu), 0.5 * kDeg);
    const unsigned long rejected_before = f.status().mag_rejected;
    if (variant == 0)
    {
      imu.mag_disturbance_yaw = 30.0 * kDeg;
    }
    else
    {
      // A steel beam: field turned by 30 degrees in the horizontal plane by an added horizontal field.
      const Eigen::Vector3d h(imu.field_world.x(), imu.field_world.y(), 0.0);
      imu.mag_disturbance_add = (Eigen::AngleAxisd(30.0 * kDeg, Eigen::Vector3d::UnitZ()) * h) * 1.5 - h;
    }
    const double worst_disturbed = run(f, imu, 10.0, Eigen::Vector3d(0.0, 0.0, 0.02));
    imu.mag_disturbance_yaw = 0.0;
    imu.mag_disturbance_add.setZero();
    const double worst_after = run(f, imu, 20.0, Eigen::Vector3d::Zero());
    std::printf("mag disturbance variant %d: max heading deviation %.3f deg during, %.3f deg after\n", variant,
                worst_disturbed / kDeg, worst_after / kDeg);
    EXPECT_LT(worst_disturbed, 2.0 * kDeg);
    EXPECT_LT(worst_after, 2.0 * kDeg);
    EXPECT_GT(f.status().mag_rejected, rejected_before + 400);
    EXPECT_TRUE(f.status().mag_used);  // accepted again once the disturbance is gone
  }
}

TEST(AttitudeFilter, MagReacquiresAfterPersistentChange)
{
  // If the field stays different for longer than mag_reject_timeout, the magnetometer wins.
  AttitudeFilterParams p;
  p.use_mag = true;
  p.mag_reject_timeout = 5.0;
  AttitudeFilter f(p);
  SyntheticImu imu(kRate, ImuNoise(), 41, Eigen::Quaterniond::Identity());
  run(f, imu, 5.0, Eigen::Vector3d::Zero());
  imu.mag_disturbance_yaw = 40.0 * kDeg;
  run(f, imu, 20.0, Eigen::Vector3d::Zero());
  // The estimate now follows the (changed) field: heading 40 degrees off the old truth.
  EXPECT_NEAR(wrapAngle(yawFromQuaternion(imu.q()) - yawFromQuaternion(f.orientation())), 40.0 * kDeg, 2.0 * kDeg);
}

TEST(AttitudeFilter, AccelerationIsDownWeighted)
{
  // 2 s of 3 m/s^2 lateral acceleration while level: gravity direction appears tilted by 17 degrees.
  double err[2];
  for (int adaptive = 0; adaptive < 2; ++adaptive)
  {
    AttitudeFilterParams p;
    p.accel_noise_sigma = 0.2;
    p.accel_adaptive_gain = adaptive ? 10.0 : 0.0;
    AttitudeFilter f(p);
    SyntheticImu imu(kRate, ImuNoise(), 51, Eigen::Quaterniond::Identity());
    run(f, imu, 5.0, Eigen::Vector3d::Zero());
    run(f, imu, 2.0, Eigen::Vector3d::Zero(), Eigen::Vector3d(0.0, 3.0, 0.0));
    err[adaptive] = tiltError(f, imu);
  }
  EXPECT_LT(err[1], 0.5 * kDeg);
  EXPECT_GT(err[0], 2.0 * err[1]);
}

TEST(AttitudeFilter, TimeJumpBackwardsResets)
{
  AttitudeFilter f;
  SyntheticImu imu(kRate, ImuNoise(), 61, quaternionFromRpy(0.1, 0.0, 0.0));
  run(f, imu, 3.0, Eigen::Vector3d(0.0, 0.0, 0.2));
  ASSERT_TRUE(f.initialised());
  EXPECT_GT(yawFromQuaternion(f.orientation()), 0.3);
  EXPECT_EQ(f.update(1.0, imu.gyro(), imu.accel()), UpdateResult::kReset);
  EXPECT_EQ(f.status().resets, 1u);
  EXPECT_FALSE(f.initialised());
  for (int k = 1; k <= 100; ++k)
  {
    f.update(1.0 + k / kRate, Eigen::Vector3d::Zero(), imu.accel());
  }
  ASSERT_TRUE(f.initialised());
  EXPECT_NEAR(yawFromQuaternion(f.orientation()), 0.0, 1e-9);  // started over
  EXPECT_NEAR(rollFromQuaternion(f.orientation()), rollFromQuaternion(imu.q()), 0.5 * kDeg);
  // A duplicate stamp is rejected, not a reset.
  EXPECT_EQ(f.update(f.lastTime(), Eigen::Vector3d::Zero(), imu.accel()), UpdateResult::kRejected);
  EXPECT_EQ(f.status().resets, 1u);
}

TEST(AttitudeFilter, NonFiniteSamplesRejected)
{
  AttitudeFilterParams p;
  p.use_mag = true;
  AttitudeFilter f(p);
  SyntheticImu imu(kRate, ImuNoise(), 71, quaternionFromRpy(0.0, 0.2, 0.5));
  run(f, imu, 3.0, Eigen::Vector3d::Zero());
  const Eigen::Quaterniond q = f.orientation();
  const auto P = f.covariance();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const double t = f.lastTime() + 0.005;
  EXPECT_EQ(f.update(t, Eigen::Vector3d(nan, 0, 0), imu.accel()), UpdateResult::kRejected);
  EXPECT_EQ(f.update(t, imu.gyro(), Eigen::Vector3d(0, inf, 0)), UpdateResult::kRejected);
  EXPECT_EQ(f.update(nan, imu.gyro(), imu.accel()), UpdateResult::kRejected);
  EXPECT_FALSE(f.updateMag(t, Eigen::Vector3d(0, 0, -inf)));
  EXPECT_EQ(f.status().rejected_samples, 3u);
  EXPECT_TRUE(f.orientation().coeffs().isApprox(q.coeffs()));
  EXPECT_TRUE(f.covariance().isApprox(P));
  // And the filter goes on normally.
  run(f, imu, 1.0, Eigen::Vector3d::Zero());
  EXPECT_TRUE(f.orientation().coeffs().allFinite());
  EXPECT_LT(tiltError(f, imu), 0.3 * kDeg);
}

TEST(AttitudeFilter, GapIsNotIntegrated)
{
  AttitudeFilter f;
  SyntheticImu imu(kRate, ImuNoise(), 81, Eigen::Quaterniond::Identity());
  run(f, imu, 2.0, Eigen::Vector3d::Zero());
  const double var_before = f.orientationCovarianceWorld()(2, 2);
  // 2 s gap with a large rate in the sample after it: not integrated over the gap.
  EXPECT_EQ(f.update(f.lastTime() + 2.0, Eigen::Vector3d(0, 0, 1.0), imu.accel()), UpdateResult::kUpdated);
  EXPECT_EQ(f.status().gaps, 1u);
  EXPECT_LT(std::abs(yawFromQuaternion(f.orientation())), 0.01);
  EXPECT_GT(f.orientationCovarianceWorld()(2, 2), var_before);
}

TEST(AttitudeFilter, CovarianceIsConsistent)
{
  AttitudeFilter f;
  SyntheticImu imu(kRate, ImuNoise(), 91, quaternionFromRpy(0.3, 0.2, 0.0));
  run(f, imu, 5.0, Eigen::Vector3d::Zero());
  Eigen::Matrix3d C = f.orientationCovarianceWorld();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(C);
  EXPECT_GT(es.eigenvalues().minCoeff(), 0.0);
  // Roll/pitch are observed, yaw (no magnetometer) is not: its variance grows while turning.
  const double yaw_var = C(2, 2);
  EXPECT_LT(C(0, 0), 1e-4);
  run(f, imu, 10.0, Eigen::Vector3d(0.0, 0.0, 0.3));
  EXPECT_GT(f.orientationCovarianceWorld()(2, 2), yaw_var);
  EXPECT_LT(f.orientationCovarianceWorld()(0, 0), 1e-4);
}

TEST(AttitudeFilter, InvalidParametersThrow)
{
  AttitudeFilterParams p;
  p.gyro_noise_density = -1.0;
  EXPECT_THROW(AttitudeFilter{p}, std::invalid_argument);
  p = AttitudeFilterParams();
  p.rest_window = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(AttitudeFilter{p}, std::invalid_argument);
  AttitudeFilter f;
  EXPECT_THROW(f.initialise(0.0, Eigen::Quaterniond(0, 0, 0, 0), Eigen::Vector3d::Zero(), 0.1, 0.1),
               std::invalid_argument);
}

TEST(AttitudeFilter, SetParamsKeepsStateAndValidates)
{
  AttitudeFilter f;
  SyntheticImu imu(kRate, ImuNoise(), 101, quaternionFromRpy(0.1, 0.0, 0.0));
  run(f, imu, 2.0, Eigen::Vector3d(0.0, 0.0, 0.1));
  const Eigen::Quaterniond q = f.orientation();
  AttitudeFilterParams p = f.params();
  p.accel_noise_sigma = 1.0;
  f.setParams(p);
  EXPECT_TRUE(f.orientation().coeffs().isApprox(q.coeffs()));
  EXPECT_EQ(f.params().accel_noise_sigma, 1.0);
  p.accel_noise_sigma = -1.0;
  EXPECT_THROW(f.setParams(p), std::invalid_argument);
  EXPECT_EQ(f.params().accel_noise_sigma, 1.0);
  p.accel_noise_sigma = 1.0;
  p.use_mag = true;
  EXPECT_THROW(f.setParams(p), std::invalid_argument);
  EXPECT_FALSE(f.params().use_mag);
}
