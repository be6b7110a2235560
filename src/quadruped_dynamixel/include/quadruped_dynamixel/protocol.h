// Dynamixel Protocol 2.0 packets (ROS-free): CRC-16, byte stuffing, instruction builders and a
// streaming parser that resynchronises on garbage. Hand-written: Debian packages no Dynamixel SDK.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace quadruped_dynamixel
{
namespace protocol
{
constexpr std::uint8_t kBroadcastId = 0xFE;
constexpr std::size_t kHeaderSize = 7;          // FF FF FD 00 ID LEN_L LEN_H
constexpr std::size_t kMaxPacketLength = 1024;  // LEN field above this is garbage (12 servos need < 200)

enum Instruction : std::uint8_t
{
  kPing = 0x01,
  kRead = 0x02,
  kWrite = 0x03,
  kReboot = 0x08,
  kStatus = 0x55,
  kSyncRead = 0x82,
  kSyncWrite = 0x83,
  kFastSyncRead = 0x8A,
  kBulkRead = 0x92,
};

// Error byte of a status packet: bit 7 = hardware alert (see Hardware Error Status), bits 0-6 = error number.
constexpr std::uint8_t kAlertBit = 0x80;
std::string statusErrorName(std::uint8_t error);  // "ok", "result fail", ... "crc error" + ", alert"
std::string hardwareErrorName(std::uint8_t hw);   // bits of Hardware Error Status (address 70)

// CRC-16 of the e-Manual (poly 0x8005, init 0, no reflection), continued from `crc`.
std::uint16_t crc16(const std::uint8_t* data, std::size_t n, std::uint16_t crc = 0);

// Appends `in` to `out` with FF FF FD -> FF FF FD FD.
void stuff(const std::uint8_t* in, std::size_t n, std::vector<std::uint8_t>& out);
// Removes the stuffing byte after every FF FF FD in place.
void unstuff(std::vector<std::uint8_t>& data);

// A complete packet: instruction packets have the parameters in `payload`; status packets
// (instruction 0x55) have the error byte first. Payload is unstuffed, except for Fast Sync Read
// status (ID 0xFE), which the e-Manual sends without stuffing.
struct Packet
{
  std::uint8_t id = 0;
  std::uint8_t instruction = 0;
  std::vector<std::uint8_t> payload;
  std::uint8_t error() const
  {
    return payload.empty() ? 0 : payload[0];
  }
};

// Writes a whole packet (header, stuffed instruction+params, length, CRC) into `out` (cleared first).
void buildPacket(std::uint8_t id, std::uint8_t instruction, const std::uint8_t* params, std::size_t n,
                 std::vector<std::uint8_t>& out);
void buildPing(std::uint8_t id, std::vector<std::uint8_t>& out);
void buildRead(std::uint8_t id, std::uint16_t address, std::uint16_t length, std::vector<std::uint8_t>& out);
void buildWrite(std::uint8_t id, std::uint16_t address, const std::uint8_t* data, std::size_t n,
                std::vector<std::uint8_t>& out);
void buildReboot(std::uint8_t id, std::vector<std::uint8_t>& out);
// Sync Read (fast = false) or Fast Sync Read (fast = true) of `length` bytes at `address` from `ids`.
void buildSyncRead(bool fast, std::uint16_t address, std::uint16_t length, const std::vector<std::uint8_t>& ids,
                   std::vector<std::uint8_t>& out);
// Sync Write: `data` holds ids.size() * length bytes, one block per servo in the order of `ids`.
void buildSyncWrite(std::uint16_t address, std::uint16_t length, const std::vector<std::uint8_t>& ids,
                    const std::uint8_t* data, std::vector<std::uint8_t>& out);
struct BulkReadItem
{
  std::uint8_t id;
  std::uint16_t address;
  std::uint16_t length;
};
void buildBulkRead(const std::vector<BulkReadItem>& items, std::vector<std::uint8_t>& out);
// A status packet (what a servo sends back); used by the emulator.
void buildStatus(std::uint8_t id, std::uint8_t error, const std::uint8_t* params, std::size_t n,
                 std::vector<std::uint8_t>& out);

// Bytes on the wire of a Fast Sync Read reply for n servos of `length` bytes each: 8 + n (length + 4).
constexpr std::size_t fastSyncReplySize(std::size_t n, std::size_t length)
{
  return 8 + n * (length + 4);
}
// Bytes of one ordinary status packet with `n` parameters (no stuffing): 11 + n.
constexpr std::size_t statusSize(std::size_t n)
{
  return 11 + n;
}

// One servo's slot in a Fast Sync Read reply.
struct FastSyncSlot
{
  std::uint8_t id;
  std::uint8_t error;
  const std::uint8_t* data;  // `length` bytes inside the packet's payload
};
// Splits a Fast Sync Read status packet (already CRC-checked by the parser) into slots of `length`
// data bytes. Returns false if the payload size does not match whole slots.
bool splitFastSync(const Packet& p, std::size_t length, std::vector<FastSyncSlot>& slots);

struct ParserCounters
{
  std::uint64_t packets = 0;
  std::uint64_t crc_errors = 0;
  std::uint64_t bad_length = 0;
  std::uint64_t discarded_bytes = 0;  // bytes before a header or of a rejected packet
};

// Streaming parser: feed any chunks of bytes, take out complete packets. On a CRC error or an
// impossible length it drops one byte and searches the next header, so a corrupted packet costs
// only itself, and interleaved garbage is skipped.
class PacketParser
{
public:
  void feed(const std::uint8_t* data, std::size_t n);
  // Next complete packet, if any (returns false when more bytes are needed).
  bool next(Packet& out);
  void clear();
  std::size_t buffered() const
  {
    return buf_.size() - start_;
  }
  const ParserCounters& counters() const
  {
    return counters_;
  }

private:
  std::vector<std::uint8_t> buf_;
  std::size_t start_ = 0;
  ParserCounters counters_;
};

inline void putU16(std::vector<std::uint8_t>& v, std::uint16_t x)
{
  v.push_back(static_cast<std::uint8_t>(x & 0xFF));
  v.push_back(static_cast<std::uint8_t>(x >> 8));
}
inline void putU32(std::uint8_t* p, std::uint32_t x)
{
  p[0] = static_cast<std::uint8_t>(x);
  p[1] = static_cast<std::uint8_t>(x >> 8);
  p[2] = static_cast<std::uint8_t>(x >> 16);
  p[3] = static_cast<std::uint8_t>(x >> 24);
}
inline std::uint16_t getU16(const std::uint8_t* p)
{
  return static_cast<std::uint16_t>(p[0] | (p[1] << 8));
}
inline std::uint32_t getU32(const std::uint8_t* p)
{
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
         (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}
}  // namespace protocol
}  // namespace quadruped_dynamixel
