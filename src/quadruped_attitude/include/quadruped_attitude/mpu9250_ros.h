// ROS wrapper of the MPU-9250 driver: /imu/data_raw and /imu/mag (REP-145, imu_link), diagnostics.
// A polling thread reads the chip on data-ready; device errors are reported, never fatal.
#pragma once

#include <diagnostic_updater/diagnostic_updater.h>
#include <diagnostic_updater/publisher.h>
#include <ros/ros.h>

#include <atomic>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "quadruped_attitude/calibration.h"
#include "quadruped_attitude/mpu9250.h"
#include "quadruped_attitude/simulated_mpu9250.h"

namespace quadruped_attitude
{
class Mpu9250Ros
{
public:
  // Throws std::invalid_argument / DeviceError on bad parameters (not on a missing device).
  Mpu9250Ros(ros::NodeHandle nh, ros::NodeHandle pnh);
  ~Mpu9250Ros();

private:
  void run();
  bool connect();  // open the bus and initialise; false (and the error recorded) on failure
  void publish(const ImuSample& s, const ros::Time& stamp);
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat);

  ros::NodeHandle nh_;
  ros::NodeHandle pnh_;
  // Node parameters and their defaults (the chip's are Mpu9250Config's; config/mpu9250.yaml documents all).
  std::string device_ = "/dev/i2c-1";     // i2c-dev adapter of the UP board header; "sim": simulated register map
  double gyro_noise_density_ = 1.75e-4;   // [rad/s/sqrt(Hz)] MPU-9250 datasheet 0.01 deg/s/sqrt(Hz)
  double accel_noise_density_ = 2.94e-3;  // [m/s^2/sqrt(Hz)] MPU-9250 datasheet 300 ug/sqrt(Hz)
  double mag_noise_ = 0.6e-6;             // [T] AK8963 per-sample noise
  bool subtract_filter_delay_ = true;     // stamp = data-ready time - DLPF group delay
  Mpu9250Config config_;
  ImuCalibration calibration_;
  bool apply_calibration_ = true;
  Eigen::Matrix3d mounting_ = Eigen::Matrix3d::Identity();  // chip frame -> imu_link
  std::string frame_id_ = "imu_link";
  double reconnect_period_ = 1.0;  // [s]
  double gyro_variance_ = 0.0;     // [rad^2/s^2] per sample
  double accel_variance_ = 0.0;    // [m^2/s^4] per sample
  double mag_variance_ = 0.0;      // [T^2] per sample
  double group_delay_ = 0.0;       // [s] DLPF delay subtracted from the stamp

  ros::Publisher imu_pub_;
  ros::Publisher mag_pub_;
  diagnostic_updater::Updater updater_;
  std::unique_ptr<diagnostic_updater::HeaderlessTopicDiagnostic> imu_freq_;
  double min_freq_ = 0.0;
  double max_freq_ = 0.0;
  ros::Timer diag_timer_;

  std::mutex mutex_;  // guards what diagnose() reads
  std::unique_ptr<RegisterBus> bus_;
  SimulatedMpu9250* sim_ = nullptr;  // bus_ when device_ == "sim"
  std::unique_ptr<Mpu9250> driver_;
  std::string error_;  // current error, empty when fine
  DriverStats stats_;
  double temperature_ = 0.0;
  unsigned long mag_published_ = 0;
  std::atomic<bool> running_{true};
  std::thread thread_;
};

}  // namespace quadruped_attitude
