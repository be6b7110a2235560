#include "quadruped_loadcell/serial_port.h"

#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>
#include <cerrno>
#include <cstring>

namespace quadruped_loadcell
{
namespace
{
speed_t toSpeed(int baud)
{
  switch (baud)
  {
    case 9600:
      return B9600;
    case 19200:
      return B19200;
    case 38400:
      return B38400;
    case 57600:
      return B57600;
    case 115200:
      return B115200;
    case 230400:
      return B230400;
    case 500000:
      return B500000;
    case 1000000:
      return B1000000;
    default:
      return B0;
  }
}
}  // namespace

SerialPort::~SerialPort()
{
  close();
}

bool SerialPort::supportedBaud(int baud)
{
  return toSpeed(baud) != B0;
}

bool SerialPort::fail(const std::string& what)
{
  error_ = what + ": " + std::strerror(errno);
  close();
  return false;
}

bool SerialPort::open(const std::string& path, int baud)
{
  close();
  const speed_t speed = toSpeed(baud);
  if (speed == B0)
  {
    error_ = "unsupported baud rate " + std::to_string(baud);
    return false;
  }
  fd_ = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0)
    return fail("open " + path);
  termios tio;
  if (tcgetattr(fd_, &tio) != 0)
    return fail("tcgetattr " + path);
  cfmakeraw(&tio);
  tio.c_cflag |= CLOCAL | CREAD;
  tio.c_cflag &= ~(CSTOPB | CRTSCTS);
  tio.c_cc[VMIN] = 0;
  tio.c_cc[VTIME] = 0;
  if (cfsetispeed(&tio, speed) != 0 || cfsetospeed(&tio, speed) != 0 || tcsetattr(fd_, TCSANOW, &tio) != 0)
    return fail("configure " + path);
  tcflush(fd_, TCIOFLUSH);  // stale bytes from before the open are not this session's
  error_.clear();
  return true;
}

void SerialPort::close()
{
  if (fd_ >= 0)
    ::close(fd_);
  fd_ = -1;
}

long SerialPort::read(std::uint8_t* buf, std::size_t size, int timeout_ms)
{
  if (fd_ < 0)
  {
    error_ = "port not open";
    return -1;
  }
  pollfd p{fd_, POLLIN, 0};
  const int r = ::poll(&p, 1, timeout_ms);
  if (r < 0)
  {
    if (errno == EINTR)
      return 0;
    fail("poll");
    return -1;
  }
  if (r == 0)
    return 0;
  if (p.revents & POLLIN)
  {
    const ssize_t n = ::read(fd_, buf, size);
    if (n > 0)
      return n;
    if (n < 0 && (errno == EAGAIN || errno == EINTR))
      return 0;
    if (n == 0)
      errno = ENODEV;
    fail("read");  // EIO / 0 bytes on a readable fd: the device went away
    return -1;
  }
  if (p.revents & (POLLHUP | POLLERR | POLLNVAL))
  {
    errno = ENODEV;
    fail("device hung up");
    return -1;
  }
  return 0;
}

bool SerialPort::write(const std::uint8_t* data, std::size_t n)
{
  std::size_t done = 0;
  int waits = 0;
  while (done < n)
  {
    const ssize_t w = ::write(fd_, data + done, n - done);
    if (w > 0)
    {
      done += static_cast<std::size_t>(w);
      continue;
    }
    if (w < 0 && (errno == EAGAIN || errno == EINTR) && ++waits < 50)
    {
      pollfd p{fd_, POLLOUT, 0};
      ::poll(&p, 1, 2);
      continue;
    }
    return fail("write");
  }
  return true;
}
}  // namespace quadruped_loadcell
