// ROS-free models of the robot's sensors (the worker's hand is in human_model.h). Each takes time steps
// and true values as arguments and draws its noise from a generator the caller owns (and seeds), so
// that a run is reproducible. Nothing here allocates after construction.
#pragma once

#include <Eigen/Core>

#include <array>
#include <random>
#include <string>
#include <vector>

namespace quadruped_sim
{
using Rng = std::mt19937_64;

// MPU-9250-like IMU: white noise + bias random walk, the DLPF as a first-order lag whose low-frequency
// group delay is `filter_delay`, and a magnetometer with white noise.
struct ImuConfig
{
  double gyro_noise_density = 1.745e-4;                                     // [rad/s/sqrt(Hz)]
  double accel_noise_density = 2.94e-3;                                     // [m/s^2/sqrt(Hz)]
  double gyro_bias_random_walk = 1.0e-5;                                    // [rad/s^2/sqrt(Hz)]
  double accel_bias_random_walk = 1.0e-4;                                   // [m/s^3/sqrt(Hz)]
  double gyro_bias_initial_std = 0.0;                                       // [rad/s] zero-rate offset drawn at reset
  double accel_bias_initial_std = 0.0;                                      // [m/s^2]
  double filter_delay = 0.0039;                                             // [s]
  Eigen::Vector3d mag_field_world = Eigen::Vector3d(0.0, 3.0e-5, -3.5e-5);  // [T] ENU
  double mag_noise_std = 6.0e-7;                                            // [T]
  double mag_rate = 100.0;                                                  // [Hz] AK8963 continuous mode 2
};

struct ImuSample
{
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();     // [rad/s] imu_link
  Eigen::Vector3d linear_acceleration = Eigen::Vector3d::Zero();  // [m/s^2] specific force, imu_link
  Eigen::Vector3d magnetic_field = Eigen::Vector3d::Zero();       // [T] imu_link
};

class ImuModel
{
public:
  explicit ImuModel(const ImuConfig& config);  // throws std::invalid_argument on negative or non-finite values
  void reset(Rng& rng);
  // One sample after `dt` seconds: true angular velocity and specific force in imu_link, and the
  // world-to-imu rotation for the magnetometer.
  const ImuSample& update(double dt, const Eigen::Vector3d& gyro, const Eigen::Vector3d& specific_force,
                          const Eigen::Matrix3d& world_to_imu, Rng& rng);
  const ImuSample& sample() const
  {
    return out_;
  }
  // True if the last update() took a new magnetometer sample (it runs at mag_rate, held in between).
  bool magFresh() const
  {
    return mag_fresh_;
  }
  // Standard deviation of one sample's white noise at sample period dt (what the covariances report).
  double gyroStd(double dt) const;
  double accelStd(double dt) const;
  const ImuConfig& config() const
  {
    return c_;
  }

private:
  ImuConfig c_;
  std::normal_distribution<double> n_{0.0, 1.0};
  bool primed_ = false;
  double mag_due_ = 0.0;  // [s] until the next magnetometer sample
  bool mag_fresh_ = false;
  Eigen::Vector3d gyro_lp_, accel_lp_, gyro_bias_, accel_bias_;
  ImuSample out_;
};

// Load cell behind an HX711: sample-and-hold at `rate` with white noise. It reports the handle's planar
// wrench in loadcell_link (force x, force y, torque z); the real one-axis cell measures force x only.
struct LoadCellConfig
{
  double rate = 80.0;               // [Hz] HX711 output data rate (80 or 10)
  double noise_std = 0.05;          // [N] force channels
  double torque_noise_std = 0.005;  // [N m] torque z channel
};

class LoadCellModel
{
public:
  explicit LoadCellModel(const LoadCellConfig& config);
  void reset();
  // Advance to time t [s] with the true wrench (force x [N], force y [N], torque z [N m]) in loadcell_link;
  // returns the held force x reading.
  double update(double t, const Eigen::Vector3d& true_wrench, Rng& rng);
  double value() const
  {
    return value_.x();
  }
  // Held (force x, force y, torque z).
  const Eigen::Vector3d& wrench() const
  {
    return value_;
  }
  // True if the last update() took a new sample.
  bool fresh() const
  {
    return fresh_;
  }

private:
  LoadCellConfig c_;
  std::normal_distribution<double> n_{0.0, 1.0};
  double next_sample_ = 0.0;
  Eigen::Vector3d value_ = Eigen::Vector3d::Zero();
  bool fresh_ = false;
};

}  // namespace quadruped_sim
