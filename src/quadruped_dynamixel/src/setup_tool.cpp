// dynamixel_setup: find servos at any ID and baud rate, and give one servo the ID and baud of the mapping.
//   dynamixel_setup scan   --port P [--bauds 57600,1000000,...] [--timeout-margin S]
//   dynamixel_setup assign --port P (--id N --baud B | --config dynamixel.yaml --joint NAME)
// assign expects exactly one servo on the bus (connect the new servo alone; XM430s ship as ID 1 at 57600).
#include "quadruped_dynamixel/bus.h"
#include "quadruped_dynamixel/serial_port.h"
#include "quadruped_dynamixel/xm430.h"
#include "setup_yaml.h"

#include <cstdio>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

using namespace quadruped_dynamixel;

namespace
{
struct Found
{
  int id;
  int baud;
  std::uint16_t model;
  std::uint8_t firmware;
};

std::vector<int> allBauds()
{
  // Factory rate first, then the fast ones the robot uses.
  return {57600, 1000000, 3000000, 4000000, 2000000, 4500000, 115200, 9600};
}

double g_margin = 0.0005;  // [s] --timeout-margin: extra reply timeout (slow adapters, loaded machines)

std::vector<Found> scan(SerialPort& port, const std::vector<int>& bauds)
{
  std::vector<Found> found;
  BusOptions o;
  o.timeout_margin = g_margin;
  o.return_delay = 0.0005;  // factory Return Delay Time
  o.retries = 0;
  Bus bus(port, o);
  for (int baud : bauds)
  {
    port.setBaud(baud);
    std::cerr << "scanning " << baud << " baud ..." << std::flush;
    int here = 0;
    for (int id = 0; id <= 252; ++id)
    {
      std::uint16_t model = 0;
      std::uint8_t fw = 0, err = 0;
      if (bus.ping(static_cast<std::uint8_t>(id), &model, &fw, &err) == Result::kOk)
      {
        found.push_back({id, baud, model, fw});
        ++here;
      }
    }
    std::cerr << " " << here << " servo(s)\n";
  }
  return found;
}

std::map<std::string, std::string> args(int argc, char** argv, int from)
{
  std::map<std::string, std::string> a;
  for (int i = from; i + 1 < argc; i += 2)
    a[argv[i]] = argv[i + 1];
  return a;
}

int usage()
{
  std::cerr << "usage:\n  dynamixel_setup scan --port P [--bauds 57600,1000000,...]\n"
               "  dynamixel_setup assign --port P (--id N --baud B | --config dynamixel.yaml --joint NAME)\n";
  return 2;
}
}  // namespace

int main(int argc, char** argv)
{
  if (argc < 2)
    return usage();
  const std::string cmd = argv[1];
  auto a = args(argc, argv, 2);
  if (!a.count("--port"))
    return usage();
  try
  {
    if (a.count("--timeout-margin"))
      g_margin = std::stod(a["--timeout-margin"]);
    SerialPort port(a["--port"], 57600);
    std::vector<int> bauds = allBauds();
    if (a.count("--bauds"))
    {
      bauds.clear();
      std::stringstream ss(a["--bauds"]);
      std::string b;
      while (std::getline(ss, b, ','))
        bauds.push_back(std::stoi(b));
    }
    const auto found = scan(port, bauds);
    for (const auto& f : found)
      std::cout << "ID " << f.id << " at " << f.baud << " baud: model " << f.model
                << (f.model == xm430::kModelNumberW210 ? " (XM430-W210)" : "") << ", firmware " << int(f.firmware)
                << "\n";
    if (cmd == "scan")
      return found.empty() ? 1 : 0;
    if (cmd != "assign")
      return usage();
    int new_id = -1, new_baud = -1;
    if (a.count("--config") && a.count("--joint"))
    {
      const SetupTarget t = loadTarget(a["--config"], a["--joint"]);
      new_id = t.id;
      new_baud = t.baud;
    }
    else if (a.count("--id") && a.count("--baud"))
    {
      new_id = std::stoi(a["--id"]);
      new_baud = std::stoi(a["--baud"]);
    }
    else
      return usage();
    if (new_id < 0 || new_id > 252 || xm430::registerFromBaud(new_baud) < 0)
      throw std::runtime_error("target ID " + std::to_string(new_id) + " / baud " + std::to_string(new_baud) +
                               " invalid (ID 0..252, baud an XM430 rate)");
    if (found.size() != 1)
      throw std::runtime_error("assign needs exactly one servo on the bus, found " + std::to_string(found.size()) +
                               ": connect the new servo alone");
    const Found f = found[0];
    port.setBaud(f.baud);
    BusOptions o;
    o.return_delay = 0.0005;
    o.timeout_margin = g_margin;
    Bus bus(port, o);
    std::uint8_t err = 0;
    auto must = [&](Result r, const std::string& what) {
      if (r != Result::kOk)
        throw std::runtime_error(what + ": " + resultName(r) + " (" + protocol::statusErrorName(err) + ")");
    };
    const auto id0 = static_cast<std::uint8_t>(f.id);
    must(bus.write1(id0, xm430::kTorqueEnable, 0, &err), "torque off");
    must(bus.write1(id0, xm430::kReturnDelayTime, 0, &err), "Return Delay Time 0");
    std::uint8_t id = id0;
    if (new_id != f.id)
    {
      must(bus.write1(id0, xm430::kId, static_cast<std::uint8_t>(new_id), &err), "write ID");
      id = static_cast<std::uint8_t>(new_id);
    }
    bus.options().return_delay = 0.0;
    if (new_baud != f.baud)
    {
      must(bus.write1(id, xm430::kBaudRate, static_cast<std::uint8_t>(xm430::registerFromBaud(new_baud)), &err),
           "write Baud Rate");
      port.setBaud(new_baud);
    }
    std::uint16_t model = 0;
    std::uint8_t fw = 0;
    must(bus.ping(id, &model, &fw, &err), "ping at the new ID and baud");
    std::cout << "servo now ID " << int(id) << " at " << new_baud << " baud (Return Delay Time 0), model " << model
              << "\n";
    return 0;
  }
  catch (const std::exception& e)
  {
    std::cerr << "dynamixel_setup: " << e.what() << "\n";
    return 1;
  }
}
