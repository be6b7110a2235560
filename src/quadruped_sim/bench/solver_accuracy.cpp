// Benchmark (not a test): how far a solver setting (ODE's direct solver, or quickstep at N
// iterations) is from a converged solution (400 quickstep iterations, 3 substeps), on the same
// scripted trial: 2 s standing on flat ground, then 4 s of trotting in place (diagonal legs lift
// alternately, hip pitch and knee +-0.3 rad at 1.5 Hz). Prints per setting: the worst joint
// separation (hinge constraint drift), the standing trunk sag, the RMS joint effort error and the
// trunk position error against the reference, and the CPU time per control step. Used to choose
// physics/solver, substeps and iterations in sim.yaml.
// Usage: solver_accuracy URDF STANCE_YAML [N[:W[:S]] | direct[::S] ...], e.g.
//   d=$(rospack find quadruped_description)
//   u=$d/urdf/quadruped.urdf; n=$d/config/nominal_stance.yaml
//   rosrun quadruped_sim solver_accuracy $u $n direct::2 50:1.3:3 30:1.3:3
#include "quadruped_sim/simulator.h"

#include <time.h>

#include <cmath>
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

double threadCpu()
{
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

struct Trace
{
  std::vector<std::vector<double>> effort;
  std::vector<Eigen::Vector3d> trunk;
  double max_separation = 0.0;  // [m]
  double stand_height = 0.0;    // [m] trunk height at the end of standing
  double cpu_per_step = 0.0;    // [s]
  std::size_t stand_index = 0;  // first control step of the trot
  double rest_accel_std = 0.0;  // [m/s^2] trunk acceleration jitter while standing (last 0.5 s)
  double law_error = 0.0;       // [N m] worst |effort - b Kp (goal - q)| while standing (last 0.5 s)
};

std::string solverLabel(int iterations, double sor)
{
  if (iterations <= 0)
    return "direct (dWorldStep),";
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%d it, SOR %.2f,", iterations, sor);
  return buf;
}

// Worst distance between where the parent says a hinge is and where the child is (ODE constraint drift).
double separation(const Simulator& sim)
{
  double worst = 0.0;
  for (const auto& j : sim.model().joints())
  {
    const Eigen::Vector3d from_parent = (sim.linkPose(j.parent_body) * j.origin).translation();
    worst = std::max(worst, (from_parent - sim.linkPose(j.child_body).translation()).norm());
  }
  return worst;
}

Trace runTrial(const RobotModel& model, const std::vector<double>& stance, int iterations, double sor, int substeps)
{
  SimConfig cfg;
  cfg.initial.joints = stance;
  using Solver = quadruped_sim::PhysicsConfig::Solver;
  cfg.physics.solver = iterations > 0 ? Solver::kQuickStep : Solver::kDirect;
  if (iterations > 0)
    cfg.physics.iterations = iterations;
  if (sor > 0.0)
    cfg.physics.sor = sor;
  if (substeps > 0)
  {
    cfg.physics.substeps = substeps;
    cfg.physics.control_period_ns -= cfg.physics.control_period_ns % substeps;
  }
  Simulator sim(model, Terrain(TerrainConfig()), cfg);
  const double dt = 1e-9 * cfg.physics.control_period_ns;
  const int stand = static_cast<int>(2.0 / dt);
  const int trot = static_cast<int>(4.0 / dt);
  Trace tr;
  tr.stand_index = stand;
  std::vector<double> cmd = stance;
  std::vector<double> acc;
  Eigen::Vector3d v_prev = Eigen::Vector3d::Zero();
  const double c0 = threadCpu();
  for (int k = 0; k < stand + trot; ++k)
  {
    if (k >= stand)
    {
      const double phase = 2.0 * M_PI * 1.5 * (k - stand) * dt;
      for (std::size_t i = 0; i < model.joints().size(); ++i)
      {
        const std::string& name = model.joints()[i].name;
        if (name.find("hip_roll") != std::string::npos)
          continue;
        const bool diagonal_a = name.rfind("fr_", 0) == 0 || name.rfind("bl_", 0) == 0;
        const double lift = std::max(0.0, std::sin(phase + (diagonal_a ? 0.0 : M_PI)));
        const double sign = name.find("knee") != std::string::npos ? 1.0 : -1.0;
        cmd[i] = stance[i] + sign * 0.3 * lift * (stance[i] >= 0.0 ? 1.0 : -1.0);
        cmd[i] = std::clamp(cmd[i], model.joints()[i].lower, model.joints()[i].upper);
      }
    }
    sim.setCommand(cmd);
    sim.step();
    tr.effort.push_back(sim.jointEfforts());
    tr.trunk.push_back(sim.groundTruth().pose.translation());
    tr.max_separation = std::max(tr.max_separation, separation(sim));
    const auto& g = sim.groundTruth();
    const Eigen::Vector3d v = g.pose.linear() * g.linear;
    if (k >= stand - stand / 4 && k < stand)
    {
      acc.push_back((v - v_prev).z() / dt);
      for (std::size_t i = 0; i < model.joints().size(); ++i)
      {
        const double law = model.joints()[i].damping * cfg.servo.position_gain * (cmd[i] - sim.trueJointPositions()[i]);
        tr.law_error = std::max(tr.law_error, std::abs(sim.jointEfforts()[i] - law));
      }
    }
    v_prev = v;
    if (k == stand - 1)
      tr.stand_height = sim.groundTruth().pose.translation().z();
  }
  tr.cpu_per_step = (threadCpu() - c0) / (stand + trot);
  double mean = 0.0, var = 0.0;
  for (double a : acc)
    mean += a / acc.size();
  for (double a : acc)
    var += (a - mean) * (a - mean) / acc.size();
  tr.rest_accel_std = std::sqrt(var);
  return tr;
}
}  // namespace

