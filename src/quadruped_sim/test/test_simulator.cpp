// Simulator core: standing, dropping, servo limits, sensors, human model, lockstep determinism,
// reset, robustness against bad commands, falls and disturbances. No ROS.
#include "quadruped_sim/simulator.h"
#include "test_util.h"

#include <gtest/gtest.h>
#include <quadruped_dynamixel/xm430.h>

#include <cmath>
#include <numeric>
#include <set>

using quadruped_sim::HumanConfig;
using quadruped_sim::RobotModel;
using quadruped_sim::SimConfig;
using quadruped_sim::Simulator;
using quadruped_sim::Terrain;
using quadruped_sim::TerrainConfig;
using namespace quadruped_sim_test;

namespace
{
const RobotModel& model()
{
  static const RobotModel m = RobotModel::fromUrdf(urdfXml());
  return m;
}

struct MeanStd
{
  double mean = 0.0, std = 0.0;
};

MeanStd meanStd(const std::vector<double>& v)
{
  MeanStd r;
  r.mean = std::accumulate(v.begin(), v.end(), 0.0) / v.size();
  double s = 0.0;
  for (double x : v)
    s += (x - r.mean) * (x - r.mean);
  r.std = std::sqrt(s / (v.size() - 1));
  return r;
}

// Lowest point of any foot sphere below the terrain [m, > 0 = penetration].
double footPenetration(const Simulator& sim)
{
  double worst = -INFINITY;
  for (const char* leg : {"fr", "fl", "br", "bl"})
  {
    const Eigen::Vector3d p = sim.framePose(sim.model().frameIndex(std::string(leg) + "_foot")).translation();
    worst = std::max(worst, sim.terrain().height(p.x(), p.y()) - (p.z() - 0.01));
  }
  return worst;
}
}  // namespace

TEST(Standing, TenSecondsOnNominalStance)
{
  Simulator sim(model(), Terrain(TerrainConfig()), standingConfig(model()));
  const Eigen::Vector3d start = sim.groundTruth().pose.translation();
  const std::vector<double> cmd = stance(model());
  double max_pen = 0.0;
  double max_contact_depth = 0.0;
  for (int k = 0; k < static_cast<int>(10.0 / 0.0033); ++k)
  {
    sim.setCommand(cmd);
    sim.step();
    if (sim.time() > 0.5)
    {
      max_pen = std::max(max_pen, footPenetration(sim));
      max_contact_depth = std::max(max_contact_depth, sim.maxPenetration());
    }
  }
  const Eigen::Vector3d end = sim.groundTruth().pose.translation();
  EXPECT_NEAR(end.z(), 0.15, 0.01);
  EXPECT_LT((end - start).head<2>().norm(), 0.005);
  EXPECT_LE(max_pen, 0.002);
  EXPECT_LE(max_contact_depth, 0.002);
  EXPECT_FALSE(sim.fallen());
  EXPECT_LT(sim.tilt(), 0.02);
  RecordProperty("height_m", std::to_string(end.z()));
  RecordProperty("drift_m", std::to_string((end - start).head<2>().norm()));
  RecordProperty("penetration_m", std::to_string(max_pen));
  std::printf("standing 10 s: height %.4f m, drift %.2f mm, penetration %.2f mm (contact depth %.2f mm)\n", end.z(),
              1e3 * (end - start).head<2>().norm(), 1e3 * max_pen, 1e3 * max_contact_depth);
}

