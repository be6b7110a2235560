// Only <asm/termbits.h> (termios2, BOTHER for arbitrary rates such as 4.5 Mbps): it clashes with <termios.h>.
#include "quadruped_dynamixel/serial_port.h"

#include <asm/termbits.h>
#include <fcntl.h>
#include <linux/serial.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace quadruped_dynamixel
{
namespace
{
std::runtime_error sysError(const std::string& what)
{
  return std::runtime_error(what + ": " + std::strerror(errno));
}
}  // namespace

void configureRaw(int fd, int baud)
{
  struct termios2 t;
  if (ioctl(fd, TCGETS2, &t) != 0)
    throw sysError("TCGETS2");
  t.c_iflag &= ~static_cast<tcflag_t>(IGNBRK | BRKINT | PARMRK | ISTRIP | INLCR | IGNCR | ICRNL | IXON | IXOFF);
  t.c_oflag &= ~static_cast<tcflag_t>(OPOST);
  t.c_lflag &= ~static_cast<tcflag_t>(ECHO | ECHONL | ICANON | ISIG | IEXTEN);
  t.c_cflag &= ~static_cast<tcflag_t>(CSIZE | PARENB | CSTOPB | CRTSCTS | CBAUD | (CBAUD << IBSHIFT));
  t.c_cflag |= CS8 | CLOCAL | CREAD | BOTHER | (BOTHER << IBSHIFT);
  t.c_ispeed = t.c_ospeed = static_cast<speed_t>(baud);
  t.c_cc[VMIN] = 0;
  t.c_cc[VTIME] = 0;
  if (ioctl(fd, TCSETS2, &t) != 0)
    throw sysError("TCSETS2 (" + std::to_string(baud) + " baud)");
}

int readBaud(int fd)
{
  struct termios2 t;
  if (ioctl(fd, TCGETS2, &t) != 0)
    return 0;
  return static_cast<int>(t.c_ospeed);
}

SerialPort::SerialPort(const std::string& path, int baud, bool low_latency) : path_(path)
{
  fd_ = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0)
    throw sysError("cannot open serial port " + path);
  try
  {
    setBaud(baud);
  }
  catch (const std::exception& e)
  {
    ::close(fd_);
    throw std::runtime_error(path + ": " + e.what());
  }
  if (low_latency)
  {
    // FTDI/CH34x honour ASYNC_LOW_LATENCY (the latency timer still needs the udev rule); a pty does not.
    struct serial_struct ss;
    if (ioctl(fd_, TIOCGSERIAL, &ss) == 0)
    {
      ss.flags |= ASYNC_LOW_LATENCY;
      low_latency_ = ioctl(fd_, TIOCSSERIAL, &ss) == 0;
    }
  }
}

SerialPort::~SerialPort()
{
  if (fd_ >= 0)
    ::close(fd_);
}

void SerialPort::setBaud(int baud)
{
  if (baud <= 0 || baud > 4500000)
    throw std::runtime_error("baud rate " + std::to_string(baud) + " out of 1..4500000");
  configureRaw(fd_, baud);
  baud_ = baud;
}

void SerialPort::write(const std::uint8_t* data, std::size_t n)
{
  std::size_t done = 0;
  while (done < n)
  {
    const ssize_t w = ::write(fd_, data + done, n - done);
    if (w > 0)
    {
      done += static_cast<std::size_t>(w);
      continue;
    }
    if (w < 0 && errno != EAGAIN && errno != EINTR)
      throw sysError("write to " + path_);
    struct pollfd p = {fd_, POLLOUT, 0};
    ::poll(&p, 1, 10);
  }
}

std::size_t SerialPort::read(std::uint8_t* buf, std::size_t max, std::chrono::microseconds timeout)
{
  const ssize_t r0 = ::read(fd_, buf, max);
  if (r0 > 0)
    return static_cast<std::size_t>(r0);
  struct pollfd p = {fd_, POLLIN, 0};
  // ppoll: sub-millisecond timeouts (the wire time of a reply at 4 Mbps is tens of microseconds).
  struct timespec ts;
  ts.tv_sec = static_cast<time_t>(timeout.count() / 1000000);
  ts.tv_nsec = static_cast<long>((timeout.count() % 1000000) * 1000);
  const int rc = ::ppoll(&p, 1, &ts, nullptr);
  if (rc < 0 && errno != EINTR)
    throw sysError("poll " + path_);
  if (rc <= 0)
    return 0;
  if (p.revents & (POLLERR | POLLHUP | POLLNVAL))
  {
    if (!(p.revents & POLLIN))
      throw std::runtime_error("serial port " + path_ + " closed or unplugged");
  }
  const ssize_t r = ::read(fd_, buf, max);
  if (r < 0 && errno != EAGAIN && errno != EINTR)
    throw sysError("read " + path_);
  return r > 0 ? static_cast<std::size_t>(r) : 0;
}

void SerialPort::discardInput()
{
  // Read and drop what is buffered (TCIFLUSH on a pty slave also drops our own unread output on some kernels).
  std::uint8_t junk[512];
  while (::read(fd_, junk, sizeof(junk)) > 0)
  {
  }
}
}  // namespace quadruped_dynamixel
