// Core tests on synthetic data: a body moving at a known velocity (and yaw rate) over feet fixed on the
// ground, joint angles from IK and joint velocities from the Jacobian, a noise-free IMU.
#include "quadruped_estimation/leg_odometry.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>

namespace qe = quadruped_estimation;
using Eigen::Quaterniond;
using Eigen::Vector3d;

namespace
{
std::string urdf()
{
  std::ifstream in(URDF_PATH);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

const double kDt = 1.0 / 300.0;
const double kG = 9.80665;

// Nominal stance of quadruped_description (front legs knee back, hind legs knee forward).
Vector3d nominalQ(std::size_t leg)
{
  return leg < 2 ? Vector3d(0.0, 0.795399, -1.590798) : Vector3d(0.0, -0.795399, 1.590798);
}

// A body at p(t) = p0 + v t with yaw(t) = w t (constant world velocity: zero acceleration), feet fixed in
// the world where the nominal stance put them at t = 0.
struct World
{
  Vector3d p0{0.0, 0.0, 0.15};
  Vector3d v{0.05, 0.01, 0.0};  // slow: the feet stay within reach over a test's 1 s
  double w = 0.0;
  std::array<Vector3d, qe::kLegs> feet_w;
  std::array<Vector3d, qe::kLegs> q_seed;
  // A foot that slips: it moves at slip_v in the world from slip_from on (leg slip_leg).
  int slip_leg = -1;
  double slip_from = 1e9;
  Vector3d slip_v = Vector3d::Zero();

  explicit World(const quadruped_ik::LegKinematics& kin)
  {
    for (std::size_t i = 0; i < qe::kLegs; ++i)
    {
      feet_w[i] = p0 + kin.forward(i, nominalQ(i));
      q_seed[i] = nominalQ(i);
    }
  }
  Quaterniond attitude(double t) const
  {
    return Quaterniond(Eigen::AngleAxisd(w * t, Vector3d::UnitZ()));
  }
  Vector3d position(double t) const
  {
    return p0 + v * t;
  }
  Vector3d foot(std::size_t i, double t) const
  {
    Vector3d f = feet_w[i];
    if (static_cast<int>(i) == slip_leg && t > slip_from)
      f += slip_v * (t - slip_from);
    return f;
  }
  Vector3d footVelocity(std::size_t i, double t) const
  {
    return (static_cast<int>(i) == slip_leg && t > slip_from) ? slip_v : Vector3d::Zero();
  }

  qe::ImuInput imu(double t) const
  {
    qe::ImuInput in;
    in.orientation = attitude(t);
    in.angular_velocity = Vector3d(0.0, 0.0, w);
    in.linear_acceleration = attitude(t).conjugate() * Vector3d(0.0, 0.0, kG);  // at rest in the world: +g up
    in.orientation_covariance = 1e-6 * Eigen::Matrix3d::Identity();
    return in;
  }

  // Joint angles by IK of the foot in base_link, joint velocities from d(foot in body)/dt = J dq.
  qe::LegInput legs(double t, const qe::LegOdometry& odom, const quadruped_ik::LegKinematics& kin)
  {
    qe::LegInput in;
    const Quaterniond q = attitude(t);
    const Vector3d omega(0.0, 0.0, w);
    for (std::size_t i = 0; i < qe::kLegs; ++i)
    {
      const Vector3d f_b = q.conjugate() * (foot(i, t) - position(t));
      Vector3d qi = q_seed[i];
      kin.inverse(i, f_b, qi);
      q_seed[i] = qi;
      Vector3d p;
      Eigen::Matrix3d J;
      odom.footKinematics(i, qi, p, J);
      // f_b = R^T (f - p)  =>  d f_b/dt = -omega x f_b + R^T (v_foot - v).
      const Vector3d df = -omega.cross(f_b) + q.conjugate() * (footVelocity(i, t) - v);
      in.q[i] = qi;
      in.dq[i] = J.lu().solve(df);
      in.valid[i] = true;
      in.in_stance[i] = true;
    }
    return in;
  }
};

// The synthetic world keeps the foot centres fixed (point feet): no rolling term.
qe::LegOdometryConfig defaultConfig()
{
  return qe::LegOdometryConfig();
}

qe::LegOdometry makeOdometry(qe::LegOdometryConfig c = defaultConfig())
{
  return qe::LegOdometry(c, quadruped_ik::LegKinematics(urdf()));
}
}  // namespace

TEST(LegOdometry, JacobianMatchesFiniteDifferenceOfForwardKinematics)
{
  const quadruped_ik::LegKinematics kin(urdf());
  const qe::LegOdometry odom = makeOdometry();
  for (std::size_t leg = 0; leg < qe::kLegs; ++leg)
  {
    const Vector3d q = nominalQ(leg) + Vector3d(0.1, -0.2, 0.15);
    Vector3d p;
    Eigen::Matrix3d J;
    odom.footKinematics(leg, q, p, J);
    EXPECT_LT((p - kin.forward(leg, q)).norm(), 1e-12);
    for (int j = 0; j < 3; ++j)
    {
      const double h = 1e-6;
      Vector3d qp = q, qm = q;
      qp[j] += h;
      qm[j] -= h;
      const Vector3d col = (kin.forward(leg, qp) - kin.forward(leg, qm)) / (2.0 * h);
      EXPECT_LT((J.col(j) - col).norm(), 1e-7) << "leg " << leg << " joint " << j;
    }
  }
}

TEST(LegOdometry, ExactVelocityAndPositionWithFeetFixed)
{
  const quadruped_ik::LegKinematics kin(urdf());
  qe::LegOdometry odom = makeOdometry();
  World world(kin);
  world.w = 0.3;  // turning while translating: the omega x p term matters
  const double t0 = 10.0;
  EXPECT_EQ(odom.addLegs(t0, world.legs(0.0, odom, kin)), qe::LegResult::kNotInitialised);  // no IMU yet
  Vector3d start = Vector3d::Zero();
  for (int k = 0; k <= 240; ++k)
  {
    const double t = k * kDt;
    ASSERT_EQ(odom.addImu(t0 + t, world.imu(t)), qe::ImuResult::kAccepted);
    const qe::LegResult r = odom.addLegs(t0 + t, world.legs(t, odom, kin));
    ASSERT_EQ(r, k == 0 ? qe::LegResult::kInitialised : qe::LegResult::kUpdated) << "cycle " << k;
    if (k == 0)
    {
      // Start: (0, 0, body height above the feet): foot centres 0.14 m below base_link (radius 0 here).
      EXPECT_NEAR(odom.position().z(), 0.14, 1e-6);
      start = odom.position();
    }
  }
  const double t = 240 * kDt;
  EXPECT_LT((odom.velocityWorld() - world.v).norm(), 1e-6);
  EXPECT_LT((odom.velocityBody() - world.attitude(t).conjugate() * world.v).norm(), 1e-6);
  const Vector3d moved = odom.position() - start;
  EXPECT_LT((moved - world.v * t).norm(), 1e-5) << moved.transpose();
  for (std::size_t i = 0; i < qe::kLegs; ++i)
    EXPECT_EQ(odom.footStatus()[i], qe::FootStatus::kUsed);
  EXPECT_EQ(odom.counters().foot_slips, 0u);
  // Honest covariances: position uncertainty grows (not measured), velocity stays small.
  EXPECT_GT(odom.positionCovariance()(0, 0), 0.0);
  EXPECT_LT(odom.velocityCovarianceBody()(0, 0), 1e-3);
  EXPECT_GT(odom.velocityCovarianceBody()(0, 0), 0.0);
}

// Trot: two diagonal feet in stance, one of them sliding sideways at 0.3 m/s; the other keeps the estimate.
TEST(LegOdometry, SlippingFootIsRejected)
{
  const quadruped_ik::LegKinematics kin(urdf());
  qe::LegOdometry odom = makeOdometry();
  World world(kin);
  world.slip_leg = 0;  // fr
  world.slip_from = 0.3;
  world.slip_v = Vector3d(0.0, 0.2, 0.0);
  qe::LegOdometry naive = makeOdometry([] {
    qe::LegOdometryConfig c = defaultConfig();
    c.soft_gate = c.reject_gate = 1e12;  // no gating: the slip goes straight into the estimate
    return c;
  }());
  int slipping_cycles = 0;
  for (int k = 0; k <= 180; ++k)
  {
    const double t = k * kDt;
    for (qe::LegOdometry* o : {&odom, &naive})
    {
      qe::LegInput in = world.legs(t, *o, kin);
      in.in_stance = {true, false, false, true};  // fr + bl
      o->addImu(t, world.imu(t));
      o->addLegs(t, in);
    }
    if (t > 0.32)
    {
      slipping_cycles += odom.footStatus()[0] == qe::FootStatus::kSlipping ? 1 : 0;
      EXPECT_EQ(odom.footStatus()[3], qe::FootStatus::kUsed);
    }
  }
  EXPECT_LT((odom.velocityWorld() - world.v).norm(), 0.005) << odom.velocityWorld().transpose();
  EXPECT_GT((naive.velocityWorld() - world.v).norm(), 0.05) << "the test slip must matter without gating";
  EXPECT_GT(slipping_cycles, 0.9 * (0.6 - 0.32) / kDt);
  EXPECT_GT(odom.counters().foot_slips, 0u);
  EXPECT_EQ(odom.footStatus()[1], qe::FootStatus::kSwing);
}

// The body is kicked to a new velocity that every leg sees but the IMU prediction does not (a jolt missed
// between samples). With a small process noise the filter cannot re-acquire by itself: after max_reject_time
// of every foot rejected, the velocity restarts from the legs.
TEST(LegOdometry, PersistentDisagreementResetsVelocity)
{
  const quadruped_ik::LegKinematics kin(urdf());
  qe::LegOdometryConfig c = defaultConfig();
  c.accel_noise = 0.01;
  qe::LegOdometry odom = makeOdometry(c);
  World before(kin);
  const double ts = 0.1;
  for (int k = 0; k * kDt <= ts; ++k)
  {
    odom.addImu(k * kDt, before.imu(k * kDt));
    odom.addLegs(k * kDt, before.legs(k * kDt, odom, kin));
  }
  World after = before;
  after.v = before.v + Vector3d(0.15, 0.0, 0.0);
  after.p0 = before.position(ts) - after.v * ts;
  bool rejected = false;
  for (int k = static_cast<int>(ts / kDt) + 1; k * kDt <= ts + 0.6; ++k)
  {
    odom.addImu(k * kDt, after.imu(k * kDt));
    odom.addLegs(k * kDt, after.legs(k * kDt, odom, kin));
    rejected = rejected || odom.footStatus()[0] == qe::FootStatus::kSlipping;
  }
  EXPECT_TRUE(rejected);
  EXPECT_EQ(odom.counters().velocity_resets, 1u);
  EXPECT_LT((odom.velocityWorld() - after.v).norm(), 0.005) << odom.velocityWorld().transpose();
}

TEST(LegOdometry, NanInputsAreRejectedAndTheStateStaysFinite)
{
  const quadruped_ik::LegKinematics kin(urdf());
  qe::LegOdometry odom = makeOdometry();
  World world(kin);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int k = 0; k <= 300; ++k)
  {
    const double t = k * kDt;
    qe::ImuInput imu = world.imu(t);
    if (k % 7 == 3)
      imu.linear_acceleration.y() = nan;
    if (k % 11 == 5)
      imu.orientation.coeffs() *= 2.0;  // not a unit quaternion
    const qe::ImuResult ri = odom.addImu(t, imu);
    EXPECT_EQ(ri, (k % 7 == 3 || k % 11 == 5) ? qe::ImuResult::kRejected : qe::ImuResult::kAccepted);
    qe::LegInput in = world.legs(t, odom, kin);
    if (k % 5 == 2)
      in.dq[2].x() = nan;
    if (k % 13 == 1)
      in.q[1].z() = std::numeric_limits<double>::infinity();
    const qe::LegResult r = odom.addLegs(t, in);
    if (k > 0)
    {
      EXPECT_EQ(r, qe::LegResult::kUpdated);
      EXPECT_EQ(odom.footStatus()[2], k % 5 == 2 ? qe::FootStatus::kInvalid : qe::FootStatus::kUsed);
    }
  }
  EXPECT_EQ(odom.addLegs(nan, world.legs(1.0, odom, kin)), qe::LegResult::kRejected);
  EXPECT_EQ(odom.addImu(nan, world.imu(1.0)), qe::ImuResult::kRejected);
  EXPECT_TRUE(odom.position().allFinite());
  EXPECT_TRUE(odom.positionCovariance().allFinite());
  EXPECT_LT((odom.velocityWorld() - world.v).norm(), 1e-6);
  EXPECT_GT(odom.counters().imu_rejected, 0u);
  EXPECT_GT(odom.counters().invalid_legs, 0u);
}

