#include "dynamixel_node.h"

#include "quadruped_dynamixel/xm430.h"

#include <quadruped_common/ros_params.h>
#include <quadruped_common/validate.h>
#include <std_srvs/Trigger.h>
#include <urdf/model.h>

#include <chrono>
#include <cmath>
#include <ctime>
#include <limits>
#include <stdexcept>

namespace quadruped_dynamixel
{
namespace
{
using quadruped_common::required;
using quadruped_common::requireThat;
const char* const kHint = "quadruped_bringup/config/dynamixel.yaml";

template <typename T>
T param(const ros::NodeHandle& pnh, const std::string& key, const T& fallback)
{
  return quadruped_common::paramOr(pnh, key, fallback);
}
}  // namespace

DynamixelNode::DynamixelNode(ros::NodeHandle nh, ros::NodeHandle pnh, const std::string& name)
  : nh_(nh), pnh_(pnh), updater_(nh, pnh, name)
{
  // Parameters are read once; defaults live in DriverConfig/BusOptions and quadruped_bringup/config/dynamixel.yaml.
  port_path_ = required<std::string>(pnh_, "port", kHint);
  baud_ = required<int>(pnh_, "baud", kHint);
  rate_ = required<double>(pnh_, "rate", kHint);
  low_latency_ = param<bool>(pnh_, "low_latency", true);
  retry_period_ = param<double>(pnh_, "startup_retry_period", retry_period_);
  sit_down_service_ = param<std::string>(pnh_, "sit_down_service", "/gait/sit_down");
  bus_options_.latency = param<double>(pnh_, "latency", bus_options_.latency);
  bus_options_.timeout_margin = param<double>(pnh_, "timeout_margin", bus_options_.timeout_margin);
  bus_options_.retries = param<int>(pnh_, "retries", bus_options_.retries);
  DriverConfig& c = config_;
  c.model_number = static_cast<std::uint16_t>(param<int>(pnh_, "model_number", c.model_number));
  c.fast_sync_read = param<bool>(pnh_, "fast_sync_read", c.fast_sync_read);
  c.position_p_gain = param<int>(pnh_, "position_p_gain", c.position_p_gain);
  c.position_i_gain = param<int>(pnh_, "position_i_gain", c.position_i_gain);
  c.position_d_gain = param<int>(pnh_, "position_d_gain", c.position_d_gain);
  c.startup_velocity = param<double>(pnh_, "startup_velocity", c.startup_velocity);
  c.startup_tolerance = param<double>(pnh_, "startup_tolerance", c.startup_tolerance);
  c.startup_timeout_margin = param<double>(pnh_, "startup_timeout_margin", c.startup_timeout_margin);
  c.lost_after_cycles = param<int>(pnh_, "lost_after_cycles", c.lost_after_cycles);
  c.lost_servo_stop = parseStopMode(param<std::string>(pnh_, "lost_servo_stop", "hold"));
  c.estop_stop = parseStopMode(param<std::string>(pnh_, "estop_stop", "torque_off"));
  c.estop_hold_time = param<double>(pnh_, "estop_hold_time", c.estop_hold_time);
  c.status_period = param<double>(pnh_, "status_period", c.status_period);
  c.min_voltage = param<double>(pnh_, "min_voltage", c.min_voltage);
  c.max_temperature = param<double>(pnh_, "max_temperature", c.max_temperature);
  c.sit_down_time = param<double>(pnh_, "sit_down_time", c.sit_down_time);

  requireThat(xm430::registerFromBaud(baud_) >= 0,
              "baud must be an XM430 rate (57600, 115200, 1000000, 2000000, "
              "3000000, 4000000, 4500000)");
  requireThat(std::isfinite(rate_) && rate_ > 0 && rate_ <= 1000, "rate must be in (0, 1000] Hz");
  requireThat(std::isfinite(retry_period_) && retry_period_ > 0, "startup_retry_period must be > 0 s");
  requireThat(std::isfinite(bus_options_.latency) && bus_options_.latency >= 0, "latency must be >= 0 s");
  requireThat(std::isfinite(bus_options_.timeout_margin) && bus_options_.timeout_margin >= 0,
              "timeout_margin must be >= 0 s");
  requireThat(bus_options_.retries >= 0 && bus_options_.retries <= 5, "retries must be in 0..5");
  requireThat(c.position_p_gain >= 0 && c.position_p_gain <= 16383 && c.position_i_gain >= 0 &&
                  c.position_i_gain <= 16383 && c.position_d_gain >= 0 && c.position_d_gain <= 16383,
              "position gains must be in 0..16383");
  requireThat(std::isfinite(c.startup_velocity) && c.startup_velocity > 0 && c.startup_velocity <= xm430::kNoLoadSpeed,
              "startup_velocity must be in (0, 8.06] rad/s");
  requireThat(std::isfinite(c.startup_tolerance) && c.startup_tolerance > 0, "startup_tolerance must be > 0 rad");
  requireThat(std::isfinite(c.startup_timeout_margin) && c.startup_timeout_margin >= 0,
              "startup_timeout_margin must be >= 0 s");
  requireThat(c.lost_after_cycles >= 1, "lost_after_cycles must be >= 1");
  requireThat(std::isfinite(c.estop_hold_time) && c.estop_hold_time >= 0, "estop_hold_time must be >= 0 s");
  requireThat(std::isfinite(c.status_period) && c.status_period > 0, "status_period must be > 0 s");
  requireThat(std::isfinite(c.min_voltage) && c.min_voltage >= 0, "min_voltage must be >= 0 V");
  requireThat(std::isfinite(c.max_temperature) && c.max_temperature > 0, "max_temperature must be > 0 deg C");
  requireThat(std::isfinite(c.sit_down_time) && c.sit_down_time >= 0, "sit_down_time must be >= 0 s");

  // Joint limits from the URDF, mapping from YAML (mapping/<joint>/{id, direction, zero_offset}).
  std::string urdf_xml;
  if (!nh_.getParam("robot_description", urdf_xml) || urdf_xml.empty())
    throw std::runtime_error("dynamixel_node: parameter " + nh_.resolveName("robot_description") +
                             " (the URDF) is not set");
  urdf::Model model;
  if (!model.initString(urdf_xml))
    throw std::runtime_error("dynamixel_node: robot_description is not a valid URDF");
  const auto names = param<std::vector<std::string>>(pnh_, "joints", defaultJointNames());
  for (const auto& jn : names)
  {
    JointMapping j;
    j.name = jn;
    const std::string key = "mapping/" + jn + "/";
    j.id = required<int>(pnh_, key + "id", kHint);
    j.direction = required<int>(pnh_, key + "direction", kHint);
    j.zero_offset = required<double>(pnh_, key + "zero_offset", kHint);
    const auto uj = model.getJoint(jn);
    if (!uj || !uj->limits)
      throw std::runtime_error("dynamixel_node: joint " + jn + " has no <limit> in the URDF");
    j.lower = uj->limits->lower;
    j.upper = uj->limits->upper;
    c.joints.push_back(j);
  }
  validateMapping(c.joints);

  command_.assign(c.joints.size(), std::numeric_limits<double>::quiet_NaN());
  state_msg_.name = names;
  state_msg_.position.assign(names.size(), 0.0);
  state_msg_.velocity.assign(names.size(), 0.0);
  state_msg_.effort.assign(names.size(), 0.0);

  updater_.setHardwareID("dynamixel " + port_path_);
  updater_.add("Dynamixel bus", this, &DynamixelNode::diagnoseBus);
  for (std::size_t k = 0; k < c.joints.size(); ++k)
    updater_.add("Servo " + c.joints[k].name + " (ID " + std::to_string(c.joints[k].id) + ")",
                 [this, k](diagnostic_updater::DiagnosticStatusWrapper& s) {
                   diagnoseServo(k, s);
                 });
  diag_timer_ = nh_.createTimer(ros::Duration(0.5), [this](const ros::TimerEvent&) {
    updater_.update();
  });

  states_pub_ = nh_.advertise<sensor_msgs::JointState>("joint_states", 10);
  command_sub_ =
      nh_.subscribe("joint_commands", 10, &DynamixelNode::onCommand, this, ros::TransportHints().tcpNoDelay());
  estop_sub_ = nh_.subscribe("estop", 1, &DynamixelNode::onEstop, this);
  torque_srv_ = pnh_.advertiseService("torque_enable", &DynamixelNode::onTorque, this);
  last_report_ = ros::WallTime::now();
  thread_ = std::thread([this] {
    loop();
  });
}

DynamixelNode::~DynamixelNode()
{
  running_ = false;
  if (thread_.joinable())
    thread_.join();
  std::lock_guard<std::mutex> lock(driver_mutex_);
  if (driver_ && started_)
  {
    driver_->torqueOffAll();  // torque off on shutdown
    ROS_INFO("dynamixel_node: torque off (shutdown)");
  }
}

bool DynamixelNode::tryStart()
{
  std::lock_guard<std::mutex> lock(driver_mutex_);
  try
  {
    if (!port_)
    {
      port_ = std::make_unique<SerialPort>(port_path_, baud_, low_latency_);
      bus_ = std::make_unique<Bus>(*port_, bus_options_);
      driver_ = std::make_unique<Driver>(*bus_, config_);
      if (low_latency_ && !port_->lowLatency())
        ROS_WARN(
            "dynamixel_node: %s does not accept ASYNC_LOW_LATENCY (a pty, or no permission): set the USB "
            "latency timer to 1 ms with the udev rule",
            port_path_.c_str());
    }
    driver_->start(ros::Time::now().toSec());
  }
  catch (const std::exception& e)
  {
    start_error_ = e.what();
    ROS_ERROR("dynamixel_node: %s (retrying every %.1f s)", e.what(), retry_period_);
    if (driver_ == nullptr || std::string(e.what()).find("cannot open") != std::string::npos)
    {
      bus_.reset();
      port_.reset();
    }
    return false;
  }
  start_error_.clear();
  started_ = true;
  if (estop_requested_)
    driver_->setEstop(true, ros::Time::now().toSec());
  const double t = driver_->cycleTime();
  achievable_rate_ = std::min(rate_, 1.0 / t);
  if (achievable_rate_ < rate_)
    ROS_WARN(
        "dynamixel_node: at %d baud one bus cycle (Sync Read + Sync Write of %zu servos) takes %.2f ms: the "
        "loop runs at %.0f Hz instead of %.0f Hz (use 3 Mbps or more for 300 Hz)",
        baud_, config_.joints.size(), 1e3 * t, achievable_rate_, rate_);
  ROS_INFO("dynamixel_node: %zu servos on %s at %d baud, %s, loop %.0f Hz (bus cycle %.2f ms)", config_.joints.size(),
           port_path_.c_str(), baud_, config_.fast_sync_read ? "Fast Sync Read" : "Sync Read", achievable_rate_,
           1e3 * t);
  return true;
}

void DynamixelNode::loop()
{
  using Clock = std::chrono::steady_clock;
  const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / rate_));
  auto next = Clock::now();
  std::vector<double> cmd(config_.joints.size());
  while (running_ && ros::ok())
  {
    if (!started_)
    {
      if (!tryStart())
      {
        for (double w = 0; w < retry_period_ && running_; w += 0.05)
          std::this_thread::sleep_for(std::chrono::milliseconds(50));
        continue;
      }
      next = Clock::now();
    }
    bool have_cmd = false;
    ros::Time cmd_stamp;
    {
      std::lock_guard<std::mutex> lock(command_mutex_);
      if (new_command_)
      {
        cmd = command_;
        cmd_stamp = command_stamp_;
        new_command_ = false;
        have_cmd = true;
      }
    }
    const auto t0 = Clock::now();
    timespec cpu0{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &cpu0);
    const ros::Time stamp = ros::Time::now();  // the read starts now: /joint_states is stamped at the read
    bool sit = false;
    try
    {
      std::lock_guard<std::mutex> lock(driver_mutex_);
      const CycleResult& r = driver_->cycle(stamp.toSec(), have_cmd ? cmd.data() : nullptr);
      sit = r.request_sit_down;
      if (!r.event.empty())
        ROS_WARN("dynamixel_node: %s", r.event.c_str());
      const auto written = Clock::now();  // the cycle reads, then writes the goals
      {
        // Before publishing: a fast answer (a nodelet in this process) looks its read up in the ring at once.
        std::lock_guard<std::mutex> stats(stats_mutex_);
        if (have_cmd)
          for (const PublishedRead& p : recent_reads_)
            if (p.stamp == cmd_stamp && !p.stamp.isZero())
              read_to_write_.add(std::chrono::duration<double>(written - p.read_start).count());
        recent_reads_[next_read_slot_] = PublishedRead{stamp, t0, Clock::now()};
        next_read_slot_ = (next_read_slot_ + 1) % recent_reads_.size();
      }
      publish(stamp);
    }
    catch (const std::exception& e)
    {
      // The port failed (e.g. USB unplugged): start again from scratch.
      ROS_ERROR("dynamixel_node: bus failed: %s", e.what());
      std::lock_guard<std::mutex> lock(driver_mutex_);
      start_error_ = e.what();
      started_ = false;
      driver_.reset();
      bus_.reset();
      port_.reset();
      continue;
    }
    if (sit)
      requestSitDown();
    const double dt = std::chrono::duration<double>(Clock::now() - t0).count();
    timespec cpu1{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &cpu1);
    {
      std::lock_guard<std::mutex> lock(stats_mutex_);
      cycle_cpu_.add(static_cast<double>(cpu1.tv_sec - cpu0.tv_sec) +
                     1e-9 * static_cast<double>(cpu1.tv_nsec - cpu0.tv_nsec));
      ++cycles_since_report_;
      cycle_time_sum_ += dt;
      cycle_time_max_ = std::max(cycle_time_max_, dt);
    }
    // Fixed period; after an overrun the next cycle starts at once (no burst to catch up).
    next += period;
    const auto now = Clock::now();
    if (next < now)
    {
      next = now;
      std::this_thread::yield();  // let the diagnostics, e-stop and service callbacks take the bus lock
    }
    else
      std::this_thread::sleep_until(next);
  }
}

