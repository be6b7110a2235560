// ROS wrapper of the bus driver: parameters, /joint_commands in, /joint_states out, /estop, ~torque_enable,
// the sit-down request to gait, diagnostics. The one class behind dynamixel_node and the nodelet.
#pragma once

#include "quadruped_dynamixel/bus.h"
#include "quadruped_dynamixel/driver.h"
#include "quadruped_dynamixel/serial_port.h"

#include <diagnostic_updater/diagnostic_updater.h>
#include <quadruped_common/latency_stats.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/Bool.h>
#include <std_srvs/SetBool.h>

#include <array>
#include <atomic>
#include <chrono>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace quadruped_dynamixel
{
class DynamixelNode
{
public:
  // Throws std::invalid_argument / std::runtime_error on an invalid parameter or a missing URDF joint.
  // A missing port or servo is not fatal: start-up is retried and reported in diagnostics.
  DynamixelNode(ros::NodeHandle nh, ros::NodeHandle pnh, const std::string& name);
  ~DynamixelNode();

private:
  void loop();
  bool tryStart();
  void publish(const ros::Time& stamp);
  void onCommand(const sensor_msgs::JointState::ConstPtr& msg);
  void onEstop(const std_msgs::Bool::ConstPtr& msg);
  bool onTorque(std_srvs::SetBool::Request& req, std_srvs::SetBool::Response& res);
  void requestSitDown();
  void diagnoseBus(diagnostic_updater::DiagnosticStatusWrapper& stat);
  void diagnoseServo(std::size_t k, diagnostic_updater::DiagnosticStatusWrapper& stat);

  ros::NodeHandle nh_, pnh_;
  std::string port_path_;
  int baud_ = 0;
  bool low_latency_ = true;
  double rate_ = 300.0;
  double retry_period_ = 2.0;
  std::string sit_down_service_;
  BusOptions bus_options_;
  DriverConfig config_;

  std::mutex driver_mutex_;  // the bus: the loop thread, the torque service and the e-stop callback
  std::unique_ptr<SerialPort> port_;
  std::unique_ptr<Bus> bus_;
  std::unique_ptr<Driver> driver_;
  bool started_ = false;
  bool estop_requested_ = false;  // latched /estop, also before start-up
  std::string start_error_;
  double achievable_rate_ = 0.0;

  std::mutex command_mutex_;
  std::vector<double> command_;
  bool new_command_ = false;
  ros::Time command_stamp_;                 // of the latest /joint_commands (the /joint_states it answers)
  std::vector<std::string> command_names_;  // names of the last message, with their joint index
  std::vector<int> command_index_;
  std::uint64_t bad_command_msgs_ = 0;

  ros::Publisher states_pub_;
  ros::Subscriber command_sub_, estop_sub_;
  ros::ServiceServer torque_srv_;
  sensor_msgs::JointState state_msg_;
  diagnostic_updater::Updater updater_;
  ros::Timer diag_timer_;

  // Loop figures since the last diagnostics report.
  std::mutex stats_mutex_;
  std::uint64_t cycles_since_report_ = 0;
  double cycle_time_sum_ = 0.0, cycle_time_max_ = 0.0;
  // Loop latency (issue 11 benchmark): a read's /joint_states -> its answering /joint_commands (answer), and the
  // read -> the Sync Write of that answer (read to write); plus the driver's own CPU time per cycle.
  struct PublishedRead
  {
    ros::Time stamp;
    std::chrono::steady_clock::time_point read_start, published;
  };
  // The last few, to match answers by stamp: a fixed ring (no allocation in the 300 Hz loop); a default stamp is
  // an empty slot.
  std::array<PublishedRead, 8> recent_reads_{};
  std::size_t next_read_slot_ = 0;
  quadruped_common::LatencyStats answer_latency_, read_to_write_, cycle_cpu_;
  ros::WallTime last_report_;
  double measured_rate_ = 0.0;
  std::uint64_t sit_down_requests_ = 0;
  std::string sit_down_result_;

  std::atomic<bool> running_{true};
  std::thread thread_;
};
}  // namespace quadruped_dynamixel
