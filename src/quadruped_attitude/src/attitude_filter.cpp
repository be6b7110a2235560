#include "quadruped_attitude/attitude_filter.h"

#include <quadruped_common/validate.h>

#include <Eigen/LU>

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace quadruped_attitude
{
namespace
{
Eigen::Matrix3d skew(const Eigen::Vector3d& v)
{
  Eigen::Matrix3d m;
  m << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return m;
}

// Exact quaternion of the rotation vector theta [rad].
Eigen::Quaterniond expRotation(const Eigen::Vector3d& theta)
{
  const double angle = theta.norm();
  if (angle < 1e-12)
  {
    return Eigen::Quaterniond(1.0, 0.5 * theta.x(), 0.5 * theta.y(), 0.5 * theta.z()).normalized();
  }
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle, theta / angle));
}

bool finite(const Eigen::Vector3d& v)
{
  return v.allFinite();
}

// The common validators, with the parameter named as the filter's YAML key.
void requirePositive(double v, const char* name)
{
  quadruped_common::requirePositive(v, std::string("attitude filter parameter ") + name);
}

void requireNonNegative(double v, const char* name)
{
  quadruped_common::requireNonNegative(v, std::string("attitude filter parameter ") + name);
}
}  // namespace

Eigen::Quaterniond quaternionFromRpy(double roll, double pitch, double yaw)
{
  return Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                            Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                            Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()));
}

void validate(const AttitudeFilterParams& p)
{
  requirePositive(p.gravity, "gravity");
  requirePositive(p.gyro_noise_density, "gyro_noise_density");
  requireNonNegative(p.gyro_bias_random_walk, "gyro_bias_random_walk");
  requirePositive(p.accel_noise_sigma, "accel_noise_sigma");
  requireNonNegative(p.accel_adaptive_gain, "accel_adaptive_gain");
  requirePositive(p.accel_reject_threshold, "accel_reject_threshold");
  requirePositive(p.initial_tilt_sigma, "initial_tilt_sigma");
  requirePositive(p.initial_yaw_sigma, "initial_yaw_sigma");
  requirePositive(p.initial_yaw_sigma_mag, "initial_yaw_sigma_mag");
  requirePositive(p.initial_bias_sigma, "initial_bias_sigma");
  requirePositive(p.init_duration, "init_duration");
  requireNonNegative(p.max_initial_bias, "max_initial_bias");
  requirePositive(p.max_dt, "max_dt");
  requirePositive(p.rest_window, "rest_window");
  requirePositive(p.rest_gyro_variance, "rest_gyro_variance");
  requirePositive(p.rest_accel_variance, "rest_accel_variance");
  requirePositive(p.rest_gyro_rate, "rest_gyro_rate");
  requirePositive(p.rest_accel_deviation, "rest_accel_deviation");
  requirePositive(p.mag_yaw_sigma, "mag_yaw_sigma");
  if (!std::isfinite(p.magnetic_declination) || !std::isfinite(p.mag_reference_norm) ||
      !std::isfinite(p.mag_reference_dip))
  {
    throw std::invalid_argument(
        "attitude filter: magnetic_declination, mag_reference_norm and mag_reference_dip "
        "must be finite");
  }
  requirePositive(p.mag_norm_tolerance, "mag_norm_tolerance");
  requirePositive(p.mag_dip_tolerance, "mag_dip_tolerance");
  requirePositive(p.mag_innovation_gate, "mag_innovation_gate");
  requirePositive(p.mag_reject_timeout, "mag_reject_timeout");
  requirePositive(p.mag_reacquire_yaw_sigma, "mag_reacquire_yaw_sigma");
}

void AttitudeFilter::Block::add(double t, const Eigen::Vector3d& gyro, const Eigen::Vector3d& accel)
{
  if (n == 0)
  {
    t0 = t;
  }
  ++n;
  gyro_sum += gyro;
  gyro_sq_sum += gyro.cwiseAbs2();
  accel_sum += accel;
  accel_sq_sum += accel.cwiseAbs2();
}

Eigen::Vector3d AttitudeFilter::Block::gyroMean() const
{
  return gyro_sum / std::max(n, 1);
}

Eigen::Vector3d AttitudeFilter::Block::accelMean() const
{
  return accel_sum / std::max(n, 1);
}

double AttitudeFilter::Block::gyroVariance() const
{
  const Eigen::Vector3d m = gyroMean();
  return std::max(0.0, (gyro_sq_sum / std::max(n, 1) - m.cwiseAbs2()).sum());
}

