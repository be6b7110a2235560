// Emulated Dynamixel bus (ROS-free): XM430-W210 servos answering Protocol 2.0 with the e-Manual's
// control-table addresses, replies timed by the wire time at the servo's baud rate, its Return Delay
// Time and a USB-serial latency-timer model, injectable faults, and a pluggable motion model.
// BusEmulator is the I/O-free core (bytes and times in, timed bytes out); PtyBusEmulator runs it on a
// pseudo-terminal in its own thread.
#pragma once

#include "quadruped_dynamixel/protocol.h"
#include "quadruped_dynamixel/servo_model.h"

#include <atomic>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <random>
#include <string>
#include <thread>
#include <vector>

namespace quadruped_dynamixel
{
struct EmulatorOptions
{
  std::vector<int> ids = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12};
  int baud = 1000000;              // every servo's initial Baud Rate (register 8 written to match)
  int return_delay_units = 250;    // initial Return Delay Time register (2 us/unit; factory 250 = 500 us)
  double usb_latency_timer = 0.0;  // [s] FTDI latency timer model (0: bytes delivered when complete)
  std::size_t usb_packet = 62;     // [bytes] FTDI payload per USB packet (sent at once when full)
  double tick = 0.001;             // [s] motion model step
  double voltage = 12.0;           // [V] Present Input Voltage of every servo
  double temperature = 35.0;       // [deg C]
  std::uint32_t seed = 1;          // fault random generator
};

struct EmulatorFaults
{
  double drop = 0.0;       // probability that a servo's reply is not sent
  double corrupt = 0.0;    // probability that one byte of a reply is flipped
  double late = 0.0;       // probability that a reply is delayed by late_by
  double late_by = 0.005;  // [s]
};

struct EmulatorCounters
{
  std::uint64_t requests = 0;  // valid instruction packets heard
  std::uint64_t replies = 0;   // status packets sent
  std::uint64_t dropped = 0, corrupted = 0, delayed = 0, silent = 0;
  std::uint64_t bad_packets = 0;  // CRC errors seen from the host
  std::uint64_t wrong_baud = 0;   // packets ignored because the line is not at the servos' rate
  std::uint64_t sync_writes = 0;
};

class BusEmulator
{
public:
  BusEmulator(const EmulatorOptions& options, std::unique_ptr<ServoMotionModel> model);

  // Bytes from the host, read at time `t` [s], on a line set to `line_baud` (0: assume every servo's rate).
  void receive(const std::uint8_t* data, std::size_t n, double t, int line_baud = 0);
  // Runs the motion model up to time t.
  void advance(double t);
  // Appends the reply bytes due at or before t; returns the delivery time of the next pending bytes (or +inf).
  double takeOutput(double t, std::vector<std::uint8_t>& out);

  // Fault injection and inspection (by servo ID; unknown IDs throw std::out_of_range).
  void setFaults(const EmulatorFaults& f);
  void setSilent(int id, bool silent);
  void setHardwareError(int id, std::uint8_t bits);
  void setVoltage(double volts);
  void setTemperature(int id, double celsius);
  bool torqueEnabled(int id) const;
  double goalPosition(int id) const;            // [rad] from the centre
  double presentPosition(int id) const;         // [rad] from the centre
  std::uint32_t profileVelocity(int id) const;  // register value
  std::uint8_t reg1(int id, std::uint16_t address) const;
  std::vector<int> ids() const;  // current IDs (they can be rewritten over the bus)
  int baudOf(int id) const;
  const EmulatorCounters& counters() const
  {
    return counters_;
  }

private:
  struct Servo
  {
    std::vector<std::uint8_t> table;
    bool silent = false;
    int index = 0;
    std::uint8_t id() const
    {
      return table[7];
    }
  };
  Servo* find(int id);
  const Servo& at(int id) const;
  void handle(const protocol::Packet& p, double t);
  // Status packet from one servo queued after the previous reply of this request.
  void reply(Servo& s, const std::uint8_t* params, std::size_t n, std::uint8_t error);
  std::uint8_t errorByte(const Servo& s, std::uint8_t number) const;
  std::uint8_t writeRegisters(Servo& s, std::uint16_t address, const std::uint8_t* data, std::size_t n);
  bool readable(std::uint16_t address, std::uint16_t length) const;
  void syncPresent(Servo& s);
  void queue(std::vector<std::uint8_t> bytes, bool corrupt, bool late);
  double wire(std::size_t bytes) const;
  bool hears(const Servo& s) const;

  EmulatorOptions options_;
  std::unique_ptr<ServoMotionModel> model_;
  std::vector<Servo> servos_;
  std::vector<ServoInput> inputs_;
  std::vector<ServoOutput> outputs_;
  double model_time_ = 0.0;
  bool model_started_ = false;
  protocol::PacketParser parser_;
  protocol::Packet packet_;
  EmulatorFaults faults_;
  std::mt19937 rng_;
  int line_baud_ = 0;
  double cursor_ = 0.0;  // [s] when the bus is free again (end of the last scheduled reply)
  struct Chunk
  {
    double when;
    std::vector<std::uint8_t> bytes;
  };
  std::deque<Chunk> out_;
  EmulatorCounters counters_;
};

// BusEmulator on a pseudo-terminal: the driver opens slavePath(). Thread-safe facade.
class PtyBusEmulator
{
public:
  // link: optional path of a symlink to the slave (replaced if it exists).
  PtyBusEmulator(const EmulatorOptions& options, std::unique_ptr<ServoMotionModel> model, const std::string& link = "");
  ~PtyBusEmulator();
  PtyBusEmulator(const PtyBusEmulator&) = delete;
  PtyBusEmulator& operator=(const PtyBusEmulator&) = delete;
  const std::string& slavePath() const
  {
    return slave_path_;
  }
  // Runs f(emulator) under the emulator's lock (fault injection, inspection).
  template <typename F>
  auto with(F&& f)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    return f(emu_);
  }

private:
  void run();
  BusEmulator emu_;
  std::mutex mutex_;
  int master_ = -1, slave_ = -1;
  std::string slave_path_, link_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};
}  // namespace quadruped_dynamixel