namespace
{
// Release 3 cm above the ground. After the first touchdown no foot may move up faster than 0.05 m/s
// (a contact bounce). The trunk rises while the compliant servos re-extend the legs after the impact
// (about 0.09 m/s); a contact launch (the Gazebo problem on heightfields) would be far faster.
void dropTest(const TerrainConfig& tc, const char* label)
{
  SimConfig c = standingConfig(model());
  c.initial.drop = 0.03;
  Simulator sim(model(), Terrain(tc), c);
  const std::vector<double> cmd = stance(model());
  std::vector<int> feet;
  for (const char* leg : {"fr", "fl", "br", "bl"})
    feet.push_back(model().frameIndex(std::string(leg) + "_foot"));
  std::vector<double> foot_z(feet.size()), touch_z(feet.size(), NAN);
  for (std::size_t f = 0; f < feet.size(); ++f)
    foot_z[f] = sim.framePose(feet[f]).translation().z();
  double max_foot_up = 0.0, max_trunk_up = 0.0, max_trunk_z = 0.0, max_pen = 0.0;
  bool touched = false;
  const double dt = 0.0033;
  for (int k = 0; k < static_cast<int>(2.0 / dt); ++k)
  {
    sim.setCommand(cmd);
    sim.step();
    touched = touched || sim.maxPenetration() > 0.0;
    for (std::size_t f = 0; f < feet.size(); ++f)
    {
      const Eigen::Vector3d p = sim.framePose(feet[f]).translation();
      if (touched)
        max_foot_up = std::max(max_foot_up, (p.z() - foot_z[f]) / dt);
      foot_z[f] = p.z();
      const double ground = sim.probeTerrainHeight(p.x(), p.y());
      max_pen = std::max(max_pen, ground - (p.z() - 0.01));
    }
    if (touched)
    {
      const auto& g = sim.groundTruth();
      max_trunk_up = std::max(max_trunk_up, (g.pose.linear() * g.linear).z());
      max_trunk_z = std::max(max_trunk_z, g.pose.translation().z());
    }
  }
  const double rest_z = sim.groundTruth().pose.translation().z();
  EXPECT_TRUE(touched) << label;
  EXPECT_LE(max_foot_up, 0.05) << label;
  EXPECT_LE(max_trunk_up, 0.15) << label;
  EXPECT_LE(max_pen, 0.002) << label;
  EXPECT_FALSE(sim.fallen()) << label;
  std::printf(
      "drop 3 cm on %s: max upward foot speed after touchdown %.4f m/s, trunk re-extension speed %.4f m/s, "
      "trunk peak %.2f mm above rest, foot penetration %.2f mm\n",
      label, max_foot_up, max_trunk_up, 1e3 * (max_trunk_z - rest_z), 1e3 * max_pen);
}
}  // namespace

TEST(Drop, NoBounceOnPlane)
{
  dropTest(TerrainConfig(), "plane");
}

TEST(Drop, NoBounceOnHeightfield)
{
  TerrainConfig tc;
  tc.type = TerrainConfig::Type::kBumps;
  tc.amplitude = 0.02;
  tc.wavelength = 0.3;
  tc.seed = 7;
  dropTest(tc, "heightfield");
}

namespace
{
SimConfig airConfig()
{
  SimConfig c = standingConfig(model());
  c.initial.fix_base = true;
  c.initial.drop = 0.2;  // feet well clear of the ground
  c.servo.position_resolution = 0;
  return c;
}
}  // namespace

TEST(Servo, StepInTheAirNeverExceedsNoLoadSpeed)
{
  Simulator sim(model(), Terrain(TerrainConfig()), airConfig());
  const int knee = model().jointIndex("fr_knee");
  const int pitch = model().jointIndex("fl_hip_pitch");
  std::vector<double> cmd = stance(model());
  for (int k = 0; k < 100; ++k)
  {
    sim.setCommand(cmd);
    sim.step();
  }
  cmd[knee] += 0.5;
  cmd[pitch] -= 0.5;
  double vmax = 0.0;
  for (int k = 0; k < 300; ++k)
  {
    sim.setCommand(cmd);
    sim.step();
    for (std::size_t j = 0; j < sim.jointCount(); ++j)
      vmax = std::max(vmax, std::abs(sim.jointVelocities()[j]));
  }
  EXPECT_LE(vmax, 8.1);
  EXPECT_GT(vmax, 4.0);  // it did move fast: the limit is what bounds it
  EXPECT_NEAR(sim.trueJointPositions()[knee], cmd[knee], 0.02);
  EXPECT_NEAR(sim.trueJointPositions()[pitch], cmd[pitch], 0.02);
  std::printf("servo 0.5 rad step: peak joint speed %.3f rad/s\n", vmax);
}

