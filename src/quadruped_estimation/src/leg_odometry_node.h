// ROS wrapper of LegOdometry: /joint_states + /imu/data + /gait/state in, /odom + tf odom -> base_link out,
// diagnostics. The one class behind both leg_odometry_node and the quadruped_estimation/LegOdometryNodelet.
#pragma once

#include "quadruped_estimation/leg_odometry.h"

#include <diagnostic_updater/diagnostic_updater.h>
#include <diagnostic_updater/update_functions.h>
#include <nav_msgs/Odometry.h>
#include <quadruped_common/joint_index.h>
#include <quadruped_msgs/GaitState.h>
#include <ros/ros.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/JointState.h>
#include <tf2_ros/transform_broadcaster.h>

#include <deque>
#include <limits>
#include <memory>
#include <mutex>
#include <string>
#include <utility>

namespace quadruped_estimation
{
// Reads the core's parameters (private namespace, names as in LegOdometryConfig; the IMU mounting is
// not among them: see imuMountFromUrdf). Throws std::invalid_argument / std::runtime_error.
LegOdometryConfig loadConfig(const ros::NodeHandle& pnh);

// Pose of `imu_frame` in `base_frame` from the URDF's fixed joints (KDL tree). Throws std::runtime_error.
void imuMountFromUrdf(const std::string& urdf_xml, const std::string& base_frame, const std::string& imu_frame,
                      Eigen::Quaterniond& rotation, Eigen::Vector3d& position);

// Radius of the collision sphere of `foot_link` (the foot) in the URDF [m]. Throws std::runtime_error.
double footRadiusFromUrdf(const std::string& urdf_xml, const std::string& foot_link);

class LegOdometryNode
{
public:
  // nh: topics and robot_description; pnh: parameters; name: for diagnostics.
  LegOdometryNode(ros::NodeHandle nh, ros::NodeHandle pnh, const std::string& name);

private:
  void onJointStates(const sensor_msgs::JointState::ConstPtr& msg);
  void onImu(const sensor_msgs::Imu::ConstPtr& msg);
  void onGaitState(const quadruped_msgs::GaitState::ConstPtr& msg);
  void processPending();
  void feedImu(std::size_t n);  // the first n buffered IMU samples into the filter
  void publish(const ros::Time& stamp);
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat);

  ros::NodeHandle nh_, pnh_;
  std::mutex mutex_;
  std::unique_ptr<LegOdometry> odom_;
  quadruped_common::JointIndex joints_;
  LegInput input_;
  ros::Subscriber joint_sub_, imu_sub_, gait_sub_;
  ros::Publisher odom_pub_;
  std::unique_ptr<tf2_ros::TransformBroadcaster> tf_;
  nav_msgs::Odometry msg_;

  std::string odom_frame_, base_frame_;
  bool publish_tf_ = true;
  double contact_timeout_ = 0.05;  // [s]
  double imu_lag_ = 0.005;         // [s] a joint sample at t waits for the IMU sample stamped >= t - imu_lag_
  // /imu/data samples not yet in the filter: each goes in just before the joint sample it belongs to.
  static constexpr std::size_t kMaxImuBuffer = 1000;
  std::deque<std::pair<double, ImuInput>> imu_buffer_;
  double last_imu_stamp_ = -std::numeric_limits<double>::infinity();      // newest received
  double last_fed_imu_stamp_ = -std::numeric_limits<double>::infinity();  // newest in the filter
  std::uint64_t imu_waits_given_up_ = 0;
  std::uint64_t imu_without_orientation_ = 0;  // REP-145 "no orientation" samples (attitude filter starting)
  double input_timeout_ = 1.0;                 // [s, wall] an input silent this long is not waited for
  ros::WallTime last_gait_wall_, last_imu_wall_;
  bool have_imu_ = false;
  static constexpr std::size_t kMaxPending = 1000;

  // Contact schedule from /gait/state, the last ones by stamp: the joint_states and gait/state streams
  // arrive on separate connections and either may lag under load; each joint sample takes the latest
  // schedule not newer than itself.
  struct Contacts
  {
    double t = 0.0;
    std::array<bool, kLegs> stance{};
    std::array<double, kLegs> progress{{-1.0, -1.0, -1.0, -1.0}};
  };
  std::deque<Contacts> contacts_;
  std::deque<std::pair<double, LegInput>> pending_;  // joint samples waiting for their gait state
  bool have_gait_ = false;

  // Counters for diagnostics.
  std::uint64_t incomplete_joint_states_ = 0, stale_contacts_ = 0, bad_gait_states_ = 0, published_ = 0;
  LegResult last_result_ = LegResult::kNotInitialised;
  std::string last_problem_;

  double min_rate_ = 0.0, max_rate_ = 0.0;
  diagnostic_updater::Updater updater_;
  std::unique_ptr<diagnostic_updater::FrequencyStatus> rate_status_;
  ros::Timer diag_timer_;
};
}  // namespace quadruped_estimation
