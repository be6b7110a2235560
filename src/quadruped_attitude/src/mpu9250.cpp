#include "quadruped_attitude/mpu9250.h"

#include "mpu9250_encoding.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace quadruped_attitude
{
using namespace mpu9250_encoding;  // NOLINT: the chip's encodings, private header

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

}  // namespace quadruped_attitude
