// ROS wrapper of AttitudeFilter, shared by attitude_node and the nodelet: /imu/data_raw (+ /imu/mag)
// in, /imu/data out, diagnostics.
#pragma once

#include <diagnostic_updater/diagnostic_updater.h>
#include <diagnostic_updater/publisher.h>
#include <dynamic_reconfigure/server.h>
#include <ros/ros.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/MagneticField.h>
#include <boost/thread/recursive_mutex.hpp>

#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "quadruped_attitude/AttitudeFilterConfig.h"
#include "quadruped_attitude/attitude_filter.h"

namespace quadruped_attitude
{
// Reads the filter parameters (private namespace, names as in AttitudeFilterParams) and validates
// them; throws std::invalid_argument.
AttitudeFilterParams loadFilterParams(const ros::NodeHandle& pnh);

class AttitudeRos
{
public:
  // nh: topics; pnh: parameters. Throws std::invalid_argument on bad parameters.
  AttitudeRos(ros::NodeHandle nh, ros::NodeHandle pnh);

private:
  void imuCallback(const sensor_msgs::Imu::ConstPtr& msg);
  // While the filter starts (and on the sample that reset it), each sample is still answered, with the
  // orientation marked unknown (REP-145: orientation_covariance[0] = -1). Consumers in lockstep (gait, leg
  // odometry) then get one answer per sample from the first on, and the first orientation reaches them at a
  // defined cycle, not at whichever cycle its message happened to arrive before.
  void publishWithoutOrientation(const sensor_msgs::Imu& in);
  void magCallback(const sensor_msgs::MagneticField::ConstPtr& msg);
  void timerCallback(const ros::TimerEvent&);
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat);
  void reconfigure(AttitudeFilterConfig& config, uint32_t level);

  ros::NodeHandle nh_;
  ros::NodeHandle pnh_;
  std::mutex mutex_;
  std::unique_ptr<AttitudeFilter> filter_;
  ros::Subscriber imu_sub_;
  ros::Subscriber mag_sub_;
  ros::Timer timer_;
  diagnostic_updater::Updater updater_;
  std::unique_ptr<diagnostic_updater::TopicDiagnostic> pub_diag_;
  double min_freq_ = 0.0;
  double max_freq_ = 0.0;
  ros::Publisher pub_;
  boost::recursive_mutex reconfigure_mutex_;
  std::unique_ptr<dynamic_reconfigure::Server<AttitudeFilterConfig>> reconfigure_server_;
  // Node parameters, their defaults (the filter's are AttitudeFilterParams'):
  double expected_rate_ = 200.0;  // [Hz] of /imu/data_raw (the MPU-9250 at its 200 Hz sample rate)
  double stale_timeout_ = 1.0;    // [s] no /imu/data_raw for this long: stale in diagnostics
  std::string frame_id_;          // output frame; empty: keep the input's (imu_link)
  ros::WallTime start_wall_;
  ros::WallTime last_imu_wall_;
  ros::WallTime last_mag_wall_;
  bool have_imu_ = false;
  bool have_mag_ = false;
  unsigned long published_ = 0;
  unsigned long published_without_orientation_ = 0;
  std::string unknown_params_;  // for the diagnostics
};

}  // namespace quadruped_attitude
