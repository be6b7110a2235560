// ROS wrapper of the load-cell bridge: serial port -> BridgeCore -> /loadcell/force, /loadcell/button,
// /loadcell/saturated, /loadcell/tare, diagnostics. The one class behind loadcell_bridge and the
// quadruped_loadcell/LoadcellBridgeNodelet nodelet. A reader thread owns the port (blocking poll),
// so that the service and diagnostics callbacks never delay a sample.
#pragma once

#include "quadruped_loadcell/bridge_core.h"
#include "quadruped_loadcell/serial_port.h"

#include <diagnostic_updater/diagnostic_updater.h>
#include <ros/ros.h>
#include <std_srvs/Trigger.h>

#include <atomic>
#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace quadruped_loadcell
{
// Node-side settings (defaults here; quadruped_bringup/config/loadcell.yaml sets each one).
struct BridgeNodeConfig
{
  std::string port = "/dev/ttyUSB0";
  int baud = 115200;
  std::string frame_id = "loadcell_link";
  double tare_duration = 1.0;    // [s] averaging window of /loadcell/tare
  double tare_max_spread = 1.0;  // [N] tare refused when the readings spread more
  double stale_warn = 0.3;       // [s] sample age for diagnostics WARN
  double stale_error = 1.0;      // [s] sample age for diagnostics ERROR
  double silence_reopen = 3.0;   // [s] no byte for this long on an open port: reopen it (0: never)
  double reopen_min = 0.2;       // [s] first reopen delay after a failure (doubles up to reopen_max)
  double reopen_max = 5.0;       // [s]
};

class LoadcellBridge
{
public:
  // Throws std::invalid_argument on an invalid parameter. The port may be absent: it is retried.
  LoadcellBridge(ros::NodeHandle nh, ros::NodeHandle pnh, const std::string& name);
  ~LoadcellBridge();

private:
  void run();
  void publish(const std::vector<Reading>& readings);
  bool onTare(std_srvs::Trigger::Request& req, std_srvs::Trigger::Response& res);
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat);

  ros::NodeHandle nh_, pnh_;
  BridgeNodeConfig nc_;
  std::mutex mutex_;  // core_, tare_, the state below
  std::condition_variable tare_cv_;
  BridgeCore core_;
  TareCollector tare_;
  SerialPort port_;  // reader thread only
  std::thread reader_;
  std::atomic<bool> running_{true};

  ros::Publisher force_pub_, button_pub_, saturated_pub_;
  ros::ServiceServer tare_srv_;
  diagnostic_updater::Updater updater_;
  ros::Timer diag_timer_;

  // Shared state (under mutex_):
  bool open_ = false;
  double opened_at_ = 0.0, last_sample_ = -1.0;
  double last_saturated_ = -1.0, last_not_ready_ = -1.0;  // host time of the latest such sample
  std::string last_error_;
  std::uint64_t reopen_count_ = 0;
  Reading last_reading_;
  BridgeCounters at_report_;
  double report_time_ = 0.0;
};
}  // namespace quadruped_loadcell
