// Bus master and driver core against the emulator in-process over a real pseudo-terminal.
#include "quadruped_dynamixel/bus.h"
#include "quadruped_dynamixel/bus_emulator.h"
#include "quadruped_dynamixel/driver.h"
#include "quadruped_dynamixel/serial_port.h"
#include "quadruped_dynamixel/xm430.h"
#include "test_util.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <memory>
#include <thread>

using namespace quadruped_dynamixel;

namespace
{
// Reply allowance for a loaded test machine (the logic is tested, not the timing; bench_bus measures that).
BusOptions testBus()
{
  BusOptions b;
  b.latency = 0.05;
  return b;
}

// The emulator thread may not have run yet on a loaded machine: wait until servo 1 answers (at most ~10 s).
void warmUp(Bus& bus)
{
  std::uint16_t m;
  std::uint8_t fw, err;
  for (int i = 0; i < 200 && bus.ping(1, &m, &fw, &err) != Result::kOk; ++i)
  {
  }
}

struct Rig
{
  explicit Rig(EmulatorOptions eo = EmulatorOptions(), const DriverConfig* cfg = nullptr)
    : emu(eo, test::model()), port(emu.slavePath(), eo.baud), bus(port, testBus())
  {
    DriverConfig c;
    if (cfg)
      c = *cfg;
    c.joints = test::mapping();
    driver = std::make_unique<Driver>(bus, c);
    warmUp(bus);
  }
  PtyBusEmulator emu;
  SerialPort port;
  Bus bus;
  std::unique_ptr<Driver> driver;
  // A ping round trip: every byte written before it has been handled by the emulator.
  void flush()
  {
    std::uint16_t m;
    std::uint8_t fw, err;
    bus.ping(1, &m, &fw, &err);
  }
  template <typename F>
  auto emuState(F&& f)
  {
    flush();
    return emu.with(f);
  }
};

EmulatorOptions fastBus()
{
  EmulatorOptions o;
  o.baud = 3000000;
  return o;
}
}  // namespace

TEST(BusOverPty, PingReadWriteSyncReadFast)
{
  Rig r(fastBus());
  std::uint16_t model = 0;
  std::uint8_t fw = 0, err = 0;
  ASSERT_EQ(r.bus.ping(5, &model, &fw, &err), Result::kOk);
  EXPECT_EQ(model, xm430::kModelNumberW210);
  EXPECT_EQ(r.bus.ping(40, &model, &fw, &err), Result::kTimeout);
  // Factory Return Delay Time is 500 us per servo; the bus options assume 0 as after start-up.
  for (std::uint8_t id = 1; id <= 12; ++id)
    ASSERT_EQ(r.bus.write1(id, xm430::kReturnDelayTime, 0, &err), Result::kOk);
  std::vector<std::uint8_t> data;
  ASSERT_EQ(r.bus.read(5, xm430::kReturnDelayTime, 1, data, &err), Result::kOk);
  EXPECT_EQ(data[0], 0);
  std::vector<ServoReply> replies;
  const std::vector<std::uint8_t> ids = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12};
  for (bool fast : {false, true})
  {
    EXPECT_EQ(r.bus.syncRead(fast, xm430::kPresentPosition, 4, ids, replies), 12u);
    const double q = (static_cast<std::int32_t>(protocol::getU32(replies[2].data.data())) - 2048) / xm430::kTicksPerRad;
    EXPECT_NEAR(q, test::initialServoPositions()[2], 1e-3);
  }
  std::vector<protocol::BulkReadItem> items = {{1, xm430::kPresentInputVoltage, 3}, {2, xm430::kPresentTemperature, 1}};
  EXPECT_EQ(r.bus.bulkRead(items, replies), 2u);
  EXPECT_EQ(protocol::getU16(replies[0].data.data()), 120);
  EXPECT_EQ(replies[1].data[0], 35);
}

