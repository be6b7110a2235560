// SerialPort against a pseudo-terminal: open, read, write, absent device, the device vanishing.
#include "quadruped_loadcell/serial_port.h"

#include <gtest/gtest.h>

#include <pty.h>
#include <termios.h>
#include <unistd.h>

#include <string>

namespace
{
struct Pty
{
  int master = -1;
  std::string slave;
  Pty()
  {
    int s = -1;
    char name[256] = {};
    EXPECT_EQ(0, openpty(&master, &s, name, nullptr, nullptr));
    slave = name;
    ::close(s);
  }
  ~Pty()
  {
    if (master >= 0)
      ::close(master);
  }
};

TEST(SerialPort, ReadsWritesAndSeesTheDeviceVanish)
{
  Pty pty;
  quadruped_loadcell::SerialPort port;
  ASSERT_TRUE(port.open(pty.slave, 115200)) << port.error();
  std::uint8_t buf[64];
  EXPECT_EQ(0, port.read(buf, sizeof(buf), 10));  // nothing yet: 0, still open
  EXPECT_TRUE(port.isOpen());
  const std::uint8_t data[] = {0xA5, 0x5A, 0x00, 0xFF, 0x0D, 0x0A, 0x03};  // raw: no CR/LF or ^C mangling
  ASSERT_EQ(static_cast<ssize_t>(sizeof(data)), ::write(pty.master, data, sizeof(data)));
  long got = 0;
  for (int i = 0; i < 50 && got < static_cast<long>(sizeof(data)); ++i)
  {
    const long n = port.read(buf + got, sizeof(buf) - static_cast<std::size_t>(got), 20);
    ASSERT_GE(n, 0);
    got += n;
  }
  ASSERT_EQ(static_cast<long>(sizeof(data)), got);
  for (std::size_t i = 0; i < sizeof(data); ++i)
    EXPECT_EQ(data[i], buf[i]);
  EXPECT_TRUE(port.write(data, sizeof(data)));
  std::uint8_t echo[16];
  EXPECT_EQ(static_cast<ssize_t>(sizeof(data)), ::read(pty.master, echo, sizeof(echo)));

  ::close(pty.master);  // unplugged
  pty.master = -1;
  EXPECT_EQ(-1, port.read(buf, sizeof(buf), 50));
  EXPECT_FALSE(port.isOpen());
  EXPECT_FALSE(port.error().empty());
  EXPECT_EQ(-1, port.read(buf, sizeof(buf), 0));  // stays closed
}

TEST(SerialPort, AbsentDeviceAndBadBaud)
{
  quadruped_loadcell::SerialPort port;
  EXPECT_FALSE(port.open("/nonexistent/ttyUSB9", 115200));
  EXPECT_NE(std::string::npos, port.error().find("No such file"));
  EXPECT_FALSE(port.isOpen());
  Pty pty;
  EXPECT_FALSE(port.open(pty.slave, 12345));
  EXPECT_NE(std::string::npos, port.error().find("baud"));
  EXPECT_TRUE(quadruped_loadcell::SerialPort::supportedBaud(115200));
  EXPECT_FALSE(quadruped_loadcell::SerialPort::supportedBaud(0));
}
}  // namespace
