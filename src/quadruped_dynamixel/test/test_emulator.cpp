// The emulator core (no I/O): e-Manual replies, wire-time scheduling, control-table rules, faults.
#include "quadruped_dynamixel/bus_emulator.h"
#include "quadruped_dynamixel/protocol.h"
#include "quadruped_dynamixel/xm430.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace quadruped_dynamixel;
using namespace quadruped_dynamixel::protocol;
using Bytes = std::vector<std::uint8_t>;

namespace
{
std::unique_ptr<ServoMotionModel> modelAt(const std::vector<int>& ticks)
{
  FirstOrderServoModel::Options o;
  for (int t : ticks)
    o.initial.push_back((t - 2048) / xm430::kTicksPerRad);
  return std::make_unique<FirstOrderServoModel>(o);
}

Bytes drain(BusEmulator& e, double t)
{
  Bytes out;
  e.takeOutput(t, out);
  return out;
}
}  // namespace

TEST(Emulator, EmanualFastSyncReadReply)
{
  EmulatorOptions o;
  o.ids = {3, 7, 4};
  o.return_delay_units = 0;
  BusEmulator e(o, modelAt({166, 2079, 1023}));
  Bytes req;
  buildSyncRead(true, 132, 4, {3, 7, 4}, req);
  e.receive(req.data(), req.size(), 0.0);
  const Bytes got = drain(e, 1.0);
  const Bytes expected = {0xFF, 0xFF, 0xFD, 0x00, 0xFE, 0x19, 0x00, 0x55, 0x00, 0x03, 0xA6,
                          0x00, 0x00, 0x00, 0x84, 0x08, 0x00, 0x07, 0x1F, 0x08, 0x00, 0x00,
                          0x16, 0xCA, 0x00, 0x04, 0xFF, 0x03, 0x00, 0x00, 0xD1, 0x9E};
  EXPECT_EQ(got, expected);
}

TEST(Emulator, EmanualSyncReadRepliesAndWireTime)
{
  EmulatorOptions o;
  o.ids = {1, 2};
  o.baud = 1000000;
  o.return_delay_units = 0;
  BusEmulator e(o, modelAt({166, 2079}));
  Bytes req;
  buildSyncRead(false, 132, 4, {1, 2}, req);
  e.receive(req.data(), req.size(), 0.0);
  // Request 16 bytes + two 15-byte replies at 1 Mbps (10 us per byte): the first reply is complete at 310 us,
  // the second at 460 us, not before.
  EXPECT_TRUE(drain(e, 305e-6).empty());
  EXPECT_EQ(drain(e, 315e-6).size(), 15u);
  EXPECT_TRUE(drain(e, 455e-6).empty());
  const Bytes rest = drain(e, 465e-6);
  EXPECT_EQ(rest, (Bytes{0xFF, 0xFF, 0xFD, 0x00, 0x02, 0x08, 0x00, 0x55, 0x00, 0x1F, 0x08, 0x00, 0x00, 0xBA, 0xBE}));
}

TEST(Emulator, ReturnDelayAndUsbLatencyDelayReplies)
{
  EmulatorOptions o;
  o.ids = {1};
  o.return_delay_units = 250;  // 500 us
  o.usb_latency_timer = 0.001;
  BusEmulator e(o, modelAt({2048}));
  Bytes req;
  buildPing(1, req);
  e.receive(req.data(), req.size(), 0.0);
  // 100 us request, 500 us return delay, 140 us reply: complete at 740 us, then held by the latency timer
  // (1 ms from the reply's first byte) until 1.6 ms.
  EXPECT_TRUE(drain(e, 0.0015).empty());
  EXPECT_EQ(drain(e, 0.0017).size(), 14u);
}