TEST(Servo, TorqueAboveStallBackDrives)
{
  const int knee = model().jointIndex("fr_knee");
  auto displacement = [&](double torque) {
    Simulator sim(model(), Terrain(TerrainConfig()), airConfig());
    const std::vector<double> cmd = stance(model());
    sim.setExternalJointTorque(knee, torque);
    for (int k = 0; k < 150; ++k)
    {
      sim.setCommand(cmd);
      sim.step();
    }
    return std::make_pair(sim.trueJointPositions()[knee] - cmd[knee], sim.jointVelocities()[knee]);
  };
  const auto below = displacement(2.0);
  const auto above = displacement(4.0);
  std::printf("external knee torque 2 N m: deflection %.3f rad, speed %.3f rad/s; 4 N m: %.3f rad, %.3f rad/s\n",
              below.first, below.second, above.first, above.second);
  EXPECT_LT(std::abs(below.second), 0.05);  // held (with the servo's compliance)
  // The README's figure: 0.147 rad under 2 N m, the real XM430 with its default position P gain 800.
  EXPECT_NEAR(below.first, 0.147, 0.005);
  EXPECT_GT(above.first, 0.5);  // back-driven towards the limit
  EXPECT_GT(above.first, 2.0 * below.first);
}

TEST(Servo, TorqueOffGoesLimpAndOnHolds)
{
  Simulator sim(model(), Terrain(TerrainConfig()), standingConfig(model()));
  for (int k = 0; k < 300; ++k)
    sim.step();
  const double h0 = sim.groundTruth().pose.translation().z();
  sim.setTorqueEnabled(false);
  for (int k = 0; k < 600; ++k)
    sim.step();
  const double h1 = sim.groundTruth().pose.translation().z();
  EXPECT_LT(h1, h0 - 0.05);  // collapsed
  sim.setTorqueEnabled(true);
  for (int k = 0; k < 300; ++k)
    sim.step();
  EXPECT_NEAR(sim.groundTruth().pose.translation().z(), h1, 0.01);  // holds where it is
}

TEST(Servo, LatencyAndQuantisation)
{
  SimConfig c = airConfig();
  c.servo.latency = 0.01;
  c.servo.position_resolution = 4096;
  Simulator sim(model(), Terrain(TerrainConfig()), c);
  std::vector<double> cmd = stance(model());
  cmd[0] = 0.3;
  sim.setCommand(cmd);
  int steps = 0;
  while (sim.targets()[0] != 0.3 && steps < 100)
  {
    sim.step();
    ++steps;
  }
  // 10 ms at 3.3 ms per step: active during the 4th step (targets() shows it after that step).
  EXPECT_EQ(steps, 4);
  const double q = 2.0 * M_PI / 4096.0;
  for (double v : sim.jointPositions())
    EXPECT_NEAR(std::remainder(v, q), 0.0, 1e-9);
}

TEST(Robustness, BadCommandsAreClampedAndCounted)
{
  Simulator sim(model(), Terrain(TerrainConfig()), standingConfig(model()));
  std::vector<double> cmd = stance(model());
  const double before = cmd[1];
  cmd[1] = NAN;
  cmd[2] = 100.0;
  cmd[3] = -INFINITY;
  std::vector<double> vel(cmd.size(), 0.0);
  vel[4] = NAN;
  EXPECT_EQ(sim.setCommand(cmd, &vel), 4);
  EXPECT_EQ(sim.counters().non_finite, 3u);
  EXPECT_EQ(sim.counters().clamped, 1u);
  for (int k = 0; k < 10; ++k)
    sim.step();
  EXPECT_DOUBLE_EQ(sim.targets()[1], before);
  EXPECT_DOUBLE_EQ(sim.targets()[2], model().joints()[2].upper);
  for (double q : sim.jointPositions())
    EXPECT_TRUE(std::isfinite(q));
  EXPECT_THROW(sim.setCommand(std::vector<double>(3, 0.0)), std::invalid_argument);
  EXPECT_THROW(sim.applyWrench(Eigen::Vector3d(NAN, 0, 0), Eigen::Vector3d::Zero(), 1.0), std::invalid_argument);
}