double AttitudeFilter::Block::accelVariance() const
{
  const Eigen::Vector3d m = accelMean();
  return std::max(0.0, (accel_sq_sum / std::max(n, 1) - m.cwiseAbs2()).sum());
}

AttitudeFilter::AttitudeFilter(const AttitudeFilterParams& params) : params_(params)
{
  validate(params_);
  reset();
  status_.resets = 0;
}

void AttitudeFilter::setParams(const AttitudeFilterParams& params)
{
  validate(params);
  if (params.use_mag != params_.use_mag || params.mag_reference_norm != params_.mag_reference_norm ||
      params.mag_reference_dip != params_.mag_reference_dip)
  {
    throw std::invalid_argument("AttitudeFilter::setParams: use_mag and the magnetometer reference need a restart");
  }
  params_ = params;
}

void AttitudeFilter::reset()
{
  q_ = Eigen::Quaterniond::Identity();
  bias_.setZero();
  omega_.setZero();
  P_.setIdentity();
  have_time_ = false;
  t_last_ = 0.0;
  const unsigned long resets = status_.resets;
  const unsigned long rejected = status_.rejected_samples;
  const unsigned long gaps = status_.gaps;
  const unsigned long mag_rejected = status_.mag_rejected;
  status_ = FilterStatus();
  status_.resets = resets;
  status_.rejected_samples = rejected;
  status_.gaps = gaps;
  status_.mag_rejected = mag_rejected;
  init_block_ = Block();
  init_mag_sum_.setZero();
  init_mag_count_ = 0;
  block_ = Block();
  previous_block_ = Block();
  previous_still_ = false;
  mag_reference_valid_ = params_.mag_reference_norm > 0.0;
  mag_reference_norm_ = params_.mag_reference_norm;
  mag_reference_dip_ = params_.mag_reference_dip;
  mag_reject_since_ = -1.0;
}

void AttitudeFilter::initialise(double t, const Eigen::Quaterniond& q, const Eigen::Vector3d& bias,
                                double attitude_sigma, double bias_sigma)
{
  if (!std::isfinite(t) || !q.coeffs().allFinite() || q.norm() < 1e-9 || !finite(bias) || !(attitude_sigma > 0.0) ||
      !(bias_sigma > 0.0))
  {
    throw std::invalid_argument("AttitudeFilter::initialise: non-finite or non-positive argument");
  }
  reset();
  q_ = q.normalized();
  bias_ = bias;
  P_.setZero();
  P_.topLeftCorner<3, 3>() = Eigen::Matrix3d::Identity() * attitude_sigma * attitude_sigma;
  P_.bottomRightCorner<3, 3>() = Eigen::Matrix3d::Identity() * bias_sigma * bias_sigma;
  t_last_ = t;
  have_time_ = true;
  status_.initialised = true;
}

Eigen::Matrix3d AttitudeFilter::orientationCovarianceWorld() const
{
  const Eigen::Matrix3d R = q_.toRotationMatrix();
  return R * P_.topLeftCorner<3, 3>() * R.transpose();
}

bool AttitudeFilter::blockStill(const Block& b, bool check_rate) const
{
  if (b.n < 2)
  {
    return false;
  }
  const double accel_dev = std::abs(b.accelMean().norm() - params_.gravity);
  bool still = b.gyroVariance() <= params_.rest_gyro_variance && b.accelVariance() <= params_.rest_accel_variance &&
               accel_dev <= params_.rest_accel_deviation;
  if (check_rate)
  {
    // While the bias itself is uncertain (start without a still window), its uncertainty widens
    // the gate so it can be learned at all; once known the gate is rest_gyro_rate.
    const double bias_sigma = std::sqrt(std::max(0.0, P_.bottomRightCorner<3, 3>().diagonal().maxCoeff()));
    still = still && (b.gyroMean() - bias_).norm() <= params_.rest_gyro_rate + 3.0 * bias_sigma;
  }
  return still;
}

