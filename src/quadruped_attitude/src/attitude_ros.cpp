#include "quadruped_attitude/attitude_ros.h"

#include <quadruped_common/ros_params.h>
#include <quadruped_common/validate.h>

#include <cmath>
#include <stdexcept>
#include <string>

namespace quadruped_attitude
{
namespace
{
void param(const ros::NodeHandle& pnh, const std::string& name, double* v)
{
  quadruped_common::optional(pnh, name, *v);
}
}  // namespace

AttitudeFilterParams loadFilterParams(const ros::NodeHandle& pnh)
{
  AttitudeFilterParams p;  // the documented defaults (attitude_filter.h); attitude.yaml may override them
  param(pnh, "gravity", &p.gravity);
  param(pnh, "gyro_noise_density", &p.gyro_noise_density);
  param(pnh, "gyro_bias_random_walk", &p.gyro_bias_random_walk);
  param(pnh, "accel_noise_sigma", &p.accel_noise_sigma);
  param(pnh, "accel_adaptive_gain", &p.accel_adaptive_gain);
  param(pnh, "accel_reject_threshold", &p.accel_reject_threshold);
  param(pnh, "initial_tilt_sigma", &p.initial_tilt_sigma);
  param(pnh, "initial_yaw_sigma", &p.initial_yaw_sigma);
  param(pnh, "initial_yaw_sigma_mag", &p.initial_yaw_sigma_mag);
  param(pnh, "initial_bias_sigma", &p.initial_bias_sigma);
  param(pnh, "init_duration", &p.init_duration);
  param(pnh, "max_initial_bias", &p.max_initial_bias);
  param(pnh, "max_dt", &p.max_dt);
  param(pnh, "rest_window", &p.rest_window);
  param(pnh, "rest_gyro_variance", &p.rest_gyro_variance);
  param(pnh, "rest_accel_variance", &p.rest_accel_variance);
  param(pnh, "rest_gyro_rate", &p.rest_gyro_rate);
  param(pnh, "rest_accel_deviation", &p.rest_accel_deviation);
  quadruped_common::optional(pnh, "use_mag", p.use_mag);
  param(pnh, "mag_yaw_sigma", &p.mag_yaw_sigma);
  param(pnh, "magnetic_declination", &p.magnetic_declination);
  param(pnh, "mag_reference_norm", &p.mag_reference_norm);
  param(pnh, "mag_reference_dip", &p.mag_reference_dip);
  param(pnh, "mag_norm_tolerance", &p.mag_norm_tolerance);
  param(pnh, "mag_dip_tolerance", &p.mag_dip_tolerance);
  param(pnh, "mag_innovation_gate", &p.mag_innovation_gate);
  param(pnh, "mag_reject_timeout", &p.mag_reject_timeout);
  param(pnh, "mag_reacquire_yaw_sigma", &p.mag_reacquire_yaw_sigma);
  validate(p);
  return p;
}

AttitudeRos::AttitudeRos(ros::NodeHandle nh, ros::NodeHandle pnh) : nh_(nh), pnh_(pnh), updater_(nh, pnh)
{
  filter_ = std::make_unique<AttitudeFilter>(loadFilterParams(pnh_));
  double expected_rate = expected_rate_;
  quadruped_common::optional(pnh_, "expected_rate", expected_rate);
  quadruped_common::optional(pnh_, "stale_timeout", stale_timeout_);
  quadruped_common::optional(pnh_, "frame_id", frame_id_);
  quadruped_common::requirePositive(expected_rate, "attitude_node: parameter expected_rate [Hz]");
  quadruped_common::requirePositive(stale_timeout_, "attitude_node: parameter stale_timeout [s]");
  const std::vector<std::string> unknown = quadruped_common::warnUnknownParams(pnh_, {"gravity",
                                                                                      "gyro_noise_density",
                                                                                      "gyro_bias_random_walk",
                                                                                      "accel_noise_sigma",
                                                                                      "accel_adaptive_gain",
                                                                                      "accel_reject_threshold",
                                                                                      "initial_tilt_sigma",
                                                                                      "initial_yaw_sigma",
                                                                                      "initial_yaw_sigma_mag",
                                                                                      "initial_bias_sigma",
                                                                                      "init_duration",
                                                                                      "max_initial_bias",
                                                                                      "max_dt",
                                                                                      "rest_window",
                                                                                      "rest_gyro_variance",
                                                                                      "rest_accel_variance",
                                                                                      "rest_gyro_rate",
                                                                                      "rest_accel_deviation",
                                                                                      "use_mag",
                                                                                      "mag_yaw_sigma",
                                                                                      "magnetic_declination",
                                                                                      "mag_reference_norm",
                                                                                      "mag_reference_dip",
                                                                                      "mag_norm_tolerance",
                                                                                      "mag_dip_tolerance",
                                                                                      "mag_innovation_gate",
                                                                                      "mag_reject_timeout",
                                                                                      "mag_reacquire_yaw_sigma",
                                                                                      "expected_rate",
                                                                                      "stale_timeout",
                                                                                      "frame_id"});
  for (const std::string& u : unknown)
  {
    unknown_params_ += (unknown_params_.empty() ? "" : ", ") + u;
  }
  min_freq_ = 0.8 * expected_rate;
  max_freq_ = 1.2 * expected_rate;

  pub_ = nh_.advertise<sensor_msgs::Imu>("imu/data", quadruped_common::kStreamQueue);
  updater_.setHardwareID("attitude_filter");
  updater_.add("attitude", this, &AttitudeRos::diagnose);
  pub_diag_ = std::make_unique<diagnostic_updater::TopicDiagnostic>(
      "imu/data", updater_, diagnostic_updater::FrequencyStatusParam(&min_freq_, &max_freq_, 0.0, 10),
      diagnostic_updater::TimeStampStatusParam(-1.0, 0.5));
  // Deep queues: a dropped sample is rotation the filter never integrates (a heading step), so
  // rather queue a few seconds when the process is starved (e.g. the simulator running faster than
  // real time on a loaded machine).
  imu_sub_ = nh_.subscribe("imu/data_raw", 1000, &AttitudeRos::imuCallback, this, ros::TransportHints().tcpNoDelay());
  if (filter_->params().use_mag)
  {
    mag_sub_ = nh_.subscribe("imu/mag", 1000, &AttitudeRos::magCallback, this, ros::TransportHints().tcpNoDelay());
  }
  // Live tuning: seed the server with the loaded values, then listen.
  reconfigure_server_ = std::make_unique<dynamic_reconfigure::Server<AttitudeFilterConfig>>(reconfigure_mutex_, pnh_);
  {
    const AttitudeFilterParams& p = filter_->params();
    AttitudeFilterConfig c;
    c.gyro_noise_density = p.gyro_noise_density;
    c.gyro_bias_random_walk = p.gyro_bias_random_walk;
    c.accel_noise_sigma = p.accel_noise_sigma;
    c.accel_adaptive_gain = p.accel_adaptive_gain;
    c.accel_reject_threshold = p.accel_reject_threshold;
    c.rest_gyro_variance = p.rest_gyro_variance;
    c.rest_accel_variance = p.rest_accel_variance;
    c.rest_gyro_rate = p.rest_gyro_rate;
    c.rest_accel_deviation = p.rest_accel_deviation;
    c.mag_yaw_sigma = p.mag_yaw_sigma;
    c.magnetic_declination = p.magnetic_declination;
    c.mag_norm_tolerance = p.mag_norm_tolerance;
    c.mag_dip_tolerance = p.mag_dip_tolerance;
    c.mag_innovation_gate = p.mag_innovation_gate;
    c.mag_reject_timeout = p.mag_reject_timeout;
    reconfigure_server_->updateConfig(c);
    // The .cfg's defaults are placeholders (the bounds): the loaded values are the defaults too.
    reconfigure_server_->setConfigDefault(c);
  }
  reconfigure_server_->setCallback([this](AttitudeFilterConfig& c, uint32_t level) {
    reconfigure(c, level);
  });
  start_wall_ = ros::WallTime::now();
  timer_ = nh_.createTimer(ros::Duration(1.0), &AttitudeRos::timerCallback, this);
  ROS_INFO("attitude filter: use_mag %s, waiting for %s", filter_->params().use_mag ? "true" : "false",
           imu_sub_.getTopic().c_str());
}

void AttitudeRos::reconfigure(AttitudeFilterConfig& c, uint32_t)
{
  std::lock_guard<std::mutex> lock(mutex_);
  AttitudeFilterParams p = filter_->params();
  p.gyro_noise_density = c.gyro_noise_density;
  p.gyro_bias_random_walk = c.gyro_bias_random_walk;
  p.accel_noise_sigma = c.accel_noise_sigma;
  p.accel_adaptive_gain = c.accel_adaptive_gain;
  p.accel_reject_threshold = c.accel_reject_threshold;
  p.rest_gyro_variance = c.rest_gyro_variance;
  p.rest_accel_variance = c.rest_accel_variance;
  p.rest_gyro_rate = c.rest_gyro_rate;
  p.rest_accel_deviation = c.rest_accel_deviation;
  p.mag_yaw_sigma = c.mag_yaw_sigma;
  p.magnetic_declination = c.magnetic_declination;
  p.mag_norm_tolerance = c.mag_norm_tolerance;
  p.mag_dip_tolerance = c.mag_dip_tolerance;
  p.mag_innovation_gate = c.mag_innovation_gate;
  p.mag_reject_timeout = c.mag_reject_timeout;
  try
  {
    filter_->setParams(p);
  }
  catch (const std::invalid_argument& e)
  {
    ROS_ERROR("attitude filter: reconfigure rejected: %s", e.what());
  }
}

void AttitudeRos::imuCallback(const sensor_msgs::Imu::ConstPtr& msg)
{
  std::lock_guard<std::mutex> lock(mutex_);
  last_imu_wall_ = ros::WallTime::now();
  have_imu_ = true;
  if (msg->header.stamp.isZero())
  {
    ROS_WARN_THROTTLE(5.0, "attitude filter: %s sample with zero stamp ignored", imu_sub_.getTopic().c_str());
    return;
  }
  const double t = msg->header.stamp.toSec();
  const Eigen::Vector3d gyro(msg->angular_velocity.x, msg->angular_velocity.y, msg->angular_velocity.z);
  const Eigen::Vector3d accel(msg->linear_acceleration.x, msg->linear_acceleration.y, msg->linear_acceleration.z);
  const double last = filter_->lastTime();
  const UpdateResult r = filter_->update(t, gyro, accel);
  switch (r)
  {
    case UpdateResult::kRejected:
      ROS_WARN_THROTTLE(5.0, "attitude filter: sample rejected (NaN/inf or duplicate stamp); %lu so far",
                        filter_->status().rejected_samples);
      return;
    case UpdateResult::kReset:
      ROS_WARN("attitude filter: time jumped backwards by %.3f s: filter reset", last - t);
      publishWithoutOrientation(*msg);
      return;
    case UpdateResult::kInitialising:
      publishWithoutOrientation(*msg);
      return;
    case UpdateResult::kInitialised:
      ROS_INFO("attitude filter initialised: roll %.2f pitch %.2f yaw %.2f deg",
               rollFromQuaternion(filter_->orientation()) * 180.0 / M_PI,
               pitchFromQuaternion(filter_->orientation()) * 180.0 / M_PI,
               yawFromQuaternion(filter_->orientation()) * 180.0 / M_PI);
      break;
    case UpdateResult::kUpdated:
      break;
  }
  sensor_msgs::Imu out = *msg;
  if (!frame_id_.empty())
  {
    out.header.frame_id = frame_id_;
  }
  const Eigen::Quaterniond& q = filter_->orientation();
  out.orientation.w = q.w();
  out.orientation.x = q.x();
  out.orientation.y = q.y();
  out.orientation.z = q.z();
  const Eigen::Matrix3d C = filter_->orientationCovarianceWorld();
  for (int i = 0; i < 3; ++i)
  {
    for (int j = 0; j < 3; ++j)
    {
      out.orientation_covariance[3 * i + j] = C(i, j);
    }
  }
  const Eigen::Vector3d& w = filter_->angularVelocity();  // bias removed
  out.angular_velocity.x = w.x();
  out.angular_velocity.y = w.y();
  out.angular_velocity.z = w.z();
  pub_.publish(out);
  pub_diag_->tick(out.header.stamp);
  ++published_;
}

void AttitudeRos::publishWithoutOrientation(const sensor_msgs::Imu& in)
{
  sensor_msgs::Imu out = in;  // rate and acceleration as measured (no bias estimate yet)
  if (!frame_id_.empty())
  {
    out.header.frame_id = frame_id_;
  }
  out.orientation.w = 1.0;
  out.orientation.x = out.orientation.y = out.orientation.z = 0.0;
  out.orientation_covariance.fill(0.0);
  out.orientation_covariance[0] = -1.0;
  pub_.publish(out);
  pub_diag_->tick(out.header.stamp);
  ++published_without_orientation_;
}

void AttitudeRos::magCallback(const sensor_msgs::MagneticField::ConstPtr& msg)
{
  std::lock_guard<std::mutex> lock(mutex_);
  last_mag_wall_ = ros::WallTime::now();
  have_mag_ = true;
  const Eigen::Vector3d m(msg->magnetic_field.x, msg->magnetic_field.y, msg->magnetic_field.z);
  filter_->updateMag(msg->header.stamp.toSec(), m);
}

void AttitudeRos::timerCallback(const ros::TimerEvent&)
{
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const ros::WallTime now = ros::WallTime::now();
    if (!have_imu_ && (now - start_wall_).toSec() > stale_timeout_)
    {
      ROS_WARN_THROTTLE(10.0, "attitude filter: still waiting for data on %s", imu_sub_.getTopic().c_str());
    }
    else if (have_imu_ && (now - last_imu_wall_).toSec() > stale_timeout_)
    {
      ROS_WARN_THROTTLE(10.0, "attitude filter: no data on %s for %.1f s", imu_sub_.getTopic().c_str(),
                        (now - last_imu_wall_).toSec());
    }
    if (filter_->params().use_mag && !have_mag_ && (now - start_wall_).toSec() > stale_timeout_)
    {
      ROS_WARN_THROTTLE(10.0, "attitude filter: use_mag is true but still waiting for data on %s",
                        mag_sub_.getTopic().c_str());
    }
  }
  updater_.update();
}

