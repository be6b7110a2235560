// Protocol 2.0 packets against the e-Manual's examples (docs/en/dxl/protocol2.md), CRC, stuffing, parsing.
#include "quadruped_dynamixel/protocol.h"

#include <gtest/gtest.h>

#include <vector>

using namespace quadruped_dynamixel::protocol;
using Bytes = std::vector<std::uint8_t>;

namespace
{
Packet parseOne(const Bytes& b)
{
  PacketParser p;
  p.feed(b.data(), b.size());
  Packet pk;
  EXPECT_TRUE(p.next(pk));
  return pk;
}
}  // namespace

TEST(Crc, EmanualPingAndKnownValue)
{
  const Bytes ping = {0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x03, 0x00, 0x01};
  EXPECT_EQ(crc16(ping.data(), ping.size()), 0x4E19);
  // Continuation equals one pass.
  EXPECT_EQ(crc16(ping.data() + 4, 4, crc16(ping.data(), 4)), 0x4E19);
}

TEST(Build, EmanualInstructionPackets)
{
  Bytes out;
  buildPing(1, out);
  EXPECT_EQ(out, (Bytes{0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x03, 0x00, 0x01, 0x19, 0x4E}));
  buildPing(kBroadcastId, out);
  EXPECT_EQ(out, (Bytes{0xFF, 0xFF, 0xFD, 0x00, 0xFE, 0x03, 0x00, 0x01, 0x31, 0x42}));
  buildRead(1, 132, 4, out);
  EXPECT_EQ(out, (Bytes{0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x07, 0x00, 0x02, 0x84, 0x00, 0x04, 0x00, 0x1D, 0x15}));
  const std::uint8_t goal[4] = {0x00, 0x02, 0x00, 0x00};
  buildWrite(1, 116, goal, 4, out);
  EXPECT_EQ(out,
            (Bytes{0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x09, 0x00, 0x03, 0x74, 0x00, 0x00, 0x02, 0x00, 0x00, 0xCA, 0x89}));
  buildReboot(1, out);
  EXPECT_EQ(out, (Bytes{0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x03, 0x00, 0x08, 0x2F, 0x4E}));
  buildSyncRead(false, 132, 4, {1, 2}, out);
  EXPECT_EQ(out,
            (Bytes{0xFF, 0xFF, 0xFD, 0x00, 0xFE, 0x09, 0x00, 0x82, 0x84, 0x00, 0x04, 0x00, 0x01, 0x02, 0xCE, 0xFA}));
  const std::uint8_t goals[8] = {0x96, 0, 0, 0, 0xAA, 0, 0, 0};
  buildSyncWrite(116, 4, {1, 2}, goals, out);
  EXPECT_EQ(out, (Bytes{0xFF, 0xFF, 0xFD, 0x00, 0xFE, 0x11, 0x00, 0x83, 0x74, 0x00, 0x04, 0x00,
                        0x01, 0x96, 0x00, 0x00, 0x00, 0x02, 0xAA, 0x00, 0x00, 0x00, 0x82, 0x87}));
  buildSyncRead(true, 132, 4, {3, 7, 4}, out);
  EXPECT_EQ(out, (Bytes{0xFF, 0xFF, 0xFD, 0x00, 0xFE, 0x0A, 0x00, 0x8A, 0x84, 0x00, 0x04, 0x00, 0x03, 0x07, 0x04, 0x20,
                        0xF2}));
  buildBulkRead({{1, 144, 2}, {2, 146, 1}}, out);
  EXPECT_EQ(out, (Bytes{0xFF, 0xFF, 0xFD, 0x00, 0xFE, 0x0D, 0x00, 0x92, 0x01, 0x90,
                        0x00, 0x02, 0x00, 0x02, 0x92, 0x00, 0x01, 0x00, 0x1A, 0x05}));
}

TEST(Build, EmanualStatusPackets)
{
  Bytes out;
  const std::uint8_t ping[3] = {0x06, 0x04, 0x26};
  buildStatus(1, 0, ping, 3, out);
  EXPECT_EQ(out, (Bytes{0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x07, 0x00, 0x55, 0x00, 0x06, 0x04, 0x26, 0x65, 0x5D}));
  buildStatus(2, 0, ping, 3, out);
  EXPECT_EQ(out, (Bytes{0xFF, 0xFF, 0xFD, 0x00, 0x02, 0x07, 0x00, 0x55, 0x00, 0x06, 0x04, 0x26, 0x6F, 0x6D}));
  const std::uint8_t pos[4] = {0xA6, 0, 0, 0};
  buildStatus(1, 0, pos, 4, out);
  EXPECT_EQ(out, (Bytes{0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x08, 0x00, 0x55, 0x00, 0xA6, 0x00, 0x00, 0x00, 0x8C, 0xC0}));
  const std::uint8_t pos2[4] = {0x1F, 0x08, 0, 0};
  buildStatus(2, 0, pos2, 4, out);
  EXPECT_EQ(out, (Bytes{0xFF, 0xFF, 0xFD, 0x00, 0x02, 0x08, 0x00, 0x55, 0x00, 0x1F, 0x08, 0x00, 0x00, 0xBA, 0xBE}));
  buildStatus(1, 0, nullptr, 0, out);
  EXPECT_EQ(out, (Bytes{0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x04, 0x00, 0x55, 0x00, 0xA1, 0x0C}));
  const std::uint8_t volt[2] = {0x77, 0x00};
  buildStatus(1, 0, volt, 2, out);
  EXPECT_EQ(out, (Bytes{0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x06, 0x00, 0x55, 0x00, 0x77, 0x00, 0xC3, 0x69}));
}

