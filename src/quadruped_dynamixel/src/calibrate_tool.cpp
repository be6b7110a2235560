// dynamixel_calibrate: measure each joint's direction and zero offset and write the mapping YAML.
//   dynamixel_calibrate --port P --config dynamixel.yaml --out new.yaml [--reference q1,...,q12]
// Guided (README "Calibration"): torque off; put the robot in the reference pose (default: every joint at
// 0 rad, legs straight down); then move each joint by hand in its positive direction when asked.
#include "quadruped_dynamixel/bus.h"
#include "quadruped_dynamixel/joint_mapping.h"
#include "quadruped_dynamixel/serial_port.h"
#include "quadruped_dynamixel/xm430.h"
#include "setup_yaml.h"

#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

using namespace quadruped_dynamixel;

namespace
{
std::int32_t readTicks(Bus& bus, std::uint8_t id, const std::string& joint)
{
  std::vector<std::uint8_t> d;
  std::uint8_t err = 0;
  if (bus.read(id, xm430::kPresentPosition, 4, d, &err) != Result::kOk)
    throw std::runtime_error("no Present Position from " + joint + " (ID " + std::to_string(id) + ")");
  return static_cast<std::int32_t>(protocol::getU32(d.data()));
}

void waitEnter(const std::string& prompt)
{
  std::cout << prompt << " [Enter]" << std::flush;
  std::string line;
  if (!std::getline(std::cin, line))
    throw std::runtime_error("input closed: calibration aborted");
}
}  // namespace

int main(int argc, char** argv)
{
  std::map<std::string, std::string> a;
  for (int i = 1; i + 1 < argc; i += 2)
    a[argv[i]] = argv[i + 1];
  if (!a.count("--port") || !a.count("--config") || !a.count("--out"))
  {
    std::cerr << "usage: dynamixel_calibrate --port P --config dynamixel.yaml --out new.yaml [--reference q1,..]\n";
    return 2;
  }
  try
  {
    YAML::Node y = loadConfig(a["--config"]);
    const auto& names = defaultJointNames();
    std::vector<double> qref(names.size(), 0.0);
    if (a.count("--reference"))
    {
      std::stringstream ss(a["--reference"]);
      std::string v;
      for (std::size_t k = 0; k < names.size(); ++k)
      {
        if (!std::getline(ss, v, ','))
          throw std::runtime_error("--reference needs 12 comma-separated angles [rad]");
        qref[k] = std::stod(v);
      }
    }
    SerialPort port(a["--port"], y["baud"].as<int>());
    BusOptions o;
    o.return_delay = 0.0005;  // not yet set to 0 on a servo that never saw dynamixel_node
    Bus bus(port, o);
    std::vector<std::uint8_t> ids;
    for (const auto& n : names)
    {
      if (!y["mapping"][n])
        throw std::runtime_error("no mapping for joint " + n + " in " + a["--config"]);
      ids.push_back(static_cast<std::uint8_t>(y["mapping"][n]["id"].as<int>()));
      std::uint8_t err = 0;
      if (bus.write1(ids.back(), xm430::kTorqueEnable, 0, &err) != Result::kOk)
        throw std::runtime_error("no reply from " + n + " (ID " + std::to_string(ids.back()) +
                                 "): run dynamixel_setup first");
    }
    std::cout << "Torque is off on all 12 servos.\n";
    std::ostringstream pose;
    for (std::size_t k = 0; k < names.size(); ++k)
      pose << "  " << names[k] << " = " << qref[k] << " rad\n";
    waitEnter("Put the robot in the reference pose (on its back or hung up, legs free):\n" + pose.str() +
              "then hold it still.");
    std::vector<std::int32_t> ref;
    for (std::size_t k = 0; k < names.size(); ++k)
      ref.push_back(readTicks(bus, ids[k], names[k]));
    for (std::size_t k = 0; k < names.size(); ++k)
    {
      waitEnter("Move " + names[k] +
                " by hand by about 30 degrees in its POSITIVE direction (right-hand rule about its URDF axis: "
                "roll +x forward, pitch/knee +y left), hold it");
      const std::int32_t moved = readTicks(bus, ids[k], names[k]);
      const CalibrationResult r = calibrateJoint(ref[k], moved, qref[k]);
      y["mapping"][names[k]]["direction"] = r.direction;
      y["mapping"][names[k]]["zero_offset"] = std::round(r.zero_offset * 1e4) / 1e4;
      std::cout << "  " << names[k] << ": direction " << r.direction << ", zero_offset " << std::fixed
                << std::setprecision(4) << r.zero_offset << " rad (moved " << moved - ref[k] << " ticks)\n";
      waitEnter("Put " + names[k] + " back to its reference angle");
    }
    std::ofstream out(a["--out"]);
    out << "# Written by dynamixel_calibrate from " << a["--config"] << "\n" << y << "\n";
    if (!out)
      throw std::runtime_error("cannot write " + a["--out"]);
    std::cout << "Mapping written to " << a["--out"] << ": review it, then copy it over "
              << "quadruped_bringup/config/dynamixel.yaml.\n";
    return 0;
  }
  catch (const std::exception& e)
  {
    std::cerr << "dynamixel_calibrate: " << e.what() << "\n";
    return 1;
  }
}
