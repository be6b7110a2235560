// Unit tests of the MPU-9250 driver core against hand-computed registers and the simulated map.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "quadruped_attitude/calibration.h"
#include "quadruped_attitude/linux_i2c.h"
#include "quadruped_attitude/mpu9250.h"
#include "quadruped_attitude/simulated_mpu9250.h"

using namespace quadruped_attitude;

namespace
{
constexpr double kG = 9.80665;
constexpr double kDegToRad = M_PI / 180.0;
}  // namespace

TEST(Mpu9250Registers, DefaultConfiguration)
{
  const Mpu9250Registers r = registersFor(Mpu9250Config());
  EXPECT_EQ(r.smplrt_div, 4);  // 1 kHz / 5 = 200 Hz
  EXPECT_DOUBLE_EQ(r.actual_rate_hz, 200.0);
  EXPECT_EQ(r.config, 2);           // 92 Hz gyro DLPF
  EXPECT_EQ(r.accel_config2, 2);    // 99 Hz accel DLPF
  EXPECT_EQ(r.gyro_config, 0x08);   // +-500 deg/s
  EXPECT_EQ(r.accel_config, 0x08);  // +-4 g
  EXPECT_EQ(r.cntl1, 0x16);         // 16-bit, continuous 100 Hz
  EXPECT_DOUBLE_EQ(r.accel_lsb_per_g, 8192.0);
  EXPECT_DOUBLE_EQ(r.gyro_lsb_per_dps, 65.5);
  EXPECT_NEAR(r.group_delay_s, 3.9e-3, 1e-9);

  Mpu9250Config c;
  c.accel_range_g = 16;
  c.gyro_range_dps = 2000;
  c.sample_rate_hz = 500;
  c.dlpf_hz = 184;
  const Mpu9250Registers r2 = registersFor(c);
  EXPECT_EQ(r2.accel_config, 0x18);
  EXPECT_EQ(r2.gyro_config, 0x18);
  EXPECT_EQ(r2.smplrt_div, 1);
  EXPECT_EQ(r2.config, 1);
  EXPECT_DOUBLE_EQ(r2.accel_lsb_per_g, 2048.0);
  EXPECT_DOUBLE_EQ(r2.gyro_lsb_per_dps, 16.4);
}

TEST(Mpu9250Registers, InvalidConfigurationThrows)
{
  Mpu9250Config c;
  c.accel_range_g = 3;
  EXPECT_THROW(registersFor(c), DeviceError);
  c = Mpu9250Config();
  c.gyro_range_dps = 300;
  EXPECT_THROW(registersFor(c), DeviceError);
  c = Mpu9250Config();
  c.dlpf_hz = 100;
  EXPECT_THROW(registersFor(c), DeviceError);
  c = Mpu9250Config();
  c.sample_rate_hz = 2000;
  EXPECT_THROW(registersFor(c), DeviceError);
  c = Mpu9250Config();
  c.sample_rate_hz = std::nan("");
  EXPECT_THROW(registersFor(c), DeviceError);
  c = Mpu9250Config();
  c.mag_rate_hz = 50;
  EXPECT_THROW(registersFor(c), DeviceError);
}

TEST(Mpu9250Decode, ScalingAndBigEndian)
{
  const Mpu9250Registers r = registersFor(Mpu9250Config());
  // accel x = 0x2000 = 8192 (1 g at +-4 g), y = 0xE000 = -8192, z = 0x0102 = 258 (not 0x0201);
  // temperature 1336 LSB = 21 + 1336 / 333.87 deg C; gyro x = 655 LSB = 10 deg/s, y = -655, z = 1.
  const uint8_t raw[14] = {0x20, 0x00, 0xE0, 0x00, 0x01, 0x02, 0x05, 0x38, 0x02, 0x8F, 0xFD, 0x71, 0x00, 0x01};
  ImuSample s;
  decodeAccelGyro(raw, r, &s);
  EXPECT_NEAR(s.accel.x(), kG, 1e-12);
  EXPECT_NEAR(s.accel.y(), -kG, 1e-12);
  EXPECT_NEAR(s.accel.z(), 258.0 / 8192.0 * kG, 1e-12);
  EXPECT_NEAR(s.temperature, 21.0 + 1336.0 / 333.87, 1e-9);
  EXPECT_NEAR(s.gyro.x(), 10.0 * kDegToRad, 1e-12);
  EXPECT_NEAR(s.gyro.y(), -10.0 * kDegToRad, 1e-12);
  EXPECT_NEAR(s.gyro.z(), 1.0 / 65.5 * kDegToRad, 1e-12);
}