TEST(Parse, EmanualStatus)
{
  const Packet p = parseOne({0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x07, 0x00, 0x55, 0x00, 0x06, 0x04, 0x26, 0x65, 0x5D});
  EXPECT_EQ(p.id, 1);
  EXPECT_EQ(p.instruction, kStatus);
  EXPECT_EQ(p.error(), 0);
  EXPECT_EQ(p.payload, (Bytes{0x00, 0x06, 0x04, 0x26}));
  EXPECT_EQ(getU16(p.payload.data() + 1), 1030);  // XM430-W210
}

// e-Manual Fast Sync Read example: IDs 3, 7, 4 at positions 166, 2079, 1023 (one packet, no stuffing).
const Bytes kFastSyncReply = {0xFF, 0xFF, 0xFD, 0x00, 0xFE, 0x19, 0x00, 0x55, 0x00, 0x03, 0xA6,
                              0x00, 0x00, 0x00, 0x84, 0x08, 0x00, 0x07, 0x1F, 0x08, 0x00, 0x00,
                              0x16, 0xCA, 0x00, 0x04, 0xFF, 0x03, 0x00, 0x00, 0xD1, 0x9E};

TEST(Parse, EmanualFastSyncReadStatus)
{
  const Packet p = parseOne(kFastSyncReply);
  std::vector<FastSyncSlot> slots;
  ASSERT_TRUE(splitFastSync(p, 4, slots));
  ASSERT_EQ(slots.size(), 3u);
  EXPECT_EQ(slots[0].id, 3);
  EXPECT_EQ(getU32(slots[0].data), 166u);
  EXPECT_EQ(slots[1].id, 7);
  EXPECT_EQ(getU32(slots[1].data), 2079u);
  EXPECT_EQ(slots[2].id, 4);
  EXPECT_EQ(getU32(slots[2].data), 1023u);
  EXPECT_EQ(kFastSyncReply.size(), fastSyncReplySize(3, 4));
  // The per-servo CRCs are the running CRC of the packet so far (what the emulator sends).
  EXPECT_EQ(crc16(kFastSyncReply.data(), 14), 0x0884);
  EXPECT_EQ(crc16(kFastSyncReply.data(), 22), 0xCA16);
  EXPECT_FALSE(splitFastSync(p, 3, slots));  // wrong slot size
}

TEST(Stuffing, RoundTripAndLength)
{
  const Bytes raw = {0x01, 0xFF, 0xFF, 0xFD, 0x02, 0xFF, 0xFF, 0xFD, 0xFD, 0xFF};
  Bytes st;
  stuff(raw.data(), raw.size(), st);
  EXPECT_EQ(st, (Bytes{0x01, 0xFF, 0xFF, 0xFD, 0xFD, 0x02, 0xFF, 0xFF, 0xFD, 0xFD, 0xFD, 0xFF}));
  Bytes back = st;
  unstuff(back);
  EXPECT_EQ(back, raw);
  // A write whose data contains FF FF FD: LEN counts the stuffing byte, the parser returns the original.
  const std::uint8_t data[4] = {0xFF, 0xFF, 0xFD, 0x00};
  Bytes pkt;
  buildWrite(5, 116, data, 4, pkt);
  EXPECT_EQ(getU16(pkt.data() + 5), 3 + 2 + 4 + 1);
  const Packet p = parseOne(pkt);
  EXPECT_EQ(p.payload, (Bytes{0x74, 0x00, 0xFF, 0xFF, 0xFD, 0x00}));
}

TEST(Parse, CorruptedTruncatedInterleaved)
{
  Bytes a, b;
  const std::uint8_t pos[4] = {0xA6, 0, 0, 0};
  buildStatus(1, 0, pos, 4, a);
  buildStatus(2, 0x80, pos, 4, b);
  // Garbage, a corrupted copy of a, a partial header, then a and b split over feeds.
  Bytes bad = a;
  bad[10] ^= 0x01;
  Bytes stream = {0x00, 0xFF, 0x13, 0xFF, 0xFF};
  stream.insert(stream.end(), bad.begin(), bad.end());
  stream.insert(stream.end(), {0xFF, 0xFF, 0xFD});
  stream.insert(stream.end(), a.begin(), a.end());
  stream.insert(stream.end(), b.begin(), b.end());
  PacketParser p;
  Packet pk;
  std::vector<int> ids;
  for (std::size_t i = 0; i < stream.size(); i += 3)
  {
    p.feed(stream.data() + i, std::min<std::size_t>(3, stream.size() - i));
    while (p.next(pk))
      ids.push_back(pk.id);
  }
  EXPECT_EQ(ids, (std::vector<int>{1, 2}));
  EXPECT_EQ(p.counters().crc_errors, 1u);
  EXPECT_EQ(pk.error() & kAlertBit, kAlertBit);
  // Truncated: nothing until the rest arrives.
  PacketParser q;
  q.feed(a.data(), a.size() - 1);
  EXPECT_FALSE(q.next(pk));
  q.feed(a.data() + a.size() - 1, 1);
  EXPECT_TRUE(q.next(pk));
  // Impossible length is skipped, the next packet still parses.
  PacketParser r;
  Bytes junk = {0xFF, 0xFF, 0xFD, 0x00, 0x01, 0xFF, 0xFF};
  junk.insert(junk.end(), a.begin(), a.end());
  r.feed(junk.data(), junk.size());
  EXPECT_TRUE(r.next(pk));
  EXPECT_EQ(pk.id, 1);
  EXPECT_EQ(r.counters().bad_length, 1u);
}

TEST(Names, Errors)
{
  EXPECT_EQ(statusErrorName(0), "ok");
  EXPECT_EQ(statusErrorName(0x83), "crc error, hardware alert");
  EXPECT_EQ(hardwareErrorName(0x05), "input voltage, overheating");
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
