// Unit tests of the ForceFollower core: step response, dead-band, limits, modes, steering, sway
// filter retuning, and the safety state machine (stale, timeout latch, button, overload, saturation,
// reset, e-stop, bad samples, clock jumps). Time is simulated: samples at 80 SPS unless stated.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "quadruped_assist/force_follower.h"

using quadruped_assist::Command;
using quadruped_assist::FollowerConfig;
using quadruped_assist::FollowerMode;
using quadruped_assist::FollowerState;
using quadruped_assist::ForceFollower;
using quadruped_assist::SampleResult;
using quadruped_assist::Wrench;

namespace
{
constexpr double kDt = 0.0125;  // 80 SPS

struct Rig
{
  explicit Rig(const FollowerConfig& c = FollowerConfig()) : f(c)
  {
    f.setButton(true);
  }
  // Feeds `n` samples of w; returns the last command; tracks the peak vx.
  Command feed(const Wrench& w, int n, bool saturated = false)
  {
    Command c;
    for (int k = 0; k < n; ++k)
    {
      t += kDt;
      f.addForce(t, w, saturated);
      c = f.command(t);
      peak = std::max(peak, c.vx);
    }
    return c;
  }
  Command push(double fx, int n)
  {
    return feed(Wrench{fx, 0.0, 0.0}, n);
  }
  ForceFollower f;
  double t = 0.0;
  double peak = 0.0;
};
}  // namespace

TEST(ForceFollower, StartsLatchedUntilHandsOff)
{
  Rig r;
  EXPECT_EQ(r.f.state(), FollowerState::kRearm);
  EXPECT_TRUE(r.push(10.0, 40).isZero());  // pushing at start-up: no lurch
  EXPECT_EQ(r.f.state(), FollowerState::kRearm);
  EXPECT_NE(r.f.reason().find("no force yet"), std::string::npos);
  r.push(0.0, 1);
  EXPECT_EQ(r.f.state(), FollowerState::kRearm);  // the filtered force still carries the push
  r.push(0.0, 20);
  EXPECT_EQ(r.f.state(), FollowerState::kFollowing);
  EXPECT_FALSE(r.f.latched());
  EXPECT_GT(r.push(10.0, 40).vx, 0.0);
}

TEST(ForceFollower, AdmittanceStepSteadyStateAndOvershoot)
{
  FollowerConfig c;  // defaults: K_f 0.02, M 10 kg, dead-band 1 N, notch at 2/T
  Rig r(c);
  r.push(0.0, 10);
  const Command end = r.push(10.0, 400);  // 5 s
  const double expected = c.push.admittance.gain * (10.0 - c.push.deadband);
  EXPECT_NEAR(end.vx, expected, 0.02 * expected);
  EXPECT_LE(r.peak, 1.05 * expected);
  EXPECT_EQ(end.vy, 0.0);
  EXPECT_EQ(end.wz, 0.0);
}

TEST(ForceFollower, AdmittanceIsLowPassNotImmediate)
{
  Rig r;
  r.push(0.0, 1);
  const double v1 = r.push(10.0, 1).vx;
  EXPECT_LT(v1, 0.1 * 0.18);  // the virtual mass: no speed step when the force steps
}

TEST(ForceFollower, ProportionalIsEquation12Exactly)
{
  FollowerConfig c;
  c.mode = FollowerMode::kProportional;
  Rig r(c);
  r.push(0.0, 1);
  EXPECT_DOUBLE_EQ(r.push(5.0, 1).vx, c.push.admittance.gain * 5.0);  // one sample: no lag
  EXPECT_DOUBLE_EQ(r.push(0.5, 1).vx, c.push.admittance.gain * 0.5);  // no dead-band either
  EXPECT_DOUBLE_EQ(r.push(8.0, 1).vx, c.push.admittance.gain * 8.0);
  EXPECT_DOUBLE_EQ(r.push(30.0, 1).vx, c.push.admittance.max_forward);  // the speed limit still holds
}

TEST(ForceFollower, DeadbandAndHysteresis)
{
  Rig r;
  r.push(0.0, 1);
  EXPECT_EQ(r.push(1.3, 200).vx, 0.0);  // below band + hysteresis (1.5 N)
  EXPECT_GT(r.push(3.0, 200).vx, 0.0);
  // Down to 1.3 N: engaged, K_f (1.3 - 1) = 0.006 m/s.
  EXPECT_NEAR(r.push(1.3, 400).vx, 0.02 * 0.3, 1e-4);
  EXPECT_NEAR(r.push(0.8, 400).vx, 0.0, 1e-9);  // released: decays to 0
  EXPECT_NEAR(r.push(1.3, 400).vx, 0.0, 1e-9);  // not re-engaged at 1.3 N
}

