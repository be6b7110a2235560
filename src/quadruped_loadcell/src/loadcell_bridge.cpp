#include "loadcell_bridge.h"

#include <geometry_msgs/WrenchStamped.h>
#include <quadruped_common/ros_params.h>
#include <quadruped_common/validate.h>
#include <std_msgs/Bool.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

namespace quadruped_loadcell
{
namespace
{
using quadruped_common::requireThat;

template <typename T>
T param(const ros::NodeHandle& pnh, const std::string& key, const T& fallback)
{
  return quadruped_common::paramOr(pnh, key, fallback);
}

BridgeConfig readCoreConfig(const ros::NodeHandle& pnh)
{
  BridgeConfig c;
  c.calibration.scale = param(pnh, "calibration/scale", c.calibration.scale);
  c.calibration.offset = param(pnh, "calibration/offset", c.calibration.offset);
  c.calibration.sign = param(pnh, "calibration/sign", c.calibration.sign);
  c.max_drift = param(pnh, "clock_max_drift", c.max_drift);
  c.open_grace = param(pnh, "open_grace", c.open_grace);
  c.rate_sps = param(pnh, "rate_sps", c.rate_sps);
  c.gain = param(pnh, "gain", c.gain);
  c.command_retry = param(pnh, "command_retry", c.command_retry);
  c.validate();  // throws naming the parameter
  return c;
}

double steadyNow()
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
}  // namespace

LoadcellBridge::LoadcellBridge(ros::NodeHandle nh, ros::NodeHandle pnh, const std::string& name)
  : nh_(nh), pnh_(pnh), core_(readCoreConfig(pnh)), updater_(nh, pnh, name)
{
  nc_.port = param(pnh_, "port", nc_.port);
  nc_.baud = param(pnh_, "baud", nc_.baud);
  nc_.frame_id = param(pnh_, "frame_id", nc_.frame_id);
  nc_.tare_duration = param(pnh_, "tare_duration", nc_.tare_duration);
  nc_.tare_max_spread = param(pnh_, "tare_max_spread", nc_.tare_max_spread);
  nc_.stale_warn = param(pnh_, "stale_warn", nc_.stale_warn);
  nc_.stale_error = param(pnh_, "stale_error", nc_.stale_error);
  nc_.silence_reopen = param(pnh_, "silence_reopen", nc_.silence_reopen);
  nc_.reopen_min = param(pnh_, "reopen_min", nc_.reopen_min);
  nc_.reopen_max = param(pnh_, "reopen_max", nc_.reopen_max);
  requireThat(!nc_.port.empty(), "port must name the serial device");
  requireThat(SerialPort::supportedBaud(nc_.baud), "baud must be a standard rate (e.g. 115200)");
  requireThat(!nc_.frame_id.empty(), "frame_id must not be empty");
  requireThat(std::isfinite(nc_.tare_duration) && nc_.tare_duration > 0.0, "tare_duration must be > 0 s");
  requireThat(std::isfinite(nc_.tare_max_spread) && nc_.tare_max_spread > 0.0, "tare_max_spread must be > 0 N");
  requireThat(std::isfinite(nc_.stale_warn) && nc_.stale_warn > 0.0, "stale_warn must be > 0 s");
  requireThat(std::isfinite(nc_.stale_error) && nc_.stale_error >= nc_.stale_warn, "stale_error must be >= stale_warn");
  requireThat(std::isfinite(nc_.silence_reopen) && nc_.silence_reopen >= 0.0, "silence_reopen must be >= 0 s");
  requireThat(std::isfinite(nc_.reopen_min) && nc_.reopen_min > 0.0, "reopen_min must be > 0 s");
  requireThat(std::isfinite(nc_.reopen_max) && nc_.reopen_max >= nc_.reopen_min, "reopen_max must be >= reopen_min");

  force_pub_ = nh_.advertise<geometry_msgs::WrenchStamped>("loadcell/force", 50);
  button_pub_ = nh_.advertise<std_msgs::Bool>("loadcell/button", 50);
  saturated_pub_ = nh_.advertise<std_msgs::Bool>("loadcell/saturated", 50);
  tare_srv_ = nh_.advertiseService("loadcell/tare", &LoadcellBridge::onTare, this);

  updater_.setHardwareID(nc_.port);
  updater_.add("Load cell", this, &LoadcellBridge::diagnose);
  report_time_ = ros::Time::now().toSec();
  diag_timer_ = nh_.createTimer(ros::Duration(0.25), [this](const ros::TimerEvent&) {
    updater_.update();
  });
  reader_ = std::thread(&LoadcellBridge::run, this);
  ROS_INFO("loadcell_bridge: %s at %d baud -> %s (scale %.4g N/count, offset %.1f counts, sign %+d)", nc_.port.c_str(),
           nc_.baud, force_pub_.getTopic().c_str(), core_.config().calibration.scale, core_.config().calibration.offset,
           core_.config().calibration.sign);
}

LoadcellBridge::~LoadcellBridge()
{
  running_ = false;
  tare_cv_.notify_all();
  if (reader_.joinable())
    reader_.join();
}

void LoadcellBridge::run()
{
  std::vector<std::uint8_t> buf(4096);
  std::vector<Reading> readings;
  double backoff = nc_.reopen_min;
  double next_open = 0.0;
  double last_byte = 0.0;
  bool logged_absent = false;
  while (running_ && ros::ok())
  {
    if (!port_.isOpen())
    {
      const double t = steadyNow();
      if (t < next_open)
      {
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
        continue;
      }
      if (!port_.open(nc_.port, nc_.baud))
      {
        if (!logged_absent)
          ROS_WARN("loadcell_bridge: cannot open %s (%s); retrying up to every %.1f s", nc_.port.c_str(),
                   port_.error().c_str(), nc_.reopen_max);
        logged_absent = true;
        std::lock_guard<std::mutex> lock(mutex_);
        last_error_ = port_.error();
        next_open = t + backoff;
        backoff = std::min(2.0 * backoff, nc_.reopen_max);
        continue;
      }
      logged_absent = false;
      last_byte = t;
      std::lock_guard<std::mutex> lock(mutex_);
      open_ = true;
      opened_at_ = ros::Time::now().toSec();
      ++reopen_count_;
      core_.startSession(opened_at_);
      ROS_INFO("loadcell_bridge: opened %s (session %lu)", nc_.port.c_str(),
               static_cast<unsigned long>(core_.counters().sessions));
    }
    const long n = port_.read(buf.data(), buf.size(), 20);
    const double now = ros::Time::now().toSec();
    const double t = steadyNow();
    if (n < 0 || (n == 0 && nc_.silence_reopen > 0.0 && t - last_byte > nc_.silence_reopen))
    {
      const std::string why = n < 0 ? port_.error() : "no data for " + std::to_string(nc_.silence_reopen) + " s";
      ROS_WARN("loadcell_bridge: %s: %s; reopening", nc_.port.c_str(), why.c_str());
      port_.close();
      std::lock_guard<std::mutex> lock(mutex_);
      open_ = false;
      last_error_ = why;
      next_open = t + backoff;
      backoff = std::min(2.0 * backoff, nc_.reopen_max);
      continue;
    }
    readings.clear();
    std::vector<std::uint8_t> commands;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (n > 0)
      {
        last_byte = t;
        core_.feed(buf.data(), static_cast<std::size_t>(n), now, readings);
        for (const Reading& r : readings)
        {
          last_sample_ = now;
          last_reading_ = r;
          if (r.saturated)
            last_saturated_ = now;
          if (r.flags & LC_FLAG_NOT_READY)
            last_not_ready_ = now;
          if (tare_.active())
          {
            const double counts = r.raw * Calibration::gainFactor((r.flags & LC_FLAG_GAIN_64) != 0);
            if (tare_.add(r.host_time, counts, r.has_force && !r.saturated))
              tare_cv_.notify_all();
          }
        }
        if (!readings.empty())
          backoff = nc_.reopen_min;  // a working session: the next failure retries quickly again
      }
      commands = core_.commandsDue(now);
    }
    if (!commands.empty() && !port_.write(commands.data(), commands.size()))
      ROS_WARN("loadcell_bridge: writing rate/gain commands: %s", port_.error().c_str());
    publish(readings);
  }
  port_.close();
}