void DynamixelNode::publish(const ros::Time& stamp)
{
  const auto& js = driver_->joints();
  state_msg_.header.stamp = stamp;
  for (std::size_t k = 0; k < js.size(); ++k)
  {
    state_msg_.position[k] = js[k].position;
    state_msg_.velocity[k] = js[k].velocity;
    state_msg_.effort[k] = js[k].effort;
  }
  states_pub_.publish(state_msg_);
}

void DynamixelNode::onCommand(const sensor_msgs::JointState::ConstPtr& msg)
{
  const auto received = std::chrono::steady_clock::now();
  {
    std::lock_guard<std::mutex> stats(stats_mutex_);
    for (const PublishedRead& p : recent_reads_)
      if (p.stamp == msg->header.stamp && !p.stamp.isZero())
        answer_latency_.add(std::chrono::duration<double>(received - p.published).count());
  }
  std::lock_guard<std::mutex> lock(command_mutex_);
  if (msg->name.size() != msg->position.size())
  {
    ++bad_command_msgs_;
    ROS_WARN_THROTTLE(5.0, "dynamixel_node: ignoring /joint_commands with %zu names and %zu positions",
                      msg->name.size(), msg->position.size());
    return;
  }
  if (msg->name != command_names_)
  {
    command_names_ = msg->name;
    command_index_.assign(msg->name.size(), -1);
    for (std::size_t i = 0; i < msg->name.size(); ++i)
      for (std::size_t k = 0; k < config_.joints.size(); ++k)
        if (config_.joints[k].name == msg->name[i])
          command_index_[i] = static_cast<int>(k);
  }
  // Joints absent from the message keep their goal (NaN); non-finite values are refused by the core.
  std::fill(command_.begin(), command_.end(), std::numeric_limits<double>::quiet_NaN());
  for (std::size_t i = 0; i < msg->name.size(); ++i)
    if (command_index_[i] >= 0)
      command_[static_cast<std::size_t>(command_index_[i])] = msg->position[i];
  command_stamp_ = msg->header.stamp;
  new_command_ = true;
}

