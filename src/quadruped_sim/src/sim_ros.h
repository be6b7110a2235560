// ROS wrapper of quadruped_sim::Simulator: parameters, the robot's topics (the same as the real robot's
// drivers), /clock, ground truth, services, diagnostics, and the lockstep loop of docs/architecture.md, Control cycle.
// The one class behind both the sim_node executable and the quadruped_sim/SimNodelet nodelet.
//
// Threading: ODE (this build has no thread-local storage) and every callback of this class run on the
// thread that calls run(): the callbacks are queued on `queue`, which run() alone services between steps.
#pragma once

#include "quadruped_sim/emulated_hardware.h"
#include "quadruped_sim/simulator.h"

#include <diagnostic_updater/diagnostic_updater.h>
#include <quadruped_common/joint_index.h>
#include <quadruped_msgs/ApplyWrench.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <std_srvs/Empty.h>
#include <std_srvs/SetBool.h>

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace quadruped_sim
{
class SimRos
{
public:
  // nh: topics and robot_description; pnh: private parameters (quadruped_bringup/config/sim.yaml). Both
  // must deliver their callbacks to `queue`. Throws std::exception with a clear message on a missing URDF
  // or an invalid parameter.
  SimRos(ros::NodeHandle nh, ros::NodeHandle pnh, ros::CallbackQueue* queue);

  // The step loop: publish at t_k, wait for the answer (lockstep) while servicing `queue`, step. Returns
  // when keep_running() is false.
  void run(const std::function<bool()>& keep_running);

private:
  SimConfig readConfig(const RobotModel& model);
  TerrainConfig readTerrain();
  void setUpEmulatedHardware();
  ros::Time stampNow() const;
  void publish(const ros::Time& stamp);
  void publishImu(const ros::Time& stamp);
  void publishFallen();
  void pace();
  void hold(const std::function<bool()>& keep_running);
  void onCommand(const sensor_msgs::JointState::ConstPtr& msg);
  bool onReset(std_srvs::Empty::Request&, std_srvs::Empty::Response&);
  bool onPause(std_srvs::SetBool::Request& req, std_srvs::SetBool::Response& res);
  bool onTorque(std_srvs::SetBool::Request& req, std_srvs::SetBool::Response& res);
  bool onWrench(quadruped_msgs::ApplyWrench::Request& req, quadruped_msgs::ApplyWrench::Response& res);
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat);

  ros::NodeHandle nh_, pnh_;
  ros::CallbackQueue* queue_;
  diagnostic_updater::Updater updater_;
  std::unique_ptr<Simulator> sim_;
  std::unique_ptr<EmulatedHardware> hw_;  // ~servo_bus set: the real drivers run against this
  bool lockstep_ = true;
  double lockstep_timeout_ = 0.0;  // [s, wall]
  double rtf_ = 0.0;
  bool imu_stamp_subtract_delay_ = true;
  std::int64_t truth_every_ = 1;    // publish /sim/ground_truth every this many control steps
  ros::Duration imu_stamp_offset_;  // subtracted from t_k for /imu/data_raw and /imu/mag
  std::string world_frame_, base_frame_;
  std::string physics_summary_;  // solver and step, for the diagnostics
  ros::Publisher clock_pub_, joint_pub_, imu_pub_, mag_pub_, force_pub_, button_pub_, truth_pub_, fallen_pub_;
  ros::Subscriber cmd_sub_;
  ros::ServiceServer reset_srv_, pause_srv_, torque_srv_, wrench_srv_;
  std::vector<std::string> joint_names_;  // the simulator's joint order (/joint_states)
  std::vector<double> imu_covariance_;    // gyro, accel, mag variances of one sample
  quadruped_common::JointIndex cmd_index_;
  std::vector<double> cmd_pos_, cmd_vel_;
  ros::Time waiting_for_;
  ros::Time last_published_;  // stamp of the last state published (lockstep: later commands are stale)
  bool answered_ = false;
  bool reset_requested_ = false;
  bool paused_ = false;  // sim/pause: held between the answer of a state and the next step
  bool fallen_published_ = false;
  std::uint64_t stale_commands_ = 0;
  std::uint64_t missed_ = 0, bad_commands_ = 0, diag_missed_ = 0, diag_bad_ = 0;
  ros::WallTime wall_start_, diag_wall_;
  double sim_start_ = 0.0, diag_sim_ = 0.0;
  double next_diag_ = 0.0;  // [s, sim] of the next diagnostics report
};
}  // namespace quadruped_sim