void AttitudeRos::diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat)
{
  std::lock_guard<std::mutex> lock(mutex_);
  const ros::WallTime now = ros::WallTime::now();
  const FilterStatus& s = filter_->status();
  if (!have_imu_)
  {
    stat.summary(diagnostic_msgs::DiagnosticStatus::ERROR, "still waiting for data on " + imu_sub_.getTopic());
  }
  else if ((now - last_imu_wall_).toSec() > stale_timeout_)
  {
    stat.summary(diagnostic_msgs::DiagnosticStatus::ERROR, "IMU data stale");
  }
  else if (!s.initialised)
  {
    stat.summary(diagnostic_msgs::DiagnosticStatus::WARN, "initialising");
  }
  else if (filter_->params().use_mag && (!have_mag_ || (now - last_mag_wall_).toSec() > stale_timeout_))
  {
    stat.summary(diagnostic_msgs::DiagnosticStatus::WARN, "no magnetometer data: yaw from the gyro only");
  }
  else
  {
    stat.summary(diagnostic_msgs::DiagnosticStatus::OK, "ok");
  }
  const Eigen::Quaterniond& q = filter_->orientation();
  stat.add("initialised", s.initialised);
  stat.add("at rest (bias learning)", s.at_rest);
  stat.add("roll [rad]", rollFromQuaternion(q));
  stat.add("pitch [rad]", pitchFromQuaternion(q));
  stat.add("yaw [rad] (eq. 10)", yawFromQuaternion(q));
  stat.add("yaw sigma [rad]", std::sqrt(std::max(0.0, filter_->orientationCovarianceWorld()(2, 2))));
  stat.add("gyro bias x [rad/s]", filter_->gyroBias().x());
  stat.add("gyro bias y [rad/s]", filter_->gyroBias().y());
  stat.add("gyro bias z [rad/s]", filter_->gyroBias().z());
  stat.add("accelerometer update used", s.accel_used);
  stat.add("use_mag", filter_->params().use_mag);
  stat.add("magnetometer used", s.mag_used);
  stat.add("magnetometer reject reason", s.mag_reject_reason);
  stat.add("magnetometer samples rejected", s.mag_rejected);
  stat.add("samples rejected (NaN/inf/duplicate)", s.rejected_samples);
  stat.add("resets (time jumped backwards)", s.resets);
  stat.add("gaps", s.gaps);
  stat.add("published", published_);
  stat.add("published without orientation (starting)", published_without_orientation_);
  stat.add("unknown parameters (ignored)", unknown_params_);
}

}  // namespace quadruped_attitude
