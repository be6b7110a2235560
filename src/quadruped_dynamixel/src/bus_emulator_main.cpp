// bus_emulator: 12 emulated XM430s on a pseudo-terminal for rostests and manual use (ROS-free).
//   bus_emulator --link PATH [--baud B] [--ids 1,2,...] [--return-delay UNITS] [--latency-timer S]
//                [--initial rad,rad,...] [--corrupt P] [--drop P] [--silent ID@T] [--voltage V@T]
//                [--corrupt-at P@T] [--hw-error ID:BITS@T] [--duration S]
// Faults with @T start T seconds after the first request the emulator hears.
#include "quadruped_dynamixel/bus_emulator.h"

#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

using namespace quadruped_dynamixel;

namespace
{
volatile std::sig_atomic_t g_stop = 0;
void onSignal(int)
{
  g_stop = 1;
}

std::vector<double> parseList(const std::string& s)
{
  std::vector<double> v;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ','))
    v.push_back(std::stod(item));
  return v;
}

struct Scheduled
{
  double at;
  std::string what;
  double a, b;
  bool done = false;
};

int usage()
{
  std::cerr << "usage: bus_emulator --link PATH [--baud B] [--ids 1,2,..] [--return-delay UNITS] "
               "[--latency-timer S] [--initial rad,..] [--corrupt P] [--drop P] [--silent ID@T] [--voltage V@T] "
               "[--corrupt-at P@T] [--hw-error ID:BITS@T] [--duration S]\n";
  return 2;
}
}  // namespace

int main(int argc, char** argv)
{
  EmulatorOptions o;
  EmulatorFaults f;
  std::string link;
  std::vector<double> initial;
  std::vector<Scheduled> schedule;
  double duration = 0;
  try
  {
    for (int i = 1; i < argc; ++i)
    {
      const std::string a = argv[i];
      if (a.rfind("__", 0) == 0)
        continue;  // roslaunch's __name:= and __log:=
      if (i + 1 >= argc)
        return usage();
      const std::string v = argv[++i];
      const auto at = v.find('@');
      const double when = at == std::string::npos ? 0.0 : std::stod(v.substr(at + 1));
      const std::string head = v.substr(0, at);
      if (a == "--link")
        link = v;
      else if (a == "--baud")
        o.baud = std::stoi(v);
      else if (a == "--ids")
      {
        o.ids.clear();
        for (double x : parseList(v))
          o.ids.push_back(static_cast<int>(x));
      }
      else if (a == "--return-delay")
        o.return_delay_units = std::stoi(v);
      else if (a == "--latency-timer")
        o.usb_latency_timer = std::stod(v);
      else if (a == "--initial")
        initial = parseList(v);
      else if (a == "--corrupt")
        f.corrupt = std::stod(v);
      else if (a == "--drop")
        f.drop = std::stod(v);
      else if (a == "--duration")
        duration = std::stod(v);
      else if (a == "--silent")
        schedule.push_back({when, "silent", std::stod(head), 0});
      else if (a == "--voltage")
        schedule.push_back({when, "voltage", std::stod(head), 0});
      else if (a == "--corrupt-at")
        schedule.push_back({when, "corrupt", std::stod(head), 0});
      else if (a == "--hw-error")
      {
        const auto colon = head.find(':');
        schedule.push_back({when, "hw", std::stod(head.substr(0, colon)), std::stod(head.substr(colon + 1))});
      }
      else
        return usage();
    }
  }
  catch (const std::exception& e)
  {
    std::cerr << "bus_emulator: bad argument: " << e.what() << "\n";
    return usage();
  }
  if (link.empty())
    return usage();
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  try
  {
    FirstOrderServoModel::Options mo;
    mo.initial = initial;
    PtyBusEmulator emu(o, std::make_unique<FirstOrderServoModel>(mo), link);
    emu.with([&](BusEmulator& e) {
      e.setFaults(f);
      return 0;
    });
    std::cout << "bus_emulator: " << o.ids.size() << " XM430-W210 at " << o.baud << " baud on " << emu.slavePath()
              << " (link " << link << ")" << std::endl;
    const auto t0 = std::chrono::steady_clock::now();
    bool heard = false;
    std::chrono::steady_clock::time_point first;
    while (!g_stop)
    {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
      const auto now = std::chrono::steady_clock::now();
      if (duration > 0 && std::chrono::duration<double>(now - t0).count() > duration)
        break;
      if (!heard)
      {
        heard = emu.with([](BusEmulator& e) {
          return e.counters().requests > 0;
        });
        first = now;
        continue;
      }
      const double t = std::chrono::duration<double>(now - first).count();
      for (auto& s : schedule)
      {
        if (s.done || t < s.at)
          continue;
        s.done = true;
        std::cout << "bus_emulator: t=" << s.at << " s: " << s.what << " " << s.a << std::endl;
        emu.with([&](BusEmulator& e) {
          if (s.what == "silent")
            e.setSilent(static_cast<int>(s.a), true);
          else if (s.what == "voltage")
            e.setVoltage(s.a);
          else if (s.what == "corrupt")
          {
            EmulatorFaults g = f;
            g.corrupt = s.a;
            e.setFaults(g);
          }
          else if (s.what == "hw")
            e.setHardwareError(static_cast<int>(s.a), static_cast<std::uint8_t>(s.b));
          return 0;
        });
      }
    }
    const EmulatorCounters c = emu.with([](BusEmulator& e) {
      return e.counters();
    });
    std::cout << "bus_emulator: " << c.requests << " requests, " << c.replies << " replies, " << c.corrupted
              << " corrupted, " << c.dropped << " dropped" << std::endl;
  }
  catch (const std::exception& e)
  {
    std::cerr << "bus_emulator: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