TEST(LegOdometry, StaleImuHoldsAttitudeAndKeepsTheLegs)
{
  const quadruped_ik::LegKinematics kin(urdf());
  qe::LegOdometry odom = makeOdometry();
  World world(kin);
  for (int k = 0; k <= 300; ++k)
  {
    const double t = k * kDt;
    if (k < 100)
      odom.addImu(t, world.imu(t));  // then the IMU stops
    EXPECT_NE(odom.addLegs(t, world.legs(t, odom, kin)), qe::LegResult::kNoContact);
  }
  EXPECT_FALSE(odom.imuFresh(odom.time()));
  EXPECT_GT(odom.counters().stale_imu_predictions, 150u);
  EXPECT_LT((odom.velocityWorld() - world.v).norm(), 1e-3);
}

TEST(LegOdometry, NoStanceFootMeansPredictionOnly)
{
  const quadruped_ik::LegKinematics kin(urdf());
  qe::LegOdometry odom = makeOdometry();
  World world(kin);
  odom.addImu(0.0, world.imu(0.0));
  ASSERT_EQ(odom.addLegs(0.0, world.legs(0.0, odom, kin)), qe::LegResult::kInitialised);
  qe::LegInput in = world.legs(kDt, odom, kin);
  in.in_stance = {false, false, false, false};
  const double var_before = odom.velocityCovarianceBody()(0, 0);
  odom.addImu(kDt, world.imu(kDt));
  EXPECT_EQ(odom.addLegs(kDt, in), qe::LegResult::kNoContact);
  EXPECT_GT(odom.velocityCovarianceBody()(0, 0), var_before);
  EXPECT_EQ(odom.counters().no_contact_cycles, 1u);
}

