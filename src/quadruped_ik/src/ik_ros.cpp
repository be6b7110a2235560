#include "quadruped_ik/ik_ros.h"

#include <quadruped_common/ros_params.h>
#include <quadruped_common/validate.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace quadruped_ik
{
IkRos::IkRos(ros::NodeHandle nh, ros::NodeHandle pnh, const std::string& name)
  : nh_(nh), pnh_(pnh), updater_(nh, pnh, name)
{
  // Parameters are read once. Defaults: IkOptions (leg_kinematics.h) and IkCycleOptions (ik_cycle.h);
  // ik_node runs from /robot_description alone. quadruped_bringup/config/ik.yaml documents each key.
  using quadruped_common::optional;
  IkOptions ik;
  optional(pnh_, "base_link", ik.base_link);
  optional(pnh_, "foot_suffix", ik.foot_suffix);
  optional(pnh_, "max_iterations", ik.max_iterations);
  optional(pnh_, "tolerance", ik.tolerance);
  optional(pnh_, "reach_tolerance", ik.reach_tolerance);
  IkCycleOptions co;
  optional(pnh_, "reseed_after", co.reseed_after);
  optional(pnh_, "min_rate", min_rate_);  // 0: no lower bound (rate reported, not judged)
  optional(pnh_, "max_rate", max_rate_);  // 0: no upper bound
  quadruped_common::warnUnknownParams(pnh_, {"base_link", "foot_suffix", "max_iterations", "tolerance",
                                             "reach_tolerance", "reseed_after", "min_rate", "max_rate"});
  const std::string prefix = "ik_node: parameter ";
  quadruped_common::requireAtLeast(ik.max_iterations, 1, prefix + "max_iterations");
  quadruped_common::requirePositive(ik.tolerance, prefix + "tolerance [m]");
  quadruped_common::requireInRange(ik.reach_tolerance, ik.tolerance, std::numeric_limits<double>::max(),
                                   prefix + "reach_tolerance [m] (>= tolerance)");
  quadruped_common::requireNonNegative(co.reseed_after, prefix + "reseed_after [s]");
  quadruped_common::requireNonNegative(min_rate_, prefix + "min_rate [Hz]");
  quadruped_common::requireNonNegative(max_rate_, prefix + "max_rate [Hz] (0: no upper bound)");
  if (max_rate_ == 0.0)
    max_rate_ = std::numeric_limits<double>::infinity();
  if (max_rate_ < min_rate_)
    throw std::invalid_argument(prefix + "max_rate must be >= min_rate");

  std::string urdf;
  if (!nh_.getParam("robot_description", urdf) || urdf.empty())
    throw std::runtime_error("ik_node: parameter " + nh_.resolveName("robot_description") + " (the URDF) is not set");
  cycle_ = std::make_unique<IkCycle>(LegKinematics(urdf, ik), co);

  command_.name = cycle_->jointNames();
  command_.position.assign(command_.name.size(), 0.0);

  updater_.setHardwareID("none");
  updater_.add("IK solver", this, &IkRos::diagnose);
  rate_status_ = std::make_unique<diagnostic_updater::FrequencyStatus>(
      diagnostic_updater::FrequencyStatusParam(&min_rate_, &max_rate_, 0.0, 5), "Foot target rate");
  updater_.add(*rate_status_);
  diag_timer_ = nh_.createTimer(ros::Duration(0.1), [this](const ros::TimerEvent&) {
    updater_.update();
  });

  commands_pub_ = nh_.advertise<sensor_msgs::JointState>("joint_commands", 10);
  // TCP_NODELAY: one small message per 3.3 ms cycle; Nagle would add latency.
  joints_sub_ = nh_.subscribe("joint_states", 10, &IkRos::onJointStates, this, ros::TransportHints().tcpNoDelay());
  targets_sub_ =
      nh_.subscribe("gait/foot_targets", 10, &IkRos::onFootTargets, this, ros::TransportHints().tcpNoDelay());
  ROS_INFO("ik_node: legs from %s, answering %s with %s", nh_.resolveName("robot_description").c_str(),
           targets_sub_.getTopic().c_str(), commands_pub_.getTopic().c_str());
}

void IkRos::onJointStates(const sensor_msgs::JointState::ConstPtr& msg)
{
  std::lock_guard<std::mutex> lock(mutex_);
  if (!cycle_->setMeasured(msg->name, msg->position))
  {
    ROS_WARN_THROTTLE(5.0, "ik_node: ignoring /joint_states without all 12 finite leg joint positions");
    return;
  }
  measured_stamp_ = msg->header.stamp;
  if (held_targets_ && held_targets_->header.stamp == measured_stamp_)
  {
    const quadruped_msgs::FootTargets::ConstPtr held = held_targets_;
    held_targets_.reset();
    solveAndPublish(*held);
  }
}

void IkRos::onFootTargets(const quadruped_msgs::FootTargets::ConstPtr& msg)
{
  std::lock_guard<std::mutex> lock(mutex_);
  if (held_targets_)
  {
    // Its /joint_states never came (other stamps): solve it with the latest one rather than stall.
    const quadruped_msgs::FootTargets::ConstPtr held = held_targets_;
    held_targets_.reset();
    solveAndPublish(*held);
  }
  // After a jump back in time (sim reset) the latest /joint_states may still be the old timeline's: wait for
  // the one of this stamp, so that the seed does not depend on which message happened to arrive first.
  if (cycle_->willReseed(msg->header.stamp.toSec()) && measured_stamp_ > msg->header.stamp)
  {
    held_targets_ = msg;
    ++held_;
    return;
  }
  solveAndPublish(*msg);
}

void IkRos::solveAndPublish(const quadruped_msgs::FootTargets& msg)
{
  have_targets_ = true;
  rate_status_->tick();
  targets_.clear();  // a member: its capacity is kept from cycle to cycle
  for (const auto& p : msg.position)
    targets_.emplace_back(p.x, p.y, p.z);
  const auto t0 = std::chrono::steady_clock::now();
  const IkCycleResult r = cycle_->solve(msg.name, targets_, msg.header.stamp.toSec(), msg.header.frame_id);
  const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  solve_time_sum_ += dt;
  solve_time_max_ = std::max(solve_time_max_, dt);
  ++solves_since_report_;
  last_ok_ = r.ok;
  if (!r.ok)
  {
    // Malformed or non-finite input: there is no target to be near to, so nothing is published.
    last_error_ = r.error;
    ROS_WARN_THROTTLE(1.0, "ik_node: no /joint_commands for stamp %.6f: %s (%lu cycles rejected so far)",
                      msg.header.stamp.toSec(), last_error_.c_str(),
                      static_cast<unsigned long>(cycle_->counters().failed));
    return;
  }
  if (!r.reached)
  {
    // Answered with the nearest reachable angles, so the joint source (lockstep sim) never waits.
    last_shortfall_ = r.error;
    ROS_WARN_THROTTLE(1.0, "ik_node: stamp %.6f: %s (%lu such cycles so far)", msg.header.stamp.toSec(),
                      r.error.c_str(), static_cast<unsigned long>(cycle_->counters().unreachable));
  }
  command_.header.stamp = msg.header.stamp;
  for (std::size_t leg = 0; leg < kLegCount; ++leg)
    for (std::size_t j = 0; j < kJointsPerLeg; ++j)
      command_.position[leg * kJointsPerLeg + j] = r.q[leg](static_cast<Eigen::Index>(j));
  commands_pub_.publish(command_);
}

void IkRos::diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat)
{
  std::lock_guard<std::mutex> lock(mutex_);
  const IkCycleCounters& c = cycle_->counters();
  const std::uint64_t new_failures = c.failed - failed_at_report_;
  const std::uint64_t new_unreachable = c.unreachable - unreachable_at_report_;
  failed_at_report_ = c.failed;
  unreachable_at_report_ = c.unreachable;
  if (!have_targets_)
    stat.summary(diagnostic_msgs::DiagnosticStatus::OK, "waiting for foot targets");
  else if (!last_ok_)
    stat.summary(diagnostic_msgs::DiagnosticStatus::ERROR, "last cycle rejected: " + last_error_);
  else if (new_failures > 0)
    stat.summaryf(diagnostic_msgs::DiagnosticStatus::WARN, "%lu cycles rejected since the last report",
                  static_cast<unsigned long>(new_failures));
  else if (new_unreachable > 0)
    stat.summaryf(diagnostic_msgs::DiagnosticStatus::WARN,
                  "%lu cycles with an unreachable leg since the last report (nearest reachable published)",
                  static_cast<unsigned long>(new_unreachable));
  else
    stat.summary(diagnostic_msgs::DiagnosticStatus::OK, "solving");
  stat.add("cycles", c.cycles);
  stat.add("published", c.published);
  stat.add("failed cycles", c.failed);  // rejected input, not answered
  stat.add("failed since last report", new_failures);
  stat.add("bad foot targets", c.bad_input);
  stat.add("unreachable cycles", c.unreachable);  // published with the nearest reachable solution
  stat.add("unreachable since last report", new_unreachable);
  stat.add("unreachable legs", c.unreachable_legs);
  stat.add("ignored joint_states", c.bad_joint_states);
  stat.add("seeded from joint_states", c.reseeds);
  stat.add("targets held for their joint_states (reseed)", held_);
  stat.add("last failure", last_error_);
  stat.add("last unreachable", last_shortfall_);
  if (solves_since_report_ > 0)
  {
    stat.add("mean solve time [us]", 1e6 * solve_time_sum_ / static_cast<double>(solves_since_report_));
    stat.add("max solve time [us]", 1e6 * solve_time_max_);
  }
  solve_time_sum_ = solve_time_max_ = 0.0;
  solves_since_report_ = 0;
}
}  // namespace quadruped_ik