void DynamixelNode::onEstop(const std_msgs::Bool::ConstPtr& msg)
{
  std::lock_guard<std::mutex> lock(driver_mutex_);
  estop_requested_ = msg->data;
  if (!driver_ || !started_)
    return;  // applied right after start-up
  driver_->setEstop(msg->data, ros::Time::now().toSec());
  ROS_WARN("dynamixel_node: /estop %s", msg->data ? "on: holding, then per estop_stop" : "released");
}

bool DynamixelNode::onTorque(std_srvs::SetBool::Request& req, std_srvs::SetBool::Response& res)
{
  std::lock_guard<std::mutex> lock(driver_mutex_);
  if (!driver_ || !started_)
  {
    res.success = false;
    res.message = "not started: " + start_error_;
    return true;
  }
  std::string why;
  res.success = driver_->setTorque(req.data, ros::Time::now().toSec(), &why);
  res.message = res.success ? (req.data ? "torque on, holding" : "torque off") : why;
  ROS_WARN("dynamixel_node: ~torque_enable %s: %s", req.data ? "true" : "false", res.message.c_str());
  return true;
}

void DynamixelNode::requestSitDown()
{
  // Not in the bus loop: the service call may take a while or fail.
  std::thread([this] {
    std_srvs::Trigger srv;
    const bool called = ros::service::call(sit_down_service_, srv);
    std::lock_guard<std::mutex> lock(stats_mutex_);
    ++sit_down_requests_;
    sit_down_result_ = called ? (srv.response.success ? "accepted" : "refused: " + srv.response.message)
                              : "service " + sit_down_service_ + " unavailable";
    ROS_WARN("dynamixel_node: sit-down request %s", sit_down_result_.c_str());
  }).detach();
}

