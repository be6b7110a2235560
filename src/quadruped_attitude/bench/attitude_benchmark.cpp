// Benchmark: attitude filter update time per sample (IMU update, and IMU + magnetometer update),
// on a synthetic 200 Hz MPU-9250 stream with turns. Prints median and p99 in microseconds.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>

#include "quadruped_attitude/attitude_filter.h"
#include "synthetic_imu.h"

using quadruped_attitude::AttitudeFilter;
using quadruped_attitude::AttitudeFilterParams;

namespace
{
void report(const char* name, std::vector<double>& us)
{
  std::sort(us.begin(), us.end());
  const double median = us[us.size() / 2];
  const double p99 = us[static_cast<std::size_t>(0.99 * (us.size() - 1))];
  std::printf("%-34s n=%zu  median %.3f us  p99 %.3f us  max %.3f us\n", name, us.size(), median, p99, us.back());
}

void bench(bool use_mag)
{
  AttitudeFilterParams p;
  p.use_mag = use_mag;
  AttitudeFilter f(p);
  quadruped_attitude::test::SyntheticImu imu(200.0, quadruped_attitude::test::ImuNoise(), 1,
                                             Eigen::Quaterniond::Identity());
  const int n = 200 * 120;  // two minutes of data
  std::vector<double> us;
  us.reserve(n);
  for (int k = 0; k < n; ++k)
  {
    const double t = k / 200.0;
    const double wz = (static_cast<int>(t) / 10) % 2 ? 0.3 : 0.0;  // alternate 10 s rest / 10 s turn
    imu.step(Eigen::Vector3d(0.0, 0.0, wz));
    const auto t0 = std::chrono::steady_clock::now();
    f.update(imu.t(), imu.gyro(), imu.accel());
    if (use_mag)
    {
      f.updateMag(imu.t(), imu.mag());
    }
    const auto t1 = std::chrono::steady_clock::now();
    if (f.initialised())
    {
      us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    }
  }
  report(use_mag ? "update + updateMag (use_mag true)" : "update (use_mag false)", us);
}
}  // namespace

int main()
{
  bench(false);
  bench(true);
  return 0;
}
