// SimRos: see sim_ros.h. Parameters are read once, at construction, all from sim.yaml (required there:
// the YAML is the one place their values are written).
#include "sim_ros.h"

#include <geometry_msgs/WrenchStamped.h>
#include <nav_msgs/Odometry.h>
#include <quadruped_common/ros_params.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/MagneticField.h>
#include <std_msgs/Bool.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>
#include <stdexcept>

namespace quadruped_sim
{
namespace
{
const char* const kHint = "load quadruped_bringup/config/sim.yaml";

template <typename T>
void req(const ros::NodeHandle& pnh, const std::string& name, T& value)
{
  value = quadruped_common::required<T>(pnh, name, kHint);
}

void reqUint(const ros::NodeHandle& pnh, const std::string& name, std::uint32_t& value)
{
  const int v = quadruped_common::required<int>(pnh, name, kHint);
  if (v < 0)
    throw std::invalid_argument("parameter " + pnh.resolveName(name) + " must be >= 0");
  value = static_cast<std::uint32_t>(v);
}

Eigen::Vector3d vector3(const ros::NodeHandle& pnh, const std::string& name)
{
  std::vector<double> v;
  quadruped_common::optionalVector(pnh, name, 3, v);
  if (v.size() != 3)
    throw std::runtime_error("parameter " + pnh.resolveName(name) + " is missing (" + kHint + ")");
  return Eigen::Vector3d(v[0], v[1], v[2]);
}

// Every key sim.yaml has (and the launch files set): anything else is a typo and gets a warning.
const std::vector<std::string> kKnownParams = {"joint_names",
                                               "lockstep",
                                               "lockstep_timeout",
                                               "real_time_factor",
                                               "ground_truth_rate",
                                               "world_frame",
                                               "base_frame",
                                               "physics/",
                                               "contact/",
                                               "servo/",
                                               "imu/",
                                               "loadcell/",
                                               "human/",
                                               "payload/",
                                               "terrain/",
                                               "initial/",
                                               "fall_tilt",
                                               "servo_bus",
                                               "loadcell_port",
                                               "dynamixel/",
                                               "loadcell_bridge/"};
}  // namespace

SimRos::SimRos(ros::NodeHandle nh, ros::NodeHandle pnh, ros::CallbackQueue* queue)
  : nh_(nh), pnh_(pnh), queue_(queue), updater_(nh, pnh)
{
  std::string urdf;
  if (!nh_.getParam("robot_description", urdf))
    throw std::invalid_argument("parameter robot_description (the URDF) is not set");
  quadruped_common::warnUnknownParams(pnh_, kKnownParams);
  // Joint order of /joint_states: sim.yaml's joint_names if given, else the URDF's order of movable joints.
  pnh_.getParam("joint_names", joint_names_);
  RobotModel model = RobotModel::fromUrdf(urdf, joint_names_);
  joint_names_.clear();
  for (const auto& j : model.joints())
    joint_names_.push_back(j.name);
  SimConfig c = readConfig(model);
  Terrain terrain(readTerrain());
  sim_ = std::make_unique<Simulator>(std::move(model), std::move(terrain), c);
  const PhysicsConfig& p = c.physics;
  std::ostringstream physics;
  physics << (p.solver == PhysicsConfig::Solver::kDirect ? "direct solver"
                                                         : "quickstep " + std::to_string(p.iterations) + " iterations")
          << ", " << p.substeps << " substeps of " << 1e-6 * static_cast<double>(p.control_period_ns / p.substeps)
          << " ms";
  physics_summary_ = physics.str();
  ROS_INFO("sim: %s", physics_summary_.c_str());

  req(pnh_, "lockstep", lockstep_);
  req(pnh_, "lockstep_timeout", lockstep_timeout_);
  req(pnh_, "real_time_factor", rtf_);
  if (!std::isfinite(lockstep_timeout_) || lockstep_timeout_ <= 0.0)
    throw std::invalid_argument("~lockstep_timeout must be > 0 [s]");
  if (!std::isfinite(rtf_))
    throw std::invalid_argument("~real_time_factor must be finite (<= 0: as fast as possible)");
  double truth_rate = 0.0;
  req(pnh_, "ground_truth_rate", truth_rate);
  if (!std::isfinite(truth_rate) || truth_rate < 0.0)
    throw std::invalid_argument("~ground_truth_rate must be >= 0 [Hz] (0: every control step)");
  const double step_s = 1e-9 * static_cast<double>(p.control_period_ns);
  truth_every_ = truth_rate > 0.0 ? std::max<std::int64_t>(1, std::llround(1.0 / (truth_rate * step_s))) : 1;
  req(pnh_, "world_frame", world_frame_);
  req(pnh_, "base_frame", base_frame_);
  req(pnh_, "imu/stamp_subtract_filter_delay", imu_stamp_subtract_delay_);
  // Like mpu9250_node: the stamp is the time the DLPF output represents, one group delay before t_k. Rounded
  // to whole control periods, so the stamp stays on the simulator's time grid (that of /sim/ground_truth):
  // 3.9 ms becomes 3.3 ms, an error smaller than the real driver's data-ready polling (period / 5).
  const double period = 1e-9 * static_cast<double>(p.control_period_ns);
  imu_stamp_offset_ = ros::Duration(imu_stamp_subtract_delay_ ? period * std::round(c.imu.filter_delay / period) : 0.0);

  setUpEmulatedHardware();
  if (!hw_)
  {
    clock_pub_ = nh_.advertise<rosgraph_msgs::Clock>("/clock", 10);
    joint_pub_ = nh_.advertise<sensor_msgs::JointState>("joint_states", quadruped_common::kStreamQueue);
    cmd_sub_ = nh_.subscribe("joint_commands", 10, &SimRos::onCommand, this, ros::TransportHints().tcpNoDelay());
  }
  // Emulated hardware: the IMU is the one sensor still published by sim_node (see README: mpu9250_node's
  // register code runs against its own SimulatedMpu9250 in tests, not against this simulator).
  imu_pub_ = nh_.advertise<sensor_msgs::Imu>("imu/data_raw", quadruped_common::kStreamQueue);
  mag_pub_ = nh_.advertise<sensor_msgs::MagneticField>("imu/mag", 10);
  if (!hw_ || pnh_.param<std::string>("loadcell_port", "").empty())
  {
    // With an emulated load-cell port, loadcell_bridge publishes these from the frames.
    force_pub_ = nh_.advertise<geometry_msgs::WrenchStamped>("loadcell/force", 10);
    button_pub_ = nh_.advertise<std_msgs::Bool>("loadcell/button", 10);
  }
  // Deep queue: a trial's recorder that falls behind (loaded machine) must not lose ground truth.
  truth_pub_ = nh_.advertise<nav_msgs::Odometry>("sim/ground_truth", 10000);
  fallen_pub_ = nh_.advertise<std_msgs::Bool>("sim/fallen", 1, true);
  reset_srv_ = nh_.advertiseService("sim/reset", &SimRos::onReset, this);
  pause_srv_ = nh_.advertiseService("sim/pause", &SimRos::onPause, this);
  torque_srv_ = nh_.advertiseService("sim/torque_enable", &SimRos::onTorque, this);
  wrench_srv_ = nh_.advertiseService("sim/apply_wrench", &SimRos::onWrench, this);

  updater_.setHardwareID("quadruped_sim");
  updater_.add("simulator", this, &SimRos::diagnose);
  cmd_index_ = quadruped_common::JointIndex(joint_names_);
  cmd_pos_.assign(sim_->jointCount(), 0.0);
  cmd_vel_.assign(sim_->jointCount(), 0.0);
  const double g = sim_->imuGyroStd(), a = sim_->imuAccelStd(), m = sim_->config().imu.mag_noise_std;
  imu_covariance_ = {g * g, a * a, m * m};
}

void SimRos::run(const std::function<bool()>& keep_running)
{
  wall_start_ = ros::WallTime::now();
  sim_start_ = sim_->time();
  publishFallen();
  while (keep_running())
  {
    if (reset_requested_)
    {
      sim_->reset();
      reset_requested_ = false;
      next_diag_ = 0.0;
      wall_start_ = ros::WallTime::now();
      sim_start_ = sim_->time();
      publishFallen();
    }
    const ros::Time stamp = stampNow();
    last_published_ = stamp;
    publish(stamp);
    if (lockstep_ && cmd_sub_.getNumPublishers() > 0)
    {
      // Wait for the command answering this state; time out so a dead controller cannot stall the sim.
      answered_ = false;
      waiting_for_ = stamp;
      const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(lockstep_timeout_);
      while (!answered_ && !reset_requested_ && keep_running())
      {
        const ros::WallTime now = ros::WallTime::now();
        if (now >= deadline)
        {
          ++missed_;
          break;
        }
        queue_->callAvailable(ros::WallDuration(std::min(0.001, (deadline - now).toSec())));
      }
    }
    else
    {
      queue_->callAvailable();
    }
    if (reset_requested_)
      continue;
    hold(keep_running);
    if (reset_requested_)
      continue;
    pace();
    if (hw_)
      hw_->apply(*sim_);
    sim_->step();
    if (hw_)
      hw_->update(*sim_);
    if (sim_->fallen() != fallen_published_)
      publishFallen();
    // Every second of sim time, by the simulator's own clock: Updater::update() would wait for ros::Time to
    // pass its last report again after a /sim/reset took the time back.
    if (sim_->time() >= next_diag_)
    {
      updater_.force_update();
      next_diag_ = sim_->time() + 1.0;
    }
  }
}

// sim/pause: held between the answer of a state and the next step, so every state published is answered
// and a paused run is the run without the pause. Services (resume, reset) and commands are served meanwhile; a
// reset publishes its t = 0 state, takes its answer and holds again.
void SimRos::hold(const std::function<bool()>& keep_running)
{
  if (!paused_)
    return;
  while (paused_ && !reset_requested_ && keep_running())
    queue_->callAvailable(ros::WallDuration(0.01));
  // Pacing restarts from here: it does not race to catch up the time held.
  wall_start_ = ros::WallTime::now();
  sim_start_ = sim_->time();
}

// Simulation time, or in emulated-hardware mode the wall clock (use_sim_time false: the drivers stamp with it).
ros::Time SimRos::stampNow() const
{
  if (hw_)
    return ros::Time::now();
  return ros::Time().fromNSec(static_cast<std::uint64_t>(sim_->timeNs()));
}

// ~servo_bus: the servos become emulated XM430s on a pty (mapping and baud from ~dynamixel/, i.e.
// dynamixel.yaml), ~loadcell_port: the load cell sends lc_frame samples (calibration from
// ~loadcell_bridge/calibration/, i.e. loadcell.yaml). The drivers then own /joint_states and /loadcell/force;
// this node runs free at real time on the wall clock and publishes only /sim/* and the IMU.
void SimRos::setUpEmulatedHardware()
{
  EmulatedHardwareOptions o;
  pnh_.param<std::string>("servo_bus", o.servo_bus, "");
  if (o.servo_bus.empty())
    return;
  const char* const hint = "load quadruped_bringup/config/dynamixel.yaml into ~dynamixel";
  o.baud = quadruped_common::required<int>(pnh_, "dynamixel/baud", hint);
  for (std::size_t j = 0; j < joint_names_.size(); ++j)
  {
    const std::string base = "dynamixel/mapping/" + joint_names_[j] + "/";
    ServoChannel c;
    c.id = quadruped_common::required<int>(pnh_, base + "id", hint);
    c.joint = static_cast<int>(j);
    c.direction = quadruped_common::required<int>(pnh_, base + "direction", hint);
    c.zero_offset = quadruped_common::required<double>(pnh_, base + "zero_offset", hint);
    o.channels.push_back(c);
  }
  pnh_.param<std::string>("loadcell_port", o.loadcell_port, "");
  if (!o.loadcell_port.empty())
  {
    const char* const lc_hint = "load quadruped_bringup/config/loadcell.yaml into ~loadcell_bridge";
    o.loadcell.scale = quadruped_common::required<double>(pnh_, "loadcell_bridge/calibration/scale", lc_hint);
    o.loadcell.offset = quadruped_common::required<double>(pnh_, "loadcell_bridge/calibration/offset", lc_hint);
    o.loadcell.sign = quadruped_common::required<int>(pnh_, "loadcell_bridge/calibration/sign", lc_hint);
  }
  if (sim_->config().servo.latency != 0.0)
    ROS_WARN("sim: emulated bus with servo/latency %.4f s: the bus adds its own, 0 is meant here",
             sim_->config().servo.latency);
  hw_ = std::make_unique<EmulatedHardware>(o, sim_->config().initial.joints);
  lockstep_ = false;  // the driver's loop is paced by the bus, not by this node
  if (rtf_ != 1.0)
    ROS_WARN("sim: emulated hardware runs at real time (real_time_factor %.2f replaced by 1)", rtf_);
  rtf_ = 1.0;
  ROS_INFO("sim: emulated servo bus on %s (%s, %d baud)%s%s", o.servo_bus.c_str(), hw_->servoBusPath().c_str(), o.baud,
           o.loadcell_port.empty() ? "" : ", load cell on ", o.loadcell_port.c_str());
}

SimConfig SimRos::readConfig(const RobotModel& model)
{
  SimConfig c;
  PhysicsConfig& p = c.physics;
  double period = 0.0;
  req(pnh_, "physics/control_period", period);
  if (!std::isfinite(period) || period <= 0.0 || period > 1.0)
    throw std::invalid_argument("~physics/control_period must be in (0, 1] s");
  p.control_period_ns = std::llround(period * 1e9);
  req(pnh_, "physics/substeps", p.substeps);
  if (p.substeps >= 1)
    p.control_period_ns -= p.control_period_ns % p.substeps;  // whole ns per substep
  req(pnh_, "physics/gravity", p.gravity);
  std::string solver;
  req(pnh_, "physics/solver", solver);
  if (solver == "direct")
    p.solver = PhysicsConfig::Solver::kDirect;
  else if (solver == "quickstep")
    p.solver = PhysicsConfig::Solver::kQuickStep;
  else
    throw std::invalid_argument("~physics/solver must be 'direct' or 'quickstep', not '" + solver + "'");
  req(pnh_, "physics/iterations", p.iterations);
  req(pnh_, "physics/sor", p.sor);
  req(pnh_, "physics/erp", p.erp);
  req(pnh_, "physics/cfm", p.cfm);
  reqUint(pnh_, "physics/seed", p.seed);
  req(pnh_, "contact/mu", p.contact_mu);
  req(pnh_, "contact/erp", p.contact_erp);
  req(pnh_, "contact/cfm", p.contact_cfm);
  req(pnh_, "contact/max_correcting_vel", p.max_correcting_vel);
  req(pnh_, "contact/surface_layer", p.surface_layer);

  ServoConfig& s = c.servo;
  req(pnh_, "servo/position_gain", s.position_gain);
  req(pnh_, "servo/back_emf_damping", s.back_emf_damping);
  req(pnh_, "servo/max_torque", s.max_torque);
  req(pnh_, "servo/max_velocity", s.max_velocity);
  req(pnh_, "servo/latency", s.latency);
  req(pnh_, "servo/position_resolution", s.position_resolution);
  req(pnh_, "servo/velocity_resolution", s.velocity_resolution);
  req(pnh_, "servo/velocity_feedforward", s.velocity_feedforward);
  req(pnh_, "servo/current_quantisation", s.current_quantisation);
  req(pnh_, "servo/current_noise_std", s.current_noise_std);

  ImuConfig& i = c.imu;
  req(pnh_, "imu/gyro_noise_density", i.gyro_noise_density);
  req(pnh_, "imu/accel_noise_density", i.accel_noise_density);
  req(pnh_, "imu/gyro_bias_random_walk", i.gyro_bias_random_walk);
  req(pnh_, "imu/accel_bias_random_walk", i.accel_bias_random_walk);
  req(pnh_, "imu/gyro_bias_initial_std", i.gyro_bias_initial_std);
  req(pnh_, "imu/accel_bias_initial_std", i.accel_bias_initial_std);
  req(pnh_, "imu/filter_delay", i.filter_delay);
  req(pnh_, "imu/mag_noise_std", i.mag_noise_std);
  req(pnh_, "imu/mag_rate", i.mag_rate);
  i.mag_field_world = vector3(pnh_, "imu/mag_field");
  req(pnh_, "imu/frame", c.imu_frame);

  req(pnh_, "loadcell/rate", c.loadcell.rate);
  req(pnh_, "loadcell/noise_std", c.loadcell.noise_std);
  req(pnh_, "loadcell/torque_noise_std", c.loadcell.torque_noise_std);
  req(pnh_, "loadcell/frame", c.loadcell_frame);

  HumanConfig& h = c.human;
  std::string mode, profile;
  req(pnh_, "human/mode", mode);
  req(pnh_, "human/profile", profile);
  h.mode = HumanConfig::parseMode(mode);
  h.profile = HumanConfig::parseProfile(profile);
  req(pnh_, "human/constant_force", h.constant_force);
  req(pnh_, "human/stiffness", h.stiffness);
  req(pnh_, "human/damping", h.damping);
  req(pnh_, "human/max_force", h.max_force);
  req(pnh_, "human/start_time", h.start_time);
  req(pnh_, "human/speed", h.speed);
  req(pnh_, "human/ramp_time", h.ramp_time);
  req(pnh_, "human/step_times", h.step_times);
  req(pnh_, "human/step_speeds", h.step_speeds);
  req(pnh_, "human/grip_stiffness", h.grip_stiffness);
  req(pnh_, "human/grip_damping", h.grip_damping);
  req(pnh_, "human/max_torque", h.max_torque);
  std::string path;
  req(pnh_, "human/path", path);
  h.path = HumanConfig::parsePath(path);
  req(pnh_, "human/turn_distance", h.turn_distance);
  req(pnh_, "human/turn_radius", h.turn_radius);
  req(pnh_, "human/turn_angle", h.turn_angle);
  req(pnh_, "human/button_release_time", h.button_release_time);

  req(pnh_, "payload/mass", c.payload.mass);
  c.payload.offset = vector3(pnh_, "payload/offset");
  c.payload.size = vector3(pnh_, "payload/size");

  InitialState& in = c.initial;
  req(pnh_, "initial/x", in.x);
  req(pnh_, "initial/y", in.y);
  req(pnh_, "initial/yaw", in.yaw);
  req(pnh_, "initial/height", in.height);
  req(pnh_, "initial/drop", in.drop);
  req(pnh_, "initial/fix_base", in.fix_base);
  std::map<std::string, double> joints;
  pnh_.getParam("initial/joints", joints);
  in.joints.assign(model.joints().size(), 0.0);
  for (const auto& kv : joints)
  {
    const int j = model.jointIndex(kv.first);
    if (j < 0)
      throw std::invalid_argument("~initial/joints: '" + kv.first + "' is not a movable joint of the URDF");
    in.joints[j] = kv.second;
  }
  if (joints.empty())
    ROS_WARN("~initial/joints not set: starting with every joint at 0 rad");
  req(pnh_, "fall_tilt", c.fall_tilt);
  return c;
}

TerrainConfig SimRos::readTerrain()
{
  TerrainConfig t;
  std::string type;
  req(pnh_, "terrain/type", type);
  t.type = TerrainConfig::parseType(type);
  req(pnh_, "terrain/slope_angle", t.slope_angle);
  req(pnh_, "terrain/size_x", t.size_x);
  req(pnh_, "terrain/size_y", t.size_y);
  req(pnh_, "terrain/resolution", t.resolution);
  req(pnh_, "terrain/amplitude", t.amplitude);
  req(pnh_, "terrain/wavelength", t.wavelength);
  reqUint(pnh_, "terrain/seed", t.seed);
  req(pnh_, "terrain/csv_file", t.csv_file);
  req(pnh_, "terrain/step_height", t.step_height);
  req(pnh_, "terrain/step_x", t.step_x);
  return t;
}

// A new message for every publish: with nodelets the subscribers hold this very object (zero copy), so a
// published message is never touched again.
void SimRos::publish(const ros::Time& stamp)
{
  rosgraph_msgs::ClockPtr clock(new rosgraph_msgs::Clock);
  clock->clock = stamp;
  clock_pub_.publish(clock);

  sensor_msgs::JointStatePtr js(new sensor_msgs::JointState);
  js->header.stamp = stamp;
  js->name = joint_names_;
  js->position = sim_->jointPositions();
  js->velocity = sim_->jointVelocities();
  js->effort = sim_->jointEfforts();
  joint_pub_.publish(js);

  publishImu(stamp);

  if (sim_->loadcellFresh())
  {
    geometry_msgs::WrenchStampedPtr force(new geometry_msgs::WrenchStamped);
    force->header.stamp = stamp;
    force->header.frame_id = sim_->config().loadcell_frame;
    const Eigen::Vector3d& w = sim_->loadcellWrench();
    force->wrench.force.x = w.x();
    force->wrench.force.y = w.y();
    force->wrench.torque.z = w.z();
    force_pub_.publish(force);
    // Like loadcell_bridge: the button state with every sample.
    std_msgs::BoolPtr button(new std_msgs::Bool);
    button->data = sim_->buttonHeld();
    button_pub_.publish(button);
  }

  if ((sim_->timeNs() / sim_->config().physics.control_period_ns) % truth_every_ != 0)
    return;
  const GroundTruth& g = sim_->groundTruth();
  nav_msgs::OdometryPtr truth(new nav_msgs::Odometry);
  truth->header.stamp = stamp;
  truth->header.frame_id = world_frame_;
  truth->child_frame_id = base_frame_;
  truth->pose.pose.position.x = g.pose.translation().x();
  truth->pose.pose.position.y = g.pose.translation().y();
  truth->pose.pose.position.z = g.pose.translation().z();
  const Eigen::Quaterniond q(g.pose.linear());
  truth->pose.pose.orientation.w = q.w();
  truth->pose.pose.orientation.x = q.x();
  truth->pose.pose.orientation.y = q.y();
  truth->pose.pose.orientation.z = q.z();
  truth->twist.twist.linear.x = g.linear.x();
  truth->twist.twist.linear.y = g.linear.y();
  truth->twist.twist.linear.z = g.linear.z();
  truth->twist.twist.angular.x = g.angular.x();
  truth->twist.twist.angular.y = g.angular.y();
  truth->twist.twist.angular.z = g.angular.z();
  truth_pub_.publish(truth);
}

// The DLPF output at t_k represents the motion one group delay earlier: stamped like mpu9250_node (t_k minus
// the delay). Samples before t = delay have no stamp >= 0 and are not published (the chip is still starting).
void SimRos::publishImu(const ros::Time& stamp)
{
  if (!hw_ && stamp.toSec() < imu_stamp_offset_.toSec())
    return;
  const ros::Time imu_stamp = stamp - imu_stamp_offset_;
  const ImuSample& s = sim_->imu();
  sensor_msgs::ImuPtr imu(new sensor_msgs::Imu);
  imu->header.stamp = imu_stamp;
  imu->header.frame_id = sim_->config().imu_frame;
  imu->orientation_covariance[0] = -1.0;  // data_raw: no orientation (REP-145)
  imu->angular_velocity.x = s.angular_velocity.x();
  imu->angular_velocity.y = s.angular_velocity.y();
  imu->angular_velocity.z = s.angular_velocity.z();
  imu->linear_acceleration.x = s.linear_acceleration.x();
  imu->linear_acceleration.y = s.linear_acceleration.y();
  imu->linear_acceleration.z = s.linear_acceleration.z();
  for (int k = 0; k < 3; ++k)
  {
    imu->angular_velocity_covariance[4 * k] = imu_covariance_[0];
    imu->linear_acceleration_covariance[4 * k] = imu_covariance_[1];
  }
  imu_pub_.publish(imu);
  // The magnetometer (100 Hz) and the HX711 (80 Hz) publish their own samples only, like their drivers.
  if (sim_->magFresh())
  {
    sensor_msgs::MagneticFieldPtr mag(new sensor_msgs::MagneticField);
    mag->header = imu->header;
    mag->magnetic_field.x = s.magnetic_field.x();
    mag->magnetic_field.y = s.magnetic_field.y();
    mag->magnetic_field.z = s.magnetic_field.z();
    for (int k = 0; k < 3; ++k)
      mag->magnetic_field_covariance[4 * k] = imu_covariance_[2];
    mag_pub_.publish(mag);
  }
}

void SimRos::publishFallen()
{
  fallen_published_ = sim_->fallen();
  std_msgs::BoolPtr b(new std_msgs::Bool);
  b->data = fallen_published_;
  fallen_pub_.publish(b);
  if (fallen_published_)
    ROS_WARN("sim: the robot fell (tilt %.1f deg%s) at t = %.3f s", sim_->tilt() * 180.0 / M_PI,
             sim_->trunkContact() ? ", trunk on the ground" : "", sim_->time());
}

// Hold the real-time factor (<= 0: as fast as possible).
void SimRos::pace()
{
  if (rtf_ <= 0.0)
    return;
  const double ahead = (sim_->time() - sim_start_) / rtf_ - (ros::WallTime::now() - wall_start_).toSec();
  if (ahead > 0.0)
    ros::WallDuration(ahead).sleep();
  else if (ahead < -0.5)
    wall_start_ += ros::WallDuration(-ahead);  // fell behind (debugger, load): do not race to catch up
}

void SimRos::onCommand(const sensor_msgs::JointState::ConstPtr& msg)
{
  const std::size_t n = sim_->jointCount();
  if (lockstep_ && !hw_ && msg->header.stamp > last_published_)
  {
    // Stamped after every state of this timeline: an answer to a state from before a /sim/reset, still in
    // flight. Applied, it would make the run after the reset depend on when the reset came.
    ++stale_commands_;
    return;
  }
  if (msg->position.size() != msg->name.size() || (!msg->velocity.empty() && msg->velocity.size() != msg->name.size()))
  {
    ++bad_commands_;
    ROS_WARN_THROTTLE(5.0, "joint_commands: name[], position[] (and velocity[] if given) differ in length: ignored");
    return;
  }
  cmd_index_.update(msg->name);
  // Joints absent from the message keep their current target.
  for (std::size_t i = 0; i < n; ++i)
  {
    cmd_pos_[i] = sim_->targets()[i];
    cmd_vel_[i] = 0.0;
  }
  cmd_index_.gather(msg->position, cmd_pos_);
  if (!msg->velocity.empty())
    cmd_index_.gather(msg->velocity, cmd_vel_);
  if (cmd_index_.unknown() > 0)
  {
    ++bad_commands_;
    ROS_WARN_THROTTLE(5.0, "joint_commands: unknown joint names ignored");
  }
  sim_->setCommand(cmd_pos_, &cmd_vel_);
  if (msg->header.stamp == waiting_for_)
    answered_ = true;
}

bool SimRos::onReset(std_srvs::Empty::Request&, std_srvs::Empty::Response&)
{
  reset_requested_ = true;
  ROS_INFO("sim: reset");
  return true;
}

bool SimRos::onPause(std_srvs::SetBool::Request& req, std_srvs::SetBool::Response& res)
{
  if (hw_)
  {
    // The drivers run on the wall clock against the emulated servos: frozen physics would be a fault to them.
    res.success = false;
    res.message = "emulated hardware runs in real time: no pause";
    return true;
  }
  paused_ = req.data;
  res.success = true;
  res.message = paused_ ? "holding after the answer of the state in progress" : "running";
  ROS_INFO("sim: %s", res.message.c_str());
  updater_.force_update();
  return true;
}

bool SimRos::onTorque(std_srvs::SetBool::Request& req, std_srvs::SetBool::Response& res)
{
  sim_->setTorqueEnabled(req.data);
  res.success = true;
  res.message = req.data ? "torque on" : "torque off (limp)";
  return true;
}

bool SimRos::onWrench(quadruped_msgs::ApplyWrench::Request& req, quadruped_msgs::ApplyWrench::Response& res)
{
  const auto& w = req.wrench;
  // A start that has already passed means the caller's timing failed: refuse rather than apply it late.
  if (!req.start.isZero() && static_cast<std::int64_t>(req.start.toNSec()) < sim_->timeNs())
  {
    res.success = false;
    res.message = "start " + std::to_string(req.start.toSec()) + " s is before the sim time " +
                  std::to_string(sim_->time()) + " s";
    return true;
  }
  try
  {
    sim_->applyWrench(Eigen::Vector3d(w.force.x, w.force.y, w.force.z),
                      Eigen::Vector3d(w.torque.x, w.torque.y, w.torque.z), req.duration,
                      static_cast<std::int64_t>(req.start.toNSec()));
    res.success = true;
    res.message = "applied";
  }
  catch (const std::invalid_argument& e)
  {
    res.success = false;
    res.message = e.what();
  }
  return true;
}

void SimRos::diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat)
{
  const SimCounters& c = sim_->counters();
  const ros::WallTime now = ros::WallTime::now();
  const double wall = (now - diag_wall_).toSec();
  const double rtf = wall > 0.0 && sim_->time() >= diag_sim_ ? (sim_->time() - diag_sim_) / wall : 0.0;
  diag_wall_ = now;
  diag_sim_ = sim_->time();
  if (sim_->fallen())
    stat.summary(diagnostic_msgs::DiagnosticStatus::ERROR, "robot fell");
  else if (missed_ > diag_missed_ || c.non_finite + c.clamped + bad_commands_ > diag_bad_)
    stat.summary(diagnostic_msgs::DiagnosticStatus::WARN, "missed deadlines or bad commands since last report");
  else
    stat.summary(diagnostic_msgs::DiagnosticStatus::OK, paused_ ? "paused" : "running");
  diag_missed_ = missed_;
  diag_bad_ = c.non_finite + c.clamped + bad_commands_;
  stat.add("sim time [s]", sim_->time());
  stat.add("real-time factor", rtf);
  stat.add("mode", hw_ ? "emulated hardware (real time)" : lockstep_ ? "lockstep" : "free-running");
  if (hw_)
  {
    stat.add("load-cell frames sent", hw_->loadcellFrames());
    stat.add("load-cell frames dropped", hw_->loadcellDropped());
  }
  stat.add("physics", physics_summary_);
  stat.add("paused", paused_);
  stat.add("controller connected", cmd_sub_.getNumPublishers() > 0);
  stat.add("missed deadlines", missed_);
  stat.add("commands", c.commands);
  stat.add("clamped command values", c.clamped);
  stat.add("non-finite command values", c.non_finite);
  stat.add("malformed commands", bad_commands_);
  stat.add("commands from before a reset dropped", stale_commands_);
  stat.add("torque", sim_->torqueEnabled() ? "on" : "off");
  stat.add("fallen", sim_->fallen());
  stat.add("tilt [deg]", sim_->tilt() * 180.0 / M_PI);
  stat.add("max penetration [m]", sim_->maxPenetration());
}
}  // namespace quadruped_sim
