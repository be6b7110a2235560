// Raw termios serial port (8N1, no flow control, non-blocking): the only OS-facing part of the bridge.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace quadruped_loadcell
{
class SerialPort
{
public:
  SerialPort() = default;
  ~SerialPort();
  SerialPort(const SerialPort&) = delete;
  SerialPort& operator=(const SerialPort&) = delete;

  // Opens and configures the port. Returns false with error() set (e.g. the device is absent).
  bool open(const std::string& path, int baud);
  void close();
  bool isOpen() const
  {
    return fd_ >= 0;
  }
  // Waits up to timeout_ms for data, then reads what is there into buf.
  // Returns the byte count (0: nothing yet), or -1 when the device is gone or failed (error() set;
  // the port is closed then).
  long read(std::uint8_t* buf, std::size_t size, int timeout_ms);
  // Writes all bytes (short waits while the driver buffer is full). False: error() set, port closed.
  bool write(const std::uint8_t* data, std::size_t n);
  const std::string& error() const
  {
    return error_;
  }
  // Whether `baud` is a rate this class can set.
  static bool supportedBaud(int baud);

private:
  bool fail(const std::string& what);
  int fd_ = -1;
  std::string error_;
};
}  // namespace quadruped_loadcell