TEST(ForceFollower, SpeedAccelerationAndForwardOnly)
{
  FollowerConfig c;
  Rig r(c);
  r.push(0.0, 1);
  double prev = 0.0;
  for (int k = 0; k < 400; ++k)
  {
    const double v = r.push(40.0, 1).vx;
    EXPECT_LE(v - prev, c.push.admittance.max_accel * kDt + 1e-12);
    prev = v;
  }
  EXPECT_DOUBLE_EQ(prev, c.push.admittance.max_forward);  // 0.25 m/s
  EXPECT_NEAR(r.push(-10.0, 400).vx, 0.0, 1e-12);         // pulling does not reverse

  c.push.admittance.max_backward = 0.1;  // reverse enabled
  Rig b(c);
  b.push(0.0, 1);
  EXPECT_DOUBLE_EQ(b.push(-30.0, 400).vx, -0.1);
}

TEST(ForceFollower, StaleForceRampsThenZeroLatchedUntilDeadband)
{
  FollowerConfig c;
  Rig r(c);
  r.push(0.0, 1);
  const double v = r.push(10.0, 400).vx;
  ASSERT_GT(v, 0.1);
  const double t0 = r.t;
  // Within two sample periods: unchanged.
  EXPECT_DOUBLE_EQ(r.f.command(t0 + 1.9 * kDt).vx, v);
  EXPECT_EQ(r.f.state(), FollowerState::kFollowing);
  // Older: a linear ramp from 2 periods to 0.25 s.
  const double mid = r.f.command(t0 + 0.5 * (2 * kDt + 0.25)).vx;
  EXPECT_EQ(r.f.state(), FollowerState::kStale);
  EXPECT_NEAR(mid, 0.5 * v, 1e-9);
  EXPECT_LT(r.f.command(t0 + 0.249).vx, 0.01 * v);
  EXPECT_TRUE(r.f.command(t0 + 0.25).isZero());
  EXPECT_EQ(r.f.state(), FollowerState::kRearm);
  EXPECT_TRUE(r.f.latched());
  EXPECT_EQ(r.f.counters().timeouts, 1u);
  // The force returns while pushed: still zero until it is inside the dead-band once.
  r.t = t0 + 1.0;
  EXPECT_TRUE(r.push(10.0, 100).isZero());
  EXPECT_TRUE(r.push(0.5, 20).isZero());
  EXPECT_FALSE(r.f.latched());
  EXPECT_GT(r.push(10.0, 100).vx, 0.0);
}

TEST(ForceFollower, TimeoutIsThreePeriodsAtTenSps)
{
  FollowerConfig c;
  c.sample_period = 0.1;  // HX711 at 10 SPS
  ForceFollower f(c);
  EXPECT_DOUBLE_EQ(f.staleAfter(), 0.2);
  EXPECT_DOUBLE_EQ(f.timeout(), 0.3);
  FollowerConfig d;
  ForceFollower g(d);
  EXPECT_DOUBLE_EQ(g.timeout(), 0.25);
}

TEST(ForceFollower, TimeoutNoticedBySampleWithoutTimer)
{
  Rig r;
  r.push(0.0, 1);
  r.push(10.0, 100);
  r.t += 0.5;  // no command() call during the gap
  EXPECT_TRUE(r.push(10.0, 1).isZero());
  EXPECT_EQ(r.f.state(), FollowerState::kRearm);
}

TEST(ForceFollower, ButtonReleaseStops)
{
  Rig r;
  r.push(0.0, 1);
  ASSERT_GT(r.push(10.0, 200).vx, 0.1);
  r.f.setButton(false);
  EXPECT_TRUE(r.f.command(r.t).isZero());
  EXPECT_EQ(r.f.state(), FollowerState::kButtonOff);
  EXPECT_TRUE(r.push(10.0, 50).isZero());
  r.f.setButton(true);
  const double v = r.push(10.0, 1).vx;
  EXPECT_GT(v, 0.0);
  EXPECT_LT(v, 0.02);  // restarts from zero through the virtual mass, not at the old speed
  // Without the button requirement (simulator): no button needed.
  FollowerConfig c;
  c.require_button = false;
  ForceFollower f(c);
  f.addForce(0.0, Wrench{}, false);
  for (int k = 1; k <= 100; ++k)
    f.addForce(k * kDt, Wrench{10.0, 0.0, 0.0}, false);
  EXPECT_GT(f.command(100 * kDt).vx, 0.1);
}