TEST(LegOdometry, LateSamplesAreDroppedAndTimeJumpsReset)
{
  const quadruped_ik::LegKinematics kin(urdf());
  qe::LegOdometry odom = makeOdometry();
  World world(kin);
  for (int k = 0; k <= 30; ++k)
  {
    odom.addImu(5.0 + k * kDt, world.imu(k * kDt));
    odom.addLegs(5.0 + k * kDt, world.legs(k * kDt, odom, kin));
  }
  EXPECT_EQ(odom.addLegs(5.0, world.legs(0.0, odom, kin)), qe::LegResult::kLate);
  EXPECT_EQ(odom.counters().leg_late, 1u);
  EXPECT_EQ(odom.addLegs(1.0, world.legs(0.0, odom, kin)), qe::LegResult::kReset);
  EXPECT_FALSE(odom.initialised());
  EXPECT_EQ(odom.counters().resets, 1u);
}

TEST(LegOdometry, TransitionsInflateTheLegNoise)
{
  const quadruped_ik::LegKinematics kin(urdf());
  std::array<double, 2> var{};
  for (int run = 0; run < 2; ++run)
  {
    qe::LegOdometry odom = makeOdometry();
    World world(kin);
    for (int k = 0; k <= 100; ++k)
    {
      qe::LegInput in = world.legs(k * kDt, odom, kin);
      in.stance_progress.fill(run == 0 ? 0.5 : 0.02);  // mid-stance vs just after touchdown
      odom.addImu(k * kDt, world.imu(k * kDt));
      odom.addLegs(k * kDt, in);
    }
    var[static_cast<std::size_t>(run)] = odom.velocityCovarianceBody()(0, 0);
  }
  EXPECT_GT(var[1], 5.0 * var[0]);
}

