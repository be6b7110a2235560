// Compute time of one control cycle: the gait core alone, and gait + IK of the four legs (the work of
// gait_node and ik_node per /joint_states). Prints median and p99 in microseconds.
// Run: roslaunch quadruped_gait benchmark.launch [cycles:=30000]  (loads gait.yaml and the URDF).
#include <ros/ros.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "quadruped_gait/gait_ros.h"

namespace
{
using Clock = std::chrono::steady_clock;

void report(const char* what, std::vector<double> us)
{
  std::sort(us.begin(), us.end());
  const double median = us[us.size() / 2];
  const double p99 = us[std::min(us.size() - 1, static_cast<std::size_t>(0.99 * static_cast<double>(us.size())))];
  std::printf("%-20s cycles %zu  median %8.2f us  p99 %8.2f us  max %8.2f us\n", what, us.size(), median, p99,
              us.back());
  std::fflush(stdout);
}
}  // namespace

int main(int argc, char** argv)
{
  ros::init(argc, argv, "gait_benchmark");
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  try
  {
    int cycles = 30000;
    pnh.param("cycles", cycles, cycles);
    double vx = 0.15, vy = 0.02, wz = 0.3;  // benchmark command: walking and turning
    pnh.param("vx", vx, vx);
    pnh.param("vy", vy, vy);
    pnh.param("wz", wz, wz);
    std::string urdf;
    if (!nh.getParam("robot_description", urdf))
    {
      throw std::runtime_error("robot_description missing");
    }
    const quadruped_ik::LegKinematics kin(urdf);
    std::map<std::string, quadruped_gait::GaitPattern> presets;
    const quadruped_gait::GaitParams params = quadruped_gait::loadParams(pnh, kin, presets);
    double dt = 0.0;
    if (!pnh.getParam("control_period", dt) || !(dt > 0.0))
    {
      throw std::runtime_error("~control_period missing");
    }
    quadruped_gait::LegJoints nominal;
    for (std::size_t i = 0; i < quadruped_gait::kLegs; ++i)
    {
      for (std::size_t j = 0; j < quadruped_ik::kJointsPerLeg; ++j)
      {
        pnh.getParam("nominal_stance/" + kin.jointNames(i)[j], nominal[i][static_cast<int>(j)]);
      }
    }
    const int warmup = static_cast<int>(std::ceil((params.stand_up_duration + 1.0) / dt));
    for (const bool with_ik : {false, true})
    {
      quadruped_gait::GaitController gait(params, [&kin](std::size_t leg, const Eigen::Vector3d& q) {
        return kin.forward(leg, q);
      });
      quadruped_gait::LegJoints joints = nominal;
      std::vector<double> us;
      us.reserve(static_cast<std::size_t>(cycles));
      double t = 0.0;
      int unreached = 0;
      for (int k = 0; k < cycles + warmup; ++k)
      {
        t += dt;
        gait.setCommand(t, vx, vy, wz);
        gait.setImuOrientation(t, 1.0, 0.0, 0.0, 0.0);
        const auto start = Clock::now();
        const auto targets = gait.update(t, &joints);
        if (with_ik && targets)
        {
          for (std::size_t i = 0; i < quadruped_gait::kLegs; ++i)
          {
            unreached += kin.inverse(i, targets->position[i], joints[i]).reached ? 0 : 1;
          }
        }
        const auto stop = Clock::now();
        if (k >= warmup)  // stood up, walking
        {
          us.push_back(std::chrono::duration<double, std::micro>(stop - start).count());
        }
      }
      report(with_ik ? "gait + IK (4 legs)" : "gait core", us);
      if (with_ik)
      {
        std::printf("IK targets not reached: %d of %d (mode at the end: %s)\n", unreached, 4 * (cycles + warmup),
                    quadruped_gait::modeName(gait.mode()));
      }
    }
  }
  catch (const std::exception& e)
  {
    std::fprintf(stderr, "gait_benchmark: %s\n", e.what());
    return 1;
  }
  return 0;
}
