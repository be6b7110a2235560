// Register encodings of the MPU-9250 + AK8963 shared by the driver (mpu9250.cpp) and the simulated
// register map (simulated_mpu9250.cpp). Private to quadruped_attitude (not installed).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>

namespace quadruped_attitude
{
namespace mpu9250_encoding
{
constexpr double kStandardGravity = 9.80665;  // [m/s^2] the chip's "g"
constexpr double kTempSensitivity = 333.87;   // [LSB/deg C] datasheet, room-temperature offset 0
constexpr double kTempOffset = 21.0;          // [deg C]
constexpr double kMag16BitTesla = 0.15e-6;    // [T/LSB] AK8963 16-bit output
constexpr double kMag14BitTesla = 0.6e-6;     // [T/LSB] AK8963 14-bit output

// DLPF_CFG 1..6: gyro bandwidth [Hz], gyro delay [s]; the accelerometer gets the same index
// (A_DLPF_CFG 1..6: 218, 99, 45, 21, 10, 5 Hz).
struct Dlpf
{
  int hz;
  uint8_t cfg;
  double delay;
};
constexpr Dlpf kDlpf[] = {{184, 1, 2.9e-3}, {92, 2, 3.9e-3},   {41, 3, 5.9e-3},
                          {20, 4, 9.9e-3},  {10, 5, 17.85e-3}, {5, 6, 33.48e-3}};

inline std::string hex(unsigned v)
{
  char b[8];
  std::snprintf(b, sizeof(b), "0x%02X", v & 0xFFu);
  return b;
}

inline int16_t be16(const uint8_t* p)
{
  return static_cast<int16_t>(static_cast<uint16_t>(p[0]) << 8 | p[1]);
}

inline int16_t le16(const uint8_t* p)
{
  return static_cast<int16_t>(static_cast<uint16_t>(p[1]) << 8 | p[0]);
}

inline double asaFactor(uint8_t asa)
{
  // AK8963 datasheet 8.3.11: Hadj = H * ((ASA - 128) * 0.5 / 128 + 1).
  return (static_cast<double>(asa) - 128.0) * 0.5 / 128.0 + 1.0;
}

inline int16_t saturate16(double v)
{
  return static_cast<int16_t>(std::max(-32768.0, std::min(32767.0, std::round(v))));
}

inline void putBe16(uint8_t* p, int16_t v)
{
  p[0] = static_cast<uint8_t>(static_cast<uint16_t>(v) >> 8);
  p[1] = static_cast<uint8_t>(static_cast<uint16_t>(v) & 0xFF);
}

inline void putLe16(uint8_t* p, int16_t v)
{
  p[0] = static_cast<uint8_t>(static_cast<uint16_t>(v) & 0xFF);
  p[1] = static_cast<uint8_t>(static_cast<uint16_t>(v) >> 8);
}

inline double accelLsbPerG(uint8_t accel_config)
{
  return 16384.0 / static_cast<double>(1 << ((accel_config >> 3) & 3));
}

inline double gyroLsbPerDps(uint8_t gyro_config)
{
  static const double lsb[] = {131.0, 65.5, 32.8, 16.4};
  return lsb[(gyro_config >> 3) & 3];
}
}  // namespace mpu9250_encoding
}  // namespace quadruped_attitude