TEST(Robustness, InvalidConfigurationThrows)
{
  SimConfig c = standingConfig(model());
  c.physics.substeps = 0;
  EXPECT_THROW(Simulator(model(), Terrain(TerrainConfig()), c), std::invalid_argument);
  c = standingConfig(model());
  c.initial.joints[2] = 3.0;  // knee outside its limit
  EXPECT_THROW(Simulator(model(), Terrain(TerrainConfig()), c), std::invalid_argument);
  c = standingConfig(model());
  c.imu.gyro_noise_density = -1.0;
  EXPECT_THROW(Simulator(model(), Terrain(TerrainConfig()), c), std::invalid_argument);
  c = standingConfig(model());
  c.imu_frame = "nope";
  EXPECT_THROW(Simulator(model(), Terrain(TerrainConfig()), c), std::invalid_argument);
}

TEST(Imu, AtRestMeasuresGravityWithConfiguredNoise)
{
  SimConfig c = standingConfig(model());
  Simulator sim(model(), Terrain(TerrainConfig()), c);
  for (int k = 0; k < 300; ++k)
    sim.step();
  std::vector<double> ax, ay, az, gx, gz, mz;
  for (int k = 0; k < 3000; ++k)
  {
    sim.step();
    ax.push_back(sim.imu().linear_acceleration.x());
    ay.push_back(sim.imu().linear_acceleration.y());
    az.push_back(sim.imu().linear_acceleration.z());
    gx.push_back(sim.imu().angular_velocity.x());
    gz.push_back(sim.imu().angular_velocity.z());
    mz.push_back(sim.imu().magnetic_field.z());
  }
  const MeanStd sax = meanStd(ax), say = meanStd(ay), saz = meanStd(az), sgx = meanStd(gx), sgz = meanStd(gz);
  // White noise of density N [unit/sqrt(Hz)] sampled every dt has a per-sample standard deviation of
  // N / sqrt(dt) (the discrete-time form of the IMU noise model, as in Kalibr's).
  const double dt = 1e-9 * static_cast<double>(c.physics.control_period_ns);
  const double accel_std = c.imu.accel_noise_density / std::sqrt(dt);
  const double gyro_std = c.imu.gyro_noise_density / std::sqrt(dt);
  EXPECT_NEAR(saz.mean, 9.81, 0.05);
  EXPECT_NEAR(sax.mean, 0.0, 0.1);
  EXPECT_NEAR(say.mean, 0.0, 0.1);
  for (const MeanStd& s : {sax, say, saz})
    EXPECT_NEAR(s.std, accel_std, 0.2 * accel_std);
  for (const MeanStd& s : {sgx, sgz})
    EXPECT_NEAR(s.std, gyro_std, 0.2 * gyro_std);
  // The covariances sim_node publishes come from the same numbers.
  EXPECT_NEAR(sim.imuAccelStd(), accel_std, 1e-12);
  EXPECT_NEAR(sim.imuGyroStd(), gyro_std, 1e-12);
  // Magnetometer: ENU field -3.5e-5 T up, seen in imu_link (level robot).
  EXPECT_NEAR(meanStd(mz).mean, c.imu.mag_field_world.z(), 2e-6);
  std::printf("IMU at rest: accel z %.4f m/s^2, accel std %.4f (configured %.4f), gyro std %.5f (configured %.5f)\n",
              saz.mean, saz.std, accel_std, sgz.std, gyro_std);
}

TEST(Imu, SeesRotation)
{
  SimConfig c = airConfig();
  c.initial.fix_base = false;
  c.physics.gravity = 0.0;
  c.imu.gyro_noise_density = 0.0;
  c.imu.gyro_bias_random_walk = 0.0;
  Simulator sim(model(), Terrain(TerrainConfig()), c);
  sim.applyWrench(Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, 0.5), 0.2);
  for (int k = 0; k < 100; ++k)
    sim.step();
  EXPECT_GT(sim.imu().angular_velocity.z(), 1.0);  // yaw rate positive (counter-clockwise, REP-103)
  EXPECT_NEAR(sim.imu().angular_velocity.z(), sim.groundTruth().angular.z(), 0.05);
}

