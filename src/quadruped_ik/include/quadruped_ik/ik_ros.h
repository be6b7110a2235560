// ROS wrapper of the IK: /gait/foot_targets + /joint_states in, /joint_commands out, diagnostics.
// The one class behind both the ik_node executable and the quadruped_ik/IkNodelet nodelet.
#pragma once

#include "quadruped_ik/ik_cycle.h"

#include <cstdint>

#include <diagnostic_updater/diagnostic_updater.h>
#include <diagnostic_updater/update_functions.h>
#include <quadruped_msgs/FootTargets.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>

#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace quadruped_ik
{
class IkRos
{
public:
  // nh: namespace of the topics and of robot_description; pnh: private parameters.
  // `name` is the node (or nodelet) name used in diagnostics.
  // Throws std::runtime_error / std::invalid_argument with a clear message on a missing URDF or
  // an invalid parameter.
  IkRos(ros::NodeHandle nh, ros::NodeHandle pnh, const std::string& name);

private:
  void onFootTargets(const quadruped_msgs::FootTargets::ConstPtr& msg);
  void onJointStates(const sensor_msgs::JointState::ConstPtr& msg);
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat);
  void solveAndPublish(const quadruped_msgs::FootTargets& msg);  // under the lock

  ros::NodeHandle nh_, pnh_;
  std::mutex mutex_;  // nodelet managers may run callbacks concurrently
  std::unique_ptr<IkCycle> cycle_;
  ros::Subscriber targets_sub_, joints_sub_;
  ros::Publisher commands_pub_;
  sensor_msgs::JointState command_;       // reused message (names fixed)
  std::vector<Eigen::Vector3d> targets_;  // reused input of each cycle

  double min_rate_ = 0.0, max_rate_ = 0.0;
  diagnostic_updater::Updater updater_;
  std::unique_ptr<diagnostic_updater::FrequencyStatus> rate_status_;
  ros::Timer diag_timer_;

  // Since the last diagnostics report:
  std::uint64_t failed_at_report_ = 0;
  std::uint64_t unreachable_at_report_ = 0;
  double solve_time_sum_ = 0.0, solve_time_max_ = 0.0;  // [s]
  std::uint64_t solves_since_report_ = 0;
  bool last_ok_ = true;
  bool have_targets_ = false;
  std::string last_error_;      // last rejected input
  std::string last_shortfall_;  // last cycle published with an unreachable leg
  // A solve seeded from the measured joints after a jump back in time uses the /joint_states of the same stamp
  // (identical runs in lockstep): foot targets that arrive before it are held until it comes (or the next
  // targets do).
  ros::Time measured_stamp_;
  quadruped_msgs::FootTargets::ConstPtr held_targets_;
  std::uint64_t held_ = 0;
};
}  // namespace quadruped_ik
