// Benchmark (not a test): cost of one simulator control step (physics substeps + servo, sensor,
// human and fall models) against bare ODE substeps (collision + ODE step only) of the same model,
// standing on flat ground and on bumps. Prints median and p99 and the real-time factor on one core.
// Usage: sim_benchmark URDF STANCE_YAML [seconds of simulated time per case, default 20], e.g.
//   d=$(rospack find quadruped_description)
//   rosrun quadruped_sim sim_benchmark $d/urdf/quadruped.urdf $d/config/nominal_stance.yaml
#include "quadruped_sim/simulator.h"

#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

using quadruped_sim::RobotModel;
using quadruped_sim::SimConfig;
using quadruped_sim::Simulator;
using quadruped_sim::Terrain;
using quadruped_sim::TerrainConfig;

namespace
{
std::string readFile(const std::string& path)
{
  std::ifstream in(path);
  if (!in)
    throw std::runtime_error("cannot read " + path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<double> readStance(const std::string& path, const RobotModel& model)
{
  std::vector<double> q(model.joints().size(), 0.0);
  for (const auto& [name, angle] : YAML::LoadFile(path).as<std::map<std::string, double>>())
  {
    const int j = model.jointIndex(name);
    if (j >= 0)
      q[j] = angle;
  }
  return q;
}

struct Stats
{
  double median, p99;
};

Stats stats(std::vector<double> v)
{
  std::sort(v.begin(), v.end());
  return {v[v.size() / 2], v[std::min(v.size() - 1, v.size() * 99 / 100)]};
}

using Clock = std::chrono::steady_clock;

// CPU time of this thread [s]: on a shared machine the wall clock also counts other processes.
double threadCpu()
{
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

void run(const char* label, const RobotModel& model, const TerrainConfig& tc, SimConfig cfg, double seconds)
{
  Simulator sim(model, Terrain(tc), cfg);
  const int steps = static_cast<int>(seconds / (1e-9 * cfg.physics.control_period_ns));
  for (int k = 0; k < 300; ++k)  // settle
    sim.step();
  std::vector<double> full(steps), bare(steps * cfg.physics.substeps);
  const std::vector<double> hold = sim.targets();
  const auto t0 = Clock::now();
  const double c0 = threadCpu();
  for (int k = 0; k < steps; ++k)
  {
    const auto a = Clock::now();
    sim.setCommand(hold);
    sim.step();
    full[k] = std::chrono::duration<double, std::micro>(Clock::now() - a).count();
  }
  const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
  const double cpu = threadCpu() - c0;
  // Bare ODE substeps from the same settled state: short bursts (0.1 s, in which the servo rows left
  // at their last command barely move the robot), re-settling with full steps in between.
  for (std::size_t k = 0; k < bare.size();)
  {
    for (int j = 0; j < 30; ++j)
    {
      sim.setCommand(hold);
      sim.step();
    }
    for (int j = 0; j < 90 && k < bare.size(); ++j, ++k)
    {
      const auto a = Clock::now();
      sim.stepPhysicsOnly();
      bare[k] = std::chrono::duration<double, std::micro>(Clock::now() - a).count();
    }
  }
  const Stats f = stats(full);
  const Stats b = stats(bare);
  const double dt_us = 1e-3 * cfg.physics.control_period_ns;
  std::printf(
      "%-34s control step %7.1f us median %7.1f us p99 | per substep %6.1f us vs bare ODE %6.1f us "
      "median (p99 %6.1f) | RTF wall %5.1f, median-based %5.1f, thread CPU time %5.1f\n",
      label, f.median, f.p99, f.median / cfg.physics.substeps, b.median, b.p99, steps * 1e-6 * dt_us / wall,
      dt_us / f.median, steps * 1e-6 * dt_us / cpu);
}
}  // namespace

int main(int argc, char** argv)
{
  if (argc < 3)
  {
    std::fprintf(stderr, "usage: sim_benchmark URDF STANCE_YAML [seconds]\n");
    return 2;
  }
  const std::string urdf = argv[1];
  const std::string stance = argv[2];
  const double seconds = argc > 3 ? std::stod(argv[3]) : 20.0;
  try
  {
    const RobotModel model = RobotModel::fromUrdf(readFile(urdf));
    SimConfig cfg;
    cfg.initial.joints = readStance(stance, model);
    TerrainConfig flat;
    TerrainConfig bumps;
    bumps.type = TerrainConfig::Type::kBumps;
    std::printf(
        "model: %zu bodies, %zu joints, %.3f kg; control period %.2f ms in %d substeps; %g s simulated "
        "per case\n",
        model.bodies().size(), model.joints().size(), model.totalMass(), 1e-6 * cfg.physics.control_period_ns,
        cfg.physics.substeps, seconds);
    run("flat, direct solver", model, flat, cfg, seconds);
    run("bumps 2 cm, direct solver", model, bumps, cfg, seconds);
    // docs/architecture.md, Simulator's iterative solver, for comparison.
    SimConfig quick = cfg;
    quick.physics.solver = quadruped_sim::PhysicsConfig::Solver::kQuickStep;
    quick.physics.substeps = 3;
    quick.physics.control_period_ns -= quick.physics.control_period_ns % 3;
    run("flat, quickstep 50 it, 3 substeps", model, flat, quick, seconds);
    quick.physics.iterations = 20;
    run("flat, quickstep 20 it, 3 substeps", model, flat, quick, seconds);
  }
  catch (const std::exception& e)
  {
    std::fprintf(stderr, "sim_benchmark: %s\n", e.what());
    return 1;
  }
  return 0;
}