TEST(LoadCell, ConstantForceModeReadsThatForce)
{
  SimConfig c = airConfig();
  c.human.mode = HumanConfig::Mode::kConstant;
  c.human.constant_force = 12.0;
  c.loadcell.noise_std = 0.1;
  Simulator sim(model(), Terrain(TerrainConfig()), c);
  std::vector<double> f;
  std::set<double> distinct;
  int fresh = 0;
  for (int k = 0; k < 909; ++k)  // 3 s
  {
    sim.step();
    if (sim.time() > 0.1)
    {
      f.push_back(sim.loadcellForce());
      distinct.insert(sim.loadcellForce());
      fresh += sim.loadcellFresh() ? 1 : 0;
    }
  }
  const MeanStd s = meanStd(f);
  EXPECT_NEAR(s.mean, 12.0, 0.05);
  EXPECT_NEAR(s.std, 0.1, 0.03);
  // Sample-and-hold at 80 Hz: about 80 new values per second, not 300.
  EXPECT_NEAR(static_cast<double>(distinct.size()) / 2.9, 80.0, 3.0);
  EXPECT_NEAR(static_cast<double>(fresh) / 2.9, 80.0, 1.0);
}

TEST(Imu, MagnetometerSamplesAtItsOwnRate)
{
  SimConfig c = airConfig();
  c.imu.mag_rate = 100.0;
  Simulator sim(model(), Terrain(TerrainConfig()), c);
  int fresh = 0;
  int held_but_changed = 0;
  const int steps = 909;  // 3 s
  for (int k = 0; k < steps; ++k)
  {
    const Eigen::Vector3d before = sim.imu().magnetic_field;
    sim.step();
    if (sim.magFresh())
      ++fresh;
    else if (sim.imu().magnetic_field != before)
      ++held_but_changed;
  }
  EXPECT_NEAR(fresh / (steps * 0.0033), 100.0, 1.0);
  EXPECT_EQ(held_but_changed, 0);  // held, not redrawn, between samples
  c.imu.mag_rate = 0.0;
  EXPECT_THROW(Simulator(model(), Terrain(TerrainConfig()), c), std::invalid_argument);
}

TEST(Human, WalkerPushesThroughTheSpring)
{
  SimConfig c = airConfig();
  c.human.mode = HumanConfig::Mode::kWalker;
  c.human.start_time = 0.5;
  c.human.speed = 0.1;
  c.human.stiffness = 200.0;
  c.human.damping = 0.0;
  c.loadcell.noise_std = 0.0;
  Simulator sim(model(), Terrain(TerrainConfig()), c);
  while (sim.time() < 1.5)
    sim.step();
  // Welded base: after 1 s of walking at 0.1 m/s the hand is 0.1 m ahead: 20 N through a 200 N/m arm.
  EXPECT_NEAR(sim.trueHandleForce(), 20.0, 0.5);
  EXPECT_NEAR(sim.loadcellForce(), 20.0, 0.5);
}

TEST(Human, ArcWalkerPullsSidewaysAndTwistsTheHandle)
{
  SimConfig c = airConfig();
  c.human.mode = HumanConfig::Mode::kWalker;
  c.human.path = HumanConfig::Path::kArc;
  c.human.turn_distance = 0.0;
  c.human.turn_radius = 0.5;
  c.human.turn_angle = M_PI / 2;
  c.human.start_time = 0.5;
  c.human.speed = 0.1;
  c.human.damping = 0.0;
  c.human.grip_damping = 0.0;
  c.human.button_release_time = 1.2;
  c.loadcell.noise_std = 0.0;
  c.loadcell.torque_noise_std = 0.0;
  Simulator sim(model(), Terrain(TerrainConfig()), c);
  EXPECT_TRUE(sim.buttonHeld());
  while (sim.time() < 1.5)
    sim.step();
  // Welded base; walked 0.5-1.2 s (halted at the release): 0.07 m of a 0.5 m left arc, so the hand is ahead
  // and to the left, turned by 0.14 rad.
  const Eigen::Vector3d w = sim.trueHandleWrench();
  const double phi = 0.07 / 0.5;
  EXPECT_NEAR(sim.handHeading(), phi, 0.005);
  EXPECT_NEAR(w.z(), c.human.grip_stiffness * phi, 0.03);
  EXPECT_NEAR(w.x(), c.human.stiffness * 0.5 * std::sin(phi), 0.5);
  EXPECT_NEAR(w.y(), c.human.stiffness * 0.5 * (1.0 - std::cos(phi)), 0.5);
  EXPECT_GT(w.y(), 1.0);
  // The load cell holds the wrench of its last sample (80 Hz): close to the true one.
  EXPECT_NEAR(sim.loadcellWrench().x(), w.x(), 0.5);
  EXPECT_NEAR(sim.loadcellWrench().y(), w.y(), 0.5);
  EXPECT_NEAR(sim.loadcellWrench().z(), w.z(), 0.05);
  EXPECT_FALSE(sim.buttonHeld());  // released at 1.2 s
}

