// Benchmark (prints figures, asserts nothing): cost of one force sample through the follower
// (addForce + command) in each mode, and of one mux selection, median and p99 over many runs.
// Usage: assist_benchmark [samples]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "quadruped_assist/command_mux.h"
#include "quadruped_assist/force_follower.h"

namespace
{
using Clock = std::chrono::steady_clock;

void report(const char* what, std::vector<double>& ns)
{
  std::sort(ns.begin(), ns.end());
  const auto at = [&](double q) {
    return ns[static_cast<std::size_t>(q * static_cast<double>(ns.size() - 1))];
  };
  std::printf("%-34s median %7.1f ns  p99 %7.1f ns  max %8.1f ns  (n = %zu)\n", what, at(0.5), at(0.99), ns.back(),
              ns.size());
}

double sink = 0.0;  // keeps the compiler from dropping the work

void benchFollower(quadruped_assist::FollowerMode mode, const char* name, int n)
{
  quadruped_assist::FollowerConfig c;
  c.mode = mode;
  quadruped_assist::ForceFollower f(c);
  f.setButton(true);
  std::vector<double> ns;
  ns.reserve(static_cast<std::size_t>(n));
  const double dt = c.sample_period;
  f.addForce(0.0, quadruped_assist::Wrench{}, false);
  for (int k = 1; k <= n; ++k)
  {
    const double t = k * dt;
    // A push with sway and noise-like content; the period changes now and then (retune cost).
    const quadruped_assist::Wrench w{10.0 + 3.0 * std::sin(25.0 * t) + 0.1 * std::sin(977.0 * t),
                                     2.0 * std::sin(0.7 * t), 0.3 * std::sin(0.5 * t)};
    if (k % 1000 == 0)
      f.setGaitPeriod(k % 2000 == 0 ? 0.5 : 0.45);
    const auto t0 = Clock::now();
    f.addForce(t, w, false);
    const quadruped_assist::Command cmd = f.command(t);
    const auto t1 = Clock::now();
    sink += cmd.vx + cmd.vy + cmd.wz;
    ns.push_back(std::chrono::duration<double, std::nano>(t1 - t0).count());
  }
  report(name, ns);
}

void benchMux(int n)
{
  quadruped_assist::CommandMux mux({{"teleop", 100, 0.5}, {"follower", 50, 0.3}, {"demo", 10, 1.0}});
  std::vector<double> ns;
  ns.reserve(static_cast<std::size_t>(n));
  for (int k = 1; k <= n; ++k)
  {
    const double t = k * 0.0125;
    const auto t0 = Clock::now();
    mux.set(1, t, quadruped_assist::Command{0.1, 0.0, 0.0});
    if (k % 3 == 0)
      mux.set(2, t, quadruped_assist::Command{0.05, 0.0, 0.0});
    const quadruped_assist::MuxSelection s = mux.select(t);
    const auto t1 = Clock::now();
    sink += s.command.vx;
    ns.push_back(std::chrono::duration<double, std::nano>(t1 - t0).count());
  }
  report("mux set + select (3 inputs)", ns);
}
}  // namespace

int main(int argc, char** argv)
{
  const int n = argc > 1 ? std::max(1000, std::atoi(argv[1])) : 200000;
  std::printf("quadruped_assist benchmark: %d samples per case (80 SPS stamps), steady_clock around each call\n", n);
  benchFollower(quadruped_assist::FollowerMode::kProportional, "follower proportional (eq. 12)", n);
  benchFollower(quadruped_assist::FollowerMode::kAdmittance, "follower admittance + notch", n);
  benchFollower(quadruped_assist::FollowerMode::kPlanar, "follower planar (3 axes)", n);
  benchMux(n);
  std::printf("(checksum %.3f)\n", sink);
  return 0;
}
