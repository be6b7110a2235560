// calibrate: the load-cell scale from a known force, with a running loadcell_bridge.
//   rosrun quadruped_loadcell calibrate --mass 5.0      (a 5 kg weight pulling along loadcell_link +x)
//   rosrun quadruped_loadcell calibrate --force 49.0 [--duration 3] [--node /loadcell_bridge] [--yes]
// Steps: tare with the handle unloaded (/loadcell/tare), then average /loadcell/force under the known
// force and scale the bridge's current calibration (Calibration::scaleFromKnownForce). Prints the
// calibration block for quadruped_bringup/config/loadcell.yaml; the bridge reads it at start.
#include "quadruped_loadcell/bridge_core.h"

#include <geometry_msgs/WrenchStamped.h>
#include <ros/ros.h>
#include <std_srvs/Trigger.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <mutex>
#include <string>
#include <vector>

namespace
{
constexpr double kGravity = 9.80665;  // [m/s^2] standard gravity

void waitForEnter(bool yes, const std::string& prompt)
{
  std::cout << prompt << (yes ? "\n" : " [Enter] ") << std::flush;
  if (!yes)
  {
    std::string line;
    std::getline(std::cin, line);
  }
}
}  // namespace

int main(int argc, char** argv)
{
  ros::init(argc, argv, "loadcell_calibrate", ros::init_options::AnonymousName);
  double known = std::nan(""), duration = 3.0;
  std::string node = "/loadcell_bridge";
  bool yes = false;
  for (int i = 1; i < argc; ++i)
  {
    const std::string a = argv[i];
    const bool has_value = i + 1 < argc;
    if (a == "--mass" && has_value)
      known = std::stod(argv[++i]) * kGravity;
    else if (a == "--force" && has_value)
      known = std::stod(argv[++i]);
    else if (a == "--duration" && has_value)
      duration = std::stod(argv[++i]);
    else if (a == "--node" && has_value)
      node = argv[++i];
    else if (a == "--yes")
      yes = true;
    else
    {
      std::cerr << "usage: calibrate (--mass KG | --force N) [--duration S] [--node NAME] [--yes]\n";
      return 2;
    }
  }
  if (!std::isfinite(known) || std::fabs(known) < 1.0 || !std::isfinite(duration) || duration <= 0.0)
  {
    std::cerr << "calibrate: give a known load of at least 1 N (--mass or --force) and a duration > 0 s\n";
    return 2;
  }
  ros::NodeHandle nh;
  quadruped_loadcell::Calibration cal;
  if (!nh.getParam(node + "/calibration/scale", cal.scale) || !nh.getParam(node + "/calibration/sign", cal.sign))
  {
    std::cerr << "calibrate: " << node << "/calibration/{scale,sign} not set: is loadcell_bridge running?\n";
    return 1;
  }

  std::mutex mutex;
  std::vector<double> forces;
  bool collecting = false;
  ros::Subscriber sub = nh.subscribe<geometry_msgs::WrenchStamped>(
      "loadcell/force", 100, [&](const geometry_msgs::WrenchStamped::ConstPtr& m) {
        std::lock_guard<std::mutex> lock(mutex);
        if (collecting)
          forces.push_back(m->wrench.force.x);
      });
  ros::AsyncSpinner spinner(1);
  spinner.start();

  waitForEnter(yes, "1/2: remove every load from the handle and keep it still.");
  std_srvs::Trigger tare;
  if (!ros::service::waitForService("loadcell/tare", ros::Duration(5.0)) ||
      !ros::service::call("loadcell/tare", tare) || !tare.response.success)
  {
    std::cerr << "calibrate: tare failed: " << tare.response.message << "\n";
    return 1;
  }
  std::cout << "  " << tare.response.message << "\n";
  waitForEnter(yes, "2/2: apply the known force (" + std::to_string(known) + " N) along loadcell_link +x.");
  {
    std::lock_guard<std::mutex> lock(mutex);
    collecting = true;
  }
  ros::WallDuration(duration).sleep();
  std::vector<double> f;
  {
    std::lock_guard<std::mutex> lock(mutex);
    collecting = false;
    f = forces;
  }
  if (f.size() < 5)
  {
    std::cerr << "calibrate: only " << f.size() << " force samples in " << duration << " s\n";
    return 1;
  }
  double mean = 0.0;
  for (double x : f)
    mean += x;
  mean /= static_cast<double>(f.size());
  const auto [lo, hi] = std::minmax_element(f.begin(), f.end());
  double offset = 0.0;
  nh.getParam(node + "/calibration/offset", offset);
  try
  {
    const double scale = cal.scaleFromKnownForce(mean, known);
    std::cout << "measured " << mean << " N (spread " << (*hi - *lo) << " N, " << f.size() << " samples) for " << known
              << " N\n"
              << "quadruped_bringup/config/loadcell.yaml:\n"
              << "  calibration:\n"
              << "    scale: " << scale << "   # [N/count]\n"
              << "    offset: " << offset << "   # [counts]\n"
              << "    sign: " << cal.sign << "\n";
  }
  catch (const std::exception& e)
  {
    std::cerr << "calibrate: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