void LoadcellBridge::publish(const std::vector<Reading>& readings)
{
  for (const Reading& r : readings)
  {
    // Never a value that was not decoded: not-ready and settling samples carry no force.
    if (r.has_force)
    {
      geometry_msgs::WrenchStamped w;
      w.header.stamp.fromSec(r.stamp);
      w.header.frame_id = nc_.frame_id;
      w.wrench.force.x = r.force;
      force_pub_.publish(w);
    }
    std_msgs::Bool b;
    b.data = r.button;
    button_pub_.publish(b);
    b.data = r.saturated;
    saturated_pub_.publish(b);
  }
}

bool LoadcellBridge::onTare(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res)
{
  std::unique_lock<std::mutex> lock(mutex_);
  if (tare_.active())
  {
    res.success = false;
    res.message = "refused: a tare is already running";
    return true;
  }
  const double start = ros::Time::now().toSec();
  tare_.start(start, nc_.tare_duration, nc_.tare_max_spread, core_.config().calibration.scale);
  const double grace = 0.5;  // [s] beyond the window for the last sample to arrive
  while (tare_.active() && running_ && ros::ok())
  {
    tare_cv_.wait_for(lock, std::chrono::milliseconds(50));
    tare_.expire(ros::Time::now().toSec(), grace);
  }
  const TareCollector::Result& r = tare_.result();
  res.success = r.ok;
  res.message = r.message;
  if (r.ok)
  {
    core_.setOffset(r.offset);
    pnh_.setParam("calibration/offset", r.offset);  // calibrate (and a YAML dump) see the tared offset
    ROS_INFO("loadcell_bridge: %s", r.message.c_str());
  }
  else
  {
    ROS_WARN("loadcell_bridge: tare %s", r.message.c_str());
  }
  return true;
}