int main(int argc, char** argv)
{
  if (argc < 3)
  {
    std::fprintf(stderr, "usage: solver_accuracy URDF STANCE_YAML [N[:W[:S]] | direct[::S] ...]\n");
    return 2;
  }
  try
  {
    const RobotModel model = RobotModel::fromUrdf(readFile(argv[1]));
    std::vector<double> stance(model.joints().size(), 0.0);
    for (const auto& [name, angle] : YAML::LoadFile(argv[2]).as<std::map<std::string, double>>())
      if (model.jointIndex(name) >= 0)
        stance[model.jointIndex(name)] = angle;
    // Each argument: N[:W[:S]] (quickstep iterations, SOR factor, substeps per control period; default the
    // SimConfig's), or direct[::S] for ODE's exact solver (dWorldStep).
    struct Case
    {
      int n;
      double sor;
      int substeps;
    };
    std::vector<Case> counts;
    for (int i = 3; i < argc; ++i)
    {
      std::stringstream a(argv[i]);
      std::string n, w, sub;
      std::getline(a, n, ':');
      std::getline(a, w, ':');
      std::getline(a, sub, ':');
      counts.push_back(
          {n == "direct" ? 0 : std::stoi(n), w.empty() ? -1.0 : std::stod(w), sub.empty() ? -1 : std::stoi(sub)});
    }
    if (counts.empty())
      for (int n : {10, 20, 30, 40, 50, 100})
        counts.push_back({n, -1.0, -1});
    const Trace ref = runTrial(model, stance, 400, -1.0, 3);
    std::printf(
        "reference 400 quickstep iterations, 3 substeps: standing trunk height %.5f m, joint separation max %.3f mm, "
        "at rest: accel "
        "jitter %.4f m/s^2, effort - servo law %.4f N m\n",
        ref.stand_height, 1e3 * ref.max_separation, ref.rest_accel_std, ref.law_error);
    for (const auto& [n, sor, substeps] : counts)
    {
      const Trace t = runTrial(model, stance, n, sor, substeps);
      double e2 = 0.0, e2_ref = 0.0, dp_max = 0.0;
      std::size_t cnt = 0;
      // Effort error while standing (last 0.5 s): once the legs move, runs diverge like any chaotic
      // contact trajectory and the difference says little about the solver.
      const std::size_t stand = t.stand_index;
      for (std::size_t k = stand - stand / 4; k < stand; ++k)
      {
        for (std::size_t i = 0; i < t.effort[k].size(); ++i, ++cnt)
        {
          e2 += std::pow(t.effort[k][i] - ref.effort[k][i], 2);
          e2_ref += std::pow(ref.effort[k][i], 2);
        }
      }
      for (std::size_t k = 0; k < t.trunk.size(); ++k)
        dp_max = std::max(dp_max, (t.trunk[k] - ref.trunk[k]).norm());
      std::printf(
          "%-20s %d substeps: CPU %6.1f us/control step (RTF %5.1f) | joint separation max %6.3f "
          "mm | standing "
          "height %+7.3f mm vs ref | standing effort RMS error %.4f N m (RMS effort %.3f) | trunk position error max "
          "%6.2f mm | at rest: accel jitter %.4f m/s^2, effort - servo law %.4f N m\n",
          solverLabel(n, sor > 0.0 ? sor : SimConfig().physics.sor).c_str(),
          substeps > 0 ? substeps : SimConfig().physics.substeps, 1e6 * t.cpu_per_step,
          1e-9 * SimConfig().physics.control_period_ns / t.cpu_per_step, 1e3 * t.max_separation,
          1e3 * (t.stand_height - ref.stand_height), std::sqrt(e2 / cnt), std::sqrt(e2_ref / cnt), 1e3 * dp_max,
          t.rest_accel_std, t.law_error);
    }
  }
  catch (const std::exception& e)
  {
    std::fprintf(stderr, "solver_accuracy: %s\n", e.what());
    return 1;
  }
  return 0;
}