TEST(Payload, AddsMassAtItsOffsetAndKeepsTheBasePose)
{
  SimConfig c = standingConfig(model());
  Simulator plain(model(), Terrain(TerrainConfig()), c);
  c.payload.mass = 1.0;
  c.payload.offset = Eigen::Vector3d(0.05, 0.0, 0.05);
  Simulator loaded(model(), Terrain(TerrainConfig()), c);
  const auto& b0 = model().bodies()[0];
  const auto& b1 = loaded.model().bodies()[0];
  EXPECT_NEAR(loaded.model().totalMass(), model().totalMass() + 1.0, 1e-12);
  const Eigen::Vector3d com = (b0.mass * b0.com + 1.0 * c.payload.offset) / (b0.mass + 1.0);
  EXPECT_NEAR((b1.com - com).norm(), 0.0, 1e-12);
  // Inertia about the combined com: the box's own plus both parallel-axis terms (about x here).
  const double box_ixx = 1.0 / 12.0 * (0.10 * 0.10 + 0.05 * 0.05);
  const Eigen::Vector3d d0 = b0.com - com, d1 = c.payload.offset - com;
  const double ixx = b0.inertia(0, 0) + b0.mass * (d0.y() * d0.y() + d0.z() * d0.z()) + box_ixx +
                     1.0 * (d1.y() * d1.y() + d1.z() * d1.z());
  EXPECT_NEAR(b1.inertia(0, 0), ixx, 1e-12);
  // base_link starts at the same pose: the body origin moved with the com, the link frame did not.
  EXPECT_NEAR((loaded.groundTruth().pose.translation() - plain.groundTruth().pose.translation()).norm(), 0.0, 1e-9);
  EXPECT_NEAR((loaded.linkPose(0).translation() - plain.linkPose(0).translation()).norm(), 0.0, 1e-9);
  const std::vector<double> cmd = stance(model());
  for (int k = 0; k < static_cast<int>(2.0 / 0.0033); ++k)
  {
    plain.setCommand(cmd);
    plain.step();
    loaded.setCommand(cmd);
    loaded.step();
  }
  const double z_plain = plain.groundTruth().pose.translation().z();
  const double z_loaded = loaded.groundTruth().pose.translation().z();
  std::printf("payload 1 kg: standing height %.4f m (without %.4f m)\n", z_loaded, z_plain);
  EXPECT_FALSE(loaded.fallen());
  EXPECT_LT(z_loaded, z_plain);  // the compliant servos sag under the extra weight
  EXPECT_NEAR(z_loaded, 0.15, 0.01);
  c.payload.size = Eigen::Vector3d(0.1, 0.0, 0.1);
  EXPECT_THROW(Simulator(model(), Terrain(TerrainConfig()), c), std::invalid_argument);
  c.payload.size = Eigen::Vector3d(0.1, 0.1, 0.1);
  c.payload.mass = -1.0;
  EXPECT_THROW(Simulator(model(), Terrain(TerrainConfig()), c), std::invalid_argument);
}

TEST(Human, SpeedProfiles)
{
  HumanConfig c;
  c.mode = HumanConfig::Mode::kWalker;
  c.start_time = 1.0;
  c.profile = HumanConfig::Profile::kRamp;
  c.speed = 0.2;
  c.ramp_time = 2.0;
  quadruped_sim::HumanModel ramp(c);
  EXPECT_DOUBLE_EQ(ramp.walkSpeed(0.5), 0.0);
  EXPECT_NEAR(ramp.walkSpeed(2.0), 0.1, 1e-12);
  EXPECT_NEAR(ramp.walkSpeed(5.0), 0.2, 1e-12);
  c.profile = HumanConfig::Profile::kSteps;
  c.step_times = {1.0, 3.0};
  c.step_speeds = {0.1, 0.3};
  quadruped_sim::HumanModel steps(c);
  EXPECT_DOUBLE_EQ(steps.walkSpeed(2.0), 0.1);
  EXPECT_DOUBLE_EQ(steps.walkSpeed(3.5), 0.3);
  c.step_speeds = {0.1};
  EXPECT_THROW(quadruped_sim::HumanModel bad(c), std::invalid_argument);
}

