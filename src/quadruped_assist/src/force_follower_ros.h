// ROS wrapper of ForceFollower: /loadcell/force (+ button, saturation), /gait/state, /assist/turn and
// /estop in; assist/cmd_vel and assist/cmd_vel_stamped (stamp: the force's + command_delay) (on every force
// sample, and from a timer while the force is stale or missing) out; ~reset; diagnostics. The one class
// behind force_follower and its nodelet.
#pragma once

#include <diagnostic_updater/diagnostic_updater.h>
#include <diagnostic_updater/update_functions.h>
#include <geometry_msgs/Twist.h>
#include <geometry_msgs/TwistStamped.h>
#include <geometry_msgs/WrenchStamped.h>
#include <quadruped_msgs/GaitState.h>
#include <ros/ros.h>
#include <std_msgs/Bool.h>
#include <std_msgs/Float64.h>
#include <std_srvs/Trigger.h>

#include <memory>
#include <mutex>
#include <string>

#include "quadruped_assist/force_follower.h"

namespace quadruped_assist
{
// Reads the follower's parameters from `pnh` (quadruped_bringup/config/assist.yaml); throws
// std::invalid_argument naming a bad one.
FollowerConfig loadFollowerConfig(const ros::NodeHandle& pnh);

class ForceFollowerRos
{
public:
  ForceFollowerRos(ros::NodeHandle nh, ros::NodeHandle pnh, const std::string& name);

private:
  void onForce(const geometry_msgs::WrenchStamped::ConstPtr& msg);
  void onButton(const std_msgs::Bool::ConstPtr& msg);
  void onSaturated(const std_msgs::Bool::ConstPtr& msg);
  void onGaitState(const quadruped_msgs::GaitState::ConstPtr& msg);
  void onTurn(const std_msgs::Float64::ConstPtr& msg);
  void onEstop(const std_msgs::Bool::ConstPtr& msg);
  void onTimer(const ros::TimerEvent& event);
  bool onReset(std_srvs::Trigger::Request& req, std_srvs::Trigger::Response& res);
  void publish(const ros::Time& stamp, const Command& c);
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat);

  ros::NodeHandle nh_, pnh_;
  std::mutex mutex_;  // nodelet managers may run callbacks concurrently
  std::unique_ptr<ForceFollower> follower_;
  std::string frame_;
  double hold_zero_ = 0.5;
  ros::Duration command_delay_;  // FollowerConfig::command_delay
  bool saturated_ = false;       // newest /loadcell/saturated (false while that topic is absent)
  ros::Time last_stamp_;
  Command last_command_;
  std::uint64_t wrong_frame_ = 0;

  ros::Subscriber force_sub_, button_sub_, saturated_sub_, gait_sub_, turn_sub_, estop_sub_;
  ros::Publisher cmd_pub_, cmd_stamped_pub_;
  ros::ServiceServer reset_srv_;
  ros::Timer timer_, diag_timer_;
  geometry_msgs::Twist twist_;
  geometry_msgs::TwistStamped twist_stamped_;

  double min_rate_ = 0.0, max_rate_ = 0.0;
  diagnostic_updater::Updater updater_;
  std::unique_ptr<diagnostic_updater::FrequencyStatus> rate_status_;
};
}  // namespace quadruped_assist
