// Unit tests of the signal blocks: biquad designs, sway filter tuning, dead-band, admittance.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "quadruped_assist/filters.h"

using quadruped_assist::Admittance;
using quadruped_assist::AdmittanceConfig;
using quadruped_assist::Deadband;
using quadruped_assist::SwayFilter;
using quadruped_assist::SwayFilterConfig;
using quadruped_assist::SwayFilterType;

namespace
{
// Peak |output| over the last `tail` seconds of a unit sine at f [Hz] fed for `duration` at fs.
double sineGain(SwayFilter& filter, double f, double fs, double duration = 10.0, double tail = 2.0)
{
  filter.reset(0.0);
  double peak = 0.0;
  const int n = static_cast<int>(duration * fs);
  for (int k = 0; k < n; ++k)
  {
    const double y = filter.step(std::sin(2.0 * M_PI * f * k / fs));
    if (k >= n - static_cast<int>(tail * fs))
      peak = std::max(peak, std::abs(y));
  }
  return peak;
}
}  // namespace

TEST(SwayFilter, NotchAttenuatesTwiceTheGaitFrequencyAndPassesSlowPushes)
{
  SwayFilter f;
  const double fs = 80.0;
  ASSERT_TRUE(f.tune(0.5, 1.0 / fs));
  EXPECT_TRUE(f.active());
  EXPECT_DOUBLE_EQ(f.frequency(), 4.0);  // 2 / T
  EXPECT_LT(f.magnitude(4.0), 1e-9);     // a notch has a zero on the unit circle
  EXPECT_LT(sineGain(f, 4.0, fs), 0.02);
  EXPECT_GT(sineGain(f, 0.25, fs), 0.98);  // a worker's push changes slowly
  EXPECT_NEAR(f.magnitude(0.0), 1.0, 1e-12);
}

TEST(SwayFilter, RetunesOnAPeriodChange)
{
  SwayFilter f;
  const double fs = 80.0;
  ASSERT_TRUE(f.tune(0.5, 1.0 / fs));
  EXPECT_FALSE(f.tune(0.5 * (1.0 + 0.5 * SwayFilter::kRetuneTolerance), 1.0 / fs));  // within tolerance
  ASSERT_TRUE(f.tune(0.4, 1.0 / fs));
  EXPECT_DOUBLE_EQ(f.frequency(), 5.0);
  EXPECT_LT(sineGain(f, 5.0, fs), 0.02);
  EXPECT_GT(sineGain(f, 4.0, fs), 0.3);  // the old sway frequency is no longer the notch
  // A sample rate change retunes too (the notch stays at 2/T in Hz).
  ASSERT_TRUE(f.tune(0.4, 1.0 / 40.0));
  EXPECT_LT(sineGain(f, 5.0, 40.0), 0.02);
}

TEST(SwayFilter, BypassedAboveItsNyquistFraction)
{
  SwayFilter f;
  // 10 SPS: Nyquist 5 Hz; 2/T = 5 Hz at T = 0.4 s cannot be notched: pass-through, reported.
  ASSERT_TRUE(f.tune(0.4, 0.1));
  EXPECT_FALSE(f.active());
  EXPECT_EQ(f.frequency(), 0.0);
  EXPECT_NEAR(f.magnitude(3.0), 1.0, 1e-12);
  // At T = 0.5 s, 4 Hz < 0.45 * 10 Hz: notched.
  ASSERT_TRUE(f.tune(0.5, 0.1));
  EXPECT_TRUE(f.active());
}

TEST(SwayFilter, LowpassOptionAndNone)
{
  SwayFilterConfig c;
  c.type = SwayFilterType::kLowpass;
  c.q = 0.707;
  SwayFilter lp(c);
  ASSERT_TRUE(lp.tune(0.5, 1.0 / 80.0));
  EXPECT_DOUBLE_EQ(lp.frequency(), 2.0);  // lowpass_ratio 0.5 of 2/T
  EXPECT_LT(sineGain(lp, 4.0, 80.0), 0.3);
  EXPECT_GT(sineGain(lp, 0.2, 80.0), 0.98);
  c.type = SwayFilterType::kNone;
  SwayFilter none(c);
  none.tune(0.5, 1.0 / 80.0);
  EXPECT_FALSE(none.active());
  EXPECT_NEAR(sineGain(none, 4.0, 80.0), 1.0, 1e-3);
}