namespace
{
std::vector<std::vector<double>> runTrace(Simulator& sim, int steps)
{
  std::vector<std::vector<double>> trace;
  std::vector<double> cmd = stance(model());
  const std::vector<double> base = cmd;
  for (int k = 0; k < steps; ++k)
  {
    for (std::size_t j = 0; j < cmd.size(); ++j)
      cmd[j] = base[j] + 0.15 * std::sin(2.0 * M_PI * 2.0 * sim.time() + j);
    sim.setCommand(cmd);
    sim.step();
    std::vector<double> row = sim.jointPositions();
    row.push_back(sim.imu().linear_acceleration.z());
    row.push_back(sim.groundTruth().pose.translation().x());
    trace.push_back(row);
  }
  return trace;
}
}  // namespace

TEST(Lockstep, SameSeedSameJointStatesAndResetRestores)
{
  TerrainConfig tc;
  tc.type = TerrainConfig::Type::kBumps;
  Simulator a(model(), Terrain(tc), standingConfig(model()));
  Simulator b(model(), Terrain(tc), standingConfig(model()));
  const auto ta = runTrace(a, 600);
  const auto tb = runTrace(b, 600);
  EXPECT_TRUE(ta == tb) << "two runs with the same seed differ";
  a.reset();
  EXPECT_EQ(a.timeNs(), 0);
  const auto tr = runTrace(a, 600);
  EXPECT_TRUE(ta == tr) << "reset does not restore the initial state";
  SimConfig other = standingConfig(model());
  other.physics.seed = 2;
  Simulator d(model(), Terrain(tc), other);
  EXPECT_FALSE(ta == runTrace(d, 600)) << "the seed has no effect";
}

TEST(Lockstep, ResetForgetsTheHistory)
{
  // /sim/reset comes at whatever time a trial driver is ready: what ran before must not matter.
  Simulator a(model(), Terrain(TerrainConfig()), standingConfig(model()));
  Simulator b(model(), Terrain(TerrainConfig()), standingConfig(model()));
  runTrace(a, 300);
  runTrace(b, 721);
  b.setCommand(stance(model()));  // a command still in flight at the reset
  a.reset();
  b.reset();
  EXPECT_TRUE(runTrace(a, 600) == runTrace(b, 600)) << "the run after a reset depends on the run before it";
}

TEST(Fall, TippedOverIsReported)
{
  Simulator sim(model(), Terrain(TerrainConfig()), standingConfig(model()));
  for (int k = 0; k < 300; ++k)
    sim.step();
  EXPECT_FALSE(sim.fallen());
  sim.applyWrench(Eigen::Vector3d::Zero(), Eigen::Vector3d(8.0, 0.0, 0.0), 0.3);  // strong roll
  for (int k = 0; k < 600; ++k)
    sim.step();
  EXPECT_TRUE(sim.fallen());
  sim.reset();
  EXPECT_FALSE(sim.fallen());
}

TEST(Disturbance, YawTorqueTurnsCounterClockwise)
{
  Simulator sim(model(), Terrain(TerrainConfig()), standingConfig(model()));
  for (int k = 0; k < 150; ++k)
    sim.step();
  // Above what the feet's friction holds (mu N r ~ 1 x 30 N x 0.13 m ~ 4 N m).
  sim.applyWrench(Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, 6.0), 0.3);
  double max_rate = 0.0;
  for (int k = 0; k < 300; ++k)
  {
    sim.step();
    max_rate = std::max(max_rate, sim.groundTruth().angular.z());
  }
  EXPECT_GT(max_rate, 0.05);
  const Eigen::Matrix3d r = sim.groundTruth().pose.linear();
  EXPECT_GT(std::atan2(r(1, 0), r(0, 0)), 0.005);
}

