// ROS-free attitude estimator: error-state (multiplicative) Kalman filter on the orientation
// quaternion and the gyro bias. World frame ENU, body frame FLU (REP-103), q rotates body vectors
// into the world. Time is passed as an argument (seconds, any epoch); nothing reads a clock.
#pragma once

#include <quadruped_common/angles.h>
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <string>

namespace quadruped_attitude
{
// Eigen adapters of quadruped_common/angles.h: yaw theta of the paper's eq. (10) (counter-clockwise
// positive, ENU, full (-pi, pi] range), and roll and pitch of the same Z-Y-X decomposition.
inline double yawFromQuaternion(const Eigen::Quaterniond& q)
{
  return quadruped_common::yawFromQuaternion(q.w(), q.x(), q.y(), q.z());
}
inline double rollFromQuaternion(const Eigen::Quaterniond& q)
{
  return quadruped_common::rollFromQuaternion(q.w(), q.x(), q.y(), q.z());
}
inline double pitchFromQuaternion(const Eigen::Quaterniond& q)
{
  return quadruped_common::pitchFromQuaternion(q.w(), q.x(), q.y(), q.z());
}
using quadruped_common::wrapAngle;
Eigen::Quaterniond quaternionFromRpy(double roll, double pitch, double yaw);

struct AttitudeFilterParams
{
  double gravity = 9.80665;               // [m/s^2] magnitude of g
  double gyro_noise_density = 1.75e-4;    // [rad/s/sqrt(Hz)] angle random walk (process noise)
  double gyro_bias_random_walk = 1.0e-5;  // [rad/s^2/sqrt(Hz)] bias drift (process noise)
  double accel_noise_sigma = 0.5;         // [m/s^2] per sample: sensor noise + unmodelled body acceleration
  double accel_adaptive_gain = 10.0;      // [-] sigma grows by gain * | |a| - g |
  double accel_reject_threshold = 3.0;    // [m/s^2] | |a| - g | above this: no gravity update
  double initial_tilt_sigma = 0.05;       // [rad] roll/pitch sigma after the accelerometer start
  double initial_yaw_sigma = 0.01;        // [rad] yaw sigma at start without magnetometer (yaw := 0)
  double initial_yaw_sigma_mag = 0.2;     // [rad] yaw sigma at start from the magnetometer
  double initial_bias_sigma = 0.05;       // [rad/s] bias sigma when it cannot be taken from a still start
  double init_duration = 0.5;             // [s] samples averaged for the start
  double max_initial_bias = 0.2;          // [rad/s] a larger mean rate at start is motion, not bias
  double max_dt = 0.1;                    // [s] longer gaps are not integrated (covariance inflated)
  // Rest detection on consecutive blocks of samples; the bias is learned only at rest and frozen
  // otherwise. A block's mean rate is used as a bias measurement only once the block after it is
  // still too, so the onset of a motion never leaks into the bias.
  double rest_window = 0.5;            // [s] block length
  double rest_gyro_variance = 1.0e-4;  // [rad^2/s^2] max summed per-axis gyro variance in a block
  double rest_accel_variance = 0.05;   // [m^2/s^4] max summed per-axis accel variance in a block
  double rest_gyro_rate = 0.01;  // [rad/s] max |mean(gyro) - bias| + 3 sigma(bias) (a slow steady turn is not rest)
  double rest_accel_deviation = 0.3;  // [m/s^2] max | |mean(accel)| - g |
  // Magnetometer (yaw only), gated by field norm, dip angle and innovation.
  bool use_mag = false;
  double mag_yaw_sigma = 0.05;           // [rad] per sample
  double magnetic_declination = 0.0;     // [rad] east positive; 0: world X = magnetic east
  double mag_reference_norm = 0.0;       // [T] expected |B|; <= 0: taken at start
  double mag_reference_dip = 0.0;        // [rad] expected dip (down positive); used if mag_reference_norm > 0
  double mag_norm_tolerance = 0.1;       // [-] relative | |B| - ref | / ref allowed
  double mag_dip_tolerance = 0.087;      // [rad] | dip - ref | allowed
  double mag_innovation_gate = 3.0;      // [sigma] larger yaw innovations are rejected
  double mag_reject_timeout = 30.0;      // [s] after this much continuous innovation rejection, re-acquire
  double mag_reacquire_yaw_sigma = 0.5;  // [rad] yaw sigma set on re-acquisition
};

// Throws std::invalid_argument naming the first bad field.
void validate(const AttitudeFilterParams& p);

enum class UpdateResult
{
  kUpdated,       // propagated and corrected
  kInitialising,  // collecting the start window
  kInitialised,   // this sample completed the start
  kRejected,      // NaN/inf or non-positive time step duplicate: sample ignored, state unchanged
  kReset,         // time jumped backwards: filter restarted with this sample
};

struct FilterStatus
{
  bool initialised = false;
  bool at_rest = false;
  bool accel_used = false;        // last gravity update applied
  bool mag_used = false;          // last magnetometer update applied
  std::string mag_reject_reason;  // empty when the last magnetometer sample was used
  unsigned long rejected_samples = 0;
  unsigned long resets = 0;
  unsigned long gaps = 0;
  unsigned long mag_rejected = 0;
};

class AttitudeFilter
{
public:
  using Vector6d = Eigen::Matrix<double, 6, 1>;
  using Matrix6d = Eigen::Matrix<double, 6, 6>;

