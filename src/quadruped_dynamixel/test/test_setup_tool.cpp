// dynamixel_setup end to end: a factory-new servo (ID 1, 57600) on the emulator gets the mapping's ID and baud.
#include "quadruped_dynamixel/bus_emulator.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <memory>
#include <string>

using namespace quadruped_dynamixel;

TEST(SetupTool, AssignsIdAndBaudToAFactoryServo)
{
  EmulatorOptions o;
  o.ids = {1};
  o.baud = 57600;
  PtyBusEmulator emu(o, std::make_unique<FirstOrderServoModel>(FirstOrderServoModel::Options()));
  // Generous timeouts: a loaded test machine; two rates only, to keep the scan short.
  const std::string cmd = std::string(SETUP_TOOL) + " assign --port " + emu.slavePath() +
                          " --id 7 --baud 3000000 --bauds 57600,3000000 --timeout-margin 0.01";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  EXPECT_EQ(emu.with([](BusEmulator& e) {
    return e.ids();
  }),
            std::vector<int>{7});
  EXPECT_EQ(emu.with([](BusEmulator& e) {
    return e.baudOf(7);
  }),
            3000000);
  EXPECT_EQ(emu.with([](BusEmulator& e) {
    return e.reg1(7, 9);
  }),
            0);  // Return Delay Time 0
  // Two servos on the bus: assign refuses (it cannot know which one is new).
  EmulatorOptions two;
  two.ids = {1, 2};
  two.baud = 57600;
  PtyBusEmulator emu2(two, std::make_unique<FirstOrderServoModel>(FirstOrderServoModel::Options()));
  const std::string cmd2 = std::string(SETUP_TOOL) + " assign --port " + emu2.slavePath() +
                           " --id 7 --baud 3000000 --bauds 57600 --timeout-margin 0.01";
  EXPECT_NE(std::system(cmd2.c_str()), 0);
  EXPECT_EQ(emu2.with([](BusEmulator& e) {
    return e.ids();
  }),
            (std::vector<int>{1, 2}));
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
