// ROS wrapper of CommandMux: geometry_msgs/Twist inputs (list from ~inputs), /estop in; /cmd_vel and
// mux/active (latched, on change) out; diagnostics. The one class behind command_mux and its nodelet.
#pragma once

#include <diagnostic_updater/diagnostic_updater.h>
#include <geometry_msgs/Twist.h>
#include <ros/ros.h>
#include <std_msgs/Bool.h>
#include <std_msgs/String.h>

#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "quadruped_assist/command_mux.h"

namespace quadruped_assist
{
class CommandMuxRos
{
public:
  CommandMuxRos(ros::NodeHandle nh, ros::NodeHandle pnh, const std::string& name);

private:
  void onInput(std::size_t index, const geometry_msgs::Twist::ConstPtr& msg);
  void onEstop(const std_msgs::Bool::ConstPtr& msg);
  void onTimer(const ros::TimerEvent& event);
  // Selects at now; publishes /cmd_vel if `always` or nothing is selected, and mux/active on change.
  void update(bool publish_selected);
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat);

  ros::NodeHandle nh_, pnh_;
  std::mutex mutex_;
  std::unique_ptr<CommandMux> mux_;
  std::vector<std::string> topics_;
  std::vector<ros::Subscriber> input_subs_;
  ros::Subscriber estop_sub_;
  ros::Publisher cmd_pub_, active_pub_;
  ros::Timer timer_, diag_timer_;
  std::string active_;
  geometry_msgs::Twist out_;
  std::uint64_t switches_ = 0;
  diagnostic_updater::Updater updater_;
};
}  // namespace quadruped_assist
