#include "quadruped_attitude/simulated_mpu9250.h"

#include "mpu9250_encoding.h"

#include <algorithm>
#include <cmath>

namespace quadruped_attitude
{
using namespace mpu9250_encoding;  // NOLINT: the chip's encodings, private header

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
