#include "command_mux_ros.h"

#include <quadruped_common/ros_params.h>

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
  // ~inputs: a list of {name, topic, priority, timeout} (quadruped_bringup/config/assist.yaml).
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
    topics_.push_back(static_cast<std::string>(e["topic"]));
  }
  try
  {
    mux_ = std::make_unique<CommandMux>(inputs);
  }
  catch (const std::invalid_argument& e)
  {
    throw std::invalid_argument("command_mux: invalid parameter " + where + ": " + e.what());
  }
  double idle_rate = 10.0;  // [Hz]
  quadruped_common::optional(pnh_, "idle_rate", idle_rate);
  quadruped_common::warnUnknownParams(pnh_, {"inputs", "idle_rate"});
  if (!std::isfinite(idle_rate) || !(idle_rate > 0.0))
    throw std::invalid_argument("command_mux: ~idle_rate must be > 0 Hz");

  cmd_pub_ = nh_.advertise<geometry_msgs::Twist>("cmd_vel", 10);
  active_pub_ = nh_.advertise<std_msgs::String>("mux/active", 1, true);
  for (std::size_t i = 0; i < topics_.size(); ++i)
  {
    input_subs_.push_back(nh_.subscribe<geometry_msgs::Twist>(
        topics_[i], 10,
        [this, i](const geometry_msgs::Twist::ConstPtr& msg) {
          onInput(i, msg);
        },
        ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay()));
    ROS_INFO("command_mux: input %s on %s, priority %d, timeout %.2f s", inputs[i].name.c_str(),
             input_subs_.back().getTopic().c_str(), inputs[i].priority, inputs[i].timeout);
  }
  estop_sub_ = nh_.subscribe("estop", 1, &CommandMuxRos::onEstop, this);
  timer_ = nh_.createTimer(ros::Duration(1.0 / idle_rate), &CommandMuxRos::onTimer, this);
  updater_.setHardwareID("none");
  updater_.add("command mux", this, &CommandMuxRos::diagnose);
  diag_timer_ = nh_.createTimer(ros::Duration(0.5), [this](const ros::TimerEvent&) {
    updater_.update();
  });
  std::lock_guard<std::mutex> lock(mutex_);
  update(true);  // zero and "none" at start
}

void CommandMuxRos::update(bool publish_selected)
{
  const MuxSelection s = mux_->select(ros::Time::now().toSec());
  if (publish_selected || s.index < 0)
  {
    out_.linear.x = s.command.vx;
    out_.linear.y = s.command.vy;
    out_.angular.z = s.command.wz;
    cmd_pub_.publish(out_);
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

void CommandMuxRos::onInput(std::size_t index, const geometry_msgs::Twist::ConstPtr& msg)
{
  std::lock_guard<std::mutex> lock(mutex_);
  if (!mux_->set(index, ros::Time::now().toSec(), Command{msg->linear.x, msg->linear.y, msg->angular.z}))
  {
    ROS_WARN_THROTTLE(1.0, "command_mux: non-finite command on %s ignored", topics_[index].c_str());
    return;
  }
  // Publish at the rate of the winning input; a losing input changes nothing.
  const MuxSelection s = mux_->select(ros::Time::now().toSec());
  if (s.index == static_cast<int>(index))
    update(true);
}

void CommandMuxRos::onEstop(const std_msgs::Bool::ConstPtr& msg)
{
  std::lock_guard<std::mutex> lock(mutex_);
  if (msg->data != mux_->estop())
    ROS_WARN("command_mux: /estop %s", msg->data ? "ON: zero command" : "released");
  mux_->setEstop(msg->data);
  update(true);
}

void CommandMuxRos::onTimer(const ros::TimerEvent& /*event*/)
{
  std::lock_guard<std::mutex> lock(mutex_);
  update(false);  // zero while no input is active or the e-stop is on; notices timeouts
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
  for (std::size_t i = 0; i < topics_.size(); ++i)
  {
    const MuxInput& in = mux_->inputs()[i];
    stat.addf("input " + in.name, "%s, priority %d, timeout %.2f s", topics_[i].c_str(), in.priority, in.timeout);
  }
}
}  // namespace quadruped_assist