// A pulse scheduled in sim time starts on the physics step of its start time, not when it is requested.
TEST(Disturbance, ScheduledPulseStartsAtItsSimTime)
{
  Simulator sim(model(), Terrain(TerrainConfig()), standingConfig(model()));
  for (int k = 0; k < 150; ++k)
    sim.step();
  const std::int64_t start_ns = sim.timeNs() + 200000000;  // in 0.2 s
  sim.applyWrench(Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, 6.0), 0.3, start_ns);
  double rate_before = 0.0, rate_during = 0.0;
  while (sim.timeNs() < start_ns + 300000000)
  {
    const bool before = sim.timeNs() < start_ns;
    sim.step();
    (before ? rate_before : rate_during) = std::max(before ? rate_before : rate_during, sim.groundTruth().angular.z());
  }
  EXPECT_LT(rate_before, 1e-3);
  EXPECT_GT(rate_during, 0.05);
  // The wrench ends after its duration: the robot stops turning.
  for (int k = 0; k < 300; ++k)
    sim.step();
  EXPECT_LT(std::abs(sim.groundTruth().angular.z()), 0.01);
}

// /joint_states effort is the motor torque: at rest it equals the servo law b Kp (goal - q) of the
// implicit motor row, and the stance knees carry a few tenths of N m.
TEST(Servo, EffortIsTheMotorTorque)
{
  const SimConfig c = standingConfig(model());
  Simulator sim(model(), Terrain(TerrainConfig()), c);
  const std::vector<double> cmd = stance(model());
  for (int k = 0; k < 600; ++k)
  {
    sim.setCommand(cmd);
    sim.step();
  }
  for (std::size_t j = 0; j < sim.jointCount(); ++j)
  {
    const double law = model().joints()[j].damping * c.servo.position_gain * (cmd[j] - sim.trueJointPositions()[j]);
    EXPECT_NEAR(sim.jointEfforts()[j], law, 0.02) << model().joints()[j].name;
  }
  EXPECT_GT(std::abs(sim.jointEfforts()[model().jointIndex("fr_knee")]), 0.2);
}

// Present Current: with quantisation the effort is a whole number of current units, within half a unit of
// the true torque; noise (seeded) moves it by about its std and repeats after reset; defaults leave it exact.
TEST(Servo, EffortQuantisedToCurrentUnits)
{
  namespace xm = quadruped_dynamixel::xm430;
  const double unit = xm::kAmpsPerCurrentUnit * xm::kTorqueConstant;
  SimConfig c = standingConfig(model());
  EXPECT_FALSE(c.servo.current_quantisation);
  c.servo.current_quantisation = true;
  Simulator sim(model(), Terrain(TerrainConfig()), c);
  c.servo.current_noise_std = 3.0;
  Simulator noisy(model(), Terrain(TerrainConfig()), c);
  const std::vector<double> cmd = stance(model());
  double noise_sq = 0.0;
  int n = 0;
  std::vector<double> first_run;
  for (int k = 0; k < 400; ++k)
  {
    sim.setCommand(cmd);
    sim.step();
    noisy.setCommand(cmd);
    noisy.step();
    for (std::size_t j = 0; j < sim.jointCount(); ++j)
    {
      const double e = sim.jointEfforts()[j], t = sim.trueJointEfforts()[j];
      EXPECT_NEAR(e / unit, std::round(e / unit), 1e-9);
      EXPECT_LE(std::abs(e - t), 0.5 * unit + 1e-12);
      const double en = noisy.jointEfforts()[j];
      EXPECT_NEAR(en / unit, std::round(en / unit), 1e-9);
      noise_sq += (en - noisy.trueJointEfforts()[j]) * (en - noisy.trueJointEfforts()[j]);
      ++n;
      first_run.push_back(en);
    }
  }
  const double std_units = std::sqrt(noise_sq / n) / unit;
  EXPECT_GT(std_units, 2.5);
  EXPECT_LT(std_units, 3.5);
  noisy.reset();
  std::size_t i = 0;
  for (int k = 0; k < 400; ++k)
  {
    noisy.setCommand(cmd);
    noisy.step();
    for (std::size_t j = 0; j < noisy.jointCount(); ++j)
      ASSERT_EQ(noisy.jointEfforts()[j], first_run[i++]);
  }
  c.servo.current_quantisation = false;
  EXPECT_THROW(Simulator bad(model(), Terrain(TerrainConfig()), c), std::invalid_argument);
}