UpdateResult AttitudeFilter::update(double t, const Eigen::Vector3d& gyro, const Eigen::Vector3d& accel)
{
  if (!std::isfinite(t) || !finite(gyro) || !finite(accel))
  {
    ++status_.rejected_samples;
    return UpdateResult::kRejected;
  }
  bool was_reset = false;
  if (have_time_ && t < t_last_)
  {
    // Time jumped backwards (bag loop, sim reset): nothing of the old state applies.
    reset();
    ++status_.resets;
    was_reset = true;
  }
  else if (have_time_ && t == t_last_)
  {
    ++status_.rejected_samples;  // duplicate sample
    return UpdateResult::kRejected;
  }

  if (!status_.initialised)
  {
    init_block_.add(t, gyro, accel);
    t_last_ = t;
    have_time_ = true;
    if (t - init_block_.t0 >= params_.init_duration)
    {
      finishInitialisation(t);
      omega_ = gyro - bias_;
      return was_reset ? UpdateResult::kReset : UpdateResult::kInitialised;
    }
    return was_reset ? UpdateResult::kReset : UpdateResult::kInitialising;
  }

  const double dt = t - t_last_;
  t_last_ = t;
  if (dt > params_.max_dt)
  {
    // A gap: integrating one rate over it would be a guess. Keep the attitude, grow its uncertainty.
    ++status_.gaps;
    P_.topLeftCorner<3, 3>() +=
        Eigen::Matrix3d::Identity() * (params_.gyro_noise_density * params_.gyro_noise_density * dt +
                                       params_.initial_bias_sigma * params_.initial_bias_sigma * dt * dt);
    P_.bottomRightCorner<3, 3>() +=
        Eigen::Matrix3d::Identity() * params_.gyro_bias_random_walk * params_.gyro_bias_random_walk * dt;
    block_ = Block();
    previous_still_ = false;
  }
  else
  {
    propagate(gyro, dt);
  }
  omega_ = gyro - bias_;
  updateRest(t, gyro, accel);
  gravityUpdate(accel);
  return was_reset ? UpdateResult::kReset : UpdateResult::kUpdated;
}

void AttitudeFilter::finishInitialisation(double t)
{
  const Block& b = init_block_;
  const Eigen::Vector3d a = b.accelMean();
  const bool still = blockStill(b, false) && b.gyroMean().norm() <= params_.max_initial_bias;
  const double roll = std::atan2(a.y(), a.z());
  const double pitch = std::atan2(-a.x(), std::hypot(a.y(), a.z()));
  q_ = quaternionFromRpy(roll, pitch, 0.0);
  double yaw_sigma = params_.initial_yaw_sigma;
  if (params_.use_mag)
  {
    if (init_mag_count_ > 0)
    {
      const Eigen::Vector3d m = init_mag_sum_ / init_mag_count_;
      q_ = quaternionFromRpy(roll, pitch, magYaw(m));
      if (!mag_reference_valid_)
      {
        setMagReference(m);
      }
      yaw_sigma = params_.initial_yaw_sigma_mag;
    }
    else
    {
      yaw_sigma = M_PI;  // unknown until the first magnetometer sample
    }
  }
  double bias_sigma = params_.initial_bias_sigma;
  if (still)
  {
    bias_ = b.gyroMean();
    // Standard error of the mean of the start window, and a floor for what the window cannot see.
    const double duration = std::max(t - b.t0, 1e-3);
    bias_sigma = std::sqrt(params_.gyro_noise_density * params_.gyro_noise_density / duration + 1e-8);
  }
  else
  {
    bias_.setZero();
  }
  const Eigen::Matrix3d R = q_.toRotationMatrix();
  Eigen::Matrix3d Pw = Eigen::Matrix3d::Zero();
  Pw(0, 0) = Pw(1, 1) = params_.initial_tilt_sigma * params_.initial_tilt_sigma;
  Pw(2, 2) = yaw_sigma * yaw_sigma;
  P_.setZero();
  P_.topLeftCorner<3, 3>() = R.transpose() * Pw * R;
  P_.bottomRightCorner<3, 3>() = Eigen::Matrix3d::Identity() * bias_sigma * bias_sigma;
  status_.initialised = true;
  // The start window is the first rest block when it was still.
  previous_block_ = b;
  previous_still_ = still;
  block_ = Block();
  init_block_ = Block();
  init_mag_sum_.setZero();
  init_mag_count_ = 0;
}

void AttitudeFilter::propagate(const Eigen::Vector3d& gyro, double dt)
{
  const Eigen::Vector3d theta = (gyro - bias_) * dt;
  const Eigen::Quaterniond dq = expRotation(theta);
  q_ = (q_ * dq).normalized();
  // Error-state transition: dtheta' = Rd^T dtheta - dt * dbias.
  Matrix6d F = Matrix6d::Identity();
  F.topLeftCorner<3, 3>() = dq.toRotationMatrix().transpose();
  F.topRightCorner<3, 3>() = -Eigen::Matrix3d::Identity() * dt;
  P_ = F * P_ * F.transpose();
  P_.topLeftCorner<3, 3>().diagonal().array() += params_.gyro_noise_density * params_.gyro_noise_density * dt;
  P_.bottomRightCorner<3, 3>().diagonal().array() += params_.gyro_bias_random_walk * params_.gyro_bias_random_walk * dt;
}

