#include "command_mux_ros.h"

#include <quadruped_common/ros_params.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace quadruped_assist
{
namespace
{
double number(XmlRpc::XmlRpcValue& v, const std::string& what)
{
  if (v.getType() == XmlRpc::XmlRpcValue::TypeDouble)
    return static_cast<double>(v);
  if (v.getType() == XmlRpc::XmlRpcValue::TypeInt)
    return static_cast<int>(v);
  throw std::invalid_argument(what + " must be a number");
}
}  // namespace

CommandMuxRos::CommandMuxRos(ros::NodeHandle nh, ros::NodeHandle pnh, const std::string& name)
  : nh_(nh), pnh_(pnh), updater_(nh, pnh, name)
{
  MuxConfig config;
  quadruped_common::optional(pnh_, "stamped", config.stamped);
  quadruped_common::optional(pnh_, "twist_delay", config.twist_delay);
  quadruped_common::optional(pnh_, "max_lead", config.max_lead);
  // ~inputs: a list of {name, topic, [stamped_topic,] priority, timeout} (quadruped_bringup/config/assist.yaml).
  XmlRpc::XmlRpcValue list;
  const std::string where = pnh_.resolveName("inputs");
  if (!pnh_.getParam("inputs", list) || list.getType() != XmlRpc::XmlRpcValue::TypeArray || list.size() == 0)
    throw std::invalid_argument("command_mux: parameter " + where + " (list of inputs) is missing or empty");
  std::vector<MuxInput> inputs;
  for (int i = 0; i < list.size(); ++i)
  {
    XmlRpc::XmlRpcValue& e = list[i];
    const std::string at = where + "[" + std::to_string(i) + "]";
    if (e.getType() != XmlRpc::XmlRpcValue::TypeStruct || !e.hasMember("name") || !e.hasMember("topic") ||
        !e.hasMember("priority") || !e.hasMember("timeout") || e["name"].getType() != XmlRpc::XmlRpcValue::TypeString ||
        e["topic"].getType() != XmlRpc::XmlRpcValue::TypeString ||
        e["priority"].getType() != XmlRpc::XmlRpcValue::TypeInt)
      throw std::invalid_argument("command_mux: " + at + " needs name, topic (strings), priority (int), timeout [s]");
    MuxInput in;
    in.name = static_cast<std::string>(e["name"]);
    in.priority = static_cast<int>(e["priority"]);
    in.timeout = number(e["timeout"], at + "/timeout");
    inputs.push_back(in);
    std::string stamped_topic;
    if (e.hasMember("stamped_topic"))
    {
      if (e["stamped_topic"].getType() != XmlRpc::XmlRpcValue::TypeString)
        throw std::invalid_argument("command_mux: " + at + "/stamped_topic must be a string");
      stamped_topic = static_cast<std::string>(e["stamped_topic"]);
    }
    // Stamped mode: an input with a stamped_topic is subscribed there (TwistStamped, timed by its stamp).
    topics_.push_back(static_cast<std::string>(e["topic"]));
    stamped_.push_back(config.stamped && !stamped_topic.empty());
    if (stamped_.back())
      topics_.back() = stamped_topic;
  }
  try
  {
    mux_ = std::make_unique<CommandMux>(inputs, config);
  }
  catch (const std::invalid_argument& e)
  {
    throw std::invalid_argument("command_mux: invalid parameter " + where + ": " + e.what());
  }
  double idle_rate = 10.0;  // [Hz]
  quadruped_common::optional(pnh_, "idle_rate", idle_rate);
  quadruped_common::warnUnknownParams(pnh_, {"inputs", "idle_rate", "stamped", "twist_delay", "max_lead"});
  if (!std::isfinite(idle_rate) || !(idle_rate > 0.0))
    throw std::invalid_argument("command_mux: ~idle_rate must be > 0 Hz");

  // Stamped mode publishes only cmd_vel_stamped: the gait must never get both.
  if (config.stamped)
    cmd_pub_ = nh_.advertise<geometry_msgs::TwistStamped>("cmd_vel_stamped", 10);
  else
    cmd_pub_ = nh_.advertise<geometry_msgs::Twist>("cmd_vel", 10);
  active_pub_ = nh_.advertise<std_msgs::String>("mux/active", 1, true);
  const ros::TransportHints hints = ros::TransportHints().tcpNoDelay();
  for (std::size_t i = 0; i < topics_.size(); ++i)
  {
    if (stamped_[i])
    {
      input_subs_.push_back(nh_.subscribe<geometry_msgs::TwistStamped>(
          topics_[i], 100,
          [this, i](const geometry_msgs::TwistStamped::ConstPtr& msg) {
            // A zero stamp (the sender did not stamp it): timed as a plain command.
            const double now = ros::Time::now().toSec();
            onInput(i, msg->header.stamp.isZero() ? mux_->plainTime(now) : msg->header.stamp.toSec(), msg->twist);
          },
          ros::VoidConstPtr(), hints));
    }
    else
    {
      input_subs_.push_back(nh_.subscribe<geometry_msgs::Twist>(
          topics_[i], 10,
          [this, i](const geometry_msgs::Twist::ConstPtr& msg) {
            onInput(i, mux_->plainTime(ros::Time::now().toSec()), *msg);
          },
          ros::VoidConstPtr(), hints));
    }
    ROS_INFO("command_mux: input %s on %s (%s), priority %d, timeout %.2f s", inputs[i].name.c_str(),
             input_subs_.back().getTopic().c_str(), stamped_[i] ? "TwistStamped, timed by its stamp" : "Twist",
             inputs[i].priority, inputs[i].timeout);
  }
  ROS_INFO("command_mux: output %s%s", cmd_pub_.getTopic().c_str(),
           config.stamped ? " (TwistStamped: the selected command's time)" : "");
  estop_sub_ = nh_.subscribe("estop", 1, &CommandMuxRos::onEstop, this);
  timer_ = nh_.createTimer(ros::Duration(1.0 / idle_rate), &CommandMuxRos::onTimer, this);
  updater_.setHardwareID("none");
  updater_.add("command mux", this, &CommandMuxRos::diagnose);
  diag_timer_ = nh_.createTimer(ros::Duration(0.5), [this](const ros::TimerEvent&) {
    updater_.force_update();  // this timer sets the rate; update() would stall after a clock reset (sim)
  });
  std::lock_guard<std::mutex> lock(mutex_);
  const double now = ros::Time::now().toSec();
  update(now, now, true);  // zero and "none" at start
}

void CommandMuxRos::update(double t, double now, bool publish_selected, double stamp)
{
  const MuxSelection s = mux_->select(t);
  if (publish_selected || s.index < 0)
  {
    out_.twist.linear.x = s.command.vx;
    out_.twist.linear.y = s.command.vy;
    out_.twist.angular.z = s.command.wz;
    if (mux_->config().stamped)
    {
      out_.header.stamp.fromSec(std::max(0.0, std::isnan(stamp) ? mux_->outputStamp(s, now) : stamp));
      out_.header.frame_id = "base_link";
      cmd_pub_.publish(out_);
    }
    else
    {
      cmd_pub_.publish(out_.twist);
    }
  }
  if (s.name() != active_)
  {
    ROS_INFO("command_mux: active input %s -> %s", active_.empty() ? "-" : active_.c_str(), s.name().c_str());
    active_ = s.name();
    ++switches_;
    std_msgs::String m;
    m.data = active_;
    active_pub_.publish(m);
  }
}

void CommandMuxRos::onInput(std::size_t index, double t, const geometry_msgs::Twist& msg)
{
  std::lock_guard<std::mutex> lock(mutex_);
  const double now = ros::Time::now().toSec();
  if (!mux_->set(index, t, Command{msg.linear.x, msg.linear.y, msg.angular.z}, now))
  {
    ROS_WARN_THROTTLE(1.0, "command_mux: command on %s ignored (non-finite, or timed %.3f s after now: > max_lead)",
                      topics_[index].c_str(), t - now);
    return;
  }
  // Publish at the rate of the winning input, selected at the command's own time (its stamp when stamped: the
  // selection does not depend on when the message arrived); a losing input changes nothing. Stamped mode: every
  // stamped command is answered at its stamp with the selection there (the e-stop's zero, another input's
  // command), so the output stream is as dense as the follower's and gait_node's lockstep hold on the stream
  // (~lockstep_cmd_gap) is always answered.
  const MuxSelection s = mux_->select(t);
  if (s.index == static_cast<int>(index) || stamped_[index])
    update(t, now, true, t);
}

void CommandMuxRos::onEstop(const std_msgs::Bool::ConstPtr& msg)
{
  std::lock_guard<std::mutex> lock(mutex_);
  if (msg->data != mux_->estop())
    ROS_WARN("command_mux: /estop %s", msg->data ? "ON: zero command" : "released");
  mux_->setEstop(msg->data);
  const double now = ros::Time::now().toSec();
  update(now, now, true);
}

void CommandMuxRos::onTimer(const ros::TimerEvent& /*event*/)
{
  std::lock_guard<std::mutex> lock(mutex_);
  const double now = ros::Time::now().toSec();
  update(now, now, false);  // zero while no input is active or the e-stop is on; notices timeouts
}

void CommandMuxRos::diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat)
{
  std::lock_guard<std::mutex> lock(mutex_);
  if (mux_->estop())
    stat.summary(diagnostic_msgs::DiagnosticStatus::WARN, "e-stop: zero command");
  else
    stat.summary(diagnostic_msgs::DiagnosticStatus::OK, "active: " + active_);
  stat.add("active", active_);
  stat.add("estop", mux_->estop());
  stat.add("switches", switches_);
  stat.add("rejected commands", mux_->rejected());
  stat.add("clock resets", mux_->clockResets());
  stat.add("stamped", mux_->config().stamped);
  for (std::size_t i = 0; i < topics_.size(); ++i)
  {
    const MuxInput& in = mux_->inputs()[i];
    stat.addf("input " + in.name, "%s (%s), priority %d, timeout %.2f s", topics_[i].c_str(),
              stamped_[i] ? "stamped" : "plain", in.priority, in.timeout);
  }
}
}  // namespace quadruped_assist