void DynamixelNode::diagnoseBus(diagnostic_updater::DiagnosticStatusWrapper& stat)
{
  {
    std::lock_guard<std::mutex> lock(stats_mutex_);
    const ros::WallTime now = ros::WallTime::now();
    const double span = (now - last_report_).toSec();
    measured_rate_ = span > 0 ? cycles_since_report_ / span : 0.0;
    stat.add("loop rate [Hz]", measured_rate_);
    stat.add("configured rate [Hz]", rate_);
    if (cycles_since_report_ > 0)
    {
      stat.add("mean cycle time [ms]", 1e3 * cycle_time_sum_ / static_cast<double>(cycles_since_report_));
      stat.add("max cycle time [ms]", 1e3 * cycle_time_max_);
    }
    // Over the last 3000 cycles (10 s at 300 Hz).
    stat.addf("answer latency p50 [ms]", "%.3f", 1e3 * answer_latency_.percentile(50.0));
    stat.addf("answer latency p99 [ms]", "%.3f", 1e3 * answer_latency_.percentile(99.0));
    stat.addf("read to write p50 [ms]", "%.3f", 1e3 * read_to_write_.percentile(50.0));
    stat.addf("read to write p99 [ms]", "%.3f", 1e3 * read_to_write_.percentile(99.0));
    stat.addf("cpu per cycle p50 [ms]", "%.3f", 1e3 * cycle_cpu_.percentile(50.0));
    stat.addf("cpu per cycle p99 [ms]", "%.3f", 1e3 * cycle_cpu_.percentile(99.0));
    stat.add("answered reads", answer_latency_.total());
    stat.add("sit-down requests", sit_down_requests_);
    stat.add("last sit-down request", sit_down_result_);
    cycles_since_report_ = 0;
    cycle_time_sum_ = cycle_time_max_ = 0.0;
    last_report_ = now;
  }
  std::lock_guard<std::mutex> lock(driver_mutex_);
  stat.add("port", port_path_);
  stat.add("baud", baud_);
  if (!started_ || !driver_)
  {
    stat.summary(diagnostic_msgs::DiagnosticStatus::ERROR, "not started: " + start_error_);
    return;
  }
  const BusCounters& b = bus_->counters();
  const DriverCounters& d = driver_->counters();
  stat.add("state", stateName(driver_->state()));
  stat.add("torque", driver_->torqueOn() ? "on" : "off");
  stat.add("estop", driver_->estop());
  stat.add("fault", driver_->fault());
  stat.add("bus cycle estimate [ms]", 1e3 * driver_->cycleTime());
  stat.add("achievable rate [Hz]", achievable_rate_);
  stat.add("cycles", d.cycles);
  stat.add("incomplete cycles", d.incomplete_cycles);
  stat.add("lost replies", b.timeouts);
  stat.add("corrupted packets", b.corrupt);
  stat.add("retries", b.retries);
  stat.add("status errors", b.status_errors);
  stat.add("stray packets", b.stray);
  stat.add("clamped commands", d.clamped);
  stat.add("non-finite commands", d.bad_commands);
  stat.add("bad /joint_commands messages", bad_command_msgs_);
  if (!driver_->fault().empty())
    stat.summary(diagnostic_msgs::DiagnosticStatus::ERROR, driver_->fault() + "; " + stateName(driver_->state()));
  else if (achievable_rate_ < rate_ * 0.99)
    stat.summaryf(diagnostic_msgs::DiagnosticStatus::WARN, "bus too slow for %.0f Hz at %d baud: running at %.0f Hz",
                  rate_, baud_, achievable_rate_);
  else if (measured_rate_ < 0.9 * rate_)
    stat.summaryf(diagnostic_msgs::DiagnosticStatus::WARN, "loop at %.0f Hz, below %.0f Hz", measured_rate_, rate_);
  else if (driver_->estop())
    stat.summary(diagnostic_msgs::DiagnosticStatus::WARN, std::string("e-stop: ") + stateName(driver_->state()));
  else
    stat.summary(diagnostic_msgs::DiagnosticStatus::OK, stateName(driver_->state()));
}

