#include "quadruped_attitude/mpu9250.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace quadruped_attitude
{
namespace
{
constexpr double kStandardGravity = 9.80665;  // [m/s^2] the chip's "g"
constexpr double kTempSensitivity = 333.87;   // [LSB/deg C] datasheet, room-temperature offset 0
constexpr double kTempOffset = 21.0;          // [deg C]
constexpr double kMag16BitTesla = 0.15e-6;    // [T/LSB] AK8963 16-bit output
constexpr double kMag14BitTesla = 0.6e-6;     // [T/LSB] AK8963 14-bit output

// DLPF_CFG 1..6: gyro bandwidth [Hz], gyro delay [s]; the accelerometer gets the same index
// (A_DLPF_CFG 1..6: 218, 99, 45, 21, 10, 5 Hz).
struct Dlpf
{
  int hz;
  uint8_t cfg;
  double delay;
};
constexpr Dlpf kDlpf[] = {{184, 1, 2.9e-3}, {92, 2, 3.9e-3},   {41, 3, 5.9e-3},
                          {20, 4, 9.9e-3},  {10, 5, 17.85e-3}, {5, 6, 33.48e-3}};

std::string hex(unsigned v)
{
  char b[8];
  std::snprintf(b, sizeof(b), "0x%02X", v & 0xFFu);
  return b;
}

int16_t be16(const uint8_t* p)
{
  return static_cast<int16_t>(static_cast<uint16_t>(p[0]) << 8 | p[1]);
}

int16_t le16(const uint8_t* p)
{
  return static_cast<int16_t>(static_cast<uint16_t>(p[1]) << 8 | p[0]);
}

double asaFactor(uint8_t asa)
{
  // AK8963 datasheet 8.3.11: Hadj = H * ((ASA - 128) * 0.5 / 128 + 1).
  return (static_cast<double>(asa) - 128.0) * 0.5 / 128.0 + 1.0;
}

int16_t saturate16(double v)
{
  return static_cast<int16_t>(std::max(-32768.0, std::min(32767.0, std::round(v))));
}

void putBe16(uint8_t* p, int16_t v)
{
  p[0] = static_cast<uint8_t>(static_cast<uint16_t>(v) >> 8);
  p[1] = static_cast<uint8_t>(static_cast<uint16_t>(v) & 0xFF);
}

void putLe16(uint8_t* p, int16_t v)
{
  p[0] = static_cast<uint8_t>(static_cast<uint16_t>(v) & 0xFF);
  p[1] = static_cast<uint8_t>(static_cast<uint16_t>(v) >> 8);
}

double accelLsbPerG(uint8_t accel_config)
{
  return 16384.0 / static_cast<double>(1 << ((accel_config >> 3) & 3));
}

double gyroLsbPerDps(uint8_t gyro_config)
{
  static const double lsb[] = {131.0, 65.5, 32.8, 16.4};
  return lsb[(gyro_config >> 3) & 3];
}
}  // namespace

void validate(const Mpu9250Config& c)
{
  (void)registersFor(c);
  if (c.max_retries < 1 || c.max_retries > 100)
  {
    throw DeviceError("mpu9250: max_retries must be 1..100, got " + std::to_string(c.max_retries));
  }
}

Mpu9250Registers registersFor(const Mpu9250Config& c)
{
  Mpu9250Registers r{};
  switch (c.accel_range_g)
  {
    case 2:
      r.accel_config = 0 << 3;
      break;
    case 4:
      r.accel_config = 1 << 3;
      break;
    case 8:
      r.accel_config = 2 << 3;
      break;
    case 16:
      r.accel_config = 3 << 3;
      break;
    default:
      throw DeviceError("mpu9250: accel_range must be 2, 4, 8 or 16 g, got " + std::to_string(c.accel_range_g));
  }
  switch (c.gyro_range_dps)
  {
    case 250:
      r.gyro_config = 0 << 3;
      break;
    case 500:
      r.gyro_config = 1 << 3;
      break;
    case 1000:
      r.gyro_config = 2 << 3;
      break;
    case 2000:
      r.gyro_config = 3 << 3;
      break;
    default:
      throw DeviceError("mpu9250: gyro_range must be 250, 500, 1000 or 2000 deg/s, got " +
                        std::to_string(c.gyro_range_dps));
  }
  r.accel_lsb_per_g = accelLsbPerG(r.accel_config);
  r.gyro_lsb_per_dps = gyroLsbPerDps(r.gyro_config);
  const Dlpf* dlpf = nullptr;
  for (const Dlpf& d : kDlpf)
  {
    if (d.hz == c.dlpf_hz)
    {
      dlpf = &d;
    }
  }
  if (!dlpf)
  {
    throw DeviceError("mpu9250: dlpf_hz must be 184, 92, 41, 20, 10 or 5, got " + std::to_string(c.dlpf_hz));
  }
  r.config = dlpf->cfg;
  r.accel_config2 = dlpf->cfg;  // ACCEL_FCHOICE_B = 0: DLPF on
  r.group_delay_s = dlpf->delay;
  if (!(c.sample_rate_hz >= 1000.0 / 256.0 && c.sample_rate_hz <= 1000.0))
  {
    throw DeviceError("mpu9250: sample_rate must be 3.9..1000 Hz (1 kHz / (1 + divider)), got " +
                      std::to_string(c.sample_rate_hz));
  }
  const long div = std::lround(1000.0 / c.sample_rate_hz) - 1;
  r.smplrt_div = static_cast<uint8_t>(std::max(0L, std::min(255L, div)));
  r.actual_rate_hz = 1000.0 / (1.0 + r.smplrt_div);
  if (c.use_mag && c.mag_rate_hz != 8 && c.mag_rate_hz != 100)
  {
    throw DeviceError("mpu9250: mag_rate must be 8 or 100 Hz, got " + std::to_string(c.mag_rate_hz));
  }
  r.cntl1 = ak8963_reg::kBit16 | (c.mag_rate_hz == 8 ? ak8963_reg::kModeCont8Hz : ak8963_reg::kModeCont100Hz);
  return r;
}

void decodeAccelGyro(const uint8_t* raw, const Mpu9250Registers& regs, ImuSample* out)
{
  for (int i = 0; i < 3; ++i)
  {
    out->accel[i] = be16(raw + 2 * i) / regs.accel_lsb_per_g * kStandardGravity;
    out->gyro[i] = be16(raw + 8 + 2 * i) / regs.gyro_lsb_per_dps * M_PI / 180.0;
  }
  out->temperature = be16(raw + 6) / kTempSensitivity + kTempOffset;
}

bool decodeMag(const uint8_t* raw, const std::array<uint8_t, 3>& asa, bool bit16, Eigen::Vector3d* mag)
{
  if (!(raw[0] & ak8963_reg::kDrdy) || (raw[7] & ak8963_reg::kHofl))
  {
    return false;
  }
  const double lsb = bit16 ? kMag16BitTesla : kMag14BitTesla;
  Eigen::Vector3d m_ak;
  for (int i = 0; i < 3; ++i)
  {
    m_ak[i] = le16(raw + 1 + 2 * i) * asaFactor(asa[i]) * lsb;
  }
  // AK8963 axes in the accelerometer frame: x_acc = y_ak, y_acc = x_ak, z_acc = -z_ak.
  *mag = Eigen::Vector3d(m_ak.y(), m_ak.x(), -m_ak.z());
  return true;
}

Mpu9250::Mpu9250(RegisterBus& bus, const Mpu9250Config& config)
  : bus_(bus), config_(config), regs_(registersFor(config))
{
  validate(config_);
}

template <typename F>
void Mpu9250::withRetry(F f)
{
  for (int attempt = 1;; ++attempt)
  {
    try
    {
      f();
      return;
    }
    catch (const I2cError& e)
    {
      if (attempt >= config_.max_retries)
      {
        throw;
      }
      ++stats_.retries;
    }
  }
}

void Mpu9250::read(uint8_t dev, uint8_t reg, uint8_t* data, std::size_t n)
{
  withRetry([&] {
    bus_.readRegisters(dev, reg, data, n);
  });
}

void Mpu9250::write(uint8_t dev, uint8_t reg, uint8_t v)
{
  withRetry([&] {
    bus_.writeRegister(dev, reg, v);
  });
}

void Mpu9250::initialise()
{
  namespace r = mpu9250_reg;
  namespace a = ak8963_reg;
  initialised_ = false;
  uint8_t who = 0;
  read(config_.address, r::kWhoAmI, &who, 1);
  if (who != r::kWhoAmIValue)
  {
    throw DeviceError("MPU-9250 WHO_AM_I at address " + hex(config_.address) + " is " + hex(who) + ", expected " +
                      hex(r::kWhoAmIValue) + " (0x70: MPU-6500 without magnetometer, 0x73: MPU-9255)");
  }
  write(config_.address, r::kPwrMgmt1, r::kHReset);
  if (sleep)
  {
    sleep(0.1);  // datasheet: registers reset within 100 ms
  }
  write(config_.address, r::kPwrMgmt1, 0x01);  // wake, PLL clock
  write(config_.address, r::kPwrMgmt2, 0x00);  // all axes on
  write(config_.address, r::kConfig, regs_.config);
  write(config_.address, r::kSmplrtDiv, regs_.smplrt_div);
  write(config_.address, r::kGyroConfig, regs_.gyro_config);
  write(config_.address, r::kAccelConfig, regs_.accel_config);
  write(config_.address, r::kAccelConfig2, regs_.accel_config2);
  write(config_.address, r::kUserCtrl, 0x00);  // internal I2C master off: bypass needs it
  write(config_.address, r::kIntPinCfg, r::kBypassEn | r::kLatchIntEn);
  write(config_.address, r::kIntEnable, r::kRawRdyEn);
  // Read back: a bus that acknowledges but does not store is a broken device.
  uint8_t check[5] = {};
  read(config_.address, r::kSmplrtDiv, check, 5);
  if (check[0] != regs_.smplrt_div || check[1] != regs_.config || check[2] != regs_.gyro_config ||
      check[3] != regs_.accel_config || check[4] != regs_.accel_config2)
  {
    throw DeviceError("MPU-9250 configuration read back differs from what was written");
  }
  if (config_.use_mag)
  {
    uint8_t wia = 0;
    read(a::kAddress, a::kWia, &wia, 1);
    if (wia != a::kWiaValue)
    {
      throw DeviceError("AK8963 WIA is " + hex(wia) + ", expected " + hex(a::kWiaValue) +
                        " (bypass mode not enabled, or not an MPU-9250)");
    }
    write(a::kAddress, a::kCntl2, 0x01);  // soft reset
    if (sleep)
    {
      sleep(0.01);
    }
    write(a::kAddress, a::kCntl1, a::kModePowerDown);
    write(a::kAddress, a::kCntl1, a::kModeFuseRom);
    if (sleep)
    {
      sleep(0.01);
    }
    read(a::kAddress, a::kAsax, asa_.data(), 3);
    write(a::kAddress, a::kCntl1, a::kModePowerDown);  // mode changes go through power-down
    if (sleep)
    {
      sleep(0.01);
    }
    write(a::kAddress, a::kCntl1, regs_.cntl1);
  }
  initialised_ = true;
  ever_initialised_ = true;
}

PollResult Mpu9250::poll(ImuSample* out)
{
  if (!initialised_)
  {
    try
    {
      const bool again = ever_initialised_;
      initialise();
      if (again)
      {
        ++stats_.reinitialisations;
      }
    }
    catch (const I2cError& e)
    {
      ++stats_.failures;
      stats_.last_error = std::string("initialisation: ") + e.what();
      return PollResult::kFailed;
    }
  }
  try
  {
    uint8_t status = 0;
    read(config_.address, mpu9250_reg::kIntStatus, &status, 1);  // clears the latched flag
    if (!(status & mpu9250_reg::kRawRdyEn))
    {
      return PollResult::kNoData;
    }
    uint8_t raw[14];
    read(config_.address, mpu9250_reg::kAccelXoutH, raw, sizeof(raw));
    decodeAccelGyro(raw, regs_, out);
    out->mag_valid = false;
    if (config_.use_mag)
    {
      uint8_t m[8];
      read(ak8963_reg::kAddress, ak8963_reg::kSt1, m, sizeof(m));  // ending at ST2 releases the data
      if ((m[0] & ak8963_reg::kDrdy) && (m[7] & ak8963_reg::kHofl))
      {
        ++stats_.mag_overflows;
      }
      out->mag_valid = decodeMag(m, asa_, (m[7] & ak8963_reg::kBit16) != 0, &out->mag);
    }
    ++stats_.samples;
    return PollResult::kSample;
  }
  catch (const I2cError& e)
  {
    ++stats_.failures;
    stats_.last_error = e.what();
    initialised_ = false;  // the chip may have reset (brown-out): configure it again
    return PollResult::kFailed;
  }
}

// ---------------------------------------------------------------------------------------------
// Simulated register map

SimulatedMpu9250::SimulatedMpu9250()
{
  powerOnReset();
  ak_.fill(0);
}

void SimulatedMpu9250::powerOnReset()
{
  const uint8_t who = mpu_[mpu9250_reg::kWhoAmI] ? mpu_[mpu9250_reg::kWhoAmI] : mpu9250_reg::kWhoAmIValue;
  mpu_.fill(0);
  mpu_[mpu9250_reg::kWhoAmI] = who;
  mpu_[mpu9250_reg::kPwrMgmt1] = 0x40;  // SLEEP after reset
}

void SimulatedMpu9250::checkFault()
{
  ++transfers_;
  if (fail_next_ > 0)
  {
    --fail_next_;
    throw I2cError("simulated I2C transfer failure (NACK)");
  }
}

void SimulatedMpu9250::readRegisters(uint8_t device, uint8_t reg, uint8_t* data, std::size_t length)
{
  checkFault();
  if (device == mpu9250_reg::kAddress)
  {
    if (reg + length > mpu_.size())
    {
      throw I2cError("simulated MPU-9250: read beyond register 0x7F");
    }
    for (std::size_t i = 0; i < length; ++i)
    {
      data[i] = mpu_[reg + i];
    }
    if (reg <= mpu9250_reg::kIntStatus && reg + length > mpu9250_reg::kIntStatus)
    {
      mpu_[mpu9250_reg::kIntStatus] = 0;  // latched interrupt cleared by reading INT_STATUS
    }
    return;
  }
  if (device == ak8963_reg::kAddress && (mpu_[mpu9250_reg::kIntPinCfg] & mpu9250_reg::kBypassEn) &&
      !(mpu_[mpu9250_reg::kUserCtrl] & mpu9250_reg::kI2cMstEn))
  {
    if (reg + length > ak_.size())
    {
      throw I2cError("simulated AK8963: read beyond register 0x1F");
    }
    for (std::size_t i = 0; i < length; ++i)
    {
      const uint8_t r = static_cast<uint8_t>(reg + i);
      if (r == ak8963_reg::kWia)
      {
        data[i] = ak_wia_;
      }
      else if (r >= ak8963_reg::kAsax && r < ak8963_reg::kAsax + 3)
      {
        data[i] = (ak_[ak8963_reg::kCntl1] & 0x0F) == ak8963_reg::kModeFuseRom ? asa_[r - ak8963_reg::kAsax] : 0;
      }
      else
      {
        data[i] = ak_[r];
      }
      if (r == ak8963_reg::kSt2)
      {
        ak_[ak8963_reg::kSt1] &= static_cast<uint8_t>(~ak8963_reg::kDrdy);  // ST2 read ends the data read
      }
    }
    return;
  }
  throw I2cError("simulated bus: no ACK from address " + hex(device));
}

void SimulatedMpu9250::writeRegister(uint8_t device, uint8_t reg, uint8_t value)
{
  checkFault();
  if (device == mpu9250_reg::kAddress)
  {
    if (reg >= mpu_.size() || reg == mpu9250_reg::kWhoAmI)
    {
      throw I2cError("simulated MPU-9250: write to invalid register " + hex(reg));
    }
    if (reg == mpu9250_reg::kPwrMgmt1 && (value & mpu9250_reg::kHReset))
    {
      powerOnReset();
      ++resets_;
      return;
    }
    mpu_[reg] = value;
    return;
  }
  if (device == ak8963_reg::kAddress && (mpu_[mpu9250_reg::kIntPinCfg] & mpu9250_reg::kBypassEn))
  {
    if (reg == ak8963_reg::kCntl2 && (value & 1))
    {
      ak_.fill(0);
      return;
    }
    if (reg == ak8963_reg::kCntl1 || reg == ak8963_reg::kCntl2)
    {
      ak_[reg] = value;
      return;
    }
    throw I2cError("simulated AK8963: write to read-only register " + hex(reg));
  }
  throw I2cError("simulated bus: no ACK from address " + hex(device));
}

void SimulatedMpu9250::setState(const Eigen::Vector3d& accel, const Eigen::Vector3d& gyro,
                                const Eigen::Vector3d& mag_field, double temperature)
{
  accel_ = accel;
  gyro_ = gyro;
  mag_ = mag_field;
  temperature_ = temperature;
}

double SimulatedMpu9250::sampleRate() const
{
  const uint8_t cfg = mpu_[mpu9250_reg::kConfig] & 7;
  return (cfg >= 1 && cfg <= 6) ? 1000.0 / (1.0 + mpu_[mpu9250_reg::kSmplrtDiv]) : 8000.0;
}

void SimulatedMpu9250::sample()
{
  if (mpu_[mpu9250_reg::kPwrMgmt1] & 0x40)
  {
    return;  // asleep: no conversions
  }
  uint8_t* p = &mpu_[mpu9250_reg::kAccelXoutH];
  const double alsb = accelLsbPerG(mpu_[mpu9250_reg::kAccelConfig]);
  const double glsb = gyroLsbPerDps(mpu_[mpu9250_reg::kGyroConfig]);
  for (int i = 0; i < 3; ++i)
  {
    putBe16(p + 2 * i, saturate16(accel_[i] / kStandardGravity * alsb));
    putBe16(p + 8 + 2 * i, saturate16(gyro_[i] * 180.0 / M_PI * glsb));
  }
  putBe16(p + 6, saturate16((temperature_ - kTempOffset) * kTempSensitivity));
  if (mpu_[mpu9250_reg::kIntEnable] & mpu9250_reg::kRawRdyEn)
  {
    mpu_[mpu9250_reg::kIntStatus] |= mpu9250_reg::kRawRdyEn;
  }
  const uint8_t mode = ak_[ak8963_reg::kCntl1] & 0x0F;
  if (mode == ak8963_reg::kModeCont8Hz || mode == ak8963_reg::kModeCont100Hz)
  {
    const bool bit16 = ak_[ak8963_reg::kCntl1] & ak8963_reg::kBit16;
    const double lsb = bit16 ? kMag16BitTesla : kMag14BitTesla;
    const Eigen::Vector3d m_ak(mag_.y(), mag_.x(), -mag_.z());  // accel frame -> AK8963 axes
    bool over = overflow_;
    for (int i = 0; i < 3; ++i)
    {
      const double raw = m_ak[i] / lsb / asaFactor(asa_[i]);
      over = over || std::abs(raw) > (bit16 ? 32760.0 : 8190.0);
      putLe16(&ak_[ak8963_reg::kHxl + 2 * i], saturate16(raw));
    }
    ak_[ak8963_reg::kSt1] |= ak8963_reg::kDrdy;
    ak_[ak8963_reg::kSt2] = static_cast<uint8_t>((bit16 ? ak8963_reg::kBit16 : 0) | (over ? ak8963_reg::kHofl : 0));
  }
}

}  // namespace quadruped_attitude