TEST(SwayFilter, RejectsBadConfigAndIgnoresBadTuning)
{
  SwayFilterConfig c;
  c.q = 0.0;
  EXPECT_THROW(SwayFilter{c}, std::invalid_argument);
  c.q = 1.0;
  c.max_fraction = 0.5;
  EXPECT_THROW(SwayFilter{c}, std::invalid_argument);
  EXPECT_THROW(quadruped_assist::swayFilterTypeFromString("bandstop"), std::invalid_argument);
  SwayFilter f;
  EXPECT_FALSE(f.tune(std::nan(""), 0.0125));
  EXPECT_FALSE(f.tune(0.5, -1.0));
  EXPECT_FALSE(f.tune(0.0, 0.0125));
}

TEST(Deadband, HysteresisAndContinuity)
{
  Deadband d(1.0, 0.5);
  EXPECT_EQ(d.apply(1.2), 0.0);  // inside band + hysteresis: not engaged
  EXPECT_FALSE(d.engaged());
  EXPECT_DOUBLE_EQ(d.apply(1.6), 0.6);  // engaged: |f| - band
  EXPECT_TRUE(d.engaged());
  EXPECT_NEAR(d.apply(1.2), 0.2, 1e-12);  // stays engaged down to the band
  EXPECT_NEAR(d.apply(1.01), 0.01, 1e-12);
  EXPECT_EQ(d.apply(0.9), 0.0);  // released (output continuous: it was ~0)
  EXPECT_FALSE(d.engaged());
  EXPECT_EQ(d.apply(1.2), 0.0);           // must exceed 1.5 N again
  EXPECT_DOUBLE_EQ(d.apply(-2.0), -1.0);  // symmetric
  EXPECT_TRUE(d.inside(-1.0));
  EXPECT_FALSE(d.inside(1.01));
  EXPECT_THROW(Deadband(-1.0, 0.0), std::invalid_argument);
}

TEST(Admittance, ExactFirstOrderResponseIndependentOfTheStep)
{
  AdmittanceConfig c;
  c.gain = 0.02;
  c.mass = 10.0;  // tau = M / D = 0.2 s
  c.max_forward = 10.0;
  c.max_accel = c.max_decel = 0.0;
  // The same 0.4 s at 80 Hz, at 10 Hz and in one irregular sequence: the exact discretisation gives
  // the same v(t) = K f (1 - exp(-t / tau)) whatever the sampling.
  const double expected = 0.02 * 10.0 * (1.0 - std::exp(-0.4 / 0.2));
  Admittance a(c), b(c), j(c);
  for (int k = 0; k < 32; ++k)
    a.step(10.0, 0.0125);
  for (int k = 0; k < 4; ++k)
    b.step(10.0, 0.1);
  for (double dt : {0.01, 0.03, 0.005, 0.155, 0.2})
    j.step(10.0, dt);
  EXPECT_NEAR(a.velocity(), expected, 1e-12);
  EXPECT_NEAR(b.velocity(), expected, 1e-12);
  EXPECT_NEAR(j.velocity(), expected, 1e-12);
  // Ignored: non-positive or non-finite steps.
  const double v = a.velocity();
  EXPECT_EQ(a.step(10.0, 0.0), v);
  EXPECT_EQ(a.step(std::nan(""), 0.01), v);
  EXPECT_EQ(a.step(10.0, std::numeric_limits<double>::infinity()), v);
}

TEST(Admittance, SpeedAndAccelerationLimits)
{
  AdmittanceConfig c;  // gain 0.02, M 10, max 0.25 forward, 0 backward, accel 0.5, decel 1.0
  Admittance a(c);
  double prev = 0.0;
  for (int k = 0; k < 400; ++k)
  {
    const double v = a.step(40.0, 0.0125);  // 0.8 m/s demanded
    EXPECT_LE(v - prev, 0.5 * 0.0125 + 1e-12);
    prev = v;
  }
  EXPECT_DOUBLE_EQ(a.velocity(), 0.25);
  for (int k = 0; k < 400; ++k)
  {
    const double v = a.step(-40.0, 0.0125);  // pulling: forward only
    EXPECT_GE(v - prev, -1.0 * 0.0125 - 1e-12);
    prev = v;
  }
  EXPECT_DOUBLE_EQ(a.velocity(), 0.0);
  c.max_backward = 0.1;
  Admittance r(c);
  for (int k = 0; k < 400; ++k)
    r.step(-40.0, 0.0125);
  EXPECT_DOUBLE_EQ(r.velocity(), -0.1);
  c.gain = 0.0;
  EXPECT_THROW(Admittance{c}, std::invalid_argument);
}
