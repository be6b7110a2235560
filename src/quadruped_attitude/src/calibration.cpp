#include "quadruped_attitude/calibration.h"

#include <Eigen/SVD>

#include <stdexcept>
#include <string>

namespace quadruped_attitude
{
void ImuCalibration::apply(Eigen::Vector3d* gyro, Eigen::Vector3d* accel, Eigen::Vector3d* mag) const
{
  if (gyro)
  {
    *gyro -= gyro_bias;
  }
  if (accel)
  {
    *accel = accel_scale.cwiseProduct(*accel - accel_bias);
  }
  if (mag)
  {
    *mag = mag_soft_iron * (*mag - mag_hard_iron);
  }
}

void validate(const ImuCalibration& c)
{
  if (!c.gyro_bias.allFinite() || !c.accel_bias.allFinite() || !c.accel_scale.allFinite() ||
      !c.mag_hard_iron.allFinite() || !c.mag_soft_iron.allFinite())
  {
    throw std::invalid_argument("IMU calibration: a value is not finite");
  }
  if (c.gyro_bias.cwiseAbs().maxCoeff() > 0.5)
  {
    throw std::invalid_argument("IMU calibration: gyro_bias above 0.5 rad/s");
  }
  if (c.accel_bias.cwiseAbs().maxCoeff() > 3.0)
  {
    throw std::invalid_argument("IMU calibration: accel_bias above 3 m/s^2");
  }
  if (c.accel_scale.minCoeff() < 0.8 || c.accel_scale.maxCoeff() > 1.2)
  {
    throw std::invalid_argument("IMU calibration: accel_scale outside 0.8..1.2");
  }
  if (c.mag_hard_iron.cwiseAbs().maxCoeff() > 1e-3)
  {
    throw std::invalid_argument("IMU calibration: mag_hard_iron above 1 mT (units are tesla)");
  }
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(c.mag_soft_iron);
  const Eigen::Vector3d s = svd.singularValues();
  if (!(s(2) > 0.0) || s(0) / s(2) > 5.0)
  {
    throw std::invalid_argument("IMU calibration: mag_soft_iron singular or condition number above 5 (got " +
                                std::to_string(s(2) > 0.0 ? s(0) / s(2) : 0.0) + ")");
  }
}

}  // namespace quadruped_attitude