TEST(Mpu9250Decode, MagLittleEndianAsaAndAxes)
{
  // ST1 = DRDY; HX = 100 (0x0064), HY = -200 (0xFF38), HZ = 0x0201 = 513 (little-endian); ST2 = BITM.
  const uint8_t raw[8] = {0x01, 0x64, 0x00, 0x38, 0xFF, 0x01, 0x02, 0x10};
  Eigen::Vector3d m;
  ASSERT_TRUE(decodeMag(raw, {{128, 128, 128}}, true, &m));
  // AK8963 x -> accel y, AK y -> accel x, AK z -> -accel z; 0.15 uT/LSB.
  EXPECT_NEAR(m.y(), 100 * 0.15e-6, 1e-15);
  EXPECT_NEAR(m.x(), -200 * 0.15e-6, 1e-15);
  EXPECT_NEAR(m.z(), -513 * 0.15e-6, 1e-15);
  // ASA: Hadj = H * ((ASA - 128) * 0.5 / 128 + 1); 176 -> 1.1875, 80 -> 0.8125.
  ASSERT_TRUE(decodeMag(raw, {{176, 80, 128}}, true, &m));
  EXPECT_NEAR(m.y(), 100 * 1.1875 * 0.15e-6, 1e-15);
  EXPECT_NEAR(m.x(), -200 * 0.8125 * 0.15e-6, 1e-15);
  // 14-bit: 0.6 uT/LSB.
  ASSERT_TRUE(decodeMag(raw, {{128, 128, 128}}, false, &m));
  EXPECT_NEAR(m.y(), 100 * 0.6e-6, 1e-15);
  // No data, overflow.
  uint8_t nodata[8] = {0x00, 0x64, 0x00, 0x38, 0xFF, 0x01, 0x02, 0x10};
  EXPECT_FALSE(decodeMag(nodata, {{128, 128, 128}}, true, &m));
  uint8_t overflow[8] = {0x01, 0x64, 0x00, 0x38, 0xFF, 0x01, 0x02, 0x18};
  EXPECT_FALSE(decodeMag(overflow, {{128, 128, 128}}, true, &m));
}

TEST(Mpu9250Driver, InitialisesTheRegisterMap)
{
  SimulatedMpu9250 sim;
  Mpu9250 dev(sim, Mpu9250Config());
  dev.initialise();
  EXPECT_TRUE(dev.initialised());
  EXPECT_EQ(sim.resets(), 1);
  EXPECT_EQ(sim.mpuRegister(mpu9250_reg::kPwrMgmt1), 0x01);
  EXPECT_EQ(sim.mpuRegister(mpu9250_reg::kSmplrtDiv), 4);
  EXPECT_EQ(sim.mpuRegister(mpu9250_reg::kConfig), 2);
  EXPECT_EQ(sim.mpuRegister(mpu9250_reg::kGyroConfig), 0x08);
  EXPECT_EQ(sim.mpuRegister(mpu9250_reg::kAccelConfig), 0x08);
  EXPECT_EQ(sim.mpuRegister(mpu9250_reg::kAccelConfig2), 2);
  EXPECT_TRUE(sim.mpuRegister(mpu9250_reg::kIntPinCfg) & mpu9250_reg::kBypassEn);
  EXPECT_EQ(sim.akRegister(ak8963_reg::kCntl1), 0x16);
  EXPECT_DOUBLE_EQ(sim.sampleRate(), 200.0);
  const std::array<uint8_t, 3> asa{{176, 164, 150}};
  EXPECT_EQ(dev.asa(), asa);
}

