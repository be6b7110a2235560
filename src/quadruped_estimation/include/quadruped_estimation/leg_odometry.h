// ROS-free leg odometry: body velocity from the stance feet (forward kinematics and Jacobian of the
// measured joints, the IMU's angular rate and attitude) fused with the IMU's acceleration in a linear
// Kalman filter on world position, world velocity and a world-frame accelerometer bias. Slipping feet
// are found by the Mahalanobis distance of their velocity innovation and down-weighted or rejected.
// Heading, roll and pitch are the attitude filter's (quadruped_attitude), passed in with each IMU sample.
#pragma once

#include <quadruped_ik/leg_kinematics.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <cstdint>
#include <memory>
#include <string>

namespace quadruped_estimation
{
constexpr std::size_t kLegs = quadruped_ik::kLegCount;

// Defaults are documented here once; quadruped_bringup/config/estimation.yaml carries the stack's values.
struct LegOdometryConfig
{
  double gravity = 9.80665;  // [m/s^2] magnitude of g (world -z)
  // IMU mounting: imu_link in base_link (the node reads it from the URDF).
  Eigen::Quaterniond imu_rotation = Eigen::Quaterniond::Identity();  // rotates imu_link vectors into base_link
  Eigen::Vector3d imu_position = Eigen::Vector3d::Zero();            // [m] imu_link origin in base_link
  double foot_radius = 0.0;  // [m] foot sphere radius (FK gives its centre); the node reads it from the URDF

  // Process model (continuous-time white-noise densities).
  double accel_noise = 0.5;           // [m/s^2/sqrt(Hz)] acceleration: sensor noise, vibration, tilt error
  double accel_bias_walk = 0.01;      // [m/s^3/sqrt(Hz)] random walk of the world-frame accelerometer bias
  double position_noise = 0.0;        // [m/sqrt(s)] extra position random walk (0: none)
  double stale_accel_noise = 2.0;     // [m/s^2/sqrt(Hz)] acceleration noise while the IMU is stale (no acc. used)
  double imu_timeout = 0.05;          // [s] IMU older than this: stale (hold attitude, no acceleration input)
  double max_dt = 0.1;                // [s] a longer prediction step is cut to this (gap in the data)
  double max_measurement_lag = 0.02;  // [s] a leg sample older than the filter time by more is dropped
  double reset_on_time_jump = 1.0;    // [s] time going backwards by more than this resets the filter

  // Leg velocity measurement.
  double joint_velocity_noise = 0.03;  // [rad/s] std of a measured joint velocity
  double gyro_noise = 0.01;            // [rad/s] std of the IMU angular rate (per sample, bias removed)
  double foot_velocity_noise = 0.02;   // [m/s] std per axis of the stance foot's motion on the ground (rolling,
                                       // compliance, contact point) when it does not slip
  double transition_fraction = 0.15;   // [-] first and last fraction of a stance treated as touchdown/lift-off
  double transition_inflation = 10.0;  // [-] velocity noise std multiplied by this in a transition
  double soft_gate = 7.81;             // [-] Mahalanobis d^2 (3 dof) above this: noise inflated by d^2/soft_gate
  double reject_gate = 16.27;          // [-] d^2 above this: the foot is slipping, its measurement rejected
  double max_reject_time = 0.3;        // [s] all stance feet rejected this long: velocity reset to the legs'
  int min_stance_feet = 1;             // [-] fewer feet in stance: no leg update in that cycle
  // Load check from the joint torques (touchdown detection): ground reaction F = -J^-T tau, its world-vertical
  // part F_z. A scheduled stance foot with F_z below contact_force_min is not (yet, or no longer) on the
  // ground: skipped. Between min and full its velocity noise std grows by full / F_z. 0: no load check.
  double contact_force_min = 0.0;   // [N]
  double contact_force_full = 0.0;  // [N] (>= contact_force_min)