TEST(ForceFollower, OverloadLatchesUntilReset)
{
  FollowerConfig c;
  Rig r(c);
  r.push(0.0, 1);
  r.push(10.0, 100);
  EXPECT_TRUE(r.push(c.push.limit + 1.0, 1).isZero());
  EXPECT_EQ(r.f.state(), FollowerState::kFault);
  EXPECT_NE(r.f.reason().find("overload"), std::string::npos);
  EXPECT_TRUE(r.push(0.0, 50).isZero());  // latched: hands off does not clear it
  EXPECT_TRUE(r.push(10.0, 50).isZero());
  std::string msg;
  r.push(c.push.limit + 5.0, 1);
  EXPECT_FALSE(r.f.reset(msg));  // still overloaded
  EXPECT_EQ(r.f.state(), FollowerState::kFault);
  r.push(10.0, 1);
  EXPECT_TRUE(r.f.reset(msg)) << msg;
  EXPECT_TRUE(r.push(10.0, 20).isZero());  // after reset: re-arm first
  EXPECT_EQ(r.f.state(), FollowerState::kRearm);
  r.push(0.0, 20);
  EXPECT_GT(r.push(10.0, 50).vx, 0.0);
  EXPECT_EQ(r.f.counters().faults, 1u);
  EXPECT_TRUE(r.f.reset(msg));  // nothing latched: fine
}

TEST(ForceFollower, SaturationLatchesUntilReset)
{
  Rig r;
  r.push(0.0, 1);
  r.push(10.0, 100);
  EXPECT_TRUE(r.feed(Wrench{10.0, 0.0, 0.0}, 1, true).isZero());
  EXPECT_EQ(r.f.state(), FollowerState::kFault);
  EXPECT_NE(r.f.reason().find("saturated"), std::string::npos);
  std::string msg;
  EXPECT_FALSE(r.f.reset(msg));  // the newest sample is saturated
  r.push(0.0, 1);
  EXPECT_TRUE(r.f.reset(msg));
  r.push(0.0, 20);
  EXPECT_EQ(r.f.state(), FollowerState::kFollowing);
}

TEST(ForceFollower, NonFiniteForceRejected)
{
  Rig r;
  r.push(0.0, 1);
  const double v = r.push(10.0, 200).vx;
  for (double bad : {std::nan(""), std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()})
  {
    EXPECT_EQ(r.f.addForce(r.t + 0.001, Wrench{bad, 0.0, 0.0}, false), SampleResult::kNonFinite);
    EXPECT_DOUBLE_EQ(r.f.command(r.t + 0.001).vx, v);  // ignored: the command is unchanged
    EXPECT_TRUE(std::isfinite(r.f.filteredForce().fx));
  }
  EXPECT_EQ(r.f.counters().non_finite, 3u);
  // A stream of NaNs is a missing force: it times out.
  for (int k = 1; k <= 30; ++k)
    r.f.addForce(r.t + k * kDt, Wrench{std::nan(""), 0.0, 0.0}, false);
  EXPECT_TRUE(r.f.command(r.t + 30 * kDt).isZero());
  EXPECT_EQ(r.f.state(), FollowerState::kRearm);
  // NaN in an unused component (admittance mode uses force.x only) is fine.
  EXPECT_EQ(r.f.addForce(r.t + 31 * kDt, Wrench{0.0, std::nan(""), 0.0}, false), SampleResult::kAccepted);
  EXPECT_EQ(r.f.addForce(r.t + 32 * kDt, Wrench{0.0, 0.0, 0.0}, false), SampleResult::kAccepted);
  EXPECT_EQ(r.f.addForce(std::nan(""), Wrench{}, false), SampleResult::kNonFinite);
}

TEST(ForceFollower, OutOfOrderAndClockJumpBack)
{
  Rig r;
  r.push(0.0, 1);
  r.push(10.0, 100);
  EXPECT_EQ(r.f.addForce(r.t, Wrench{10.0, 0.0, 0.0}, false), SampleResult::kOutOfOrder);
  EXPECT_EQ(r.f.addForce(r.t - 0.1, Wrench{10.0, 0.0, 0.0}, false), SampleResult::kOutOfOrder);
  EXPECT_EQ(r.f.counters().out_of_order, 2u);
  // Simulator reset: time restarts at 0 -> start over, latched until hands off.
  r.t = 0.0;
  EXPECT_TRUE(r.push(10.0, 10).isZero());
  EXPECT_EQ(r.f.counters().clock_resets, 1u);
  EXPECT_NE(r.f.reason().find("clock"), std::string::npos);
  r.push(0.0, 20);
  EXPECT_GT(r.push(10.0, 50).vx, 0.0);
}