TEST(Mpu9250Driver, RoundTripThroughRegisters)
{
  SimulatedMpu9250 sim;
  sim.setAsa({{190, 100, 128}});
  Mpu9250 dev(sim, Mpu9250Config());
  dev.initialise();
  ImuSample s;
  EXPECT_EQ(dev.poll(&s), PollResult::kNoData);
  const Eigen::Vector3d accel(1.0, -2.0, 9.5), gyro(0.1, -0.2, 0.3), mag(20e-6, -5e-6, -40e-6);
  sim.setState(accel, gyro, mag, 30.0);
  sim.sample();
  ASSERT_EQ(dev.poll(&s), PollResult::kSample);
  EXPECT_LT((s.accel - accel).cwiseAbs().maxCoeff(), 0.5 * kG / 8192.0 + 1e-12);
  EXPECT_LT((s.gyro - gyro).cwiseAbs().maxCoeff(), 0.5 / 65.5 * kDegToRad + 1e-12);
  EXPECT_NEAR(s.temperature, 30.0, 0.5 / 333.87 + 1e-9);
  ASSERT_TRUE(s.mag_valid);
  EXPECT_LT((s.mag - mag).cwiseAbs().maxCoeff(), 0.15e-6 * 1.25);
  // Data-ready is latched and cleared by the read: no second sample until the next conversion.
  EXPECT_EQ(dev.poll(&s), PollResult::kNoData);
  sim.sample();
  ASSERT_EQ(dev.poll(&s), PollResult::kSample);
  EXPECT_EQ(dev.stats().samples, 2u);
}

TEST(Mpu9250Driver, WrongWhoAmIIsAClearError)
{
  SimulatedMpu9250 sim;
  sim.setWhoAmI(0x70);
  Mpu9250 dev(sim, Mpu9250Config());
  try
  {
    dev.initialise();
    FAIL() << "expected DeviceError";
  }
  catch (const DeviceError& e)
  {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("WHO_AM_I"), std::string::npos) << msg;
    EXPECT_NE(msg.find("0x70"), std::string::npos) << msg;
    EXPECT_NE(msg.find("expected 0x71"), std::string::npos) << msg;
  }
  EXPECT_FALSE(dev.initialised());
  // poll() does not hide it either.
  ImuSample s;
  EXPECT_THROW(dev.poll(&s), DeviceError);
}

TEST(Mpu9250Driver, WrongMagnetometerIdIsAClearError)
{
  SimulatedMpu9250 sim;
  sim.setAkWia(0x00);
  Mpu9250 dev(sim, Mpu9250Config());
  try
  {
    dev.initialise();
    FAIL() << "expected DeviceError";
  }
  catch (const DeviceError& e)
  {
    EXPECT_NE(std::string(e.what()).find("expected 0x48"), std::string::npos) << e.what();
  }
  // Without the magnetometer the same chip works.
  Mpu9250Config c;
  c.use_mag = false;
  Mpu9250 dev2(sim, c);
  EXPECT_NO_THROW(dev2.initialise());
}

TEST(Mpu9250Driver, TransientErrorsAreRetried)
{
  SimulatedMpu9250 sim;
  Mpu9250Config c;
  c.max_retries = 3;
  Mpu9250 dev(sim, c);
  dev.initialise();
  sim.sample();
  sim.failNextTransfers(2);
  ImuSample s;
  EXPECT_EQ(dev.poll(&s), PollResult::kSample);
  EXPECT_EQ(dev.stats().retries, 2u);
  EXPECT_EQ(dev.stats().failures, 0u);
  EXPECT_EQ(dev.stats().reinitialisations, 0u);
}

TEST(Mpu9250Driver, PersistentErrorsReinitialiseNeverThrow)
{
  SimulatedMpu9250 sim;
  Mpu9250Config c;
  c.max_retries = 3;
  Mpu9250 dev(sim, c);
  dev.initialise();
  EXPECT_EQ(sim.resets(), 1);
  sim.sample();
  sim.failNextTransfers(8);  // the poll fails (3), the first re-initialisation fails (3), then 2 more
  ImuSample s;
  EXPECT_EQ(dev.poll(&s), PollResult::kFailed);
  EXPECT_FALSE(dev.initialised());
  EXPECT_NE(dev.stats().last_error.find("simulated I2C transfer failure"), std::string::npos);
  EXPECT_EQ(dev.poll(&s), PollResult::kFailed);  // re-initialisation attempt fails
  EXPECT_NE(dev.stats().last_error.find("initialisation"), std::string::npos);
  EXPECT_NO_THROW(dev.poll(&s));  // the re-initialisation succeeds after 2 retries
  EXPECT_TRUE(dev.initialised());
  EXPECT_EQ(dev.stats().reinitialisations, 1u);
  EXPECT_EQ(sim.resets(), 2);  // the chip was reset and configured again
  EXPECT_EQ(sim.mpuRegister(mpu9250_reg::kSmplrtDiv), 4);
  sim.sample();
  EXPECT_EQ(dev.poll(&s), PollResult::kSample);
  EXPECT_EQ(dev.stats().failures, 2u);
}

