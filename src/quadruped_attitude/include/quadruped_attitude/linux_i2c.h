// Linux i2c-dev implementation of RegisterBus (/dev/i2c-N): register reads as one combined
// write-then-read transfer (ioctl I2C_RDWR), register writes addressed with ioctl I2C_SLAVE.
#pragma once

#include <string>

#include "quadruped_attitude/mpu9250.h"

namespace quadruped_attitude
{
class LinuxI2cBus : public RegisterBus
{
public:
  // Throws I2cError naming the device and the reason if it cannot be opened.
  explicit LinuxI2cBus(const std::string& device);
  ~LinuxI2cBus() override;
  LinuxI2cBus(const LinuxI2cBus&) = delete;
  LinuxI2cBus& operator=(const LinuxI2cBus&) = delete;

  void readRegisters(uint8_t device, uint8_t reg, uint8_t* data, std::size_t length) override;
  void writeRegister(uint8_t device, uint8_t reg, uint8_t value) override;

private:
  std::string path_;
  int fd_ = -1;
  int slave_ = -1;  // address last set with I2C_SLAVE
};

}  // namespace quadruped_attitude
