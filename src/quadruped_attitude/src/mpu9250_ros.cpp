#include "quadruped_attitude/mpu9250_ros.h"

#include <sensor_msgs/Imu.h>
#include <sensor_msgs/MagneticField.h>

#include <Eigen/Geometry>

#include <chrono>
#include <stdexcept>
#include <vector>

#include "quadruped_attitude/linux_i2c.h"

#include <quadruped_common/ros_params.h>

namespace quadruped_attitude
{
namespace
{
Eigen::Vector3d vectorParam(const ros::NodeHandle& pnh, const std::string& name, const Eigen::Vector3d& def)
{
  std::vector<double> v(def.data(), def.data() + 3);
  try
  {
    quadruped_common::optionalVector(pnh, name, 3, v);
  }
  catch (const std::runtime_error& e)
  {
    throw std::invalid_argument(std::string("mpu9250_node: ") + e.what());
  }
  return Eigen::Vector3d(v[0], v[1], v[2]);
}

ImuCalibration loadCalibration(const ros::NodeHandle& pnh)
{
  ImuCalibration c;
  const ros::NodeHandle n(pnh, "calibration");
  c.gyro_bias = vectorParam(n, "gyro_bias", c.gyro_bias);
  c.accel_bias = vectorParam(n, "accel_bias", c.accel_bias);
  c.accel_scale = vectorParam(n, "accel_scale", c.accel_scale);
  c.mag_hard_iron = vectorParam(n, "mag_hard_iron", c.mag_hard_iron);
  std::vector<double> s;
  if (n.getParam("mag_soft_iron", s))
  {
    if (s.size() != 9)
    {
      throw std::invalid_argument("mpu9250_node: calibration/mag_soft_iron must be 9 numbers (row-major 3x3)");
    }
    c.mag_soft_iron = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(s.data());
  }
  validate(c);
  return c;
}
}  // namespace

Mpu9250Ros::Mpu9250Ros(ros::NodeHandle nh, ros::NodeHandle pnh) : nh_(nh), pnh_(pnh), updater_(nh, pnh)
{
  // Defaults: the members (mpu9250_ros.h) and Mpu9250Config; config/mpu9250.yaml documents every key.
  pnh_.param("i2c_device", device_, device_);
  int address = config_.address;
  pnh_.param("address", address, address);
  if (address < 0x08 || address > 0x77)
  {
    throw std::invalid_argument("mpu9250_node: address must be a 7-bit I2C address");
  }
  config_.address = static_cast<uint8_t>(address);
  pnh_.param("accel_range", config_.accel_range_g, config_.accel_range_g);
  pnh_.param("gyro_range", config_.gyro_range_dps, config_.gyro_range_dps);
  pnh_.param("sample_rate", config_.sample_rate_hz, config_.sample_rate_hz);
  pnh_.param("dlpf_hz", config_.dlpf_hz, config_.dlpf_hz);
  pnh_.param("use_mag", config_.use_mag, config_.use_mag);
  pnh_.param("mag_rate", config_.mag_rate_hz, config_.mag_rate_hz);
  pnh_.param("max_retries", config_.max_retries, config_.max_retries);
  validate(config_);  // DeviceError naming the field
  const Mpu9250Registers regs = registersFor(config_);
  pnh_.param("frame_id", frame_id_, frame_id_);
  pnh_.param("reconnect_period", reconnect_period_, reconnect_period_);
  const Eigen::Vector3d rpy = vectorParam(pnh_, "mounting_rpy", Eigen::Vector3d::Zero());
  // REP-103 fixed-axis roll, pitch, yaw of the chip in imu_link: R = Rz(yaw) Ry(pitch) Rx(roll).
  mounting_ =
      (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
       Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
          .toRotationMatrix();
  pnh_.param("apply_calibration", apply_calibration_, apply_calibration_);
  calibration_ = loadCalibration(pnh_);
  pnh_.param("gyro_noise_density", gyro_noise_density_, gyro_noise_density_);
  pnh_.param("accel_noise_density", accel_noise_density_, accel_noise_density_);
  pnh_.param("mag_noise", mag_noise_, mag_noise_);
  pnh_.param("stamp_subtract_filter_delay", subtract_filter_delay_, subtract_filter_delay_);
  const double gyro_density = gyro_noise_density_, accel_density = accel_noise_density_, mag_noise = mag_noise_;
  if (!(reconnect_period_ > 0.0) || !(gyro_density > 0.0) || !(accel_density > 0.0) || !(mag_noise > 0.0) ||
      !mounting_.allFinite())
  {
    throw std::invalid_argument("mpu9250_node: reconnect_period, noise parameters must be > 0, mounting_rpy finite");
  }
  // White noise of density n seen through the DLPF: variance ~ n^2 * (pi/2) * bandwidth.
  const double bw = config_.dlpf_hz * M_PI / 2.0;
  gyro_variance_ = gyro_density * gyro_density * bw;
  accel_variance_ = accel_density * accel_density * bw;
  mag_variance_ = mag_noise * mag_noise;
  group_delay_ = subtract_filter_delay_ ? regs.group_delay_s : 0.0;

  quadruped_common::warnUnknownParams(pnh_, {"i2c_device",
                                             "address",
                                             "accel_range",
                                             "gyro_range",
                                             "sample_rate",
                                             "dlpf_hz",
                                             "use_mag",
                                             "mag_rate",
                                             "max_retries",
                                             "frame_id",
                                             "reconnect_period",
                                             "mounting_rpy",
                                             "apply_calibration",
                                             "calibration/",
                                             "gyro_noise_density",
                                             "accel_noise_density",
                                             "mag_noise",
                                             "stamp_subtract_filter_delay",
                                             "sim_accel",
                                             "sim_gyro",
                                             "sim_mag"});
  imu_pub_ = nh_.advertise<sensor_msgs::Imu>("imu/data_raw", 50);
  if (config_.use_mag)
  {
    mag_pub_ = nh_.advertise<sensor_msgs::MagneticField>("imu/mag", 50);
  }
  updater_.setHardwareID("mpu9250 " + device_ + " address " + std::to_string(address));
  updater_.add("mpu9250", this, &Mpu9250Ros::diagnose);
  min_freq_ = 0.9 * regs.actual_rate_hz;
  max_freq_ = 1.1 * regs.actual_rate_hz;
  imu_freq_ = std::make_unique<diagnostic_updater::HeaderlessTopicDiagnostic>(
      "imu/data_raw", updater_, diagnostic_updater::FrequencyStatusParam(&min_freq_, &max_freq_, 0.0, 10));
  diag_timer_ = nh_.createTimer(ros::Duration(1.0), [this](const ros::TimerEvent&) {
    updater_.update();
  });
  ROS_INFO("mpu9250_node: %s, %.1f Hz, +-%d g, +-%d deg/s, DLPF %d Hz, magnetometer %s", device_.c_str(),
           regs.actual_rate_hz, config_.accel_range_g, config_.gyro_range_dps, config_.dlpf_hz,
           config_.use_mag ? "on" : "off");
  thread_ = std::thread(&Mpu9250Ros::run, this);
}

Mpu9250Ros::~Mpu9250Ros()
{
  running_ = false;
  if (thread_.joinable())
  {
    thread_.join();
  }
}

bool Mpu9250Ros::connect()
{
  std::string error;
  try
  {
    std::unique_ptr<RegisterBus> bus;
    SimulatedMpu9250* sim = nullptr;
    if (device_ == "sim")
    {
      auto s = std::make_unique<SimulatedMpu9250>();
      // Physical state of the simulated chip (chip frame): level, at rest, a mid-latitude field.
      s->setState(vectorParam(pnh_, "sim_accel", Eigen::Vector3d(0.0, 0.0, 9.80665)),
                  vectorParam(pnh_, "sim_gyro", Eigen::Vector3d::Zero()),
                  vectorParam(pnh_, "sim_mag", Eigen::Vector3d(0.0, 30e-6, -36e-6)), 25.0);
      int who_am_i = mpu9250_reg::kWhoAmIValue;  // another value tests the wrong-device path
      pnh_.param("sim_who_am_i", who_am_i, who_am_i);
      s->setWhoAmI(static_cast<uint8_t>(who_am_i));
      sim = s.get();
      bus = std::move(s);
    }
    else
    {
      bus = std::make_unique<LinuxI2cBus>(device_);
    }
    auto driver = std::make_unique<Mpu9250>(*bus, config_);
    if (!sim)
    {
      driver->sleep = [](double s) {
        std::this_thread::sleep_for(std::chrono::duration<double>(s));
      };
    }
    driver->initialise();
    std::lock_guard<std::mutex> lock(mutex_);
    bus_ = std::move(bus);
    sim_ = sim;
    driver_ = std::move(driver);
    error_.clear();
    ROS_INFO("mpu9250_node: %s initialised (AK8963 ASA %d %d %d)", device_.c_str(), driver_->asa()[0],
             driver_->asa()[1], driver_->asa()[2]);
    return true;
  }
  catch (const std::exception& e)  // I2cError, DeviceError: report and retry later
  {
    error = e.what();
  }
  std::lock_guard<std::mutex> lock(mutex_);
  if (error != error_)
  {
    ROS_ERROR("mpu9250_node: %s (retrying every %.1f s)", error.c_str(), reconnect_period_);
  }
  error_ = error;
  return false;
}

void Mpu9250Ros::run()
{
  const double period = 1.0 / registersFor(config_).actual_rate_hz;
  ros::WallTime next_sim_sample = ros::WallTime::now();
  while (running_ && ros::ok())
  {
    if (!driver_ && !connect())
    {
      const ros::WallTime until = ros::WallTime::now() + ros::WallDuration(reconnect_period_);
      while (running_ && ros::ok() && ros::WallTime::now() < until)
      {
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      }
      continue;
    }
    if (sim_ && ros::WallTime::now() >= next_sim_sample)
    {
      sim_->sample();  // the simulated chip converts at its configured rate
      next_sim_sample += ros::WallDuration(1.0 / sim_->sampleRate());
    }
    ImuSample s;
    PollResult r;
    try
    {
      r = driver_->poll(&s);
    }
    catch (const DeviceError& e)  // a re-initialisation found a different device
    {
      std::lock_guard<std::mutex> lock(mutex_);
      error_ = e.what();
      ROS_ERROR("mpu9250_node: %s", e.what());
      driver_.reset();
      bus_.reset();
      sim_ = nullptr;
      continue;
    }
    const ros::Time now = ros::Time::now();
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stats_ = driver_->stats();
      if (r == PollResult::kFailed)
      {
        error_ = stats_.last_error;
        ROS_WARN_THROTTLE(1.0, "mpu9250_node: %s (re-initialising)", error_.c_str());
      }
      else if (r == PollResult::kSample)
      {
        error_.clear();
        temperature_ = s.temperature;
      }
    }
    if (r == PollResult::kSample)
    {
      // The sample was converted about one DLPF group delay before data-ready was seen.
      publish(s, now - ros::Duration(group_delay_));
    }
    else
    {
      // Poll at about 5x the sample rate: a stamp error of at most period/5.
      std::this_thread::sleep_for(std::chrono::duration<double>(r == PollResult::kFailed ? 0.01 : period / 5.0));
    }
  }
}

void Mpu9250Ros::publish(const ImuSample& s, const ros::Time& stamp)
{
  Eigen::Vector3d gyro = mounting_ * s.gyro;
  Eigen::Vector3d accel = mounting_ * s.accel;
  Eigen::Vector3d mag = mounting_ * s.mag;
  if (apply_calibration_)
  {
    calibration_.apply(&gyro, &accel, &mag);
  }
  sensor_msgs::Imu imu;
  imu.header.stamp = stamp;
  imu.header.frame_id = frame_id_;
  imu.orientation_covariance[0] = -1.0;  // REP-145: no orientation in data_raw
  imu.angular_velocity.x = gyro.x();
  imu.angular_velocity.y = gyro.y();
  imu.angular_velocity.z = gyro.z();
  imu.linear_acceleration.x = accel.x();
  imu.linear_acceleration.y = accel.y();
  imu.linear_acceleration.z = accel.z();
  for (int i = 0; i < 3; ++i)
  {
    imu.angular_velocity_covariance[4 * i] = gyro_variance_;
    imu.linear_acceleration_covariance[4 * i] = accel_variance_;
  }
  imu_pub_.publish(imu);
  imu_freq_->tick();
  if (config_.use_mag && s.mag_valid)
  {
    sensor_msgs::MagneticField m;
    m.header = imu.header;
    m.magnetic_field.x = mag.x();
    m.magnetic_field.y = mag.y();
    m.magnetic_field.z = mag.z();
    for (int i = 0; i < 3; ++i)
    {
      m.magnetic_field_covariance[4 * i] = mag_variance_;
    }
    mag_pub_.publish(m);
    std::lock_guard<std::mutex> lock(mutex_);
    ++mag_published_;
  }
}

void Mpu9250Ros::diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat)
{
  std::lock_guard<std::mutex> lock(mutex_);
  if (!driver_)
  {
    stat.summary(diagnostic_msgs::DiagnosticStatus::ERROR, error_.empty() ? "not connected" : error_);
  }
  else if (!error_.empty())
  {
    stat.summary(diagnostic_msgs::DiagnosticStatus::ERROR, error_);
  }
  else
  {
    stat.summary(diagnostic_msgs::DiagnosticStatus::OK, "ok");
  }
  stat.add("device", device_);
  stat.add("samples", stats_.samples);
  stat.add("retries", stats_.retries);
  stat.add("failures", stats_.failures);
  stat.add("re-initialisations", stats_.reinitialisations);
  stat.add("magnetometer overflows", stats_.mag_overflows);
  stat.add("magnetometer samples published", mag_published_);
  stat.add("temperature [deg C]", temperature_);
  stat.add("calibration applied", apply_calibration_);
}

}  // namespace quadruped_attitude