void AttitudeFilter::updateRest(double t, const Eigen::Vector3d& gyro, const Eigen::Vector3d& accel)
{
  block_.add(t, gyro, accel);
  // At rest now: the last complete block was still and the samples of this one so far are too.
  const bool partial_ok =
      block_.n < 2 ? (gyro - bias_).norm() <= 3.0 * params_.rest_gyro_rate : blockStill(block_, true);
  status_.at_rest = previous_still_ && partial_ok;
  if (t - block_.t0 >= params_.rest_window)
  {
    const bool still = blockStill(block_, true);
    if (still && previous_still_)
    {
      // The previous block is bracketed by rest on both sides: its mean rate is the bias.
      zeroRateUpdate(previous_block_.gyroMean(), std::max(block_.t0 - previous_block_.t0, 1e-3));
    }
    previous_block_ = block_;
    previous_still_ = still;
    block_ = Block();
  }
}

template <int M>
void AttitudeFilter::correct(const Eigen::Matrix<double, M, 6>& H, const Eigen::Matrix<double, M, M>& R,
                             Eigen::Matrix<double, 6, M> K, const Eigen::Matrix<double, M, 1>& innovation)
{
  if (!status_.at_rest)
  {
    K.template bottomRows<3>().setZero();  // bias frozen while moving (Schmidt "consider" state)
  }
  const Vector6d dx = K * innovation;
  q_ = (q_ * expRotation(dx.head<3>())).normalized();
  bias_ += dx.tail<3>();
  // Joseph form: stays valid for the modified (sub-optimal) gain.
  const Matrix6d IKH = Matrix6d::Identity() - K * H;
  P_ = IKH * P_ * IKH.transpose() + K * R * K.transpose();
  P_ = 0.5 * (P_ + P_.transpose());
}

void AttitudeFilter::gravityUpdate(const Eigen::Vector3d& accel)
{
  const double norm = accel.norm();
  const double dev = std::abs(norm - params_.gravity);
  status_.accel_used = false;
  if (dev > params_.accel_reject_threshold || norm < 1e-6)
  {
    return;
  }
  const Eigen::Vector3d z = accel / norm;
  const Eigen::Matrix3d Rot = q_.toRotationMatrix();
  const Eigen::Vector3d h = Rot.row(2).transpose();  // world up in the body frame
  Eigen::Matrix<double, 3, 6> H = Eigen::Matrix<double, 3, 6>::Zero();
  H.leftCols<3>() = skew(h);
  const double sigma_a = params_.accel_noise_sigma;
  const double sigma = std::sqrt(sigma_a * sigma_a + std::pow(params_.accel_adaptive_gain * dev, 2)) / params_.gravity;
  const Eigen::Matrix3d R = Eigen::Matrix3d::Identity() * sigma * sigma;
  const Eigen::Matrix3d S = H * P_ * H.transpose() + R;
  const Eigen::Matrix<double, 6, 3> K = P_ * H.transpose() * S.inverse();
  correct<3>(H, R, K, z - h);
  status_.accel_used = true;
}

void AttitudeFilter::zeroRateUpdate(const Eigen::Vector3d& mean_gyro, double duration)
{
  Eigen::Matrix<double, 3, 6> H = Eigen::Matrix<double, 3, 6>::Zero();
  H.rightCols<3>().setIdentity();
  // Variance of a mean rate over `duration`; a floor keeps the gain sane for tiny blocks.
  const double var = params_.gyro_noise_density * params_.gyro_noise_density / duration + 1e-12;
  const Eigen::Matrix3d R = Eigen::Matrix3d::Identity() * var;
  const Eigen::Matrix3d S = H * P_ * H.transpose() + R;
  const Eigen::Matrix<double, 6, 3> K = P_ * H.transpose() * S.inverse();
  const bool at_rest = status_.at_rest;
  status_.at_rest = true;  // by construction this measurement is taken at rest
  correct<3>(H, R, K, mean_gyro - bias_);
  status_.at_rest = at_rest;
}

