// ik_benchmark: time for the IK of all four legs per control cycle over a trot-like foot target
// sequence (stance: feet sweep back at the body speed; swing: cosine forward with a step height),
// for the KDL solver warm-started from the previous cycle, the same cold-started, and the closed
// form. Prints median, p99 and max per cycle. Not a test: nothing is asserted on time.
//
// usage: ik_benchmark URDF STANCE_YAML [--period s] [--duty-factor b] [--step-height m] [--vx m/s]
//                     [--vy m/s] [--dt s] [--seconds s]
// Defaults are a trot of quadruped_bringup's gait parameters (docs/architecture.md, "Parameters").
#include "quadruped_ik/closed_form_leg.h"
#include "quadruped_ik/leg_kinematics.h"

#include <quadruped_common/files.h>

#include <Eigen/Core>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <stdexcept>
#include <string>

#include <yaml-cpp/yaml.h>
#include <vector>

namespace
{
using Clock = std::chrono::steady_clock;
using quadruped_ik::kLegCount;
using Targets = std::array<Eigen::Vector3d, kLegCount>;

std::map<std::string, double> readFlatYaml(const std::string& path)
{
  return YAML::LoadFile(path).as<std::map<std::string, double>>();
}

struct Gait
{
  double period = 0.5;        // [s]
  double duty = 0.6;          // [-]
  double step_height = 0.03;  // [m]
  double vx = 0.2;            // [m/s]
  double vy = 0.05;           // [m/s]
  double dt = 0.0033;         // [s]
  double seconds = 20.0;      // [s] of walking per pass
};

// Trot: fr, bl in phase; fl, br half a period later (kLegNames order fr, fl, br, bl).
std::vector<Targets> trotSequence(const Targets& nominal, const Gait& g)
{
  const std::array<double, kLegCount> offset = {0.0, 0.5, 0.5, 0.0};
  const Eigen::Vector3d v(g.vx, g.vy, 0.0);
  const Eigen::Vector3d half_stride = 0.5 * g.duty * g.period * v;
  std::vector<Targets> seq;
  const int n = static_cast<int>(g.seconds / g.dt);
  for (int k = 0; k < n; ++k)
  {
    const double phase = std::fmod(k * g.dt / g.period, 1.0);
    Targets t;
    for (std::size_t leg = 0; leg < kLegCount; ++leg)
    {
      const double phi = std::fmod(phase + offset[leg], 1.0);
      Eigen::Vector3d p = nominal[leg];
      if (phi < g.duty)
        p += half_stride - 2.0 * half_stride * (phi / g.duty);
      else
      {
        const double s = (phi - g.duty) / (1.0 - g.duty);
        p += -half_stride + half_stride * (1.0 - std::cos(M_PI * s));
        p.z() += 0.5 * g.step_height * (1.0 - std::cos(2.0 * M_PI * s));
      }
      t[leg] = p;
    }
    seq.push_back(t);
  }
  return seq;
}

struct Stats
{
  double median, p99, max, mean;
};

Stats stats(std::vector<double> v)
{
  std::sort(v.begin(), v.end());
  double sum = 0.0;
  for (double x : v)
    sum += x;
  const auto at = [&](double f) {
    return v[std::min(v.size() - 1, static_cast<std::size_t>(f * v.size()))];
  };
  return {at(0.5), at(0.99), v.back(), sum / v.size()};
}

void print(const char* name, const Stats& s, double cycle)
{
  std::printf(
      "%-28s median %7.2f us  p99 %7.2f us  max %8.2f us  mean %7.2f us  (p99 = %.2f %% of the %.1f ms cycle)\n", name,
      1e6 * s.median, 1e6 * s.p99, 1e6 * s.max, 1e6 * s.mean, 100.0 * s.p99 / cycle, 1e3 * cycle);
}
}  // namespace

