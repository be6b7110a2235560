// ROS wrapper of GaitController, used by both gait_node and the GaitNodelet: parameters (read once,
// validated), /joint_states -> /gait/foot_targets + /gait/state + /odom (+ tf), /cmd_vel, /imu/data,
// services, dynamic_reconfigure, markers and diagnostics.
#pragma once

#include <diagnostic_updater/diagnostic_updater.h>
#include <diagnostic_updater/update_functions.h>
#include <dynamic_reconfigure/server.h>
#include <geometry_msgs/Twist.h>
#include <geometry_msgs/TwistStamped.h>
#include <nav_msgs/Odometry.h>
#include <quadruped_msgs/FootTargets.h>
#include <quadruped_msgs/GaitState.h>
#include <quadruped_msgs/ScheduleCommands.h>
#include <ros/ros.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/Bool.h>
#include <std_srvs/SetBool.h>
#include <std_srvs/Trigger.h>
#include <tf2_ros/transform_broadcaster.h>
#include <visualization_msgs/MarkerArray.h>

#include <boost/thread/recursive_mutex.hpp>

#include <array>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "quadruped_gait/GaitConfig.h"
#include "quadruped_gait/command_schedule.h"
#include "quadruped_gait/gait_controller.h"
#include "quadruped_ik/leg_kinematics.h"

#include <quadruped_common/joint_index.h>

namespace quadruped_gait
{
// Reads every gait parameter from the private handle `pnh` (see quadruped_bringup/config/gait.yaml),
// the nominal stance x/y from FK of ~nominal_stance and the foot radius from the URDF (both via
// `kinematics`). Throws std::runtime_error naming the missing/bad parameter.
GaitParams loadParams(const ros::NodeHandle& pnh, const quadruped_ik::LegKinematics& kinematics,
                      std::map<std::string, GaitPattern>& presets);

class GaitRos
{
public:
  GaitRos(ros::NodeHandle nh, ros::NodeHandle pnh);

private:
  void jointStatesCallback(const sensor_msgs::JointState::ConstPtr& msg);
  void cmdVelCallback(const geometry_msgs::Twist::ConstPtr& msg);
  void imuCallback(const sensor_msgs::Imu::ConstPtr& msg);
  void estopCallback(const std_msgs::Bool::ConstPtr& msg);
  // Lockstep (README "Identical runs"): cmd_vel_stamped applies from its stamp; a /joint_states whose
  // /imu/data has not arrived yet is held (never blocking a callback) until it does or the wall-clock
  // bound ~lockstep_imu_wait passes.
  void cmdVelStampedCallback(const geometry_msgs::TwistStamped::ConstPtr& msg);
  bool scheduleCommands(quadruped_msgs::ScheduleCommands::Request& req,
                        quadruped_msgs::ScheduleCommands::Response& res);
  enum class CommandAdded
  {
    kScheduled,
    kLate,      // scheduled, but stamped at or before the last cycle run
    kRejected,  // NaN/inf
    kDropped,   // over 1 s ahead of the cycles with the stream hold on
  };
  CommandAdded addStampedCommand(const geometry_msgs::TwistStamped& msg);  // mutex_ held
  void imuWaitTimeout(const ros::WallTimerEvent& event);
  bool imuLive(const ros::Time& stamp) const;
  bool imuAnswers(const ros::Time& stamp) const;  // the last /imu/data is the one of this /joint_states
  bool imuPending(const ros::Time& stamp) const;  // the cycle of `stamp` waits for its /imu/data
  // The cycle of `stamp` waits for cmd_vel_stamped (~lockstep_cmd_gap > 0): a live stamped command stream
  // (newest stamp at most lockstep_cmd_gap before `stamp`) has not reached `stamp` yet.
  bool cmdPending(const ros::Time& stamp) const;
  void restart(const ros::Time& stamp);
  bool sitDown(std_srvs::Trigger::Request& req, std_srvs::Trigger::Response& res);
  bool standUp(std_srvs::Trigger::Request& req, std_srvs::Trigger::Response& res);
  bool enableWalking(std_srvs::SetBool::Request& req, std_srvs::SetBool::Response& res);
  void reconfigure(GaitConfig& config, uint32_t level);
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat);
  bool extractJoints(const sensor_msgs::JointState& msg, LegJoints& joints);
  bool extractEffort(const sensor_msgs::JointState& msg, LegJoints& effort);
  // One cycle's messages: built under the lock, published after it (publishing can block on slow links).
  struct CycleMessages
  {
    quadruped_msgs::FootTargets targets;
    quadruped_msgs::GaitState state;
    nav_msgs::Odometry odom;
    std::optional<visualization_msgs::MarkerArray> markers;
  };
  void buildMessages(const ros::Time& stamp, const FootTargets& targets, CycleMessages& out);
  visualization_msgs::MarkerArray buildMarkers(const ros::Time& stamp, const FootTargets& targets) const;
  void publish(const CycleMessages& messages);
  // One control cycle for `msg` stamped `stamp` (under the lock); false if the gait has no targets yet.
  bool runCycle(const sensor_msgs::JointState& msg, const ros::Time& stamp, CycleMessages& out);
  void finishCycle(const CycleMessages& messages);  // publish and tick (outside the lock)
  // The held cycle (if any) has its /imu/data and command stream; runHeldCycle runs it (both: mutex_ held).
  bool heldCycleReady() const;
  bool runHeldCycle(CycleMessages& out);
  struct PendingCycle  // a /joint_states held for its /imu/data (lockstep)
  {
    sensor_msgs::JointState::ConstPtr msg;
    ros::Time stamp;
  };

