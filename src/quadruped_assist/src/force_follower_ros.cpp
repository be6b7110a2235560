#include "force_follower_ros.h"

#include <quadruped_common/ros_params.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace quadruped_assist
{
namespace
{
using quadruped_common::optional;

template <typename T>
T param(const ros::NodeHandle& pnh, const std::string& key, T value)
{
  optional(pnh, key, value);
  return value;
}

const char* const kAxisKeys[] = {"gain",      "mass",      "deadband", "hysteresis",    "max_speed",
                                 "max_accel", "max_decel", "f_max",    "allow_reverse", "max_reverse_speed"};

AxisConfig loadAxis(const ros::NodeHandle& pnh, const std::string& ns, AxisConfig a, bool reverse_option)
{
  AdmittanceConfig& ad = a.admittance;
  optional(pnh, ns + "/gain", ad.gain);
  optional(pnh, ns + "/mass", ad.mass);
  optional(pnh, ns + "/max_speed", ad.max_forward);
  if (reverse_option)
  {
    // The core's max_backward is 0 (forward only); the reverse limit is used only when enabled.
    const bool reverse = param(pnh, ns + "/allow_reverse", false);
    const double max_reverse = param(pnh, ns + "/max_reverse_speed", 0.1);
    ad.max_backward = reverse ? max_reverse : 0.0;
  }
  else
  {
    ad.max_backward = ad.max_forward;  // lateral and yaw: symmetric
  }
  optional(pnh, ns + "/max_accel", ad.max_accel);
  optional(pnh, ns + "/max_decel", ad.max_decel);
  optional(pnh, ns + "/deadband", a.deadband);
  optional(pnh, ns + "/hysteresis", a.hysteresis);
  optional(pnh, ns + "/f_max", a.limit);
  return a;
}

std::vector<std::string> knownFollowerParams()
{
  std::vector<std::string> known = {"mode",
                                    "frame",
                                    "require_button",
                                    "sample_period",
                                    "stale_periods",
                                    "timeout_periods",
                                    "min_timeout",
                                    "gait_period",
                                    "follow_gait_period",
                                    "clock_jump_back",
                                    "command_delay",
                                    "timer_rate",
                                    "hold_zero",
                                    "max_yaw_rate",
                                    "sway_filter/type",
                                    "sway_filter/q",
                                    "sway_filter/lowpass_ratio",
                                    "sway_filter/max_fraction",
                                    "turn/enabled",
                                    "turn/max_rate",
                                    "turn/timeout"};
  for (const char* axis : {"push", "lateral", "yaw"})
    for (const char* key : kAxisKeys)
      known.push_back(std::string(axis) + "/" + key);
  return known;
}
}  // namespace

FollowerConfig loadFollowerConfig(const ros::NodeHandle& pnh)
{
  FollowerConfig c;
  c.mode = followerModeFromString(param<std::string>(pnh, "mode", followerModeName(c.mode)));
  c.push = loadAxis(pnh, "push", c.push, true);
  c.lateral = loadAxis(pnh, "lateral", c.lateral, false);
  c.yaw = loadAxis(pnh, "yaw", c.yaw, false);
  c.sway.type = swayFilterTypeFromString(param<std::string>(pnh, "sway_filter/type", swayFilterTypeName(c.sway.type)));
  optional(pnh, "sway_filter/q", c.sway.q);
  optional(pnh, "sway_filter/lowpass_ratio", c.sway.lowpass_ratio);
  optional(pnh, "sway_filter/max_fraction", c.sway.max_fraction);
  optional(pnh, "gait_period", c.gait_period);
  optional(pnh, "sample_period", c.sample_period);
  optional(pnh, "stale_periods", c.stale_periods);
  optional(pnh, "timeout_periods", c.timeout_periods);
  optional(pnh, "min_timeout", c.min_timeout);
  optional(pnh, "require_button", c.require_button);
  optional(pnh, "turn/enabled", c.turn_input);
  optional(pnh, "turn/max_rate", c.max_turn_rate);
  optional(pnh, "turn/timeout", c.turn_timeout);
  optional(pnh, "max_yaw_rate", c.max_yaw_rate);
  optional(pnh, "clock_jump_back", c.clock_jump_back);
  optional(pnh, "command_delay", c.command_delay);
  validate(c);
  return c;
}

ForceFollowerRos::ForceFollowerRos(ros::NodeHandle nh, ros::NodeHandle pnh, const std::string& name)
  : nh_(nh), pnh_(pnh), updater_(nh, pnh, name)
{
  FollowerConfig config;
  try
  {
    config = loadFollowerConfig(pnh_);
  }
  catch (const std::invalid_argument& e)
  {
    throw std::invalid_argument("force_follower: invalid parameter " + pnh_.getNamespace() + ": " + e.what());
  }
  quadruped_common::warnUnknownParams(pnh_, knownFollowerParams());
  follower_ = std::make_unique<ForceFollower>(config);
  command_delay_ = ros::Duration(config.command_delay);
  frame_ = param<std::string>(pnh_, "frame", "loadcell_link");
  hold_zero_ = param(pnh_, "hold_zero", hold_zero_);
  const double timer_rate = param(pnh_, "timer_rate", 50.0);
  if (!std::isfinite(hold_zero_) || hold_zero_ < 0.0)
    throw std::invalid_argument("force_follower: ~hold_zero must be >= 0 s");
  if (!std::isfinite(timer_rate) || !(timer_rate > 0.0))
    throw std::invalid_argument("force_follower: ~timer_rate must be > 0 Hz");
  // The rate check brackets the nominal sample rate by +-20 %.
  min_rate_ = 0.8 / config.sample_period;
  max_rate_ = 1.2 / config.sample_period;

  updater_.setHardwareID(frame_);
  updater_.add("force follower", this, &ForceFollowerRos::diagnose);
  rate_status_ = std::make_unique<diagnostic_updater::FrequencyStatus>(
      diagnostic_updater::FrequencyStatusParam(&min_rate_, &max_rate_, 0.0, 5), "force sample rate");
  updater_.add(*rate_status_);
  diag_timer_ = nh_.createTimer(ros::Duration(0.5), [this](const ros::TimerEvent&) {
    updater_.force_update();  // this timer sets the rate; update() would stall after a clock reset (sim)
  });

  cmd_pub_ = nh_.advertise<geometry_msgs::Twist>("assist/cmd_vel", 10);
  cmd_stamped_pub_ = nh_.advertise<geometry_msgs::TwistStamped>("assist/cmd_vel_stamped", 10);
  reset_srv_ = pnh_.advertiseService("reset", &ForceFollowerRos::onReset, this);
  const ros::TransportHints hints = ros::TransportHints().tcpNoDelay();
  force_sub_ = nh_.subscribe("loadcell/force", 10, &ForceFollowerRos::onForce, this, hints);
  button_sub_ = nh_.subscribe("loadcell/button", 10, &ForceFollowerRos::onButton, this, hints);
  saturated_sub_ = nh_.subscribe("loadcell/saturated", 10, &ForceFollowerRos::onSaturated, this, hints);
  if (param(pnh_, "follow_gait_period", true))
    gait_sub_ = nh_.subscribe("gait/state", 1, &ForceFollowerRos::onGaitState, this);
  turn_sub_ = nh_.subscribe("assist/turn", 10, &ForceFollowerRos::onTurn, this, hints);
  estop_sub_ = nh_.subscribe("estop", 1, &ForceFollowerRos::onEstop, this);
  timer_ = nh_.createTimer(ros::Duration(1.0 / timer_rate), &ForceFollowerRos::onTimer, this);
  ROS_INFO("force_follower: mode %s, K_f %.4f m/(s N), %s -> %s", followerModeName(config.mode),
           config.push.admittance.gain, force_sub_.getTopic().c_str(), cmd_pub_.getTopic().c_str());
}

void ForceFollowerRos::publish(const ros::Time& stamp, const Command& c)
{
  last_command_ = c;
  twist_.linear.x = c.vx;
  twist_.linear.y = c.vy;
  twist_.angular.z = c.wz;
  // The stamped command takes effect command_delay after its force sample (FollowerConfig::command_delay).
  twist_stamped_.header.stamp = stamp + command_delay_;
  twist_stamped_.header.frame_id = "base_link";
  twist_stamped_.twist = twist_;
  cmd_pub_.publish(twist_);
  cmd_stamped_pub_.publish(twist_stamped_);
}

void ForceFollowerRos::onForce(const geometry_msgs::WrenchStamped::ConstPtr& msg)
{
  std::lock_guard<std::mutex> lock(mutex_);
  rate_status_->tick();
  const ros::Time stamp = msg->header.stamp.isZero() ? ros::Time::now() : msg->header.stamp;
  if (!msg->header.frame_id.empty() && msg->header.frame_id != frame_)
  {
    ++wrong_frame_;
    ROS_WARN_THROTTLE(5.0, "force_follower: /loadcell/force in frame '%s', expected '%s' (used as is)",
                      msg->header.frame_id.c_str(), frame_.c_str());
  }
  const Wrench w{msg->wrench.force.x, msg->wrench.force.y, msg->wrench.torque.z};
  const SampleResult r = follower_->addForce(stamp.toSec(), w, saturated_);
  if (r == SampleResult::kNonFinite)
    ROS_WARN_THROTTLE(1.0, "force_follower: non-finite force sample ignored");
  else if (r == SampleResult::kOutOfOrder)
    ROS_WARN_THROTTLE(1.0, "force_follower: force sample stamped before the previous one ignored");
  else
    last_stamp_ = stamp;
  publish(stamp, follower_->command(stamp.toSec()));
}

void ForceFollowerRos::onTimer(const ros::TimerEvent& /*event*/)
{
  std::lock_guard<std::mutex> lock(mutex_);
  const ros::Time now = ros::Time::now();
  const double age = follower_->forceAge(now.toSec());
  // Samples publish themselves; the timer covers a stale or stopped stream: the ramp, then zeros
  // for hold_zero, then silence so that the mux hands over to a lower-priority input.
  if (!std::isfinite(age) || age <= follower_->staleAfter() || age > follower_->timeout() + hold_zero_)
    return;
  publish(now, follower_->command(now.toSec()));
}

void ForceFollowerRos::onButton(const std_msgs::Bool::ConstPtr& msg)
{
  std::lock_guard<std::mutex> lock(mutex_);
  follower_->setButton(msg->data);
}

void ForceFollowerRos::onSaturated(const std_msgs::Bool::ConstPtr& msg)
{
  std::lock_guard<std::mutex> lock(mutex_);
  saturated_ = msg->data;
}

void ForceFollowerRos::onGaitState(const quadruped_msgs::GaitState::ConstPtr& msg)
{
  std::lock_guard<std::mutex> lock(mutex_);
  if (!follower_->setGaitPeriod(msg->period))
    ROS_WARN_THROTTLE(5.0, "force_follower: /gait/state period %f is not > 0: sway filter unchanged", msg->period);
}

void ForceFollowerRos::onTurn(const std_msgs::Float64::ConstPtr& msg)
{
  std::lock_guard<std::mutex> lock(mutex_);
  if (!follower_->setTurn(ros::Time::now().toSec(), msg->data))
    ROS_WARN_THROTTLE(1.0, "force_follower: non-finite /assist/turn ignored");
}

void ForceFollowerRos::onEstop(const std_msgs::Bool::ConstPtr& msg)
{
  std::lock_guard<std::mutex> lock(mutex_);
  follower_->setEstop(msg->data);
}

bool ForceFollowerRos::onReset(std_srvs::Trigger::Request& /*req*/, std_srvs::Trigger::Response& res)
{
  std::lock_guard<std::mutex> lock(mutex_);
  res.success = follower_->reset(res.message);
  ROS_INFO("force_follower: ~reset: %s", res.message.c_str());
  return true;
}

void ForceFollowerRos::diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat)
{
  std::lock_guard<std::mutex> lock(mutex_);
  const double now = ros::Time::now().toSec();
  follower_->command(now);  // brings the state (timeout latch) up to now
  const FollowerState s = follower_->state();
  const FollowerCounters& c = follower_->counters();
  if (s == FollowerState::kFault)
    stat.summary(diagnostic_msgs::DiagnosticStatus::ERROR, follower_->reason());
  else if (s == FollowerState::kFollowing)
    stat.summary(diagnostic_msgs::DiagnosticStatus::OK, "following");
  else
    stat.summary(diagnostic_msgs::DiagnosticStatus::WARN,
                 std::string(followerStateName(s)) + ": " + follower_->reason());
  stat.add("mode", followerModeName(follower_->config().mode));
  stat.add("command delay [s]", follower_->config().command_delay);
  stat.add("state", followerStateName(s));
  stat.add("latched", follower_->latched());
  stat.add("reason", follower_->reason());
  stat.add("force age [s]", follower_->forceAge(now));
  stat.add("force.x filtered [N]", follower_->filteredForce().fx);
  stat.add("command vx [m/s]", last_command_.vx);
  stat.add("command vy [m/s]", last_command_.vy);
  stat.add("command wz [rad/s]", last_command_.wz);
  stat.add("sample interval [s]", follower_->sampleInterval());
  stat.add("sway filter", swayFilterTypeName(follower_->config().sway.type));
  stat.add("sway filter frequency [Hz]", follower_->swayFilter().frequency());
  stat.add("accepted samples", c.accepted);
  stat.add("non-finite samples", c.non_finite);
  stat.add("out-of-order samples", c.out_of_order);
  stat.add("wrong frame samples", wrong_frame_);
  stat.add("faults", c.faults);
  stat.add("timeouts", c.timeouts);
  stat.add("clock resets", c.clock_resets);
  stat.add("filter retunes", c.retunes);
}
}  // namespace quadruped_assist