double AttitudeFilter::magYaw(const Eigen::Vector3d& mag) const
{
  // Level the field with the current roll/pitch: m_level = Rz(yaw)^T m_world.
  const Eigen::Quaterniond q_rp = quaternionFromRpy(rollFromQuaternion(q_), pitchFromQuaternion(q_), 0.0);
  const Eigen::Vector3d m = q_rp * mag;
  // Magnetic north points along world (sin D, cos D) in ENU.
  return wrapAngle(M_PI / 2.0 - params_.magnetic_declination - std::atan2(m.y(), m.x()));
}

void AttitudeFilter::setMagReference(const Eigen::Vector3d& mag)
{
  const Eigen::Vector3d mw = q_ * mag;
  mag_reference_norm_ = mag.norm();
  mag_reference_dip_ = std::atan2(-mw.z(), std::hypot(mw.x(), mw.y()));
  mag_reference_valid_ = mag_reference_norm_ > 0.0;
}

bool AttitudeFilter::updateMag(double t, const Eigen::Vector3d& mag)
{
  status_.mag_used = false;
  if (!params_.use_mag)
  {
    status_.mag_reject_reason = "magnetometer disabled (use_mag false)";
    return false;
  }
  if (!std::isfinite(t) || !finite(mag) || mag.norm() <= 0.0)
  {
    ++status_.mag_rejected;
    status_.mag_reject_reason = "non-finite or zero magnetometer sample";
    return false;
  }
  if (!status_.initialised)
  {
    init_mag_sum_ += mag;
    ++init_mag_count_;
    status_.mag_reject_reason = "collecting start window";
    return false;
  }
  if (!mag_reference_valid_)
  {
    setMagReference(mag);
    status_.mag_reject_reason = "reference field taken";
    return false;
  }
  // The reason is formatted only for a rejected sample (this runs at the magnetometer's rate).
  const auto reject = [this](const auto&... parts) {
    std::ostringstream reason;
    (reason << ... << parts);
    ++status_.mag_rejected;
    status_.mag_reject_reason = reason.str();
    return false;
  };
  const double norm = mag.norm();
  if (std::abs(norm - mag_reference_norm_) > params_.mag_norm_tolerance * mag_reference_norm_)
  {
    return reject("field norm ", norm * 1e6, " uT, expected ", mag_reference_norm_ * 1e6, " uT");
  }
  const Eigen::Matrix3d Rot = q_.toRotationMatrix();
  const Eigen::Vector3d mw = Rot * mag;
  const double dip = std::atan2(-mw.z(), std::hypot(mw.x(), mw.y()));
  if (std::abs(dip - mag_reference_dip_) > params_.mag_dip_tolerance)
  {
    return reject("dip ", dip, " rad, expected ", mag_reference_dip_, " rad");
  }
  const Eigen::Vector3d up_body = Rot.row(2).transpose();  // world z in the body frame
  Eigen::Matrix<double, 1, 6> H = Eigen::Matrix<double, 1, 6>::Zero();
  H.leftCols<3>() = up_body.transpose();  // yaw change = world-z component of the body-frame error
  Eigen::Matrix<double, 1, 1> R;
  R(0, 0) = params_.mag_yaw_sigma * params_.mag_yaw_sigma;
  Eigen::Matrix<double, 1, 1> nu;
  nu(0, 0) = wrapAngle(magYaw(mag) - yawFromQuaternion(q_));
  double S = (H * P_ * H.transpose())(0, 0) + R(0, 0);
  if (std::abs(nu(0, 0)) > params_.mag_innovation_gate * std::sqrt(S))
  {
    if (mag_reject_since_ < 0.0)
    {
      mag_reject_since_ = t;
    }
    if (t - mag_reject_since_ < params_.mag_reject_timeout)
    {
      return reject("yaw innovation ", nu(0, 0), " rad outside gate");
    }
    // Consistently different for long: the gyro yaw is what is wrong. Re-acquire.
    const double s2 = params_.mag_reacquire_yaw_sigma * params_.mag_reacquire_yaw_sigma;
    P_.topLeftCorner<3, 3>() += up_body * up_body.transpose() * s2;
    S = (H * P_ * H.transpose())(0, 0) + R(0, 0);
  }
  mag_reject_since_ = -1.0;
  Eigen::Matrix<double, 6, 1> K = P_ * H.transpose() / S;
  // Yaw only: keep the world-z part of the attitude correction so the field never tilts the estimate.
  K.head<3>() = up_body * (up_body.dot(K.head<3>()));
  correct<1>(H, R, K, nu);
  status_.mag_used = true;
  status_.mag_reject_reason.clear();
  return true;
}

}  // namespace quadruped_attitude