void DynamixelNode::diagnoseServo(std::size_t k, diagnostic_updater::DiagnosticStatusWrapper& stat)
{
  std::lock_guard<std::mutex> lock(driver_mutex_);
  if (!started_ || !driver_)
  {
    stat.summary(diagnostic_msgs::DiagnosticStatus::STALE, "bus not started");
    return;
  }
  const JointStatus& s = driver_->joints()[k];
  const DriverConfig& c = driver_->config();
  stat.add("answered last cycle", s.answered);
  stat.add("missed replies", s.missed);
  stat.add("status error", protocol::statusErrorName(s.error));
  stat.add("hardware error", protocol::hardwareErrorName(s.hw_error));
  stat.add("voltage [V]", s.voltage);
  stat.add("temperature [C]", s.temperature);
  stat.add("current [A]", s.effort / (c.joints[k].direction * xm430::kTorqueConstant));
  stat.add("effort [N m]", s.effort);
  stat.add("position [rad]", s.position);
  stat.add("goal [rad]", s.goal);
  stat.add("goal clamped", s.clamped);
  if (s.lost)
    stat.summary(diagnostic_msgs::DiagnosticStatus::ERROR, "not answering");
  else if (s.hw_error)
    stat.summary(diagnostic_msgs::DiagnosticStatus::ERROR,
                 "hardware error: " + protocol::hardwareErrorName(s.hw_error));
  else if (s.voltage > 0 && s.voltage < c.min_voltage)
    stat.summary(diagnostic_msgs::DiagnosticStatus::ERROR, "low voltage");
  else if (s.temperature > c.max_temperature)
    stat.summary(diagnostic_msgs::DiagnosticStatus::ERROR, "over temperature");
  else if (!s.answered)
    stat.summary(diagnostic_msgs::DiagnosticStatus::WARN, "missed the last reply");
  else
    stat.summary(diagnostic_msgs::DiagnosticStatus::OK, "ok");
}
}  // namespace quadruped_dynamixel
