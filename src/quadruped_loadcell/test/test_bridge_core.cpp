// BridgeCore and its parts: calibration maths, sequence gaps, clock alignment, tare, the whole
// byte-stream-to-reading path (flags, grace period, restarts, commands).
#include "quadruped_loadcell/bridge_core.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

namespace ql = quadruped_loadcell;

namespace
{
std::vector<std::uint8_t> frame(std::uint16_t seq, std::uint32_t t_us, std::int32_t raw, std::uint8_t flags)
{
  const lc_sample_t s{seq, t_us, raw, flags};
  std::vector<std::uint8_t> b(LC_SAMPLE_FRAME);
  lc_encode_sample(&s, b.data());
  return b;
}

ql::BridgeConfig config()
{
  ql::BridgeConfig c;
  c.calibration.scale = 2.0e-4;
  c.calibration.offset = 1000.0;
  c.calibration.sign = -1;
  c.open_grace = 1.0;
  return c;
}

TEST(Calibration, CountsToNewtonsAndBack)
{
  ql::Calibration c;
  c.scale = 2.0e-4;
  c.offset = 1000.0;
  c.sign = -1;
  EXPECT_DOUBLE_EQ(0.0, c.toNewtons(1000.0));
  EXPECT_DOUBLE_EQ(-2.0, c.toNewtons(11000.0));  // sign -1: counts up means a pull
  EXPECT_DOUBLE_EQ(2.0, c.toNewtons(-9000.0));
  EXPECT_NEAR(-9000.0, c.toCounts(2.0), 1e-9);
  EXPECT_DOUBLE_EQ(2.0, ql::Calibration::gainFactor(true));
  EXPECT_DOUBLE_EQ(1.0, ql::Calibration::gainFactor(false));
}

TEST(Calibration, ScaleFromKnownForce)
{
  ql::Calibration c;
  c.scale = 1.0e-4;
  // 49.03 N hung on, 45 N read: the scale was 45/49.03 of the truth.
  const double s = c.scaleFromKnownForce(45.0, 49.03325);
  EXPECT_NEAR(1.0e-4 * 49.03325 / 45.0, s, 1e-15);
  c.scale = s;
  // The same counts now read the known force.
  EXPECT_NEAR(49.03325, c.toNewtons(45.0 / 1.0e-4), 1e-9);
  EXPECT_THROW(c.scaleFromKnownForce(-45.0, 49.0), std::invalid_argument);  // sign, not scale
  EXPECT_THROW(c.scaleFromKnownForce(0.0, 49.0), std::invalid_argument);
  EXPECT_THROW(c.scaleFromKnownForce(std::nan(""), 49.0), std::invalid_argument);
  EXPECT_THROW(c.scaleFromKnownForce(45.0, std::numeric_limits<double>::infinity()), std::invalid_argument);
}

TEST(Calibration, ValidateRejectsBadValues)
{
  ql::Calibration c;
  EXPECT_NO_THROW(c.validate());
  c.scale = 0.0;
  EXPECT_THROW(c.validate(), std::invalid_argument);
  c.scale = std::nan("");
  EXPECT_THROW(c.validate(), std::invalid_argument);
  c = ql::Calibration();
  c.sign = 0;
  EXPECT_THROW(c.validate(), std::invalid_argument);
  c = ql::Calibration();
  c.offset = std::numeric_limits<double>::infinity();
  EXPECT_THROW(c.validate(), std::invalid_argument);
  ql::BridgeConfig b;
  b.rate_sps = 20;
  EXPECT_THROW(ql::BridgeCore core(b), std::invalid_argument);
  b = ql::BridgeConfig();
  b.gain = 32;
  EXPECT_THROW(ql::BridgeCore core(b), std::invalid_argument);
}

TEST(SequenceTracker, GapsWrapAndRestarts)
{
  ql::SequenceTracker t;
  using S = ql::SequenceTracker::Step;
  EXPECT_EQ(S::kFirst, t.update(65530));
  EXPECT_EQ(S::kNext, t.update(65531));
  EXPECT_EQ(S::kGap, t.update(65534));  // 65532, 65533 lost
  EXPECT_EQ(2u, t.lastGap());
  EXPECT_EQ(S::kNext, t.update(65535));
  EXPECT_EQ(S::kNext, t.update(0));  // wrap is not a gap
  EXPECT_EQ(S::kGap, t.update(3));
  EXPECT_EQ(4u, t.lost());
  EXPECT_EQ(S::kRestart, t.update(1));  // back: firmware restarted
  EXPECT_EQ(4u, t.lost());
  EXPECT_EQ(S::kNext, t.update(2));
  // A jump forward to a frame flagged "just booted" is a restart, not 39 lost samples.
  EXPECT_EQ(S::kRestart, t.update(42, true));
  EXPECT_EQ(4u, t.lost());
}

TEST(ClockAligner, StampsNeverLaterThanReceiptAndRejectDelays)
{
  ql::ClockAligner a(0.01);
  // Host receive time = firmware time + 5 s + transport delay (1 ms base, every 7th sample 30 ms late).
  double last = -1.0;
  for (int i = 0; i < 400; ++i)
  {
    const std::uint32_t fw = static_cast<std::uint32_t>(i) * 12500u;
    const double delay = (i % 7 == 3) ? 0.030 : 0.001;
    const double host = 5.0 + fw * 1e-6 + delay;
    const double stamp = a.update(fw, host);
    EXPECT_LE(stamp, host + 1e-12);
    EXPECT_GE(stamp, last);
    last = stamp;
    if (i > 0)  // after the first sample: the late packets do not move the estimate
    {
      EXPECT_NEAR(5.0 + fw * 1e-6 + 0.001, stamp, 2e-4) << i;
    }
  }
}

TEST(ClockAligner, TracksDriftAndWraps)
{
  for (double drift : {-0.005, 0.005})
  {
    ql::ClockAligner a(0.01);
    std::uint32_t fw = 0xFFFFFFFFu - 2000000u;  // wraps 2 s in
    double fw_s = 0.0;
    for (int i = 0; i < 800; ++i)
    {
      const double host = 100.0 + fw_s * (1.0 + drift) + 0.002;
      const double stamp = a.update(fw, host);
      EXPECT_LE(stamp, host + 1e-12);
      // A constant delay is indistinguishable from a clock offset: the stamp is the receive time
      // minus the delay above the smallest seen, here 0, whichever way the clocks drift.
      EXPECT_NEAR(host, stamp, 1e-6) << "drift " << drift << " i " << i;
      fw += 12500u;
      fw_s += 0.0125;
    }
  }
}

TEST(ClockAligner, DriftBeyondTheBoundLagsButStaysBelowReceipt)
{
  ql::ClockAligner a(0.01);
  double lag = 0.0;
  for (int i = 0; i < 800; ++i)
  {
    const double host = 1.0 + 0.0125 * i * 1.02;  // host clock 2 % fast: more than max_drift
    const double stamp = a.update(static_cast<std::uint32_t>(i) * 12500u, host);
    EXPECT_LE(stamp, host + 1e-12);
    lag = host - stamp;
  }
  EXPECT_NEAR(0.01 * 0.0125 * 799, lag, 1e-6);  // it lags by (2 % - 1 %) of the elapsed time
}

TEST(Tare, AveragesAndRefusesSpreadAndInvalid)
{
  ql::TareCollector t;
  t.start(10.0, 1.0, 1.0, 1.0e-4);  // 1 N = 10000 counts
  for (int i = 0; i < 80; ++i)
    EXPECT_FALSE(t.add(10.0 + i * 0.0125, 5000.0 + (i % 2 ? 2000.0 : -2000.0), true));
  EXPECT_TRUE(t.active());
  EXPECT_TRUE(t.add(11.0, 0.0, true));  // first sample past the window ends it (and is not used)
  EXPECT_FALSE(t.active());
  EXPECT_TRUE(t.result().ok) << t.result().message;
  EXPECT_NEAR(5000.0, t.result().offset, 1e-9);
  EXPECT_NEAR(0.4, t.result().spread, 1e-9);
  EXPECT_EQ(80u, t.result().samples);

  t.start(20.0, 1.0, 1.0, 1.0e-4);
  t.add(20.1, 0.0, true);
  t.add(20.2, 10001.0, true);  // 1.0001 N spread: refused
  t.add(21.0, 0.0, true);
  EXPECT_FALSE(t.result().ok);
  EXPECT_NE(std::string::npos, t.result().message.find("spread"));

  t.start(30.0, 1.0, 1.0, 1.0e-4);
  t.add(30.1, 0.0, true);
  t.add(30.2, 0.0, false);  // a saturated sample inside the window
  t.add(30.3, 0.0, true);
  t.add(31.5, 0.0, true);
  EXPECT_FALSE(t.result().ok);

  t.start(40.0, 1.0, 1.0, 1.0e-4);
  EXPECT_FALSE(t.expire(41.2, 0.5));
  EXPECT_TRUE(t.expire(41.5, 0.5));  // no samples at all
  EXPECT_FALSE(t.result().ok);
  EXPECT_EQ(0u, t.result().samples);
}

TEST(BridgeCore, EveryFrameGivesOneReadingWithItsValue)
{
  ql::BridgeCore core(config());
  core.startSession(0.0);
  std::vector<ql::Reading> out;
  for (int i = 0; i < 50; ++i)
  {
    const auto b = frame(static_cast<std::uint16_t>(i), 1000u + i * 12500u, 1000 + i * 100, LC_FLAG_RATE_80);
    core.feed(b.data(), b.size(), 2.0 + i * 0.0125, out);
  }
  ASSERT_EQ(50u, out.size());
  for (int i = 0; i < 50; ++i)
  {
    EXPECT_TRUE(out[i].has_force);
    EXPECT_DOUBLE_EQ(-2.0e-4 * i * 100, out[i].force);
    EXPECT_EQ(i, out[i].seq);
  }
  EXPECT_EQ(0u, core.counters().lost + core.counters().crc_errors + core.counters().skipped_bytes);
}

TEST(BridgeCore, FlagsDecideWhatIsPublished)
{
  ql::BridgeCore core(config());
  core.startSession(0.0);
  std::vector<ql::Reading> out;
  std::vector<std::uint8_t> s;
  for (const auto& b : {frame(0, 0, 0, LC_FLAG_NOT_READY | LC_FLAG_BUTTON), frame(1, 1, 5000, LC_FLAG_SETTLING),
                        frame(2, 2, LC_RAW_MAX, LC_FLAG_SATURATED), frame(3, 3, 1500, LC_FLAG_GAIN_64)})
    s.insert(s.end(), b.begin(), b.end());
  core.feed(s.data(), s.size(), 5.0, out);
  ASSERT_EQ(4u, out.size());
  EXPECT_FALSE(out[0].has_force);  // not ready: no value, but the button still counts
  EXPECT_TRUE(out[0].button);
  EXPECT_FALSE(out[1].has_force);  // settling
  EXPECT_TRUE(out[2].has_force);   // saturated: a finite value, flagged
  EXPECT_TRUE(out[2].saturated);
  EXPECT_TRUE(std::isfinite(out[2].force));
  EXPECT_DOUBLE_EQ(-2.0e-4 * (3000.0 - 1000.0), out[3].force);  // gain 64 counts doubled
  EXPECT_EQ(1u, core.counters().not_ready);
  EXPECT_EQ(1u, core.counters().settling);
  EXPECT_EQ(1u, core.counters().saturated);
  EXPECT_EQ(2u, core.counters().forces);
}

TEST(BridgeCore, GarbageInGraceIsNotAnErrorLaterItIs)
{
  ql::BridgeCore core(config());
  core.startSession(10.0);
  std::vector<ql::Reading> out;
  const std::vector<std::uint8_t> junk = {0x00, 0xA5, 0x5A, 0x01, 0x0A, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 0x33};
  core.feed(junk.data(), junk.size(), 10.5, out);  // bootloader noise
  EXPECT_EQ(0u, core.counters().crc_errors + core.counters().skipped_bytes);
  EXPECT_GT(core.counters().grace_discarded, 0u);
  core.feed(junk.data(), junk.size(), 12.0, out);
  EXPECT_EQ(1u, core.counters().crc_errors);
  EXPECT_GT(core.counters().skipped_bytes, 0u);
  EXPECT_TRUE(out.empty());
}

TEST(BridgeCore, BitFlipsNeverGiveAWrongValue)
{
  std::mt19937 rng(7);
  ql::BridgeCore core(config());
  core.startSession(0.0);
  std::vector<ql::Reading> out;
  int corrupted = 0;
  for (int i = 0; i < 2000; ++i)
  {
    auto b = frame(static_cast<std::uint16_t>(i), i * 12500u, 1000 + i, 0);
    if (i > 0 && i < 1999 && rng() % 3 == 0)  // first and last whole: a gap shows between two frames
    {
      b[4 + rng() % (b.size() - 4)] ^= static_cast<std::uint8_t>(1u << (rng() % 8));  // payload or CRC
      ++corrupted;
    }
    core.feed(b.data(), b.size(), 2.0 + i * 0.0125, out);
  }
  EXPECT_EQ(2000u - corrupted, out.size());
  for (const auto& r : out)
    EXPECT_DOUBLE_EQ(-2.0e-4 * r.seq, r.force);  // the value that was sent with this seq
  EXPECT_GE(core.counters().crc_errors, static_cast<std::uint64_t>(corrupted));
  EXPECT_EQ(static_cast<std::uint64_t>(corrupted), core.counters().lost);
}

TEST(BridgeCore, RestartRealignsTheClock)
{
  ql::BridgeCore core(config());
  core.startSession(0.0);
  std::vector<ql::Reading> out;
  auto feed = [&](std::uint16_t seq, std::uint32_t t, std::uint8_t flags, double host) {
    const auto b = frame(seq, t, 1000, flags);
    core.feed(b.data(), b.size(), host, out);
  };
  feed(500, 50000000u, 0, 100.0);
  feed(501, 50012500u, 0, 100.0125);
  feed(0, 1000000u, LC_FLAG_RESET, 101.0);  // rebooted: time restarted at ~1 s
  feed(1, 1012500u, LC_FLAG_RESET, 101.0125);
  ASSERT_EQ(4u, out.size());
  EXPECT_EQ(1u, core.counters().restarts);
  EXPECT_EQ(0u, core.counters().lost);
  EXPECT_NEAR(101.0125, out[3].stamp, 1e-6);
}

TEST(BridgeCore, CommandsAfterGraceAndWhileMismatched)
{
  ql::BridgeConfig c = config();
  c.rate_sps = 10;
  c.gain = 64;
  c.command_retry = 1.0;
  ql::BridgeCore core(c);
  core.startSession(0.0);
  std::vector<ql::Reading> out;
  EXPECT_TRUE(core.commandsDue(0.5).empty());  // grace
  EXPECT_TRUE(core.commandsDue(1.5).empty());  // firmware has not spoken yet
  auto b = frame(0, 0, 0, LC_FLAG_RATE_80);
  core.feed(b.data(), b.size(), 1.6, out);
  const auto cmd = core.commandsDue(1.6);
  const std::vector<std::uint8_t> expect = {0xA5, 0x5A, 0x10, 0x01, 0x00, 0, 0, 0xA5, 0x5A, 0x11, 0x01, 0x40, 0, 0};
  ASSERT_EQ(expect.size(), cmd.size());
  EXPECT_EQ(0x10, cmd[2]);
  EXPECT_EQ(0x00, cmd[4]);  // 10 SPS
  EXPECT_EQ(0x11, cmd[9]);
  EXPECT_EQ(64, cmd[11]);
  // The commands decode with the shared decoder (what the firmware runs).
  lc_decoder_t d;
  lc_decoder_init(&d);
  lc_frame_t f;
  int frames = 0;
  for (std::uint8_t x : cmd)
  {
    lc_decoder_put(&d, x);
    while (lc_decoder_poll(&d, &f) == LC_POLL_FRAME)
      ++frames;
  }
  EXPECT_EQ(2, frames);
  EXPECT_TRUE(core.commandsDue(2.0).empty());   // sent; retry only after command_retry
  EXPECT_FALSE(core.commandsDue(2.7).empty());  // still reported as 80 SPS / gain 128
  b = frame(1, 100, 0, LC_FLAG_GAIN_64);        // now 10 SPS, gain 64
  core.feed(b.data(), b.size(), 2.8, out);
  EXPECT_TRUE(core.commandsDue(5.0).empty());
}
}  // namespace