TEST(Mpu9250Driver, MagOverflowIsCountedAndNotUsed)
{
  SimulatedMpu9250 sim;
  Mpu9250 dev(sim, Mpu9250Config());
  dev.initialise();
  sim.setMagOverflow(true);
  sim.sample();
  ImuSample s;
  ASSERT_EQ(dev.poll(&s), PollResult::kSample);
  EXPECT_FALSE(s.mag_valid);
  EXPECT_EQ(dev.stats().mag_overflows, 1u);
}

TEST(Mpu9250Driver, MagnetometerNeedsBypass)
{
  SimulatedMpu9250 sim;
  uint8_t wia = 0;
  EXPECT_THROW(sim.readRegisters(ak8963_reg::kAddress, ak8963_reg::kWia, &wia, 1), I2cError);
  sim.writeRegister(mpu9250_reg::kAddress, mpu9250_reg::kIntPinCfg, mpu9250_reg::kBypassEn);
  sim.readRegisters(ak8963_reg::kAddress, ak8963_reg::kWia, &wia, 1);
  EXPECT_EQ(wia, 0x48);
}

TEST(LinuxI2cBus, MissingDeviceIsAClearError)
{
  try
  {
    LinuxI2cBus bus("/dev/i2c-does-not-exist");
    FAIL() << "expected I2cError";
  }
  catch (const I2cError& e)
  {
    EXPECT_NE(std::string(e.what()).find("/dev/i2c-does-not-exist"), std::string::npos) << e.what();
  }
  // A file that is not an I2C adapter: transfers fail with I2cError, no crash.
  LinuxI2cBus bus("/dev/null");
  uint8_t b = 0;
  EXPECT_THROW(bus.readRegisters(0x68, 0x75, &b, 1), I2cError);
  EXPECT_THROW(bus.writeRegister(0x68, 0x6B, 0), I2cError);
}

TEST(Calibration, AppliesAndValidates)
{
  ImuCalibration c;
  c.gyro_bias = Eigen::Vector3d(0.01, -0.02, 0.03);
  c.accel_bias = Eigen::Vector3d(0.1, 0.0, -0.2);
  c.accel_scale = Eigen::Vector3d(1.01, 0.99, 1.0);
  c.mag_hard_iron = Eigen::Vector3d(5e-6, -3e-6, 1e-6);
  c.mag_soft_iron << 1.1, 0.05, 0.0, 0.05, 0.9, 0.0, 0.0, 0.0, 1.0;
  EXPECT_NO_THROW(validate(c));
  Eigen::Vector3d g(0.01, 0.0, 0.0), a(0.1, 1.0, 9.8), m(5e-6, 7e-6, 1e-6);
  c.apply(&g, &a, &m);
  EXPECT_TRUE(g.isApprox(Eigen::Vector3d(0.0, 0.02, -0.03)));
  EXPECT_TRUE(a.isApprox(Eigen::Vector3d(0.0, 0.99, 10.0)));
  EXPECT_TRUE(m.isApprox(Eigen::Vector3d(0.5e-6, 9e-6, 0.0), 1e-9));
  ImuCalibration bad = c;
  bad.accel_scale.x() = 2.0;
  EXPECT_THROW(validate(bad), std::invalid_argument);
  bad = c;
  bad.mag_soft_iron.setZero();
  EXPECT_THROW(validate(bad), std::invalid_argument);
  bad = c;
  bad.mag_hard_iron.x() = 40.0;  // microtesla written where tesla is expected
  EXPECT_THROW(validate(bad), std::invalid_argument);
  bad = c;
  bad.gyro_bias.z() = std::nan("");
  EXPECT_THROW(validate(bad), std::invalid_argument);
}