int main(int argc, char** argv)
{
  if (argc < 3)
  {
    std::fprintf(stderr,
                 "usage: %s URDF STANCE_YAML [--period s] [--duty-factor b] [--step-height m] [--vx m/s] "
                 "[--vy m/s] [--dt s] [--seconds s]\n",
                 argv[0]);
    return 2;
  }
  Gait g;
  const std::map<std::string, double*> options = {{"--period", &g.period},
                                                  {"--duty-factor", &g.duty},
                                                  {"--step-height", &g.step_height},
                                                  {"--vx", &g.vx},
                                                  {"--vy", &g.vy},
                                                  {"--dt", &g.dt},
                                                  {"--seconds", &g.seconds}};
  for (int i = 3; i + 1 < argc; i += 2)
  {
    const auto it = options.find(argv[i]);
    if (it == options.end())
    {
      std::fprintf(stderr, "unknown option %s\n", argv[i]);
      return 2;
    }
    *it->second = std::atof(argv[i + 1]);
  }
  try
  {
    const quadruped_ik::LegKinematics kin(quadruped_common::readTextFile(argv[1]));
    const auto stance = readFlatYaml(argv[2]);
    Targets nominal;
    Targets q_nominal;
    std::vector<quadruped_ik::ClosedFormLeg> closed;
    for (std::size_t leg = 0; leg < kLegCount; ++leg)
    {
      for (std::size_t j = 0; j < 3; ++j)
        q_nominal[leg](j) = stance.at(kin.jointNames(leg)[j]);
      nominal[leg] = kin.forward(leg, q_nominal[leg]);
      closed.emplace_back(kin.chain(leg), kin.lowerLimits(leg), kin.upperLimits(leg));
    }
    const std::vector<Targets> seq = trotSequence(nominal, g);
    std::printf(
        "trot: T %.3f s, duty factor %.2f, step height %.3f m, v (%.3f, %.3f) m/s, dt %.4f s, %zu cycles "
        "x 5 passes\n",
        g.period, g.duty, g.step_height, g.vx, g.vy, g.dt, seq.size());

    std::vector<double> t_warm, t_cold, t_closed;
    std::size_t unreached = 0, closed_failed = 0, unreached_expected = 0;
    double max_disagreement = 0.0, max_error = 0.0;
    std::vector<int> iterations;
    for (int pass = 0; pass < 5; ++pass)
    {
      Targets q_warm = q_nominal, q_closed = q_nominal;
      for (const Targets& targets : seq)
      {
        auto t0 = Clock::now();
        int it = 0;
        for (std::size_t leg = 0; leg < kLegCount; ++leg)
        {
          const auto r = kin.inverse(leg, targets[leg], q_warm[leg]);
          unreached += !r.reached;
          max_error = std::max(max_error, r.error);
          it += r.iterations;
        }
        t_warm.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
        iterations.push_back(it);

        t0 = Clock::now();
        for (std::size_t leg = 0; leg < kLegCount; ++leg)
        {
          Eigen::Vector3d q = kin.midRange(leg);
          unreached += !kin.inverse(leg, targets[leg], q).reached;
        }
        t_cold.push_back(std::chrono::duration<double>(Clock::now() - t0).count());

        t0 = Clock::now();
        for (std::size_t leg = 0; leg < kLegCount; ++leg)
          closed_failed += !closed[leg].inverse(targets[leg], q_closed[leg], q_closed[leg]);
        t_closed.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
        for (std::size_t leg = 0; leg < kLegCount; ++leg)
          max_disagreement = std::max(max_disagreement, (q_closed[leg] - q_warm[leg]).cwiseAbs().maxCoeff());
      }
    }
    print("KDL NR_JL, warm start", stats(t_warm), g.dt);
    print("KDL NR_JL, cold start", stats(t_cold), g.dt);
    print("closed form", stats(t_closed), g.dt);
    // Failure path, per leg: a target far below (beyond the reach bound) and one on the hip pitch
    // axis (inside the reach bound, closer than the folded knee allows: every restart runs).
    const Eigen::Vector3d hip_axis = closed[0].rollOrigin() + Eigen::Vector3d(0.0, closed[0].lateralOffset(), 0.0);
    const std::array<std::pair<const char*, Eigen::Vector3d>, 2> bad = {
        {{"unreachable far, 1 leg", nominal[0] + Eigen::Vector3d(0.0, 0.0, -1.0)},
         {"unreachable near hip, 1 leg", hip_axis}}};
    for (const auto& b : bad)
    {
      std::vector<double> t_unreachable;
      for (int i = 0; i < 1000; ++i)
      {
        Eigen::Vector3d q = q_nominal[0];
        const auto t0 = Clock::now();
        unreached_expected += !kin.inverse(0, b.second, q).reached;
        t_unreachable.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
      }
      print(b.first, stats(t_unreachable), g.dt);
    }
    std::sort(iterations.begin(), iterations.end());
    std::printf("warm-start Newton iterations per cycle (4 legs): median %d, max %d\n",
                iterations[iterations.size() / 2], iterations.back());
    std::printf(
        "unreached solves: %zu, closed-form failures: %zu, max IK error %.3g m, max |q_kdl - q_closed| "
        "%.3g rad\n",
        unreached, closed_failed, max_error, max_disagreement);
    return unreached == 0 && closed_failed == 0 && unreached_expected == 2000 ? 0 : 1;
  }
  catch (const std::exception& e)
  {
    std::fprintf(stderr, "ik_benchmark: %s\n", e.what());
    return 1;
  }
}
