// Protocol 2.0 master (ROS-free): one request, its replies, timeouts from the wire time, retries within
// the call, counters. Not thread-safe: one owner per port.
#pragma once

#include "quadruped_dynamixel/protocol.h"
#include "quadruped_dynamixel/serial_port.h"

#include <cstdint>
#include <vector>

namespace quadruped_dynamixel
{
struct BusOptions
{
  double return_delay = 0.0;       // [s] servos' Return Delay Time (0 after start-up; factory 500 us)
  double latency = 0.001;          // [s] USB-serial latency allowance (FTDI latency timer at 1 ms)
  double timeout_margin = 0.0005;  // [s] added to every reply timeout (scheduling jitter)
  int retries = 1;                 // extra attempts for a lost or corrupted reply, within the same call
};

enum class Result
{
  kOk,
  kTimeout,      // no (complete) reply in time
  kCorrupt,      // reply(ies) with a bad CRC or wrong size only
  kStatusError,  // a reply with a non-zero error number (bits 0-6)
};
const char* resultName(Result r);

struct BusCounters
{
  std::uint64_t transactions = 0;
  std::uint64_t timeouts = 0;  // expected replies that did not arrive (per servo)
  std::uint64_t corrupt = 0;   // packets rejected by CRC or length
  std::uint64_t retries = 0;   // repeated requests
  std::uint64_t status_errors = 0;
  std::uint64_t stray = 0;  // valid packets nobody asked for (late replies)
};

// One servo's answer in a group read.
struct ServoReply
{
  bool ok = false;
  std::uint8_t error = 0;  // status error byte (bit 7 = hardware alert)
  std::vector<std::uint8_t> data;
};

class Bus
{
public:
  Bus(Port& port, const BusOptions& options);

  // Wire time of n bytes at the port's rate (10 bits per byte, 8N1).
  double wireTime(std::size_t bytes) const;
  // Expected time of one Sync Read (or Fast Sync Read) of `length` bytes from n servos plus one Sync Write of
  // `write_length` bytes to n servos, from the request bytes to the last reply byte [s].
  double cycleTime(std::size_t n, std::size_t length, std::size_t write_length, bool fast) const;

  Result ping(std::uint8_t id, std::uint16_t* model, std::uint8_t* firmware, std::uint8_t* error);
  Result read(std::uint8_t id, std::uint16_t address, std::uint16_t length, std::vector<std::uint8_t>& data,
              std::uint8_t* error);
  Result write(std::uint8_t id, std::uint16_t address, const std::uint8_t* data, std::size_t n, std::uint8_t* error);
  Result write1(std::uint8_t id, std::uint16_t address, std::uint8_t v, std::uint8_t* error);
  Result write2(std::uint8_t id, std::uint16_t address, std::uint16_t v, std::uint8_t* error);
  Result write4(std::uint8_t id, std::uint16_t address, std::uint32_t v, std::uint8_t* error);
  Result reboot(std::uint8_t id, std::uint8_t* error);
  // No reply (broadcast). `data`: ids.size() * length bytes.
  void syncWrite(std::uint16_t address, std::uint16_t length, const std::vector<std::uint8_t>& ids,
                 const std::uint8_t* data);
  // Reads `length` bytes at `address` from every id. Missing or corrupted replies are asked again (Sync Read of
  // the missing ids) up to `retries` times within the call. Returns the number of servos that answered.
  // fast: Fast Sync Read (one packet for all; any loss re-asks the missing ones with a plain Sync Read).
  std::size_t syncRead(bool fast, std::uint16_t address, std::uint16_t length, const std::vector<std::uint8_t>& ids,
                       std::vector<ServoReply>& replies);
  // Bulk Read: one item per servo; replies in the order of `items`.
  std::size_t bulkRead(const std::vector<protocol::BulkReadItem>& items, std::vector<ServoReply>& replies);

  const BusCounters& counters() const
  {
    return counters_;
  }
  Port& port()
  {
    return port_;
  }
  BusOptions& options()
  {
    return options_;
  }

private:
  void send(const std::vector<std::uint8_t>& packet);
  // Collects status packets until all `pending` ids answered or the deadline; fills replies[index].
  void collect(const std::vector<std::uint8_t>& ids, std::vector<ServoReply>& replies, std::vector<bool>& pending,
               double timeout, bool fast, std::uint16_t length);
  Result single(const std::vector<std::uint8_t>& packet, std::uint8_t id, std::size_t reply_params,
                std::vector<std::uint8_t>* data, std::uint8_t* error);
  double replyTimeout(std::size_t tx_bytes, std::size_t rx_bytes, std::size_t servos) const;

  Port& port_;
  BusOptions options_;
  protocol::PacketParser parser_;
  protocol::Packet packet_;
  std::vector<std::uint8_t> tx_;
  std::vector<std::uint8_t> rx_;
  std::vector<protocol::FastSyncSlot> slots_;
  std::vector<std::uint8_t> missing_;
  std::vector<ServoReply> retry_replies_;
  std::uint64_t corrupt_seen_ = 0;
  BusCounters counters_;
};
}  // namespace quadruped_dynamixel