  // Start.
  double initial_velocity_sigma = 0.05;  // [m/s] velocity std at start (velocity := mean of the stance feet)
  double initial_bias_sigma = 0.2;       // [m/s^2] accelerometer bias std at start
  double initial_height_sigma = 0.01;    // [m] height std at start (z := body height above the stance feet)
};

// Throws std::invalid_argument naming the first bad field.
void validate(const LegOdometryConfig& c);

// One /imu/data sample (REP-145): attitude of imu_link in the world, rate and specific force in imu_link.
struct ImuInput
{
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();   // imu_link -> world (ENU)
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();        // [rad/s] bias removed
  Eigen::Vector3d linear_acceleration = Eigen::Vector3d::Zero();     // [m/s^2] specific force (g included)
  Eigen::Matrix3d orientation_covariance = Eigen::Matrix3d::Zero();  // [rad^2] world frame, as the filter gives it
};

// One /joint_states sample with the gait's contact schedule.
struct LegInput
{
  std::array<Eigen::Vector3d, kLegs> q;       // [rad] hip_roll, hip_pitch, knee per leg (kLegNames order)
  std::array<Eigen::Vector3d, kLegs> dq;      // [rad/s]
  std::array<bool, kLegs> valid{};            // false: this leg's joints are missing or not finite (skipped)
  std::array<Eigen::Vector3d, kLegs> effort;  // [N m] measured joint torques (load check), if has_effort
  std::array<bool, kLegs> has_effort{};       // false: no (finite) torques for this leg: no load check
  std::array<bool, kLegs> in_stance{};
  // Progress through the current stance in [0, 1] (phase / duty factor); < 0: unknown (no transition inflation).
  std::array<double, kLegs> stance_progress{{-1.0, -1.0, -1.0, -1.0}};
};

enum class ImuResult
{
  kAccepted,
  kRejected,  // NaN/inf or a non-unit quaternion: sample ignored, state held
  kReset,     // time jumped backwards: filter reset, this sample starts it again
};

enum class LegResult
{
  kUpdated,         // at least one stance foot updated the filter
  kNoContact,       // initialised, but no usable stance foot (prediction only)
  kNotInitialised,  // waiting for the first IMU sample or a stance foot
  kInitialised,     // this sample started the filter
  kLate,            // older than max_measurement_lag: dropped
  kRejected,        // non-finite time: dropped
  kReset,           // time jumped backwards: filter reset
};

// Per-leg outcome of the last leg update.
enum class FootStatus
{
  kSwing,
  kInvalid,   // joints missing/NaN
  kUnloaded,  // scheduled stance but the joint torques show no load (not on the ground)
  kUsed,      // accepted with its nominal noise (transition inflation included)
  kDownWeighted,
  kSlipping,  // rejected by the gate
};

struct LegOdometryCounters
{
  std::uint64_t imu_samples = 0, imu_rejected = 0;
  std::uint64_t leg_samples = 0, leg_late = 0, leg_rejected = 0, invalid_legs = 0;
  std::uint64_t foot_updates = 0, foot_down_weighted = 0, foot_slips = 0, foot_unloaded = 0;
  std::uint64_t no_contact_cycles = 0, stale_imu_predictions = 0, velocity_resets = 0, resets = 0;
};

class LegOdometry
{
public:
  // Throws std::invalid_argument for a bad config.
  LegOdometry(const LegOdometryConfig& config, quadruped_ik::LegKinematics kinematics);
  ~LegOdometry();
  LegOdometry(LegOdometry&&) noexcept;
  LegOdometry& operator=(LegOdometry&&) noexcept;

  // Time t [s] of the sample (sensor stamp). The filter runs at the latest time seen.
  ImuResult addImu(double t, const ImuInput& imu);
  LegResult addLegs(double t, const LegInput& legs);
  void reset();

  bool initialised() const;
  double time() const;  // [s] of the state
  bool imuFresh(double t) const;

  // State (world = odom frame, ENU; body = base_link).
  Eigen::Vector3d position() const;                // [m]
  Eigen::Vector3d velocityWorld() const;           // [m/s]
  Eigen::Vector3d velocityBody() const;            // [m/s] in base_link
  Eigen::Vector3d accelBias() const;               // [m/s^2] world frame
  Eigen::Quaterniond orientation() const;          // base_link -> world
  Eigen::Vector3d angularVelocityBody() const;     // [rad/s]
  Eigen::Matrix3d positionCovariance() const;      // [m^2]
  Eigen::Matrix3d velocityCovarianceBody() const;  // [(m/s)^2] in base_link
  Eigen::Matrix3d orientationCovariance() const;   // [rad^2] as given by the attitude filter
  Eigen::Matrix3d angularVelocityCovariance() const;

  // Last leg update, per leg.
  const std::array<FootStatus, kLegs>& footStatus() const;
  const std::array<double, kLegs>& footMahalanobis() const;         // d^2 of the innovation (0 if not used)
  const std::array<Eigen::Vector3d, kLegs>& footPositions() const;  // [m] FK in base_link
  // World-vertical ground reaction of each foot from its joint torques in the last update [N] (NaN: none).
  const std::array<double, kLegs>& footForces() const;
  // Velocity of the body measured by leg i alone (world frame) in the last update.
  const std::array<Eigen::Vector3d, kLegs>& legVelocities() const;

  const LegOdometryCounters& counters() const;
  const LegOdometryConfig& config() const;

  // Foot position and translational Jacobian d p_foot / d q of leg `leg` in base_link (KDL).
  void footKinematics(std::size_t leg, const Eigen::Vector3d& q, Eigen::Vector3d& p, Eigen::Matrix3d& J) const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};
}  // namespace quadruped_estimation