TEST(LegOdometry, ImuMountIsApplied)
{
  // IMU yawed 90 degrees and mounted 3 cm above the body origin: the body attitude and rate come out right.
  const quadruped_ik::LegKinematics kin(urdf());
  qe::LegOdometryConfig c = defaultConfig();
  c.imu_rotation = Quaterniond(Eigen::AngleAxisd(M_PI / 2.0, Vector3d::UnitZ()));
  c.imu_position = Vector3d(0.0, 0.0, 0.03);
  qe::LegOdometry odom = makeOdometry(c);
  World world(kin);
  world.w = 0.5;
  for (int k = 0; k <= 150; ++k)
  {
    const double t = k * kDt;
    qe::ImuInput imu = world.imu(t);
    imu.orientation = world.attitude(t) * c.imu_rotation;
    imu.angular_velocity = c.imu_rotation.conjugate() * imu.angular_velocity;
    imu.linear_acceleration = c.imu_rotation.conjugate() * imu.linear_acceleration;
    odom.addImu(t, imu);
    odom.addLegs(t, world.legs(t, odom, kin));
  }
  EXPECT_LT(odom.orientation().angularDistance(world.attitude(150 * kDt)), 1e-9);
  EXPECT_LT((odom.angularVelocityBody() - Vector3d(0.0, 0.0, 0.5)).norm(), 1e-9);
  EXPECT_LT((odom.velocityWorld() - world.v).norm(), 1e-6);
}