TEST(DriverOverPty, StartMovesSmoothlyThenFollows)
{
  Rig r(fastBus());
  r.driver->start(0.0);
  EXPECT_EQ(r.driver->state(), DriverState::kHolding);
  for (int id = 1; id <= 12; ++id)
  {
    EXPECT_EQ(r.emuState([&](BusEmulator& e) {
      return e.reg1(id, xm430::kReturnDelayTime);
    }),
              0);
    EXPECT_TRUE(r.emuState([&](BusEmulator& e) {
      return e.torqueEnabled(id);
    }));
  }
  // Holding: the goals are the present positions (no jump when the torque came on).
  const double start_knee = r.driver->joints()[2].position;
  EXPECT_NEAR(start_knee, -1.2, 1e-3);
  EXPECT_NEAR(r.emuState([](BusEmulator& e) {
    return e.goalPosition(3);
  }),
              -1.2, 1e-3);
  std::vector<double> cmd(12, 0.0);
  cmd[2] = cmd[5] = cmd[8] = cmd[11] = -0.8;  // knees
  r.driver->cycle(0.01, cmd.data());
  EXPECT_EQ(r.driver->state(), DriverState::kMovingToStart);
  const std::uint32_t profile = r.emuState([](BusEmulator& e) {
    return e.profileVelocity(3);
  });
  EXPECT_EQ(profile, profileVelocityUnits(r.driver->config().startup_velocity));
  double t = 0.01;
  for (int i = 0; i < 5000 && r.driver->state() == DriverState::kMovingToStart; ++i)
    r.driver->cycle(t += 0.0033, cmd.data());
  EXPECT_EQ(r.driver->state(), DriverState::kRunning);
  EXPECT_NEAR(r.driver->joints()[2].position, -0.8, 0.04);
  EXPECT_EQ(r.emuState([](BusEmulator& e) {
    return e.profileVelocity(3);
  }),
            0u);  // cleared for walking
  // Walking: commands reach the servos (direction -1 joint included), clamped to the limits.
  cmd[1] = 0.3;
  cmd[0] = 5.0;  // beyond the hip-roll limit 0.6
  cmd[4] = std::nan("");
  r.driver->cycle(t += 0.0033, cmd.data());
  EXPECT_NEAR(r.emuState([](BusEmulator& e) {
    return e.goalPosition(2);
  }),
              -0.3, 1e-3);
  EXPECT_NEAR(r.emuState([](BusEmulator& e) {
    return e.goalPosition(1);
  }),
              0.6, 1e-3);
  EXPECT_EQ(r.driver->counters().bad_commands, 1u);
  EXPECT_GE(r.driver->counters().clamped, 1u);
  r.driver->torqueOffAll();
  EXPECT_FALSE(r.emuState([](BusEmulator& e) {
    return e.torqueEnabled(7);
  }));
}

TEST(DriverOverPty, MissingIdNamesTheJoint)
{
  EmulatorOptions o = fastBus();
  o.ids = {1, 2, 3, 4, 5, 6, 8, 9, 10, 11, 12};  // ID 7 (br_hip_roll) absent
  PtyBusEmulator emu(o, test::model());
  SerialPort port(emu.slavePath(), o.baud);
  Bus bus(port, testBus());
  warmUp(bus);
  DriverConfig c;
  c.joints = test::mapping();
  Driver d(bus, c);
  try
  {
    d.start(0.0);
    FAIL() << "start-up must fail";
  }
  catch (const std::runtime_error& e)
  {
    EXPECT_NE(std::string(e.what()).find("br_hip_roll (ID 7)"), std::string::npos) << e.what();
  }
}

TEST(DriverOverPty, SilentServoIsLostAndStopsSafely)
{
  Rig r(fastBus());
  r.driver->start(0.0);
  std::vector<double> cmd(12, 0.0);
  cmd[2] = cmd[5] = cmd[8] = cmd[11] = -1.2;
  double t = 0;
  for (int i = 0; i < 20; ++i)
    r.driver->cycle(t += 0.0033, cmd.data());
  r.emu.with([](BusEmulator& e) {
    e.setSilent(4, true);
    return 0;
  });
  for (int i = 0; i < 15; ++i)
    r.driver->cycle(t += 0.0033, cmd.data());
  EXPECT_TRUE(r.driver->joints()[3].lost);
  EXPECT_NE(r.driver->fault().find("fl_hip_roll (ID 4)"), std::string::npos);
  EXPECT_EQ(r.driver->state(), DriverState::kHoldStop);  // default: hold
  EXPECT_TRUE(r.emuState([](BusEmulator& e) {
    return e.torqueEnabled(1);
  }));
  // Commands are ignored while stopped: the goal stays where the stop put it.
  const double held = r.emuState([](BusEmulator& e) {
    return e.goalPosition(2);
  });
  cmd[1] = 1.0;
  r.driver->cycle(t += 0.0033, cmd.data());
  EXPECT_EQ(r.emuState([](BusEmulator& e) {
    return e.goalPosition(2);
  }),
            held);
  // Torque cannot come back while the servo is silent.
  std::string why;
  EXPECT_FALSE(r.driver->setTorque(true, t, &why));
  EXPECT_NE(why.find("ID 4"), std::string::npos);
}

TEST(DriverOverPty, TorqueOffStopMode)
{
  DriverConfig c;
  c.lost_servo_stop = StopMode::kTorqueOff;
  Rig r(fastBus(), &c);
  r.driver->start(0.0);
  r.emu.with([](BusEmulator& e) {
    e.setSilent(9, true);
    return 0;
  });
  double t = 0;
  for (int i = 0; i < 15; ++i)
    r.driver->cycle(t += 0.0033, nullptr);
  EXPECT_EQ(r.driver->state(), DriverState::kStopped);
  EXPECT_FALSE(r.emuState([](BusEmulator& e) {
    return e.torqueEnabled(1);
  }));
}