void LoadcellBridge::diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat)
{
  std::lock_guard<std::mutex> lock(mutex_);
  const double now = ros::Time::now().toSec();
  const BridgeCounters& c = core_.counters();
  const double dt = std::max(1e-3, now - report_time_);
  const double rate = static_cast<double>(c.samples - at_report_.samples) / dt;
  const std::uint64_t crc = c.crc_errors - at_report_.crc_errors + c.len_errors - at_report_.len_errors;
  const std::uint64_t lost = c.lost - at_report_.lost;
  // Events stay in the summary for kEventHold, whatever the phase of the diagnostics period.
  constexpr double kEventHold = 2.0;  // [s]
  const bool saturated = last_saturated_ >= 0.0 && now - last_saturated_ <= kEventHold;
  const bool not_ready = last_not_ready_ >= 0.0 && now - last_not_ready_ <= kEventHold;
  const bool grace = open_ && core_.inGrace(now);
  const double age = last_sample_ < 0.0 ? -1.0 : now - std::max(last_sample_, opened_at_);
  const double since_open = now - opened_at_;

  stat.summary(diagnostic_msgs::DiagnosticStatus::OK, "streaming");
  if (!open_)
    stat.summary(diagnostic_msgs::DiagnosticStatus::ERROR, "port closed: " + last_error_);
  else if (saturated)  // before "stale": a recent overload must not be hidden
    stat.summary(diagnostic_msgs::DiagnosticStatus::ERROR, "saturated: the HX711 is at its limit (overload?)");
  else if (not_ready)
    stat.summary(diagnostic_msgs::DiagnosticStatus::ERROR, "HX711 not ready (wiring, power)");
  else if (!grace && (age < 0.0 ? since_open : age) > nc_.stale_error)
    stat.summary(diagnostic_msgs::DiagnosticStatus::ERROR, "stale: no sample for " + std::to_string(age) + " s");
  else if (!grace && (age < 0.0 ? since_open : age) > nc_.stale_warn)
    stat.summary(diagnostic_msgs::DiagnosticStatus::WARN, "late: no sample for " + std::to_string(age) + " s");
  else if (crc > 0 || lost > 0)
    stat.summary(diagnostic_msgs::DiagnosticStatus::WARN,
                 "line errors: " + std::to_string(crc) + " bad frames, " + std::to_string(lost) + " lost");
  else if (grace)
    stat.summary(diagnostic_msgs::DiagnosticStatus::OK, "opening (Nano reset grace period)");

  stat.add("port", nc_.port);
  stat.add("open", open_);
  stat.add("sessions (opens)", reopen_count_);
  stat.add("rate [Hz]", rate);
  stat.add("expected rate [Hz]", core_.config().rate_sps);
  stat.add("sample age [s]", age);
  stat.add("samples", c.samples);
  stat.add("forces published", c.forces);
  stat.add("crc errors", c.crc_errors);
  stat.add("length errors", c.len_errors);
  stat.add("skipped bytes", c.skipped_bytes);
  stat.add("discarded in grace", c.grace_discarded);
  stat.add("unknown frames", c.unknown_frames);
  stat.add("lost samples (gaps)", c.lost);
  stat.add("gap events", c.gaps);
  stat.add("firmware restarts", c.restarts);
  stat.add("saturated samples", c.saturated);
  stat.add("not-ready samples", c.not_ready);
  stat.add("settling samples", c.settling);
  stat.add("last raw [counts]", last_reading_.raw);
  stat.add("last force [N]", last_reading_.force);
  stat.add("button", last_reading_.button);
  stat.add("offset [counts]", core_.config().calibration.offset);
  stat.add("scale [N/count]", core_.config().calibration.scale);
  stat.add("clock offset [s]", last_reading_.host_time - last_reading_.stamp);
  at_report_ = c;
  report_time_ = now;
}
}  // namespace quadruped_loadcell
