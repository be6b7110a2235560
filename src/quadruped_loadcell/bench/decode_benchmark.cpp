// Benchmark (not a test): bridge decode cost per sample, the whole ROS-free path a sample takes in
// loadcell_bridge (decoder with CRC, sequence check, calibration, clock alignment).
//   rosrun quadruped_loadcell loadcell_decode_benchmark [samples]
#include "quadruped_loadcell/bridge_core.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

int main(int argc, char** argv)
{
  const int n = argc > 1 ? std::atoi(argv[1]) : 200000;
  if (n < 100)
  {
    std::fprintf(stderr, "usage: loadcell_decode_benchmark [samples >= 100]\n");
    return 2;
  }
  std::vector<std::uint8_t> stream(static_cast<std::size_t>(n) * LC_SAMPLE_FRAME);
  for (int i = 0; i < n; ++i)
  {
    const lc_sample_t s{static_cast<std::uint16_t>(i), static_cast<std::uint32_t>(i) * 12500u, (i * 7919) % 4000000,
                        LC_FLAG_RATE_80};
    lc_encode_sample(&s, &stream[static_cast<std::size_t>(i) * LC_SAMPLE_FRAME]);
  }
  quadruped_loadcell::BridgeConfig config;
  config.open_grace = 0.0;
  quadruped_loadcell::BridgeCore core(config);
  core.startSession(0.0);
  std::vector<quadruped_loadcell::Reading> out;
  out.reserve(4);
  std::vector<double> ns(static_cast<std::size_t>(n));
  double checksum = 0.0;
  for (int i = 0; i < n; ++i)
  {
    out.clear();
    const auto t0 = std::chrono::steady_clock::now();
    core.feed(&stream[static_cast<std::size_t>(i) * LC_SAMPLE_FRAME], LC_SAMPLE_FRAME, 1.0 + i * 0.0125, out);
    const auto t1 = std::chrono::steady_clock::now();
    ns[static_cast<std::size_t>(i)] = std::chrono::duration<double, std::nano>(t1 - t0).count();
    checksum += out.empty() ? 0.0 : out[0].force;
  }
  // Same work without the clock reads, for the timer overhead.
  const auto b0 = std::chrono::steady_clock::now();
  core.startSession(0.0);
  for (int i = 0; i < n; ++i)
  {
    out.clear();
    core.feed(&stream[static_cast<std::size_t>(i) * LC_SAMPLE_FRAME], LC_SAMPLE_FRAME, 1.0 + i * 0.0125, out);
  }
  const double batch_ns = std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - b0).count() / n;
  std::sort(ns.begin(), ns.end());
  std::printf(
      "decode per sample (%d samples of %u bytes): median %.0f ns, p99 %.0f ns, max %.0f ns; "
      "batch mean %.0f ns (no timer reads); forces %llu, checksum %.3g\n",
      n, LC_SAMPLE_FRAME, ns[ns.size() / 2], ns[ns.size() * 99 / 100], ns.back(), batch_ns,
      static_cast<unsigned long long>(core.counters().forces), checksum);
  return 0;
}
