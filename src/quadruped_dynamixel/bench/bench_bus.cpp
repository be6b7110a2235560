// bench_bus: one bus cycle (Sync Read or Fast Sync Read of current/velocity/position + Sync Write of goals, 12
// servos) against the emulator on a pty at 1, 3 and 4 Mbps, versus the wire-time budget (docs/architecture.md,
// Hardware); CPU time of the driver side per cycle; packet build and parse cost. Prints figures, asserts nothing.
//   bench_bus [cycles=500] [usb_latency_timer_s=0]
#include "quadruped_dynamixel/bus.h"
#include "quadruped_dynamixel/bus_emulator.h"
#include "quadruped_dynamixel/protocol.h"
#include "quadruped_dynamixel/xm430.h"

#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

using namespace quadruped_dynamixel;
using Clock = std::chrono::steady_clock;

namespace
{
double threadCpu()
{
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

double pct(std::vector<double> v, double p)
{
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(p * (v.size() - 1))];
}
}  // namespace

int main(int argc, char** argv)
{
  const int cycles = argc > 1 ? std::atoi(argv[1]) : 500;
  const double latency_timer = argc > 2 ? std::atof(argv[2]) : 0.0;
  const std::vector<std::uint8_t> ids = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12};
  std::printf("bus cycle, 12 servos, %d cycles per row, emulated USB latency timer %.1f ms\n", cycles,
              1e3 * latency_timer);
  std::printf("%-9s %-5s %6s %10s %10s %10s %10s %9s %8s\n", "baud", "read", "bytes", "wire[ms]", "mean[ms]", "p50[ms]",
              "p99[ms]", "cpu[us]", "lost");
  for (int baud : {1000000, 3000000, 4000000})
    for (bool fast : {false, true})
    {
      EmulatorOptions eo;
      eo.baud = baud;
      eo.return_delay_units = 0;
      eo.usb_latency_timer = latency_timer;
      PtyBusEmulator emu(eo, std::make_unique<FirstOrderServoModel>(FirstOrderServoModel::Options()));
      SerialPort port(emu.slavePath(), baud);
      BusOptions bo;
      bo.latency = std::max(0.002, 2 * latency_timer);  // generous: measure, do not lose replies to jitter
      Bus bus(port, bo);
      std::vector<ServoReply> replies;
      std::vector<std::uint8_t> goals(12 * 4);
      for (std::size_t k = 0; k < 12; ++k)
        protocol::putU32(goals.data() + 4 * k, 2048);
      std::vector<double> t;
      double cpu = 0;
      std::size_t lost = 0;
      for (int i = 0; i < cycles + 20; ++i)
      {
        const auto t0 = Clock::now();
        const double c0 = threadCpu();
        lost += 12 - bus.syncRead(fast, xm430::kStateAddress, xm430::kStateLength, ids, replies);
        bus.syncWrite(xm430::kGoalPosition, 4, ids, goals.data());
        const double c1 = threadCpu();
        const double dt = std::chrono::duration<double>(Clock::now() - t0).count();
        if (i >= 20)  // warm-up
        {
          t.push_back(dt);
          cpu += c1 - c0;
        }
      }
      const std::size_t bytes =
          (14 + 12) + (fast ? protocol::fastSyncReplySize(12, 10) : 12 * protocol::statusSize(10)) + (14 + 12 * 5);
      const double wire = 10.0 * bytes / baud;
      double mean = 0;
      for (double x : t)
        mean += x;
      mean /= t.size();
      std::printf("%-9d %-5s %6zu %10.3f %10.3f %10.3f %10.3f %9.1f %8zu\n", baud, fast ? "fast" : "sync", bytes,
                  1e3 * wire, 1e3 * mean, 1e3 * pct(t, 0.5), 1e3 * pct(t, 0.99), 1e6 * cpu / t.size(), lost);
    }

  // Packet build and parse cost (CPU only).
  const int n = 200000;
  std::vector<std::uint8_t> out, goals(48, 0x10);
  auto t0 = Clock::now();
  for (int i = 0; i < n; ++i)
    protocol::buildSyncWrite(xm430::kGoalPosition, 4, ids, goals.data(), out);
  const double build = std::chrono::duration<double>(Clock::now() - t0).count() / n;
  // A Fast Sync Read reply of 12 servos from the emulator core, parsed and split.
  EmulatorOptions eo;
  eo.return_delay_units = 0;
  BusEmulator core(eo, std::make_unique<FirstOrderServoModel>(FirstOrderServoModel::Options()));
  std::vector<std::uint8_t> req, reply;
  protocol::buildSyncRead(true, xm430::kStateAddress, xm430::kStateLength, ids, req);
  core.receive(req.data(), req.size(), 0.0);
  core.takeOutput(1.0, reply);
  protocol::PacketParser parser;
  protocol::Packet pk;
  std::vector<protocol::FastSyncSlot> slots;
  t0 = Clock::now();
  std::size_t ok = 0;
  for (int i = 0; i < n; ++i)
  {
    parser.feed(reply.data(), reply.size());
    while (parser.next(pk))
      ok += protocol::splitFastSync(pk, xm430::kStateLength, slots) ? slots.size() : 0;
  }
  const double parse = std::chrono::duration<double>(Clock::now() - t0).count() / n;
  std::printf(
      "build Sync Write (12 x 4 bytes, %zu bytes): %.2f us; parse Fast Sync Read reply (%zu bytes): %.2f us "
      "(%zu slots)\n",
      out.size(), 1e6 * build, reply.size(), 1e6 * parse, ok / n);
  return 0;
}