TEST(ForceFollower, EstopZeroesAndRearms)
{
  Rig r;
  r.push(0.0, 1);
  r.push(10.0, 100);
  r.f.setEstop(true);
  EXPECT_TRUE(r.f.command(r.t).isZero());
  EXPECT_EQ(r.f.state(), FollowerState::kEstop);
  EXPECT_TRUE(r.push(10.0, 10).isZero());
  EXPECT_TRUE(r.push(0.0, 10).isZero());  // hands off during the e-stop does not count
  r.f.setEstop(false);
  EXPECT_TRUE(r.push(10.0, 10).isZero());  // released while pushing: re-arm first
  EXPECT_EQ(r.f.state(), FollowerState::kRearm);
  r.push(0.0, 20);
  EXPECT_GT(r.push(10.0, 10).vx, 0.0);
}

TEST(ForceFollower, TurnInputMergedClampedAndTimedOut)
{
  FollowerConfig c;
  Rig r(c);
  r.push(0.0, 1);
  ASSERT_TRUE(r.f.setTurn(r.t, 0.3));
  EXPECT_DOUBLE_EQ(r.push(10.0, 1).wz, 0.3);
  EXPECT_GT(r.push(10.0, 100).vx, 0.1);        // and the push still drives vx
  EXPECT_DOUBLE_EQ(r.f.command(r.t).wz, 0.0);  // 1.25 s later the turn input is stale
  ASSERT_TRUE(r.f.setTurn(r.t, 5.0));
  EXPECT_DOUBLE_EQ(r.f.command(r.t).wz, c.max_turn_rate);
  EXPECT_FALSE(r.f.setTurn(r.t, std::nan("")));
  EXPECT_DOUBLE_EQ(r.f.command(r.t).wz, c.max_turn_rate);
  r.f.setButton(false);
  EXPECT_EQ(r.f.command(r.t).wz, 0.0);  // no turning without the button either
  c.turn_input = false;
  Rig off(c);
  off.push(0.0, 1);
  off.f.setTurn(off.t, 0.3);
  EXPECT_EQ(off.push(0.0, 1).wz, 0.0);
}

TEST(ForceFollower, PlanarLateralForceAndYawTorque)
{
  FollowerConfig c;
  c.mode = FollowerMode::kPlanar;
  Rig r(c);
  r.feed(Wrench{}, 1);
  const Command cmd = r.feed(Wrench{10.0, 5.0, 1.0}, 800);
  EXPECT_NEAR(cmd.vx, c.push.admittance.gain * (10.0 - c.push.deadband), 0.002);
  const double vy = std::min(c.lateral.admittance.gain * (5.0 - c.lateral.deadband), c.lateral.admittance.max_forward);
  EXPECT_NEAR(cmd.vy, vy, 0.002);
  const double wz = std::min(c.yaw.admittance.gain * (1.0 - c.yaw.deadband), c.yaw.admittance.max_forward);
  EXPECT_NEAR(cmd.wz, wz, 0.002);
  EXPECT_GT(cmd.wz, 0.0);  // counter-clockwise torque turns left (REP-103)
  const Command right = r.feed(Wrench{10.0, -5.0, -1.0}, 800);
  EXPECT_NEAR(right.vy, -vy, 0.002);
  EXPECT_NEAR(right.wz, -wz, 0.002);
  // Lateral overload latches too; NaN in a used component is rejected.
  EXPECT_EQ(r.f.addForce(r.t + kDt, Wrench{0.0, 0.0, std::nan("")}, false), SampleResult::kNonFinite);
  r.feed(Wrench{0.0, c.lateral.limit + 1.0, 0.0}, 1);
  EXPECT_EQ(r.f.state(), FollowerState::kFault);
}