  explicit AttitudeFilter(const AttitudeFilterParams& params = AttitudeFilterParams());

  // One IMU sample at time t [s]: gyro [rad/s] and accelerometer specific force [m/s^2] in the
  // body frame (at rest and level: accel = (0, 0, +g), REP-145).
  UpdateResult update(double t, const Eigen::Vector3d& gyro, const Eigen::Vector3d& accel);
  // One magnetometer sample [T] in the body frame; applied to the current state (the caller feeds
  // it after the IMU sample nearest in time). Returns false if not used (see status()).
  bool updateMag(double t, const Eigen::Vector3d& mag);

  // Start over: the next samples initialise the filter again.
  void reset();
  // Change the parameters and keep the state (live tuning). Throws std::invalid_argument and keeps
  // the old parameters if the new ones are invalid or change use_mag or the magnetometer reference.
  void setParams(const AttitudeFilterParams& params);
  // Force a state (e.g. a known start, or a test's deliberately wrong start) with sigmas [rad],
  // [rad/s]; the magnetometer reference (if taken at start) is learned from the next mag sample.
  void initialise(double t, const Eigen::Quaterniond& q, const Eigen::Vector3d& bias, double attitude_sigma,
                  double bias_sigma);

  bool initialised() const
  {
    return status_.initialised;
  }
  const Eigen::Quaterniond& orientation() const
  {
    return q_;
  }
  const Eigen::Vector3d& gyroBias() const
  {
    return bias_;
  }
  // Angular velocity, bias removed [rad/s], body frame (of the last sample).
  const Eigen::Vector3d& angularVelocity() const
  {
    return omega_;
  }
  const Matrix6d& covariance() const
  {
    return P_;
  }
  // Orientation error covariance about the world (fixed) x, y, z axes [rad^2], as in sensor_msgs/Imu.
  Eigen::Matrix3d orientationCovarianceWorld() const;
  const FilterStatus& status() const
  {
    return status_;
  }
  const AttitudeFilterParams& params() const
  {
    return params_;
  }
  double lastTime() const
  {
    return t_last_;
  }

private:
  // Running sums over a block of samples.
  struct Block
  {
    int n = 0;
    double t0 = 0.0;
    Eigen::Vector3d gyro_sum = Eigen::Vector3d::Zero();
    Eigen::Vector3d gyro_sq_sum = Eigen::Vector3d::Zero();
    Eigen::Vector3d accel_sum = Eigen::Vector3d::Zero();
    Eigen::Vector3d accel_sq_sum = Eigen::Vector3d::Zero();
    void add(double t, const Eigen::Vector3d& gyro, const Eigen::Vector3d& accel);
    Eigen::Vector3d gyroMean() const;
    Eigen::Vector3d accelMean() const;
    double gyroVariance() const;   // summed over axes
    double accelVariance() const;  // summed over axes
  };

  void finishInitialisation(double t);
  void propagate(const Eigen::Vector3d& gyro, double dt);
  bool blockStill(const Block& b, bool check_rate) const;
  void updateRest(double t, const Eigen::Vector3d& gyro, const Eigen::Vector3d& accel);
  void gravityUpdate(const Eigen::Vector3d& accel);
  void zeroRateUpdate(const Eigen::Vector3d& mean_gyro, double duration);
  // Joseph-form correction with gain K (rows 3..5 zeroed when the bias is frozen).
  template <int M>
  void correct(const Eigen::Matrix<double, M, 6>& H, const Eigen::Matrix<double, M, M>& R,
               Eigen::Matrix<double, 6, M> K, const Eigen::Matrix<double, M, 1>& innovation);
  double magYaw(const Eigen::Vector3d& mag) const;  // yaw from tilt-compensated field, current roll/pitch
  void setMagReference(const Eigen::Vector3d& mag);

  AttitudeFilterParams params_;
  Eigen::Quaterniond q_ = Eigen::Quaterniond::Identity();
  Eigen::Vector3d bias_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d omega_ = Eigen::Vector3d::Zero();
  Matrix6d P_ = Matrix6d::Identity();
  double t_last_ = 0.0;
  FilterStatus status_;

  bool have_time_ = false;

  // Start window.
  Block init_block_;
  Eigen::Vector3d init_mag_sum_ = Eigen::Vector3d::Zero();
  int init_mag_count_ = 0;

  // Rest detection: the block being filled and the last complete one.
  Block block_;
  Block previous_block_;
  bool previous_still_ = false;

  // Magnetometer reference and innovation-rejection timer.
  bool mag_reference_valid_ = false;
  double mag_reference_norm_ = 0.0;
  double mag_reference_dip_ = 0.0;
  double mag_reject_since_ = -1.0;  // < 0: not rejecting
};

}  // namespace quadruped_attitude
