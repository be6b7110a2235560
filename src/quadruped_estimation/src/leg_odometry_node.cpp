#include "leg_odometry_node.h"

#include <geometry_msgs/TransformStamped.h>
#include <quadruped_common/ros_params.h>
#include <quadruped_common/validate.h>

#include <urdf/model.h>
#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/tree.hpp>
#include <kdl_parser/kdl_parser.hpp>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace quadruped_estimation
{
namespace
{
const char* kHint = "load quadruped_bringup/config/estimation.yaml";

const char* resultName(LegResult r)
{
  switch (r)
  {
    case LegResult::kUpdated:
      return "updated";
    case LegResult::kNoContact:
      return "no usable stance foot";
    case LegResult::kNotInitialised:
      return "waiting for IMU and stance feet";
    case LegResult::kInitialised:
      return "initialised";
    case LegResult::kLate:
      return "late joint_states dropped";
    case LegResult::kRejected:
      return "bad joint_states stamp";
    case LegResult::kReset:
      return "time jumped back: reset";
  }
  return "?";
}
}  // namespace

LegOdometryConfig loadConfig(const ros::NodeHandle& pnh)
{
  using quadruped_common::optional;
  LegOdometryConfig c;
  optional(pnh, "gravity", c.gravity);
  optional(pnh, "accel_noise", c.accel_noise);
  optional(pnh, "accel_bias_walk", c.accel_bias_walk);
  optional(pnh, "position_noise", c.position_noise);
  optional(pnh, "stale_accel_noise", c.stale_accel_noise);
  optional(pnh, "imu_timeout", c.imu_timeout);
  optional(pnh, "max_dt", c.max_dt);
  optional(pnh, "max_measurement_lag", c.max_measurement_lag);
  optional(pnh, "reset_on_time_jump", c.reset_on_time_jump);
  optional(pnh, "joint_velocity_noise", c.joint_velocity_noise);
  optional(pnh, "gyro_noise", c.gyro_noise);
  optional(pnh, "foot_velocity_noise", c.foot_velocity_noise);
  optional(pnh, "transition_fraction", c.transition_fraction);
  optional(pnh, "transition_inflation", c.transition_inflation);
  optional(pnh, "soft_gate", c.soft_gate);
  optional(pnh, "reject_gate", c.reject_gate);
  optional(pnh, "max_reject_time", c.max_reject_time);
  optional(pnh, "min_stance_feet", c.min_stance_feet);
  optional(pnh, "contact_force_min", c.contact_force_min);
  optional(pnh, "contact_force_full", c.contact_force_full);
  optional(pnh, "initial_velocity_sigma", c.initial_velocity_sigma);
  optional(pnh, "initial_bias_sigma", c.initial_bias_sigma);
  optional(pnh, "initial_height_sigma", c.initial_height_sigma);
  validate(c);
  return c;
}

void imuMountFromUrdf(const std::string& urdf_xml, const std::string& base_frame, const std::string& imu_frame,
                      Eigen::Quaterniond& rotation, Eigen::Vector3d& position)
{
  urdf::Model model;
  if (!model.initString(urdf_xml))
    throw std::runtime_error("robot_description does not parse as URDF");
  KDL::Tree tree;
  if (!kdl_parser::treeFromUrdfModel(model, tree))
    throw std::runtime_error("kdl_parser could not build a tree from robot_description");
  KDL::Chain chain;
  if (!tree.getChain(base_frame, imu_frame, chain))
    throw std::runtime_error("robot_description has no chain " + base_frame + " -> " + imu_frame);
  if (chain.getNrOfJoints() != 0)
    throw std::runtime_error(imu_frame + " must be fixed to " + base_frame + " (the chain has moving joints)");
  KDL::ChainFkSolverPos_recursive fk(chain);
  KDL::JntArray q(0);
  KDL::Frame f;
  fk.JntToCart(q, f);
  double x, y, z, w;
  f.M.GetQuaternion(x, y, z, w);
  rotation = Eigen::Quaterniond(w, x, y, z).normalized();
  position = Eigen::Vector3d(f.p.x(), f.p.y(), f.p.z());
}

double footRadiusFromUrdf(const std::string& urdf_xml, const std::string& foot_link)
{
  urdf::Model model;
  if (!model.initString(urdf_xml))
    throw std::runtime_error("robot_description does not parse as URDF");
  const urdf::LinkConstSharedPtr link = model.getLink(foot_link);
  if (!link || !link->collision || !link->collision->geometry ||
      link->collision->geometry->type != urdf::Geometry::SPHERE)
    throw std::runtime_error("robot_description: link " + foot_link + " needs a sphere collision (the foot)");
  return std::static_pointer_cast<const urdf::Sphere>(link->collision->geometry)->radius;
}

LegOdometryNode::LegOdometryNode(ros::NodeHandle nh, ros::NodeHandle pnh, const std::string& name)
  : nh_(nh), pnh_(pnh), updater_(nh, pnh, name)
{
  using quadruped_common::optional;
  using quadruped_common::required;
  LegOdometryConfig config = loadConfig(pnh_);
  odom_frame_ = required<std::string>(pnh_, "odom_frame", kHint);
  base_frame_ = required<std::string>(pnh_, "base_frame", kHint);
  const std::string imu_frame = required<std::string>(pnh_, "imu_frame", kHint);
  publish_tf_ = required<bool>(pnh_, "publish_tf", kHint);
  contact_timeout_ = required<double>(pnh_, "contact_timeout", kHint);
  imu_lag_ = required<double>(pnh_, "imu_lag", kHint);
  input_timeout_ = required<double>(pnh_, "input_timeout", kHint);
  const double expected_rate = required<double>(pnh_, "expected_rate", kHint);
  quadruped_common::requirePositive(contact_timeout_, "contact_timeout");
  quadruped_common::requireNonNegative(imu_lag_, "imu_lag");
  quadruped_common::requirePositive(input_timeout_, "input_timeout");
  quadruped_common::requirePositive(expected_rate, "expected_rate");
  min_rate_ = 0.8 * expected_rate;
  max_rate_ = 1.2 * expected_rate;
  quadruped_common::warnUnknownParams(pnh_, {"gravity",
                                             "accel_noise",
                                             "accel_bias_walk",
                                             "position_noise",
                                             "stale_accel_noise",
                                             "imu_timeout",
                                             "max_dt",
                                             "max_measurement_lag",
                                             "reset_on_time_jump",
                                             "joint_velocity_noise",
                                             "gyro_noise",
                                             "foot_velocity_noise",
                                             "transition_fraction",
                                             "transition_inflation",
                                             "soft_gate",
                                             "reject_gate",
                                             "max_reject_time",
                                             "min_stance_feet",
                                             "contact_force_min",
                                             "contact_force_full",
                                             "initial_velocity_sigma",
                                             "initial_bias_sigma",
                                             "initial_height_sigma",
                                             "odom_frame",
                                             "base_frame",
                                             "imu_frame",
                                             "publish_tf",
                                             "contact_timeout",
                                             "imu_lag",
                                             "input_timeout",
                                             "expected_rate"});

  std::string urdf;
  if (!nh_.getParam("robot_description", urdf) || urdf.empty())
    throw std::runtime_error("parameter " + nh_.resolveName("robot_description") + " (the URDF) is not set");
  imuMountFromUrdf(urdf, base_frame_, imu_frame, config.imu_rotation, config.imu_position);
  config.foot_radius = footRadiusFromUrdf(urdf, std::string(quadruped_ik::kLegNames[0]) + "_foot");
  validate(config);
  quadruped_ik::IkOptions ik;
  ik.base_link = base_frame_;
  quadruped_ik::LegKinematics kin(urdf, ik);
  std::vector<std::string> names;
  for (std::size_t i = 0; i < kLegs; ++i)
    for (const std::string& j : kin.jointNames(i))
      names.push_back(j);
  joints_ = quadruped_common::JointIndex(names);
  odom_ = std::make_unique<LegOdometry>(config, std::move(kin));

  msg_.header.frame_id = odom_frame_;
  msg_.child_frame_id = base_frame_;
  if (publish_tf_)
    tf_ = std::make_unique<tf2_ros::TransformBroadcaster>();

  updater_.setHardwareID("none");
  updater_.add("leg odometry", this, &LegOdometryNode::diagnose);
  rate_status_ = std::make_unique<diagnostic_updater::FrequencyStatus>(
      diagnostic_updater::FrequencyStatusParam(&min_rate_, &max_rate_, 0.1, 10), "odometry rate");
  updater_.add(*rate_status_);
  diag_timer_ = nh_.createTimer(ros::Duration(1.0), [this](const ros::TimerEvent&) {
    updater_.update();
  });

  odom_pub_ = nh_.advertise<nav_msgs::Odometry>("odom", quadruped_common::kStreamQueue);
  imu_sub_ = nh_.subscribe("imu/data", quadruped_common::kStreamQueue, &LegOdometryNode::onImu, this,
                           ros::TransportHints().tcpNoDelay());
  gait_sub_ = nh_.subscribe("gait/state", quadruped_common::kStreamQueue, &LegOdometryNode::onGaitState, this,
                            ros::TransportHints().tcpNoDelay());
  joint_sub_ = nh_.subscribe("joint_states", quadruped_common::kStreamQueue, &LegOdometryNode::onJointStates, this,
                             ros::TransportHints().tcpNoDelay());
  ROS_INFO("leg odometry: %s in %s (imu_link at %.3f %.3f %.3f m), publishing %s%s", base_frame_.c_str(),
           odom_frame_.c_str(), odom_->config().imu_position.x(), odom_->config().imu_position.y(),
           odom_->config().imu_position.z(), odom_pub_.getTopic().c_str(),
           publish_tf_ ? (" and tf " + odom_frame_ + " -> " + base_frame_).c_str() : "");
}

void LegOdometryNode::onImu(const sensor_msgs::Imu::ConstPtr& msg)
{
  std::lock_guard<std::mutex> lock(mutex_);
  ImuInput in;
  in.orientation = Eigen::Quaterniond(msg->orientation.w, msg->orientation.x, msg->orientation.y, msg->orientation.z);
  in.angular_velocity = Eigen::Vector3d(msg->angular_velocity.x, msg->angular_velocity.y, msg->angular_velocity.z);
  in.linear_acceleration =
      Eigen::Vector3d(msg->linear_acceleration.x, msg->linear_acceleration.y, msg->linear_acceleration.z);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      in.orientation_covariance(i, j) = msg->orientation_covariance[static_cast<std::size_t>(3 * i + j)];
  // REP-145: orientation_covariance[0] = -1 means "no orientation": the attitude filter answers so while it
  // starts. Such a sample still answers its joint sample (buffered like the others; feedImu skips it), so that
  // the first orientation is used from a defined sample on, whichever connection delivered first.
  const double t = msg->header.stamp.toSec();
  if (!imu_buffer_.empty() && t < imu_buffer_.back().first - odom_->config().reset_on_time_jump)
    imu_buffer_.clear();  // time went back (sim reset, bag loop): the old timeline's samples are of no use
  imu_buffer_.emplace_back(t, in);
  last_imu_stamp_ = t;
  last_imu_wall_ = ros::WallTime::now();
  have_imu_ = true;
  while (imu_buffer_.size() > kMaxImuBuffer)
    feedImu(1);  // no joint samples (or they stopped): the attitude stays current
  processPending();
}

void LegOdometryNode::feedImu(std::size_t n)
{
  for (std::size_t i = 0; i < n && !imu_buffer_.empty(); ++i)
  {
    const auto [t, in] = imu_buffer_.front();
    imu_buffer_.pop_front();
    if (in.orientation_covariance(0, 0) < 0.0)
    {
      ++imu_without_orientation_;
      last_fed_imu_stamp_ = t;
      ROS_INFO_THROTTLE(10.0,
                        "leg odometry: %s without orientation (%lu so far): the attitude filter is starting, or the "
                        "topic carries raw data, which this node cannot use",
                        imu_sub_.getTopic().c_str(), static_cast<unsigned long>(imu_without_orientation_));
      continue;
    }
    const ImuResult r = odom_->addImu(t, in);
    if (r == ImuResult::kRejected)
    {
      last_problem_ = "imu sample with NaN/inf, a non-unit quaternion or out of order";
      ROS_WARN_THROTTLE(5.0,
                        "leg odometry: IMU sample rejected (NaN/inf, non-unit quaternion or out of order); %lu so far",
                        static_cast<unsigned long>(odom_->counters().imu_rejected));
      continue;
    }
    if (r == ImuResult::kReset)
      ROS_WARN("leg odometry: IMU time jumped backwards: filter reset");
    last_fed_imu_stamp_ = t;
  }
}

void LegOdometryNode::onGaitState(const quadruped_msgs::GaitState::ConstPtr& msg)
{
  std::lock_guard<std::mutex> lock(mutex_);
  const std::size_t n = msg->leg_name.size();
  if (msg->in_stance.size() != n || msg->leg_phase.size() != n)
  {
    ++bad_gait_states_;
    last_problem_ = "gait/state arrays differ in length";
    return;
  }
  std::array<bool, kLegs> found{};
  Contacts c;
  c.t = msg->header.stamp.toSec();
  for (std::size_t k = 0; k < n; ++k)
  {
    for (std::size_t i = 0; i < kLegs; ++i)
    {
      if (msg->leg_name[k] != quadruped_ik::kLegNames[i])
        continue;
      found[i] = true;
      c.stance[i] = msg->in_stance[k];
      // Stance progress only while the pattern runs; standing, all feet are down for good.
      const bool stepping = msg->mode == "walking" || msg->mode == "stopping";
      const double beta = msg->duty_factor;
      const double phase = msg->leg_phase[k];
      c.progress[i] = (stepping && msg->in_stance[k] && beta > 0.0 && std::isfinite(phase))
                          ? std::min(1.0, std::max(0.0, phase / beta))
                          : -1.0;
    }
  }
  if (!(found[0] && found[1] && found[2] && found[3]))
  {
    ++bad_gait_states_;
    last_problem_ = "gait/state lacks a leg";
    return;
  }
  if (!contacts_.empty() && c.t < contacts_.back().t)
    contacts_.clear();  // time went back (sim reset, bag loop)
  contacts_.push_back(c);
  last_gait_wall_ = ros::WallTime::now();
  while (contacts_.size() > kMaxPending)
    contacts_.pop_front();
  have_gait_ = true;
  processPending();
}

void LegOdometryNode::onJointStates(const sensor_msgs::JointState::ConstPtr& msg)
{
  std::lock_guard<std::mutex> lock(mutex_);
  const double t = msg->header.stamp.toSec();
  joints_.update(msg->name);
  bool complete = true;
  for (std::size_t i = 0; i < kLegs; ++i)
  {
    bool ok = true;
    for (std::size_t j = 0; j < quadruped_ik::kJointsPerLeg; ++j)
    {
      const int k = joints_[i * quadruped_ik::kJointsPerLeg + j];
      if (k < 0 || static_cast<std::size_t>(k) >= msg->position.size() ||
          static_cast<std::size_t>(k) >= msg->velocity.size())
      {
        ok = false;
        break;
      }
      input_.q[i][static_cast<int>(j)] = msg->position[static_cast<std::size_t>(k)];
      input_.dq[i][static_cast<int>(j)] = msg->velocity[static_cast<std::size_t>(k)];
    }
    input_.valid[i] = ok;
    // Torques are optional (load check): all three of the leg or none.
    bool effort = ok;
    for (std::size_t j = 0; effort && j < quadruped_ik::kJointsPerLeg; ++j)
    {
      const int k = joints_[i * quadruped_ik::kJointsPerLeg + j];
      effort = static_cast<std::size_t>(k) < msg->effort.size();
      if (effort)
        input_.effort[i][static_cast<int>(j)] = msg->effort[static_cast<std::size_t>(k)];
    }
    input_.has_effort[i] = effort;
    complete = complete && ok;
  }
  if (!complete)
  {
    ++incomplete_joint_states_;
    last_problem_ = "joint_states lack positions/velocities of some leg joints";
    ROS_WARN_THROTTLE(5.0,
                      "leg odometry: /joint_states lacks position or velocity of some leg joints (those legs "
                      "are skipped)");
  }
  // The gait answers this very message after we get it: its last state is usually one cycle old (fine).
  if (!pending_.empty() && t < pending_.back().first)
    pending_.clear();  // time went back (sim reset, bag loop)
  pending_.emplace_back(t, input_);
  processPending();
}

void LegOdometryNode::processPending()
{
  // Each joint sample waits for the gait's answer to it (the /gait/state of the same stamp) unless the gait
  // is silent for longer than contact_timeout (then: load check alone, or prediction only).
  const ros::WallTime now = ros::WallTime::now();  // once per call: the loop below may take many samples
  while (!pending_.empty())
  {
    const double t = pending_.front().first;
    LegInput& in = pending_.front().second;
    const Contacts* c = nullptr;
    for (auto it = contacts_.rbegin(); it != contacts_.rend(); ++it)
    {
      if (it->t <= t + 1e-6)
      {
        c = &*it;
        break;
      }
    }
    // Answered by the state of t or a later one of the same timeline (one from before a time jump answers
    // nothing: the gait's first state after a /sim/reset may come after the first joint samples).
    const double jump = odom_->config().reset_on_time_jump;
    const bool answered = !contacts_.empty() && contacts_.back().t >= t - 1e-6 && contacts_.back().t <= t + jump;
    // Beside the lockstep loop the three inputs arrive on separate connections, and one may lag the others by
    // hundreds of samples (a socket read brings many at once): a joint sample waits for its gait state and IMU
    // sample however long, unless that input is dead (nothing for input_timeout, wall clock) or the queue is
    // full. Only then does the result depend on timing; such cycles are counted.
    const bool overflow = pending_.size() > kMaxPending;
    const bool gait_silent = overflow || !have_gait_ || (now - last_gait_wall_).toSec() > input_timeout_;
    // The IMU sample of this state (the first stamped >= t - imu_lag) and those before it go into the filter
    // first, and none after it, or the result would depend on which of the two connections delivered first.
    // A sample from before a time jump (sim reset, bag loop) answers nothing. A stale or silent IMU is not
    // waited for.
    std::size_t matching = imu_buffer_.size();
    for (std::size_t k = 0; k < imu_buffer_.size(); ++k)
    {
      if (imu_buffer_[k].first >= t - imu_lag_)
      {
        matching = k;
        break;
      }
    }
    const bool buffered_answer = matching < imu_buffer_.size() && imu_buffer_[matching].first <= t + jump;
    const bool fed_answer = last_fed_imu_stamp_ >= t - imu_lag_ && last_fed_imu_stamp_ <= t + jump;
    const bool imu_silent = overflow || !have_imu_ || (now - last_imu_wall_).toSec() > input_timeout_;
    if ((!answered && !gait_silent) || (!buffered_answer && !fed_answer && !imu_silent))
      return;
    if (buffered_answer)
    {
      feedImu(matching + 1);
    }
    else if (!fed_answer)
    {
      ++imu_waits_given_up_;
      std::size_t older = 0;  // what there is, up to this sample's time
      while (older < imu_buffer_.size() && imu_buffer_[older].first <= t)
        ++older;
      feedImu(older);
    }
    const bool fresh = c && t - c->t <= contact_timeout_;
    bool any_effort = false;
    for (std::size_t i = 0; i < kLegs; ++i)
      any_effort = any_effort || in.has_effort[i];
    // Without the schedule, every loaded foot counts as stance (touchdown detection from the torques).
    const bool by_load = !fresh && any_effort && odom_->config().contact_force_min > 0.0;
    if (!fresh)
    {
      ++stale_contacts_;
      if (have_gait_)
        last_problem_ = by_load ? "gait/state stale: stance from foot load only" : "gait/state stale: no stance known";
    }
    for (std::size_t i = 0; i < kLegs; ++i)
    {
      in.in_stance[i] = fresh ? c->stance[i] : by_load;
      in.stance_progress[i] = fresh ? c->progress[i] : -1.0;
    }
    last_result_ = odom_->addLegs(t, in);
    if (last_result_ == LegResult::kReset)
      ROS_WARN("leg odometry: joint_states time jumped backwards: filter reset");
    if (odom_->initialised() && last_result_ != LegResult::kLate && last_result_ != LegResult::kRejected)
      publish(ros::Time(t));
    pending_.pop_front();
  }
}

void LegOdometryNode::publish(const ros::Time& stamp)
{
  msg_.header.stamp = stamp;
  const Eigen::Vector3d p = odom_->position();
  const Eigen::Quaterniond q = odom_->orientation();
  msg_.pose.pose.position.x = p.x();
  msg_.pose.pose.position.y = p.y();
  msg_.pose.pose.position.z = p.z();
  msg_.pose.pose.orientation.w = q.w();
  msg_.pose.pose.orientation.x = q.x();
  msg_.pose.pose.orientation.y = q.y();
  msg_.pose.pose.orientation.z = q.z();
  const Eigen::Vector3d v = odom_->velocityBody();
  const Eigen::Vector3d w = odom_->angularVelocityBody();
  msg_.twist.twist.linear.x = v.x();
  msg_.twist.twist.linear.y = v.y();
  msg_.twist.twist.linear.z = v.z();
  msg_.twist.twist.angular.x = w.x();
  msg_.twist.twist.angular.y = w.y();
  msg_.twist.twist.angular.z = w.z();
  // Pose covariance: position from the filter, orientation from the attitude filter (both in odom);
  // their cross terms are not tracked (0). Twist covariance in base_link.
  const Eigen::Matrix3d Pp = odom_->positionCovariance();
  const Eigen::Matrix3d Po = odom_->orientationCovariance();
  const Eigen::Matrix3d Pv = odom_->velocityCovarianceBody();
  const Eigen::Matrix3d Pw = odom_->angularVelocityCovariance();
  msg_.pose.covariance.fill(0.0);
  msg_.twist.covariance.fill(0.0);
  for (int i = 0; i < 3; ++i)
  {
    for (int j = 0; j < 3; ++j)
    {
      msg_.pose.covariance[static_cast<std::size_t>(6 * i + j)] = Pp(i, j);
      msg_.pose.covariance[static_cast<std::size_t>(6 * (i + 3) + j + 3)] = Po(i, j);
      msg_.twist.covariance[static_cast<std::size_t>(6 * i + j)] = Pv(i, j);
      msg_.twist.covariance[static_cast<std::size_t>(6 * (i + 3) + j + 3)] = Pw(i, j);
    }
  }
  odom_pub_.publish(msg_);
  if (tf_)
  {
    geometry_msgs::TransformStamped tf;
    tf.header = msg_.header;
    tf.child_frame_id = base_frame_;
    tf.transform.translation.x = p.x();
    tf.transform.translation.y = p.y();
    tf.transform.translation.z = p.z();
    tf.transform.rotation = msg_.pose.pose.orientation;
    tf_->sendTransform(tf);
  }
  ++published_;
  rate_status_->tick();
}

void LegOdometryNode::diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat)
{
  std::lock_guard<std::mutex> lock(mutex_);
  const LegOdometryCounters& c = odom_->counters();
  const double t = odom_->time();
  if (!odom_->initialised())
    stat.summary(diagnostic_msgs::DiagnosticStatus::WARN, resultName(last_result_));
  else if (!odom_->imuFresh(t))
    stat.summary(diagnostic_msgs::DiagnosticStatus::WARN, "IMU stale: dead reckoning on the legs alone");
  else if (last_result_ == LegResult::kNoContact)
    stat.summary(diagnostic_msgs::DiagnosticStatus::WARN, "no usable stance foot: IMU prediction only");
  else
    stat.summary(diagnostic_msgs::DiagnosticStatus::OK, resultName(last_result_));
  stat.add("published", published_);
  stat.add("imu samples", c.imu_samples);
  stat.add("imu rejected", c.imu_rejected);
  stat.add("imu without orientation (filter starting)", imu_without_orientation_);
  stat.add("joint samples processed without their imu sample", imu_waits_given_up_);
  stat.add("joint_states", c.leg_samples);
  stat.add("joint_states late", c.leg_late);
  stat.add("joint_states incomplete", incomplete_joint_states_);
  stat.add("cycles without fresh gait/state", stale_contacts_);
  stat.add("bad gait/state", bad_gait_states_);
  stat.add("foot updates", c.foot_updates);
  stat.add("foot updates down-weighted", c.foot_down_weighted);
  stat.add("foot slips rejected", c.foot_slips);
  stat.add("stance feet without load", c.foot_unloaded);
  stat.add("cycles without stance foot", c.no_contact_cycles);
  stat.add("predictions with stale IMU", c.stale_imu_predictions);
  stat.add("velocity resets", c.velocity_resets);
  stat.add("filter resets", c.resets);
  stat.add("last problem", last_problem_);
  if (odom_->initialised())
  {
    const Eigen::Vector3d b = odom_->accelBias();
    stat.addf("accel bias (world) [m/s^2]", "%.3f %.3f %.3f", b.x(), b.y(), b.z());
    stat.addf("position std [m]", "%.4f", std::sqrt(odom_->positionCovariance().trace()));
  }
}
}  // namespace quadruped_estimation