  ros::NodeHandle nh_;
  ros::NodeHandle pnh_;
  std::mutex mutex_;  // the nodelet manager may run callbacks on several threads
  std::unique_ptr<quadruped_ik::LegKinematics> kinematics_;
  std::unique_ptr<GaitController> gait_;
  std::map<std::string, GaitPattern> presets_;
  std::string odom_frame_;
  std::string base_frame_;
  bool publish_tf_ = true;
  double marker_period_ = 0.1;
  ros::Time last_marker_;
  double last_t_ = 0.0;

  // The 12 leg joints (legs fr, fl, br, bl, root to tip) in the last /joint_states.
  quadruped_common::JointIndex joint_index_;
  std::vector<double> joint_buffer_;
  std::size_t incomplete_joint_states_ = 0;
  std::size_t rejected_imu_ = 0;
  std::size_t imu_without_orientation_ = 0;  // REP-145 "no orientation" (the filter starting)
  std::optional<double> unoriented_since_;   // [s] stamp of the first of the current run of such samples
  // /estop (latched): while true the command is zero and walking is disabled; ~enable_walking is
  // remembered separately so that releasing the e-stop restores what the service last asked for.
  bool estop_ = false;
  bool walking_requested_ = true;

  bool lockstep_ = false;
  double lockstep_imu_wait_ = 0.0;  // [s, wall clock]
  double lockstep_imu_lag_ = 0.0;   // [s] ~lockstep_imu_lag plus half a control period
  CommandSchedule schedule_;
  std::optional<PendingCycle> pending_;
  ros::WallTimer imu_wait_timer_;  // lockstep: checks the held cycle's hold_deadline_ (periodic)
  ros::WallTime hold_deadline_;
  ros::Time last_imu_stamp_;
  bool have_imu_stamp_ = false;
  bool have_cycle_ = false;
  std::size_t imu_waits_ = 0;           // cycles held for their /imu/data
  std::size_t imu_wait_timeouts_ = 0;   // of those, completed with an older sample (bound passed)
  std::size_t imu_wait_preempted_ = 0;  // of those, completed because the next /joint_states came first
  std::size_t restarts_ = 0;            // /joint_states stamp jumped back (simulator reset)
  ros::Time last_diag_;                 // ROS time of the last diagnostics report (finishCycle)
  std::mutex diag_mutex_;               // guards last_diag_
  // [s] lockstep: hold a cycle while the stamped command stream is at most this far behind it (0: never).
  // Set with the simulator's stamped force chain (assist_lockstep.yaml), whose commands stream at 80 Hz:
  // the chain is then inside the lockstep and no command arrives after its cycle.
  double lockstep_cmd_gap_ = 0.0;
  double newest_cmd_stamp_ = 0.0;  // [s] newest cmd_vel_stamped stamp of this timeline
  bool have_cmd_stamp_ = false;
  std::size_t cmd_waits_ = 0;          // cycles held for cmd_vel_stamped
  std::size_t cmd_wait_timeouts_ = 0;  // of those, run when the bound passed (the command may come late)
  std::size_t stream_dropped_ = 0;     // lockstep_cmd_gap > 0: commands stamped over 1 s after the last cycle
  ros::Subscriber cmd_stamped_sub_;

  ros::Subscriber joint_sub_;
  ros::Subscriber cmd_sub_;
  ros::Subscriber imu_sub_;
  ros::Subscriber estop_sub_;
  ros::Publisher targets_pub_;
  ros::Publisher state_pub_;
  ros::Publisher odom_pub_;
  ros::Publisher marker_pub_;
  ros::ServiceServer sit_srv_;
  ros::ServiceServer stand_srv_;
  ros::ServiceServer enable_srv_;
  ros::ServiceServer schedule_srv_;
  tf2_ros::TransformBroadcaster tf_;
  std::unique_ptr<dynamic_reconfigure::Server<GaitConfig>> reconfigure_;
  boost::recursive_mutex reconfigure_mutex_;
  diagnostic_updater::Updater diagnostics_;
  double expected_rate_ = 0.0;
  double min_rate_ = 0.0;
  double max_rate_ = 0.0;
  std::unique_ptr<diagnostic_updater::FrequencyStatus> rate_;
};
}  // namespace quadruped_gait