TEST(ForceFollower, SwayFilterFollowsTheGaitPeriod)
{
  FollowerConfig c;
  ForceFollower f(c);
  EXPECT_DOUBLE_EQ(f.swayFilter().frequency(), 4.0);
  EXPECT_TRUE(f.setGaitPeriod(0.4));
  EXPECT_DOUBLE_EQ(f.swayFilter().frequency(), 5.0);
  EXPECT_FALSE(f.setGaitPeriod(0.0));
  EXPECT_FALSE(f.setGaitPeriod(std::nan("")));
  EXPECT_DOUBLE_EQ(f.swayFilter().frequency(), 5.0);

  // Through the whole follower: a 10 N push with +-4 N sway at 2/T. The speed ripple with the notch
  // at 2/T is far smaller than with the notch left at the old period.
  const auto ripple = [](double notch_period, double sway_period) {
    FollowerConfig cfg;
    cfg.push.admittance.mass = 2.0;  // a light virtual mass, so the notch does the work
    ForceFollower ff(cfg);
    ff.setButton(true);
    ff.setGaitPeriod(notch_period);
    double lo = 1e9, hi = -1e9, t = 0.0;
    ff.addForce(t, Wrench{}, false);
    for (int k = 1; k <= 800; ++k)
    {
      t = k * kDt;
      ff.addForce(t, Wrench{10.0 + 4.0 * std::sin(2.0 * M_PI * (2.0 / sway_period) * t), 0.0, 0.0}, false);
      const double v = ff.command(t).vx;
      if (k > 600)
      {
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
    }
    return hi - lo;
  };
  const double tuned = ripple(0.4, 0.4), detuned = ripple(0.5, 0.4);
  EXPECT_LT(tuned, 0.2 * detuned) << "tuned " << tuned << " detuned " << detuned;
}

TEST(ForceFollower, RejectsBadConfig)
{
  FollowerConfig c;
  c.push.admittance.gain = -0.02;
  EXPECT_THROW(ForceFollower{c}, std::invalid_argument);
  c = FollowerConfig();
  c.push.limit = 1.0;  // not above dead-band + hysteresis
  EXPECT_THROW(ForceFollower{c}, std::invalid_argument);
  c = FollowerConfig();
  c.min_timeout = 0.0;
  c.timeout_periods = 1.0;  // timeout before the ramp starts
  EXPECT_THROW(ForceFollower{c}, std::invalid_argument);
  c = FollowerConfig();
  c.sample_period = std::nan("");
  EXPECT_THROW(ForceFollower{c}, std::invalid_argument);
  EXPECT_THROW(quadruped_assist::followerModeFromString("impedance"), std::invalid_argument);
}

TEST(ForceFollower, ClockResetStartsOverAsFresh)
{
  // After a clock reset the follower must behave exactly as a freshly started one (bit for bit): a
  // simulator trial restarted by /sim/reset must not depend on what ran before it.
  FollowerConfig c;
  c.mode = FollowerMode::kPlanar;
  Rig old(c);
  old.push(0.0, 2);
  old.feed(Wrench{15.0, 3.0, 0.5}, 200);  // moving: admittance states, filters, turn input all non-zero
  old.f.setTurn(old.t, 0.3);
  for (int k = 0; k < 40; ++k)  // irregular sample intervals move the running sample-period estimate
  {
    old.t += (k % 2) ? 0.010 : 0.016;
    old.f.addForce(old.t, Wrench{12.0, -2.0, 0.3}, false);
  }
  old.feed(Wrench{60.0, 0.0, 0.0}, 1);  // overload: latched fault
  ASSERT_EQ(old.f.state(), FollowerState::kFault);
  ASSERT_NE(old.f.sampleInterval(), c.sample_period);
  old.f.setGaitPeriod(0.6);
  Rig fresh(c);
  fresh.f.setGaitPeriod(0.6);
  old.t = 0.0;  // /sim/reset
  fresh.t = 0.0;
  for (int phase = 0; phase < 3; ++phase)
  {
    const Wrench w = phase == 0 ? Wrench{0.0, 0.0, 0.0} : Wrench{10.0 + phase, 2.0, 0.4};
    for (int k = 0; k < 80; ++k)
    {
      const Command a = old.feed(w, 1), b = fresh.feed(w, 1);
      ASSERT_EQ(a.vx, b.vx) << "phase " << phase << " sample " << k;
      ASSERT_EQ(a.vy, b.vy);
      ASSERT_EQ(a.wz, b.wz);
      ASSERT_EQ(old.f.state(), fresh.f.state());
    }
  }
  EXPECT_GT(fresh.feed(Wrench{12.0, 0.0, 0.0}, 1).vx, 0.0);  // the comparison covered motion
  EXPECT_EQ(old.f.counters().clock_resets, 1u);
  EXPECT_EQ(old.f.sampleInterval(), fresh.f.sampleInterval());
}

TEST(ForceFollower, RejectsBadCommandDelay)
{
  FollowerConfig c;
  c.command_delay = 0.02;
  EXPECT_NO_THROW(ForceFollower{c});
  c.command_delay = -0.001;
  EXPECT_THROW(ForceFollower{c}, std::invalid_argument);
  c.command_delay = std::nan("");
  EXPECT_THROW(ForceFollower{c}, std::invalid_argument);
  c.command_delay = std::numeric_limits<double>::infinity();
  EXPECT_THROW(ForceFollower{c}, std::invalid_argument);
}