TEST(Emulator, ControlTableRules)
{
  EmulatorOptions o;
  o.ids = {1};
  o.return_delay_units = 0;
  BusEmulator e(o, modelAt({2048}));
  PacketParser p;
  Packet pk;
  auto ask = [&](const Bytes& req) {
    e.receive(req.data(), req.size(), 0.0);
    const Bytes b = drain(e, 1.0);
    p.feed(b.data(), b.size());
    return p.next(pk);
  };
  Bytes req;
  const std::uint8_t one = 1, zero = 0;
  buildWrite(1, xm430::kTorqueEnable, &one, 1, req);
  ASSERT_TRUE(ask(req));
  EXPECT_EQ(pk.error(), 0);
  EXPECT_TRUE(e.torqueEnabled(1));
  buildWrite(1, xm430::kReturnDelayTime, &zero, 1, req);  // EEPROM locked while torque is on
  ASSERT_TRUE(ask(req));
  EXPECT_EQ(pk.error(), 0x07);
  e.setHardwareError(1, 0x04);
  EXPECT_FALSE(e.torqueEnabled(1));
  buildRead(1, xm430::kHardwareErrorStatus, 1, req);
  ASSERT_TRUE(ask(req));
  EXPECT_EQ(pk.error(), kAlertBit);
  EXPECT_EQ(pk.payload[1], 0x04);
  buildReboot(1, req);
  ASSERT_TRUE(ask(req));
  EXPECT_EQ(e.reg1(1, xm430::kHardwareErrorStatus), 0);
  // New ID and baud: the servo then answers only there.
  const std::uint8_t id9 = 9, baud3m = 5;
  buildWrite(1, xm430::kId, &id9, 1, req);
  ASSERT_TRUE(ask(req));
  buildWrite(9, xm430::kBaudRate, &baud3m, 1, req);
  ASSERT_TRUE(ask(req));
  EXPECT_EQ(e.baudOf(9), 3000000);
  buildPing(9, req);
  e.receive(req.data(), req.size(), 0.0, 1000000);
  EXPECT_TRUE(drain(e, 1.0).empty());
  EXPECT_EQ(e.counters().wrong_baud, 1u);
  e.receive(req.data(), req.size(), 0.0, 3000000);
  EXPECT_EQ(drain(e, 1.0).size(), 14u);
}

TEST(Emulator, SilentAndCorruptFaults)
{
  EmulatorOptions o;
  o.ids = {1, 2, 3};
  o.return_delay_units = 0;
  BusEmulator e(o, modelAt({2048, 2048, 2048}));
  e.setSilent(2, true);
  Bytes req;
  buildSyncRead(false, 132, 4, {1, 2, 3}, req);
  e.receive(req.data(), req.size(), 0.0);
  PacketParser p;
  Bytes b = drain(e, 1.0);
  p.feed(b.data(), b.size());
  Packet pk;
  std::vector<int> ids;
  while (p.next(pk))
    ids.push_back(pk.id);
  EXPECT_EQ(ids, (std::vector<int>{1, 3}));
  EmulatorFaults f;
  f.corrupt = 1.0;
  e.setFaults(f);
  e.receive(req.data(), req.size(), 2.0);
  b = drain(e, 3.0);
  p.feed(b.data(), b.size());
  // Neither corrupted packet passes (a flipped LEN byte shows as a length error or a wait for more bytes).
  EXPECT_FALSE(p.next(pk));
  EXPECT_GE(p.counters().crc_errors + p.counters().bad_length, 1u);
}

TEST(ServoModel, FirstOrderSaturatesAtNoLoadSpeed)
{
  FirstOrderServoModel::Options o;
  o.initial = {0.0};
  FirstOrderServoModel m(o);
  std::vector<ServoOutput> out(1);
  m.reset(out);
  std::vector<ServoInput> in(1);
  in[0].torque_enabled = true;
  in[0].goal = 2.0;
  m.step(0.001, in, out);
  EXPECT_NEAR(out[0].velocity, 8.06, 1e-9);
  for (int i = 0; i < 2000; ++i)
    m.step(0.001, in, out);
  EXPECT_NEAR(out[0].position, 2.0, 1e-6);
  in[0].profile_velocity = 0.5;
  in[0].goal = 0.0;
  m.step(0.001, in, out);
  EXPECT_NEAR(out[0].velocity, -0.5, 1e-9);
  in[0].torque_enabled = false;
  const double before = out[0].position;
  m.step(0.001, in, out);
  EXPECT_EQ(out[0].position, before);
}
