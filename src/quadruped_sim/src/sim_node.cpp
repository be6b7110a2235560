// sim_node: thin ROS wrapper around quadruped_sim::Simulator. Publishes the robot's topics (the same
// as the real robot's drivers), /clock and the simulator's own ground truth; steps in lockstep with
// the /joint_commands answering each /joint_states (DESIGN.md section 4) or free-running.
// Everything (ODE included) runs in the main thread: callbacks are processed between steps.
#include "quadruped_sim/simulator.h"

#include <diagnostic_updater/diagnostic_updater.h>
#include <geometry_msgs/WrenchStamped.h>
#include <nav_msgs/Odometry.h>
#include <quadruped_msgs/ApplyWrench.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/JointState.h>
#include <sensor_msgs/MagneticField.h>
#include <std_msgs/Bool.h>
#include <std_srvs/Empty.h>
#include <std_srvs/SetBool.h>

#include <Eigen/Geometry>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace quadruped_sim
{
namespace
{
const std::vector<std::string> kDefaultJoints = {"fr_hip_roll",  "fr_hip_pitch", "fr_knee",      "fl_hip_roll",
                                                 "fl_hip_pitch", "fl_knee",      "br_hip_roll",  "br_hip_pitch",
                                                 "br_knee",      "bl_hip_roll",  "bl_hip_pitch", "bl_knee"};

Eigen::Vector3d vectorParam(ros::NodeHandle& nh, const std::string& name, const Eigen::Vector3d& def)
{
  std::vector<double> v;
  if (!nh.getParam(name, v))
    return def;
  if (v.size() != 3)
    throw std::invalid_argument("~" + name + " must be a list of 3 numbers");
  return Eigen::Vector3d(v[0], v[1], v[2]);
}

class SimNode
{
public:
  SimNode(ros::NodeHandle& nh, ros::NodeHandle& pnh) : nh_(nh), pnh_(pnh), updater_(nh, pnh)
  {
    std::string urdf;
    if (!nh.getParam("robot_description", urdf))
      throw std::invalid_argument("parameter robot_description (the URDF) is not set");
    pnh.param("joint_names", joint_names_, kDefaultJoints);
    RobotModel model = RobotModel::fromUrdf(urdf, joint_names_);
    SimConfig c = readConfig(model);
    Terrain terrain(readTerrain());
    sim_ = std::make_unique<Simulator>(std::move(model), std::move(terrain), c);
    const PhysicsConfig& p = c.physics;
    std::ostringstream physics;
    physics << (p.solver == PhysicsConfig::Solver::kDirect
                    ? "direct solver"
                    : "quickstep " + std::to_string(p.iterations) + " iterations")
            << ", " << p.substeps << " substeps of " << 1e-6 * static_cast<double>(p.control_period_ns / p.substeps)
            << " ms";
    physics_summary_ = physics.str();
    ROS_INFO("sim: %s", physics_summary_.c_str());

    pnh.param("lockstep", lockstep_, true);
    pnh.param("lockstep_timeout", lockstep_timeout_, 0.5);
    pnh.param("real_time_factor", rtf_, 1.0);
    if (!std::isfinite(lockstep_timeout_) || lockstep_timeout_ <= 0.0)
      throw std::invalid_argument("~lockstep_timeout must be > 0 [s]");
    if (!std::isfinite(rtf_))
      throw std::invalid_argument("~real_time_factor must be finite (<= 0: as fast as possible)");
    pnh.param<std::string>("world_frame", world_frame_, "world");
    pnh.param<std::string>("base_frame", base_frame_, "base_link");

    clock_pub_ = nh.advertise<rosgraph_msgs::Clock>("/clock", 10);
    joint_pub_ = nh.advertise<sensor_msgs::JointState>("joint_states", 10);
    imu_pub_ = nh.advertise<sensor_msgs::Imu>("imu/data_raw", 10);
    mag_pub_ = nh.advertise<sensor_msgs::MagneticField>("imu/mag", 10);
    force_pub_ = nh.advertise<geometry_msgs::WrenchStamped>("loadcell/force", 10);
    // Deep queue: a trial's recorder that falls behind (loaded machine) must not lose ground truth.
    truth_pub_ = nh.advertise<nav_msgs::Odometry>("sim/ground_truth", 10000);
    fallen_pub_ = nh.advertise<std_msgs::Bool>("sim/fallen", 1, true);
    cmd_sub_ = nh.subscribe("joint_commands", 10, &SimNode::onCommand, this, ros::TransportHints().tcpNoDelay());
    reset_srv_ = nh.advertiseService("sim/reset", &SimNode::onReset, this);
    torque_srv_ = nh.advertiseService("sim/torque_enable", &SimNode::onTorque, this);
    wrench_srv_ = nh.advertiseService("sim/apply_wrench", &SimNode::onWrench, this);

    updater_.setHardwareID("quadruped_sim");
    updater_.add("simulator", this, &SimNode::diagnose);
    prepareMessages();
    cmd_pos_.assign(sim_->jointCount(), 0.0);
    cmd_vel_.assign(sim_->jointCount(), 0.0);
  }

  void run()
  {
    ros::CallbackQueue* queue = ros::getGlobalCallbackQueue();
    wall_start_ = ros::WallTime::now();
    sim_start_ = sim_->time();
    publishFallen();
    while (ros::ok())
    {
      if (reset_requested_)
      {
        sim_->reset();
        reset_requested_ = false;
        wall_start_ = ros::WallTime::now();
        sim_start_ = sim_->time();
        publishFallen();
      }
      const ros::Time stamp = ros::Time().fromNSec(static_cast<std::uint64_t>(sim_->timeNs()));
      publish(stamp);
      if (lockstep_ && cmd_sub_.getNumPublishers() > 0)
      {
        // Wait for the command answering this state; time out so a dead controller cannot stall the sim.
        answered_ = false;
        waiting_for_ = stamp;
        const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(lockstep_timeout_);
        while (!answered_ && !reset_requested_ && ros::ok())
        {
          const ros::WallTime now = ros::WallTime::now();
          if (now >= deadline)
          {
            ++missed_;
            break;
          }
          queue->callAvailable(ros::WallDuration(std::min(0.001, (deadline - now).toSec())));
        }
      }
      else
      {
        queue->callAvailable();
      }
      if (reset_requested_)
        continue;
      pace();
      sim_->step();
      if (sim_->fallen() != fallen_published_)
        publishFallen();
      updater_.update();
    }
  }

private:
  SimConfig readConfig(const RobotModel& model)
  {
    SimConfig c;
    PhysicsConfig& p = c.physics;
    double period = 0.0033;
    pnh_.param("physics/control_period", period, period);
    if (!std::isfinite(period) || period <= 0.0 || period > 1.0)
      throw std::invalid_argument("~physics/control_period must be in (0, 1] s");
    p.control_period_ns = std::llround(period * 1e9);
    pnh_.param("physics/substeps", p.substeps, p.substeps);
    if (p.substeps >= 1)
      p.control_period_ns -= p.control_period_ns % p.substeps;  // whole ns per substep
    pnh_.param("physics/gravity", p.gravity, p.gravity);
    std::string solver = p.solver == PhysicsConfig::Solver::kDirect ? "direct" : "quickstep";
    pnh_.param("physics/solver", solver, solver);
    if (solver == "direct")
      p.solver = PhysicsConfig::Solver::kDirect;
    else if (solver == "quickstep")
      p.solver = PhysicsConfig::Solver::kQuickStep;
    else
      throw std::invalid_argument("~physics/solver must be 'direct' or 'quickstep', not '" + solver + "'");
    pnh_.param("physics/iterations", p.iterations, p.iterations);
    pnh_.param("physics/sor", p.sor, p.sor);
    pnh_.param("physics/erp", p.erp, p.erp);
    pnh_.param("physics/cfm", p.cfm, p.cfm);
    int seed = static_cast<int>(p.seed);
    pnh_.param("physics/seed", seed, seed);
    p.seed = static_cast<std::uint32_t>(seed);
    pnh_.param("contact/mu", p.contact_mu, p.contact_mu);
    pnh_.param("contact/erp", p.contact_erp, p.contact_erp);
    pnh_.param("contact/cfm", p.contact_cfm, p.contact_cfm);
    pnh_.param("contact/max_correcting_vel", p.max_correcting_vel, p.max_correcting_vel);
    pnh_.param("contact/surface_layer", p.surface_layer, p.surface_layer);

    ServoConfig& s = c.servo;
    pnh_.param("servo/position_gain", s.position_gain, s.position_gain);
    pnh_.param("servo/back_emf_damping", s.back_emf_damping, s.back_emf_damping);
    pnh_.param("servo/max_torque", s.max_torque, s.max_torque);
    pnh_.param("servo/max_velocity", s.max_velocity, s.max_velocity);
    pnh_.param("servo/latency", s.latency, s.latency);
    pnh_.param("servo/position_resolution", s.position_resolution, s.position_resolution);
    pnh_.param("servo/velocity_resolution", s.velocity_resolution, s.velocity_resolution);
    pnh_.param("servo/velocity_feedforward", s.velocity_feedforward, s.velocity_feedforward);

    ImuConfig& i = c.imu;
    pnh_.param("imu/gyro_noise_density", i.gyro_noise_density, i.gyro_noise_density);
    pnh_.param("imu/accel_noise_density", i.accel_noise_density, i.accel_noise_density);
    pnh_.param("imu/gyro_bias_random_walk", i.gyro_bias_random_walk, i.gyro_bias_random_walk);
    pnh_.param("imu/accel_bias_random_walk", i.accel_bias_random_walk, i.accel_bias_random_walk);
    pnh_.param("imu/gyro_bias_initial_std", i.gyro_bias_initial_std, i.gyro_bias_initial_std);
    pnh_.param("imu/accel_bias_initial_std", i.accel_bias_initial_std, i.accel_bias_initial_std);
    pnh_.param("imu/filter_delay", i.filter_delay, i.filter_delay);
    pnh_.param("imu/mag_noise_std", i.mag_noise_std, i.mag_noise_std);
    pnh_.param("imu/mag_rate", i.mag_rate, i.mag_rate);
    i.mag_field_world = vectorParam(pnh_, "imu/mag_field", i.mag_field_world);
    pnh_.param("imu/frame", c.imu_frame, c.imu_frame);

    pnh_.param("loadcell/rate", c.loadcell.rate, c.loadcell.rate);
    pnh_.param("loadcell/noise_std", c.loadcell.noise_std, c.loadcell.noise_std);
    pnh_.param("loadcell/frame", c.loadcell_frame, c.loadcell_frame);

    HumanConfig& h = c.human;
    std::string mode = "off";
    std::string profile = "constant";
    pnh_.param("human/mode", mode, mode);
    pnh_.param("human/profile", profile, profile);
    h.mode = HumanConfig::parseMode(mode);
    h.profile = HumanConfig::parseProfile(profile);
    pnh_.param("human/constant_force", h.constant_force, h.constant_force);
    pnh_.param("human/stiffness", h.stiffness, h.stiffness);
    pnh_.param("human/damping", h.damping, h.damping);
    pnh_.param("human/max_force", h.max_force, h.max_force);
    pnh_.param("human/start_time", h.start_time, h.start_time);
    pnh_.param("human/speed", h.speed, h.speed);
    pnh_.param("human/ramp_time", h.ramp_time, h.ramp_time);
    pnh_.param("human/step_times", h.step_times, h.step_times);
    pnh_.param("human/step_speeds", h.step_speeds, h.step_speeds);

    InitialState& in = c.initial;
    pnh_.param("initial/x", in.x, in.x);
    pnh_.param("initial/y", in.y, in.y);
    pnh_.param("initial/yaw", in.yaw, in.yaw);
    pnh_.param("initial/height", in.height, in.height);
    pnh_.param("initial/drop", in.drop, in.drop);
    pnh_.param("initial/fix_base", in.fix_base, in.fix_base);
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
    pnh_.param("fall_tilt", c.fall_tilt, c.fall_tilt);
    return c;
  }

  TerrainConfig readTerrain()
  {
    TerrainConfig t;
    std::string type = "flat";
    pnh_.param("terrain/type", type, type);
    t.type = TerrainConfig::parseType(type);
    pnh_.param("terrain/slope_angle", t.slope_angle, t.slope_angle);
    pnh_.param("terrain/size_x", t.size_x, t.size_x);
    pnh_.param("terrain/size_y", t.size_y, t.size_y);
    pnh_.param("terrain/resolution", t.resolution, t.resolution);
    pnh_.param("terrain/amplitude", t.amplitude, t.amplitude);
    pnh_.param("terrain/wavelength", t.wavelength, t.wavelength);
    int seed = static_cast<int>(t.seed);
    pnh_.param("terrain/seed", seed, seed);
    t.seed = static_cast<std::uint32_t>(seed);
    pnh_.param("terrain/csv_file", t.csv_file, t.csv_file);
    return t;
  }

  void prepareMessages()
  {
    const std::size_t n = sim_->jointCount();
    joint_msg_.name.clear();
    for (const auto& j : sim_->model().joints())
      joint_msg_.name.push_back(j.name);
    joint_msg_.position.resize(n);
    joint_msg_.velocity.resize(n);
    joint_msg_.effort.resize(n);
    imu_msg_.header.frame_id = sim_->config().imu_frame;
    imu_msg_.orientation_covariance[0] = -1.0;  // data_raw: no orientation (REP-145)
    const double g2 = sim_->imuGyroStd() * sim_->imuGyroStd();
    const double a2 = sim_->imuAccelStd() * sim_->imuAccelStd();
    const double m2 = sim_->config().imu.mag_noise_std * sim_->config().imu.mag_noise_std;
    for (int k = 0; k < 3; ++k)
    {
      imu_msg_.angular_velocity_covariance[4 * k] = g2;
      imu_msg_.linear_acceleration_covariance[4 * k] = a2;
      mag_msg_.magnetic_field_covariance[4 * k] = m2;
    }
    mag_msg_.header.frame_id = sim_->config().imu_frame;
    force_msg_.header.frame_id = sim_->config().loadcell_frame;
    truth_msg_.header.frame_id = world_frame_;
    truth_msg_.child_frame_id = base_frame_;
  }

  void publish(const ros::Time& stamp)
  {
    clock_msg_.clock = stamp;
    clock_pub_.publish(clock_msg_);
    const std::size_t n = sim_->jointCount();
    joint_msg_.header.stamp = stamp;
    for (std::size_t i = 0; i < n; ++i)
    {
      joint_msg_.position[i] = sim_->jointPositions()[i];
      joint_msg_.velocity[i] = sim_->jointVelocities()[i];
      joint_msg_.effort[i] = sim_->jointEfforts()[i];
    }
    joint_pub_.publish(joint_msg_);

    const ImuSample& s = sim_->imu();
    imu_msg_.header.stamp = stamp;
    imu_msg_.angular_velocity.x = s.angular_velocity.x();
    imu_msg_.angular_velocity.y = s.angular_velocity.y();
    imu_msg_.angular_velocity.z = s.angular_velocity.z();
    imu_msg_.linear_acceleration.x = s.linear_acceleration.x();
    imu_msg_.linear_acceleration.y = s.linear_acceleration.y();
    imu_msg_.linear_acceleration.z = s.linear_acceleration.z();
    imu_pub_.publish(imu_msg_);
    // The magnetometer (100 Hz) and the HX711 (80 Hz) publish their own samples only, like their drivers.
    if (sim_->magFresh())
    {
      mag_msg_.header.stamp = stamp;
      mag_msg_.magnetic_field.x = s.magnetic_field.x();
      mag_msg_.magnetic_field.y = s.magnetic_field.y();
      mag_msg_.magnetic_field.z = s.magnetic_field.z();
      mag_pub_.publish(mag_msg_);
    }
    if (sim_->loadcellFresh())
    {
      force_msg_.header.stamp = stamp;
      force_msg_.wrench.force.x = sim_->loadcellForce();
      force_pub_.publish(force_msg_);
    }

    const GroundTruth& g = sim_->groundTruth();
    truth_msg_.header.stamp = stamp;
    truth_msg_.pose.pose.position.x = g.pose.translation().x();
    truth_msg_.pose.pose.position.y = g.pose.translation().y();
    truth_msg_.pose.pose.position.z = g.pose.translation().z();
    const Eigen::Quaterniond q(g.pose.linear());
    truth_msg_.pose.pose.orientation.w = q.w();
    truth_msg_.pose.pose.orientation.x = q.x();
    truth_msg_.pose.pose.orientation.y = q.y();
    truth_msg_.pose.pose.orientation.z = q.z();
    truth_msg_.twist.twist.linear.x = g.linear.x();
    truth_msg_.twist.twist.linear.y = g.linear.y();
    truth_msg_.twist.twist.linear.z = g.linear.z();
    truth_msg_.twist.twist.angular.x = g.angular.x();
    truth_msg_.twist.twist.angular.y = g.angular.y();
    truth_msg_.twist.twist.angular.z = g.angular.z();
    truth_pub_.publish(truth_msg_);
  }

  void publishFallen()
  {
    fallen_published_ = sim_->fallen();
    std_msgs::Bool b;
    b.data = fallen_published_;
    fallen_pub_.publish(b);
    if (fallen_published_)
      ROS_WARN("sim: the robot fell (tilt %.1f deg%s) at t = %.3f s", sim_->tilt() * 180.0 / M_PI,
               sim_->trunkContact() ? ", trunk on the ground" : "", sim_->time());
  }

  // Hold the real-time factor (<= 0: as fast as possible).
  void pace()
  {
    if (rtf_ <= 0.0)
      return;
    const double ahead = (sim_->time() - sim_start_) / rtf_ - (ros::WallTime::now() - wall_start_).toSec();
    if (ahead > 0.0)
      ros::WallDuration(ahead).sleep();
    else if (ahead < -0.5)
      wall_start_ += ros::WallDuration(-ahead);  // fell behind (debugger, load): do not race to catch up
  }

  void onCommand(const sensor_msgs::JointState::ConstPtr& msg)
  {
    const std::size_t n = sim_->jointCount();
    if (msg->position.size() != msg->name.size() ||
        (!msg->velocity.empty() && msg->velocity.size() != msg->name.size()))
    {
      ++bad_commands_;
      ROS_WARN_THROTTLE(5.0, "joint_commands: name[], position[] (and velocity[] if given) differ in length: ignored");
      return;
    }
    // Map names to joints; rebuilt only when the sender's name order changes.
    if (msg->name != cmd_names_)
    {
      cmd_names_ = msg->name;
      cmd_map_.assign(cmd_names_.size(), -1);
      for (std::size_t k = 0; k < cmd_names_.size(); ++k)
        cmd_map_[k] = sim_->model().jointIndex(cmd_names_[k]);
    }
    // Joints absent from the message keep their current target.
    for (std::size_t i = 0; i < n; ++i)
    {
      cmd_pos_[i] = sim_->targets()[i];
      cmd_vel_[i] = 0.0;
    }
    bool unknown = false;
    for (std::size_t k = 0; k < cmd_map_.size(); ++k)
    {
      if (cmd_map_[k] < 0)
      {
        unknown = true;
        continue;
      }
      cmd_pos_[cmd_map_[k]] = msg->position[k];
      if (!msg->velocity.empty())
        cmd_vel_[cmd_map_[k]] = msg->velocity[k];
    }
    if (unknown)
    {
      ++bad_commands_;
      ROS_WARN_THROTTLE(5.0, "joint_commands: unknown joint names ignored");
    }
    sim_->setCommand(cmd_pos_, &cmd_vel_);
    if (msg->header.stamp == waiting_for_)
      answered_ = true;
  }

  bool onReset(std_srvs::Empty::Request&, std_srvs::Empty::Response&)
  {
    reset_requested_ = true;
    ROS_INFO("sim: reset");
    return true;
  }

  bool onTorque(std_srvs::SetBool::Request& req, std_srvs::SetBool::Response& res)
  {
    sim_->setTorqueEnabled(req.data);
    res.success = true;
    res.message = req.data ? "torque on" : "torque off (limp)";
    return true;
  }

  bool onWrench(quadruped_msgs::ApplyWrench::Request& req, quadruped_msgs::ApplyWrench::Response& res)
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

  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat)
  {
    const SimCounters& c = sim_->counters();
    const ros::WallTime now = ros::WallTime::now();
    const double wall = (now - diag_wall_).toSec();
    const double rtf = wall > 0.0 ? (sim_->time() - diag_sim_) / wall : 0.0;
    diag_wall_ = now;
    diag_sim_ = sim_->time();
    if (sim_->fallen())
      stat.summary(diagnostic_msgs::DiagnosticStatus::ERROR, "robot fell");
    else if (missed_ > diag_missed_ || c.non_finite + c.clamped + bad_commands_ > diag_bad_)
      stat.summary(diagnostic_msgs::DiagnosticStatus::WARN, "missed deadlines or bad commands since last report");
    else
      stat.summary(diagnostic_msgs::DiagnosticStatus::OK, "running");
    diag_missed_ = missed_;
    diag_bad_ = c.non_finite + c.clamped + bad_commands_;
    stat.add("sim time [s]", sim_->time());
    stat.add("real-time factor", rtf);
    stat.add("mode", lockstep_ ? "lockstep" : "free-running");
    stat.add("physics", physics_summary_);
    stat.add("controller connected", cmd_sub_.getNumPublishers() > 0);
    stat.add("missed deadlines", missed_);
    stat.add("commands", c.commands);
    stat.add("clamped command values", c.clamped);
    stat.add("non-finite command values", c.non_finite);
    stat.add("malformed commands", bad_commands_);
    stat.add("torque", sim_->torqueEnabled() ? "on" : "off");
    stat.add("fallen", sim_->fallen());
    stat.add("tilt [deg]", sim_->tilt() * 180.0 / M_PI);
    stat.add("max penetration [m]", sim_->maxPenetration());
  }

  ros::NodeHandle nh_, pnh_;
  diagnostic_updater::Updater updater_;
  std::unique_ptr<Simulator> sim_;
  std::vector<std::string> joint_names_;
  bool lockstep_ = true;
  double lockstep_timeout_ = 0.5;
  double rtf_ = 1.0;
  std::string world_frame_, base_frame_;
  std::string physics_summary_;  // solver and step, for the diagnostics
  ros::Publisher clock_pub_, joint_pub_, imu_pub_, mag_pub_, force_pub_, truth_pub_, fallen_pub_;
  ros::Subscriber cmd_sub_;
  ros::ServiceServer reset_srv_, torque_srv_, wrench_srv_;
  rosgraph_msgs::Clock clock_msg_;
  sensor_msgs::JointState joint_msg_;
  sensor_msgs::Imu imu_msg_;
  sensor_msgs::MagneticField mag_msg_;
  geometry_msgs::WrenchStamped force_msg_;
  nav_msgs::Odometry truth_msg_;
  std::vector<std::string> cmd_names_;
  std::vector<int> cmd_map_;
  std::vector<double> cmd_pos_, cmd_vel_;
  ros::Time waiting_for_;
  bool answered_ = false;
  bool reset_requested_ = false;
  bool fallen_published_ = false;
  std::uint64_t missed_ = 0, bad_commands_ = 0, diag_missed_ = 0, diag_bad_ = 0;
  ros::WallTime wall_start_, diag_wall_;
  double sim_start_ = 0.0, diag_sim_ = 0.0;
};
}  // namespace
}  // namespace quadruped_sim

int main(int argc, char** argv)
{
  ros::init(argc, argv, "sim_node");
  ros::NodeHandle nh, pnh("~");
  try
  {
    quadruped_sim::SimNode node(nh, pnh);
    node.run();
  }
  catch (const std::exception& e)
  {
    ROS_FATAL("sim_node: %s", e.what());
    return 1;
  }
  return 0;
}
