#include "quadruped_dynamixel/protocol.h"

#include <array>
#include <cstring>

namespace quadruped_dynamixel
{
namespace protocol
{
namespace
{
constexpr std::array<std::uint16_t, 256> makeCrcTable()
{
  std::array<std::uint16_t, 256> t{};
  for (unsigned i = 0; i < 256; ++i)
  {
    std::uint16_t c = static_cast<std::uint16_t>(i << 8);
    for (int b = 0; b < 8; ++b)
      c = static_cast<std::uint16_t>((c & 0x8000) ? ((c << 1) ^ 0x8005) : (c << 1));
    t[i] = c;
  }
  return t;
}
constexpr std::array<std::uint16_t, 256> kCrcTable = makeCrcTable();
}  // namespace

std::uint16_t crc16(const std::uint8_t* data, std::size_t n, std::uint16_t crc)
{
  for (std::size_t i = 0; i < n; ++i)
    crc = static_cast<std::uint16_t>((crc << 8) ^ kCrcTable[((crc >> 8) ^ data[i]) & 0xFF]);
  return crc;
}

std::string statusErrorName(std::uint8_t error)
{
  static const char* const names[] = {"ok",         "result fail",       "instruction error", "crc error",
                                      "data range", "data length error", "data limit error",  "access error"};
  const std::uint8_t num = error & 0x7F;
  std::string s = num < 8 ? names[num] : "error " + std::to_string(num);
  if (error & kAlertBit)
    s += ", hardware alert";
  return s;
}

std::string hardwareErrorName(std::uint8_t hw)
{
  if (hw == 0)
    return "none";
  static const char* const bits[] = {"input voltage",    "bit1",     "overheating", "motor encoder",
                                     "electrical shock", "overload", "bit6",        "bit7"};
  std::string s;
  for (int b = 0; b < 8; ++b)
    if (hw & (1 << b))
      s += (s.empty() ? "" : ", ") + std::string(bits[b]);
  return s;
}

void stuff(const std::uint8_t* in, std::size_t n, std::vector<std::uint8_t>& out)
{
  for (std::size_t i = 0; i < n; ++i)
  {
    out.push_back(in[i]);
    if (in[i] == 0xFD && i >= 2 && in[i - 1] == 0xFF && in[i - 2] == 0xFF)
      out.push_back(0xFD);
  }
}

void unstuff(std::vector<std::uint8_t>& d)
{
  std::size_t w = 0;
  for (std::size_t r = 0; r < d.size(); ++r)
  {
    d[w++] = d[r];
    // Looked for in the output (unstuffed so far): the input positions before r may be overwritten.
    if (d[r] == 0xFD && w >= 3 && d[w - 2] == 0xFF && d[w - 3] == 0xFF && r + 1 < d.size() && d[r + 1] == 0xFD)
      ++r;  // skip the stuffing byte
  }
  d.resize(w);
}

void buildPacket(std::uint8_t id, std::uint8_t instruction, const std::uint8_t* params, std::size_t n,
                 std::vector<std::uint8_t>& out)
{
  out.clear();
  out.insert(out.end(), {0xFF, 0xFF, 0xFD, 0x00, id, 0, 0, instruction});
  stuff(params, n, out);
  // Stuffing may also be needed across the instruction byte; the instruction values never form FF FF FD.
  const std::size_t len = out.size() - kHeaderSize + 2;
  out[5] = static_cast<std::uint8_t>(len & 0xFF);
  out[6] = static_cast<std::uint8_t>(len >> 8);
  putU16(out, crc16(out.data(), out.size()));
}

void buildPing(std::uint8_t id, std::vector<std::uint8_t>& out)
{
  buildPacket(id, kPing, nullptr, 0, out);
}

void buildRead(std::uint8_t id, std::uint16_t address, std::uint16_t length, std::vector<std::uint8_t>& out)
{
  const std::uint8_t p[4] = {static_cast<std::uint8_t>(address), static_cast<std::uint8_t>(address >> 8),
                             static_cast<std::uint8_t>(length), static_cast<std::uint8_t>(length >> 8)};
  buildPacket(id, kRead, p, 4, out);
}

void buildWrite(std::uint8_t id, std::uint16_t address, const std::uint8_t* data, std::size_t n,
                std::vector<std::uint8_t>& out)
{
  std::vector<std::uint8_t> p;
  p.reserve(2 + n);
  putU16(p, address);
  p.insert(p.end(), data, data + n);
  buildPacket(id, kWrite, p.data(), p.size(), out);
}

void buildReboot(std::uint8_t id, std::vector<std::uint8_t>& out)
{
  buildPacket(id, kReboot, nullptr, 0, out);
}

void buildSyncRead(bool fast, std::uint16_t address, std::uint16_t length, const std::vector<std::uint8_t>& ids,
                   std::vector<std::uint8_t>& out)
{
  std::uint8_t p[4 + 253];
  p[0] = static_cast<std::uint8_t>(address);
  p[1] = static_cast<std::uint8_t>(address >> 8);
  p[2] = static_cast<std::uint8_t>(length);
  p[3] = static_cast<std::uint8_t>(length >> 8);
  const std::size_t n = std::min<std::size_t>(ids.size(), 253);
  std::memcpy(p + 4, ids.data(), n);
  buildPacket(kBroadcastId, fast ? kFastSyncRead : kSyncRead, p, 4 + n, out);
}

void buildSyncWrite(std::uint16_t address, std::uint16_t length, const std::vector<std::uint8_t>& ids,
                    const std::uint8_t* data, std::vector<std::uint8_t>& out)
{
  thread_local std::vector<std::uint8_t> p;
  p.clear();
  putU16(p, address);
  putU16(p, length);
  for (std::size_t i = 0; i < ids.size(); ++i)
  {
    p.push_back(ids[i]);
    p.insert(p.end(), data + i * length, data + (i + 1) * length);
  }
  buildPacket(kBroadcastId, kSyncWrite, p.data(), p.size(), out);
}

void buildBulkRead(const std::vector<BulkReadItem>& items, std::vector<std::uint8_t>& out)
{
  std::vector<std::uint8_t> p;
  for (const auto& it : items)
  {
    p.push_back(it.id);
    putU16(p, it.address);
    putU16(p, it.length);
  }
  buildPacket(kBroadcastId, kBulkRead, p.data(), p.size(), out);
}

void buildStatus(std::uint8_t id, std::uint8_t error, const std::uint8_t* params, std::size_t n,
                 std::vector<std::uint8_t>& out)
{
  std::vector<std::uint8_t> p;
  p.reserve(n + 1);
  p.push_back(error);
  p.insert(p.end(), params, params + n);
  buildPacket(id, kStatus, p.data(), p.size(), out);
}

bool splitFastSync(const Packet& p, std::size_t length, std::vector<FastSyncSlot>& slots)
{
  slots.clear();
  // payload: ERR ID DATA [CRC ERR ID DATA]...; every slot but the last is followed by 2 CRC bytes.
  const std::size_t n = p.payload.size();
  if (p.instruction != kStatus || n < 2 + length || (n + 2) % (length + 4) != 0)
    return false;
  const std::size_t count = (n + 2) / (length + 4);
  for (std::size_t i = 0; i < count; ++i)
  {
    const std::uint8_t* s = p.payload.data() + i * (length + 4);
    slots.push_back({s[1], s[0], s + 2});
  }
  return true;
}

void PacketParser::feed(const std::uint8_t* data, std::size_t n)
{
  // Compact once the consumed prefix dominates, so the buffer does not grow without bound.
  if (start_ > 0 && start_ >= buf_.size() / 2)
  {
    buf_.erase(buf_.begin(), buf_.begin() + static_cast<std::ptrdiff_t>(start_));
    start_ = 0;
  }
  buf_.insert(buf_.end(), data, data + n);
}

void PacketParser::clear()
{
  buf_.clear();
  start_ = 0;
}

bool PacketParser::next(Packet& out)
{
  for (;;)
  {
    // Find FF FF FD 00.
    std::size_t i = start_;
    const std::size_t end = buf_.size();
    while (i + 4 <= end && !(buf_[i] == 0xFF && buf_[i + 1] == 0xFF && buf_[i + 2] == 0xFD && buf_[i + 3] == 0x00))
      ++i;
    if (i + 4 > end)
    {
      // Keep up to 3 trailing bytes that may start a header.
      std::size_t keep = start_;
      if (end >= 3 && end - 3 > keep)
        keep = end - 3;
      while (keep < end && buf_[keep] != 0xFF)
        ++keep;
      counters_.discarded_bytes += keep - start_;
      start_ = keep;
      return false;
    }
    counters_.discarded_bytes += i - start_;
    start_ = i;
    if (end - start_ < kHeaderSize)
      return false;
    const std::uint8_t* h = buf_.data() + start_;
    const std::size_t len = getU16(h + 5);
    if (len < 3 || len > kMaxPacketLength || h[4] == 0xFF || h[4] == 0xFD)
    {
      ++counters_.bad_length;
      ++counters_.discarded_bytes;
      ++start_;
      continue;
    }
    const std::size_t total = kHeaderSize + len;
    if (end - start_ < total)
      return false;
    const std::uint16_t crc = crc16(h, total - 2);
    if (crc != getU16(h + total - 2))
    {
      ++counters_.crc_errors;
      ++counters_.discarded_bytes;
      ++start_;
      continue;
    }
    out.id = h[4];
    out.instruction = h[7];
    out.payload.assign(h + 8, h + total - 2);
    if (!(out.instruction == kStatus && out.id == kBroadcastId))
      unstuff(out.payload);
    start_ += total;
    ++counters_.packets;
    return true;
  }
}
}  // namespace protocol
}  // namespace quadruped_dynamixel
