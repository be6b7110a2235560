#include "quadruped_gait/heading.h"

#include <quadruped_common/angles.h>
#include <quadruped_common/validate.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "quadruped_gait/foot_trajectory.h"

namespace quadruped_gait
{
using quadruped_common::wrapAngle;

HeadingController::HeadingController(double gain, double imu_timeout, bool enabled)
  : gain_(gain), imu_timeout_(imu_timeout), enabled_(enabled)
{
  setGain(gain);
  quadruped_common::requirePositive(imu_timeout, "IMU timeout [s]");
}

void HeadingController::setGain(double gain)
{
  quadruped_common::requireNonNegative(gain, "heading gain");
  gain_ = gain;
}

bool HeadingController::setYaw(double t, double yaw)
{
  if (!std::isfinite(t) || !std::isfinite(yaw))
  {
    return false;
  }
  theta_ = wrapAngle(yaw);
  t_imu_ = t;
  have_imu_ = true;
  return true;
}

bool HeadingController::imuFresh(double t) const
{
  return have_imu_ && t - t_imu_ <= imu_timeout_ && t >= t_imu_ - imu_timeout_;
}

std::optional<double> HeadingController::yaw(double t) const
{
  if (!imuFresh(t))
  {
    return std::nullopt;
  }
  return theta_;
}

void HeadingController::reset()
{
  active_ = false;
  theta_ref_ = theta_;
}

double HeadingController::update(double t, double dt, double omega_cmd)
{
  theta_ref_ = wrapAngle(theta_ref_ + omega_cmd * dt);
  const bool closed = enabled_ && imuFresh(t);
  if (closed && !active_)
  {
    theta_ref_ = theta_;
  }
  active_ = closed;
  if (!active_)
  {
    return omega_cmd;
  }
  return omega_cmd + gain_ * wrapAngle(theta_ref_ - theta_);
}

void GaitOdometry::reset()
{
  *this = GaitOdometry();
}

void GaitOdometry::update(double dt, const Eigen::Vector2d& v, double w, const std::optional<double>& imu_yaw)
{
  const double yaw_before = yaw_;
  if (imu_yaw)
  {
    if (!imu_offset_)
    {
      imu_offset_ = wrapAngle(yaw_ - *imu_yaw);
    }
    yaw_ = wrapAngle(*imu_yaw + *imu_offset_);
  }
  else
  {
    imu_offset_.reset();
    yaw_ = wrapAngle(yaw_ + w * dt);
  }
  // Midpoint heading for the translation of this step.
  const double mid = yaw_before + 0.5 * wrapAngle(yaw_ - yaw_before);
  position_ += rotateZ(mid, v * dt);
  v_ = v;
  w_ = (imu_yaw && dt > 0.0) ? wrapAngle(yaw_ - yaw_before) / dt : w;
}
}  // namespace quadruped_gait
