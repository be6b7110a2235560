#include "quadruped_attitude/linux_i2c.h"

#include <fcntl.h>
#include <linux/i2c-dev.h>
#include <linux/i2c.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace quadruped_attitude
{
namespace
{
std::string errnoText()
{
  return std::strerror(errno);
}
}  // namespace

LinuxI2cBus::LinuxI2cBus(const std::string& device) : path_(device)
{
  fd_ = ::open(device.c_str(), O_RDWR | O_CLOEXEC);
  if (fd_ < 0)
  {
    throw I2cError("cannot open I2C device " + device + ": " + errnoText() +
                   " (is the i2c-dev module loaded and the user in group i2c?)");
  }
}

LinuxI2cBus::~LinuxI2cBus()
{
  if (fd_ >= 0)
  {
    ::close(fd_);
  }
}

void LinuxI2cBus::readRegisters(uint8_t device, uint8_t reg, uint8_t* data, std::size_t length)
{
  // One combined transfer (repeated start) so no other master can slip in between.
  i2c_msg msgs[2];
  msgs[0].addr = device;
  msgs[0].flags = 0;
  msgs[0].len = 1;
  msgs[0].buf = &reg;
  msgs[1].addr = device;
  msgs[1].flags = I2C_M_RD;
  msgs[1].len = static_cast<__u16>(length);
  msgs[1].buf = data;
  i2c_rdwr_ioctl_data xfer;
  xfer.msgs = msgs;
  xfer.nmsgs = 2;
  if (::ioctl(fd_, I2C_RDWR, &xfer) != 2)
  {
    throw I2cError(path_ + ": read of " + std::to_string(length) + " bytes at register " + std::to_string(reg) +
                   " of device " + std::to_string(device) + " failed: " + errnoText());
  }
}

void LinuxI2cBus::writeRegister(uint8_t device, uint8_t reg, uint8_t value)
{
  if (slave_ != device)
  {
    if (::ioctl(fd_, I2C_SLAVE, static_cast<long>(device)) < 0)
    {
      throw I2cError(path_ + ": I2C_SLAVE " + std::to_string(device) + " failed: " + errnoText());
    }
    slave_ = device;
  }
  const uint8_t buf[2] = {reg, value};
  if (::write(fd_, buf, 2) != 2)
  {
    throw I2cError(path_ + ": write to register " + std::to_string(reg) + " of device " + std::to_string(device) +
                   " failed: " + errnoText());
  }
}

}  // namespace quadruped_attitude