TEST(DriverOverPty, CorruptRepliesAreRetriedAndCounted)
{
  Rig r(fastBus());
  r.driver->start(0.0);
  EmulatorFaults f;
  f.corrupt = 0.02;  // per servo reply
  f.drop = 0.01;
  r.emu.with([&](BusEmulator& e) {
    e.setFaults(f);
    return 0;
  });
  double t = 0;
  int complete = 0;
  for (int i = 0; i < 300; ++i)
    complete += r.driver->cycle(t += 0.0033, nullptr).all_answered ? 1 : 0;
  EXPECT_GT(r.bus.counters().corrupt + r.bus.counters().timeouts, 0u);
  EXPECT_GT(r.bus.counters().retries, 0u);
  EXPECT_GT(complete, 270);  // retries within the cycle recover almost every cycle
  for (const auto& j : r.driver->joints())
    EXPECT_FALSE(j.lost);
}

TEST(DriverOverPty, LowVoltageSitsDownThenTorqueOff)
{
  Rig r(fastBus());
  r.driver->start(0.0);
  std::vector<double> cmd(12, 0.0);
  double t = 0;
  r.driver->cycle(t += 0.0033, cmd.data());
  r.emu.with([](BusEmulator& e) {
    e.setVoltage(9.8);
    return 0;
  });
  int requests = 0;
  bool torque_off_before_request = false;
  for (int i = 0; i < 1200 && r.driver->torqueOn(); ++i)
  {
    const CycleResult& res = r.driver->cycle(t += 0.0033, cmd.data());
    requests += res.request_sit_down ? 1 : 0;
    torque_off_before_request = torque_off_before_request || (requests == 0 && !r.driver->torqueOn());
  }
  EXPECT_EQ(requests, 1);
  EXPECT_FALSE(torque_off_before_request);
  EXPECT_FALSE(r.driver->torqueOn());
  EXPECT_FALSE(r.emuState([](BusEmulator& e) {
    return e.torqueEnabled(12);
  }));
  EXPECT_NE(r.driver->fault().find("V below"), std::string::npos);
}

TEST(DriverOverPty, EstopHoldsThenTorqueOffAndRecovers)
{
  Rig r(fastBus());
  r.driver->start(0.0);
  std::vector<double> cmd(12, 0.0);
  double t = 0;
  r.driver->cycle(t += 0.0033, cmd.data());
  r.driver->setEstop(true, t);
  EXPECT_EQ(r.driver->state(), DriverState::kHoldStop);
  r.driver->cycle(t += 0.1, cmd.data());
  EXPECT_TRUE(r.driver->torqueOn());
  r.driver->cycle(t += 0.5, cmd.data());
  EXPECT_FALSE(r.driver->torqueOn());
  r.driver->setEstop(false, t);
  EXPECT_TRUE(r.driver->torqueOn());
  EXPECT_EQ(r.driver->state(), DriverState::kHolding);
}

TEST(DriverOverPty, HardwareErrorIsReported)
{
  Rig r(fastBus());
  r.driver->start(0.0);
  r.emu.with([](BusEmulator& e) {
    e.setHardwareError(6, 0x04);
    return 0;
  });
  double t = 0;
  for (int i = 0; i < 3; ++i)
    r.driver->cycle(t += 0.0033, nullptr);
  EXPECT_EQ(r.driver->joints()[5].hw_error, 0x04);
  EXPECT_NE(r.driver->fault().find("overheating"), std::string::npos);
  EXPECT_FALSE(r.driver->torqueOn());
}

TEST(BusOverPty, LateReplyTimesOutAndIsNotTakenForTheNext)
{
  Rig r(fastBus());
  std::uint16_t model = 0;
  std::uint8_t fw = 0, err = 0;
  for (std::uint8_t id = 1; id <= 12; ++id)
    ASSERT_EQ(r.bus.write1(id, xm430::kReturnDelayTime, 0, &err), Result::kOk);
  EmulatorFaults f;
  f.late = 1.0;
  f.late_by = 0.1;  // far beyond the 50 ms test allowance
  r.emu.with([&](BusEmulator& e) {
    e.setFaults(f);
    return 0;
  });
  r.bus.options().retries = 0;
  std::vector<std::uint8_t> data;
  EXPECT_EQ(r.bus.read(3, xm430::kPresentPosition, 4, data, &err), Result::kTimeout);
  r.emu.with([](BusEmulator& e) {
    e.setFaults(EmulatorFaults());
    return 0;
  });
  // The late Present Position reply arrives during this exchange: it must not be taken for the Model Number.
  std::this_thread::sleep_for(std::chrono::milliseconds(90));
  ASSERT_EQ(r.bus.read(3, xm430::kModelNumber, 2, data, &err), Result::kOk);
  EXPECT_EQ(protocol::getU16(data.data()), xm430::kModelNumberW210);
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ASSERT_EQ(r.bus.ping(3, &model, &fw, &err), Result::kOk);
  EXPECT_EQ(model, xm430::kModelNumberW210);
  EXPECT_GE(r.bus.counters().timeouts, 1u);
}
