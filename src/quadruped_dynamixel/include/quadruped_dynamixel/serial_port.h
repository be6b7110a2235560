// Byte transport of the bus: an interface (so the bus core can be tested on any stream) and the Linux
// serial port (termios2: any baud rate up to 4.5 Mbps, raw mode, ASYNC_LOW_LATENCY where supported).
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <string>

namespace quadruped_dynamixel
{
class Port
{
public:
  virtual ~Port() = default;
  // Writes all bytes (throws std::runtime_error on an I/O error).
  virtual void write(const std::uint8_t* data, std::size_t n) = 0;
  // Reads what is available, waiting at most `timeout` for the first byte; returns 0 on timeout.
  virtual std::size_t read(std::uint8_t* buf, std::size_t max, std::chrono::microseconds timeout) = 0;
  // Drops unread input (late replies of an earlier exchange).
  virtual void discardInput() = 0;
  virtual void setBaud(int baud) = 0;
  virtual int baud() const = 0;
};

class SerialPort : public Port
{
public:
  // Opens `path` (e.g. /dev/ttyUSB0 or a pty) raw, 8N1, at `baud`. Throws std::runtime_error naming the
  // path on failure. `low_latency` asks the driver for ASYNC_LOW_LATENCY (ignored where unsupported;
  // see lowLatency()).
  SerialPort(const std::string& path, int baud, bool low_latency = true);
  ~SerialPort() override;
  SerialPort(const SerialPort&) = delete;
  SerialPort& operator=(const SerialPort&) = delete;

  void write(const std::uint8_t* data, std::size_t n) override;
  std::size_t read(std::uint8_t* buf, std::size_t max, std::chrono::microseconds timeout) override;
  void discardInput() override;
  void setBaud(int baud) override;
  int baud() const override
  {
    return baud_;
  }
  bool lowLatency() const
  {
    return low_latency_;
  }
  const std::string& path() const
  {
    return path_;
  }

private:
  std::string path_;
  int fd_ = -1;
  int baud_ = 0;
  bool low_latency_ = false;
};

// termios2 helpers (also used by the emulator on its pty master): raw 8N1 at any bit rate.
void configureRaw(int fd, int baud);
int readBaud(int fd);  // the bit rate set on the line (a pty shares it between both ends), 0 if unknown
}  // namespace quadruped_dynamixel
