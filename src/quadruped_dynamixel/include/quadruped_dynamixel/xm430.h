// XM430-W210 control table (e-Manual, firmware >= 45) and unit conversions (ROS-free).
#pragma once

#include <cmath>
#include <cstdint>

namespace quadruped_dynamixel
{
namespace xm430
{
constexpr std::uint16_t kModelNumberW210 = 1030;
// Addresses (size in bytes).
constexpr std::uint16_t kModelNumber = 0;            // 2
constexpr std::uint16_t kFirmwareVersion = 6;        // 1
constexpr std::uint16_t kId = 7;                     // 1
constexpr std::uint16_t kBaudRate = 8;               // 1
constexpr std::uint16_t kReturnDelayTime = 9;        // 1, 2 us/unit
constexpr std::uint16_t kOperatingMode = 11;         // 1, 3 = position control
constexpr std::uint16_t kTorqueEnable = 64;          // 1
constexpr std::uint16_t kHardwareErrorStatus = 70;   // 1
constexpr std::uint16_t kPositionDGain = 80;         // 2
constexpr std::uint16_t kPositionIGain = 82;         // 2
constexpr std::uint16_t kPositionPGain = 84;         // 2
constexpr std::uint16_t kProfileAcceleration = 108;  // 4
constexpr std::uint16_t kProfileVelocity = 112;      // 4, 0.229 rpm/unit, 0 = no profile
constexpr std::uint16_t kGoalPosition = 116;         // 4
constexpr std::uint16_t kPresentCurrent = 126;       // 2, signed, 2.69 mA/unit
constexpr std::uint16_t kPresentVelocity = 128;      // 4, signed, 0.229 rpm/unit
constexpr std::uint16_t kPresentPosition = 132;      // 4, signed, 4096/rev
constexpr std::uint16_t kPresentInputVoltage = 144;  // 2, 0.1 V
constexpr std::uint16_t kPresentTemperature = 146;   // 1, deg C
constexpr std::uint16_t kControlTableSize = 662;

// Current, velocity and position are contiguous: one 10-byte read per servo per cycle.
constexpr std::uint16_t kStateAddress = kPresentCurrent;
constexpr std::uint16_t kStateLength = 10;

constexpr std::uint8_t kOperatingModePosition = 3;
constexpr std::int32_t kCentreTicks = 2048;
constexpr double kTicksPerRad = 4096.0 / (2.0 * M_PI);
constexpr double kRadPerSecPerVelUnit = 0.229 * 2.0 * M_PI / 60.0;  // 0.02398 rad/s
constexpr double kAmpsPerCurrentUnit = 2.69e-3;
// Torque constant from the datasheet's stall point at 12 V: 3.0 N m at 2.3 A -> 1.304 N m/A.
// It is the slope through the origin (no-load current and friction neglected): good to ~10 %.
constexpr double kTorqueConstant = 3.0 / 2.3;              // [N m / A]
constexpr double kNoLoadSpeed = 77.0 * 2.0 * M_PI / 60.0;  // 8.06 rad/s at 12 V

// Baud Rate register (address 8) values <-> bit rate.
inline int baudFromRegister(std::uint8_t v)
{
  static const int table[] = {9600, 57600, 115200, 1000000, 2000000, 3000000, 4000000, 4500000};
  return v < 8 ? table[v] : 0;
}
inline int registerFromBaud(int baud)
{
  for (std::uint8_t v = 0; v < 8; ++v)
    if (baudFromRegister(v) == baud)
      return v;
  return -1;
}
}  // namespace xm430
}  // namespace quadruped_dynamixel
