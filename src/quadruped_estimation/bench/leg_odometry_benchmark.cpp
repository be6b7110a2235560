// Benchmark (not a test): cost of one control cycle of the leg odometry (one IMU sample + one leg update with
// two or four stance feet: FK + Jacobian per foot, prediction, sequential Kalman updates). Prints median and
// p99 over many cycles. Usage: leg_odometry_benchmark <quadruped.urdf> [cycles]
#include "quadruped_estimation/leg_odometry.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace qe = quadruped_estimation;

int main(int argc, char** argv)
{
  if (argc < 2)
  {
    std::fprintf(stderr, "usage: %s <quadruped.urdf> [cycles]\n", argv[0]);
    return 2;
  }
  std::ifstream in(argv[1]);
  std::stringstream ss;
  ss << in.rdbuf();
  const int cycles = argc > 2 ? std::max(100, std::atoi(argv[2])) : 30000;
  qe::LegOdometry odom(qe::LegOdometryConfig(), quadruped_ik::LegKinematics(ss.str()));
  const double dt = 1.0 / 300.0;
  for (int feet : {4, 2})
  {
    std::vector<double> us;
    us.reserve(static_cast<std::size_t>(cycles));
    odom.reset();
    for (int k = 0; k < cycles; ++k)
    {
      const double t = k * dt;
      qe::ImuInput imu;
      imu.linear_acceleration = Eigen::Vector3d(0.01 * std::sin(t), 0.0, 9.80665);
      imu.orientation_covariance = 1e-4 * Eigen::Matrix3d::Identity();
      qe::LegInput legs;
      for (std::size_t i = 0; i < qe::kLegs; ++i)
      {
        const double s = i < 2 ? 1.0 : -1.0;
        legs.q[i] = Eigen::Vector3d(0.01 * std::sin(3.0 * t), s * 0.795399, -s * 1.590798);
        legs.dq[i] = Eigen::Vector3d(0.03 * std::cos(3.0 * t), 0.01, -0.02);
        legs.valid[i] = true;
        // Trot: diagonal pairs alternate every 0.25 s; with 4 feet all are down.
        const bool pair = std::fmod(t, 0.5) < 0.25;
        legs.in_stance[i] = feet == 4 || ((i == 0 || i == 3) == pair);
        legs.stance_progress[i] = std::fmod(t, 0.25) / 0.25;
      }
      const auto t0 = std::chrono::steady_clock::now();
      odom.addImu(t, imu);
      odom.addLegs(t, legs);
      const auto t1 = std::chrono::steady_clock::now();
      us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    }
    std::sort(us.begin(), us.end());
    std::printf(
        "leg odometry cycle (IMU + legs), %d stance feet, %d cycles: median %.2f us, p99 %.2f us, max %.2f us\n", feet,
        cycles, us[us.size() / 2], us[us.size() * 99 / 100], us.back());
  }
  return 0;
}