// Sphere feet (radius 1 cm) rolling on the ground while the body moves and pitches: the centre of each foot
// moves over the ground; with the radius known the velocity is exact, with point feet assumed it is not.
TEST(LegOdometry, RollingSphereFeet)
{
  const quadruped_ik::LegKinematics kin(urdf());
  const Vector3d v_b(0.2, 0.0, 0.0), w_b(0.0, 0.4, 0.0);
  std::array<double, 2> error{};
  for (int run = 0; run < 2; ++run)
  {
    qe::LegOdometryConfig c;
    c.foot_radius = run == 0 ? 0.01 : 0.0;
    qe::LegOdometry odom = makeOdometry(c);
    qe::LegInput in;
    const Vector3d up = Vector3d::UnitZ();  // level body at this instant
    for (std::size_t i = 0; i < qe::kLegs; ++i)
    {
      Vector3d p;
      Eigen::Matrix3d J;
      odom.footKinematics(i, nominalQ(i), p, J);
      // Angular Jacobian from the URDF's joint axes (roll about x, pitch and knee about y; at zero roll all
      // three are base_link's x, y, y): an independent check of the core's KDL angular rows.
      Eigen::Matrix3d Jw;
      Jw << 1, 0, 0, 0, 1, 1, 0, 0, 0;
      const Eigen::Matrix3d up_x =
          (Eigen::Matrix3d() << 0, -up.z(), up.y(), up.z(), 0, -up.x(), -up.y(), up.x(), 0).finished();
      // (J + rho [up]x Jw) dq = -(v + w x p) - rho [up]x w   (rolling without slip; see leg_odometry.cpp)
      const double rho = 0.01;
      in.q[i] = nominalQ(i);
      in.dq[i] = (J + rho * up_x * Jw).lu().solve(-(v_b + w_b.cross(p)) - rho * up_x * w_b);
      in.valid[i] = true;
      in.in_stance[i] = true;
    }
    qe::ImuInput imu;
    imu.angular_velocity = w_b;
    imu.linear_acceleration = Vector3d(0.0, 0.0, kG);
    odom.addImu(0.0, imu);
    odom.addLegs(0.0, in);
    error[static_cast<std::size_t>(run)] = (odom.velocityWorld() - v_b).norm();
  }
  EXPECT_LT(error[0], 1e-9);
  EXPECT_GT(error[1], 1e-3);
}

TEST(LegOdometry, BadConfigIsRefused)
{
  const auto bad = [](auto change) {
    qe::LegOdometryConfig c;
    change(c);
    return c;
  };
  EXPECT_NO_THROW(qe::validate(qe::LegOdometryConfig()));
  EXPECT_THROW(qe::validate(bad([](qe::LegOdometryConfig& c) {
                 c.accel_noise = -1.0;
               })),
               std::invalid_argument);
  EXPECT_THROW(qe::validate(bad([](qe::LegOdometryConfig& c) {
                 c.foot_velocity_noise = 0.0;
               })),
               std::invalid_argument);
  EXPECT_THROW(qe::validate(bad([](qe::LegOdometryConfig& c) {
                 c.reject_gate = 1.0;
               })),
               std::invalid_argument);
  EXPECT_THROW(qe::validate(bad([](qe::LegOdometryConfig& c) {
                 c.transition_fraction = 0.7;
               })),
               std::invalid_argument);
  EXPECT_THROW(qe::validate(bad([](qe::LegOdometryConfig& c) {
                 c.min_stance_feet = 5;
               })),
               std::invalid_argument);
  EXPECT_THROW(qe::validate(bad([](qe::LegOdometryConfig& c) {
                 c.gravity = std::nan("");
               })),
               std::invalid_argument);
  EXPECT_THROW(qe::validate(bad([](qe::LegOdometryConfig& c) {
                 c.imu_rotation.coeffs() << 0, 0, 0, 2;
               })),
               std::invalid_argument);
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
