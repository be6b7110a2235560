// Heading correction (paper section 3.3, eqs. 10-11) and the commanded-velocity odometry.
#pragma once

#include <Eigen/Core>

#include <optional>

namespace quadruped_gait
{
// (Yaw of a quaternion, eq. 10, and the angle wrap are quadruped_common/angles.h.)

// omega_d = omega_cmd + K_theta * wrap(theta_ref - theta) (eq. 11 plus the feed-forward that removes
// the lag omega_cmd / K_theta of a pure P law); theta_ref integrates omega_cmd from the start of walking.
// Open loop (omega_d = omega_cmd) when disabled or when the last IMU yaw is older than imu_timeout;
// theta_ref is re-synchronised to theta whenever the loop closes again, so a long IMU outage does not
// end in a sudden turn.
class HeadingController
{
public:
  HeadingController(double gain, double imu_timeout, bool enabled);

  // Returns false (sample ignored) if yaw or t is not finite.
  bool setYaw(double t, double yaw);
  bool imuFresh(double t) const;
  std::optional<double> yaw(double t) const;  // IMU yaw if fresh

  // Start of walking: theta_ref restarts from the measured heading.
  void reset();
  double update(double t, double dt, double omega_cmd);

  void setGain(double gain);
  void setEnabled(bool enabled)
  {
    enabled_ = enabled;
  }
  bool active() const
  {
    return active_;
  }
  double thetaRef() const
  {
    return theta_ref_;
  }
  double theta() const
  {
    return theta_;
  }
  double gain() const
  {
    return gain_;
  }

private:
  double gain_;
  double imu_timeout_;
  bool enabled_;
  double theta_ = 0.0;
  double t_imu_ = 0.0;
  bool have_imu_ = false;
  double theta_ref_ = 0.0;
  bool active_ = false;
};

// Planar odometry of base_link in odom from the commanded body velocity; the yaw follows the IMU when
// it is fresh (offset so that odom yaw stays continuous when the IMU appears or returns), otherwise
// it integrates the yaw-rate demand.
class GaitOdometry
{
public:
  void update(double dt, const Eigen::Vector2d& v, double w, const std::optional<double>& imu_yaw);
  void reset();
  const Eigen::Vector2d& position() const
  {
    return position_;
  }
  double yaw() const
  {
    return yaw_;
  }
  const Eigen::Vector2d& velocity() const
  {
    return v_;
  }
  double yawRate() const
  {
    return w_;
  }

private:
  Eigen::Vector2d position_ = Eigen::Vector2d::Zero();
  double yaw_ = 0.0;
  Eigen::Vector2d v_ = Eigen::Vector2d::Zero();
  double w_ = 0.0;
  std::optional<double> imu_offset_;
};
}  // namespace quadruped_gait
