// ROS-free MPU-9250 driver core: register access behind RegisterBus (Linux i2c-dev on the robot,
// SimulatedMpu9250 register map in tests), configuration, AK8963 magnetometer in bypass mode with
// its sensitivity adjustment (ASA), decoding to SI units, bounded retries and re-initialisation.
#pragma once

#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>

namespace quadruped_attitude
{
// A transfer on the bus failed (NACK, timeout, device gone).
class I2cError : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

// The device answered but is not what it should be (wrong WHO_AM_I, bad configuration).
class DeviceError : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

// Register-level access to 7-bit I2C devices. Implementations throw I2cError on failure.
class RegisterBus
{
public:
  virtual ~RegisterBus() = default;
  virtual void readRegisters(uint8_t device, uint8_t reg, uint8_t* data, std::size_t length) = 0;
  virtual void writeRegister(uint8_t device, uint8_t reg, uint8_t value) = 0;
};

namespace mpu9250_reg
{
constexpr uint8_t kAddress = 0x68;  // AD0 low
constexpr uint8_t kSmplrtDiv = 0x19;
constexpr uint8_t kConfig = 0x1A;
constexpr uint8_t kGyroConfig = 0x1B;
constexpr uint8_t kAccelConfig = 0x1C;
constexpr uint8_t kAccelConfig2 = 0x1D;
constexpr uint8_t kIntPinCfg = 0x37;
constexpr uint8_t kIntEnable = 0x38;
constexpr uint8_t kIntStatus = 0x3A;
constexpr uint8_t kAccelXoutH = 0x3B;  // 14 bytes: accel xyz, temperature, gyro xyz, big-endian
constexpr uint8_t kUserCtrl = 0x6A;
constexpr uint8_t kPwrMgmt1 = 0x6B;
constexpr uint8_t kPwrMgmt2 = 0x6C;
constexpr uint8_t kWhoAmI = 0x75;
constexpr uint8_t kWhoAmIValue = 0x71;
constexpr uint8_t kBypassEn = 0x02;    // INT_PIN_CFG
constexpr uint8_t kLatchIntEn = 0x20;  // INT_PIN_CFG
constexpr uint8_t kRawRdyEn = 0x01;    // INT_ENABLE / INT_STATUS
constexpr uint8_t kHReset = 0x80;      // PWR_MGMT_1
constexpr uint8_t kI2cMstEn = 0x20;    // USER_CTRL
}  // namespace mpu9250_reg

namespace ak8963_reg
{
constexpr uint8_t kAddress = 0x0C;
constexpr uint8_t kWia = 0x00;
constexpr uint8_t kWiaValue = 0x48;
constexpr uint8_t kSt1 = 0x02;  // 8 bytes ST1, HXL..HZH (little-endian), ST2
constexpr uint8_t kHxl = 0x03;
constexpr uint8_t kSt2 = 0x09;
constexpr uint8_t kCntl1 = 0x0A;
constexpr uint8_t kCntl2 = 0x0B;
constexpr uint8_t kAsax = 0x10;
constexpr uint8_t kDrdy = 0x01;   // ST1
constexpr uint8_t kHofl = 0x08;   // ST2 magnetic overflow
constexpr uint8_t kBit16 = 0x10;  // CNTL1 16-bit output
constexpr uint8_t kModePowerDown = 0x00;
constexpr uint8_t kModeCont8Hz = 0x02;
constexpr uint8_t kModeCont100Hz = 0x06;
constexpr uint8_t kModeFuseRom = 0x0F;
}  // namespace ak8963_reg

struct Mpu9250Config
{
  uint8_t address = mpu9250_reg::kAddress;
  int accel_range_g = 4;        // 2, 4, 8, 16 [g]
  int gyro_range_dps = 500;     // 250, 500, 1000, 2000 [deg/s]
  double sample_rate_hz = 200;  // 1000 / (1 + SMPLRT_DIV): 4 ... 1000 [Hz]
  int dlpf_hz = 92;             // gyro DLPF bandwidth: 184, 92, 41, 20, 10, 5 [Hz] (accel the nearest)
  bool use_mag = true;
  int mag_rate_hz = 100;  // AK8963 continuous mode: 8 or 100 [Hz]
  int max_retries = 3;    // attempts per transfer before the read counts as failed
};

// Throws DeviceError naming the bad field.
void validate(const Mpu9250Config& c);

// Register values a configuration gives (exposed for the tests).
struct Mpu9250Registers
{
  uint8_t smplrt_div, config, gyro_config, accel_config, accel_config2, cntl1;
  double accel_lsb_per_g, gyro_lsb_per_dps;
  double actual_rate_hz;
  double group_delay_s;  // DLPF delay of the gyro [s]
};
Mpu9250Registers registersFor(const Mpu9250Config& c);

// One decoded sample in the accelerometer/gyro chip frame (the AK8963 axes already aligned to it).
struct ImuSample
{
  Eigen::Vector3d accel = Eigen::Vector3d::Zero();  // [m/s^2]
  Eigen::Vector3d gyro = Eigen::Vector3d::Zero();   // [rad/s]
  double temperature = 0.0;                         // [deg C]
  bool mag_valid = false;                           // a new, non-overflowed magnetometer sample
  Eigen::Vector3d mag = Eigen::Vector3d::Zero();    // [T]
};

// Pure decoding (tested against hand-computed register contents).
// 14 bytes from ACCEL_XOUT_H (big-endian).
void decodeAccelGyro(const uint8_t* raw, const Mpu9250Registers& regs, ImuSample* out);
// 8 bytes from ST1: ST1, HXL, HXH, HYL, HYH, HZL, HZH, ST2 (little-endian); asa: ASAX..ASAZ.
// Returns false (mag untouched) if no new data or overflow. The AK8963 axes are x = chip y,
// y = chip x, z = -chip z of the accelerometer: the result is in the accelerometer frame.
bool decodeMag(const uint8_t* raw, const std::array<uint8_t, 3>& asa, bool bit16, Eigen::Vector3d* mag);

enum class PollResult
{
  kSample,  // *out holds a new sample
  kNoData,  // no new sample since the last one
  kFailed,  // the transfers failed after the retries; the device will be re-initialised next poll
};

struct DriverStats
{
  unsigned long samples = 0;
  unsigned long retries = 0;   // transfers that failed and were retried
  unsigned long failures = 0;  // polls that failed after all retries
  unsigned long reinitialisations = 0;
  unsigned long mag_overflows = 0;
  std::string last_error;
};

class Mpu9250
{
public:
  Mpu9250(RegisterBus& bus, const Mpu9250Config& config);

  // Reset and configure both chips. Throws DeviceError (wrong WHO_AM_I) or I2cError.
  void initialise();
  bool initialised() const
  {
    return initialised_;
  }
  // Poll data-ready and read a sample; never throws I2cError: retries, and re-initialises on the next
  // call after a failure. Throws DeviceError only if a re-initialisation finds a wrong device.
  PollResult poll(ImuSample* out);

  const Mpu9250Registers& registers() const
  {
    return regs_;
  }
  const std::array<uint8_t, 3>& asa() const
  {
    return asa_;
  }
  const DriverStats& stats() const
  {
    return stats_;
  }

  // Waits the chip needs after a reset, in seconds; empty (no wait) against the simulated map.
  std::function<void(double)> sleep;

private:
  template <typename F>
  void withRetry(F f);
  void read(uint8_t dev, uint8_t reg, uint8_t* data, std::size_t n);
  void write(uint8_t dev, uint8_t reg, uint8_t v);

  RegisterBus& bus_;
  Mpu9250Config config_;
  Mpu9250Registers regs_;
  std::array<uint8_t, 3> asa_{{128, 128, 128}};
  bool initialised_ = false;
  bool ever_initialised_ = false;
  DriverStats stats_;
};

}  // namespace quadruped_attitude
