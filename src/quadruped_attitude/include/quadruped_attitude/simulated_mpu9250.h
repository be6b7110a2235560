// Simulated MPU-9250 + AK8963 register map (bypass mode): the chip's side of RegisterBus, for the
// driver's tests and for running mpu9250_node without hardware (i2c_device "sim").
#pragma once

#include <Eigen/Core>

#include <array>
#include <cstdint>

#include "quadruped_attitude/mpu9250.h"

namespace quadruped_attitude
{
// Simulated register map of an MPU-9250 + AK8963 (bypass mode), for tests and for running
// mpu9250_node without hardware. Physical values in, registers out, with the chip's encoding.
class SimulatedMpu9250 : public RegisterBus
{
public:
  SimulatedMpu9250();
  void readRegisters(uint8_t device, uint8_t reg, uint8_t* data, std::size_t length) override;
  void writeRegister(uint8_t device, uint8_t reg, uint8_t value) override;

  // Physical state, in the accelerometer chip frame: [m/s^2], [rad/s], [T], [deg C].
  void setState(const Eigen::Vector3d& accel, const Eigen::Vector3d& gyro, const Eigen::Vector3d& mag_field,
                double temperature);
  // Latch a new sample into the output registers (sets data-ready flags), as the chip does at its
  // sample rate.
  void sample();
  // Sample rate the configuration registers select [Hz].
  double sampleRate() const;

  // Fault injection.
  void failNextTransfers(int n)
  {
    fail_next_ = n;
  }
  void setWhoAmI(uint8_t v)
  {
    mpu_[mpu9250_reg::kWhoAmI] = v;
  }
  void setAkWia(uint8_t v)
  {
    ak_wia_ = v;
  }
  void setAsa(const std::array<uint8_t, 3>& asa)
  {
    asa_ = asa;
  }
  void setMagOverflow(bool v)
  {
    overflow_ = v;
  }
  int resets() const
  {
    return resets_;
  }
  uint8_t mpuRegister(uint8_t reg) const
  {
    return mpu_[reg];
  }
  uint8_t akRegister(uint8_t reg) const
  {
    return ak_[reg];
  }
  unsigned long transfers() const
  {
    return transfers_;
  }

private:
  void checkFault();
  void powerOnReset();

  std::array<uint8_t, 128> mpu_{};
  std::array<uint8_t, 32> ak_{};
  std::array<uint8_t, 3> asa_{{176, 164, 150}};  // a real chip's ASA values vary around 128..200
  uint8_t ak_wia_ = ak8963_reg::kWiaValue;
  bool overflow_ = false;
  int fail_next_ = 0;
  int resets_ = 0;
  unsigned long transfers_ = 0;
  Eigen::Vector3d accel_ = Eigen::Vector3d(0.0, 0.0, 9.80665);
  Eigen::Vector3d gyro_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d mag_ = Eigen::Vector3d(0.0, 30e-6, -36e-6);
  double temperature_ = 25.0;
};

}  // namespace quadruped_attitude
