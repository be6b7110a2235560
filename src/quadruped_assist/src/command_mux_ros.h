// ROS wrapper of CommandMux: inputs (list from ~inputs: geometry_msgs/Twist, or TwistStamped on an input's
// stamped_topic in stamped mode), /estop in; /cmd_vel (Twist) or, with ~stamped, cmd_vel_stamped
// (TwistStamped), and mux/active (latched, on change) out; diagnostics. The one class behind command_mux
// and its nodelet.
#pragma once

#include <diagnostic_updater/diagnostic_updater.h>
#include <geometry_msgs/Twist.h>
#include <geometry_msgs/TwistStamped.h>
#include <ros/ros.h>
#include <std_msgs/Bool.h>
#include <std_msgs/String.h>

#include <limits>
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
  // A command of input `index` timed t [s] (its stamp, or CommandMux::plainTime of its arrival).
  void onInput(std::size_t index, double t, const geometry_msgs::Twist& twist);
  void onEstop(const std_msgs::Bool::ConstPtr& msg);
  void onTimer(const ros::TimerEvent& event);
  // Selects at t; publishes the output if `publish_selected` or nothing is selected (stamped: at `stamp`, NaN:
  // CommandMux::outputStamp), mux/active on change.
  void update(double t, double now, bool publish_selected, double stamp = std::numeric_limits<double>::quiet_NaN());
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat);

  ros::NodeHandle nh_, pnh_;
  std::mutex mutex_;
  std::unique_ptr<CommandMux> mux_;
  std::vector<std::string> topics_;  // the subscribed topic of each input
  std::vector<bool> stamped_;        // input subscribed as TwistStamped (stamped mode and a stamped_topic)
  std::vector<ros::Subscriber> input_subs_;
  ros::Subscriber estop_sub_;
  ros::Publisher cmd_pub_, active_pub_;  // cmd_pub_: cmd_vel (Twist) or cmd_vel_stamped (TwistStamped)
  ros::Timer timer_, diag_timer_;
  std::string active_;
  geometry_msgs::TwistStamped out_;
  std::uint64_t switches_ = 0;
  diagnostic_updater::Updater updater_;
};
}  // namespace quadruped_assist
