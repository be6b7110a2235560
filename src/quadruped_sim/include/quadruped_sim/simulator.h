// ROS-free simulator core: the robot of a RobotModel in an ODE 0.16 world on a Terrain, with XM430
// servo models, IMU, load cell, a human at the handle and external disturbances. Time advances only
// through step(); the caller (sim_node, tests, benchmark) owns the clock. One instance per thread
// (this ODE build has no thread-local storage: use it from a single thread).
#pragma once

#include "quadruped_sim/human_model.h"
#include "quadruped_sim/robot_model.h"
#include "quadruped_sim/sensor_models.h"
#include "quadruped_sim/servo_model.h"
#include "quadruped_sim/terrain.h"

#include <Eigen/Geometry>

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

namespace quadruped_sim
{
struct PhysicsConfig
{
  // kQuickStep: dWorldQuickStep, iterative (SOR, `iterations`); kDirect: dWorldStep, ODE's exact (Dantzig LCP)
  // solver, whose cost grows with the cube of the constraint rows but is fixed per step.
  enum class Solver
  {
    kQuickStep,
    kDirect
  };
  Solver solver = Solver::kDirect;
  std::int64_t control_period_ns = 3300000;  // [ns] one control cycle (docs/architecture.md, Control cycle)
  int substeps = 2;                          // physics steps per control cycle
  double gravity = 9.80665;                  // [m/s^2]
  int iterations = 50;                       // ODE quickstep iterations
  double sor = 1.3;                          // quickstep over-relaxation
  double erp = 0.2;                          // world ERP (joints)
  double cfm = 1e-9;                         // world CFM (joints)
  double contact_mu = 1.0;                   // Coulomb friction (dContactApprox1)
  double contact_erp = 0.2;                  // contact ERP
  double contact_cfm = 1e-5;                 // contact CFM
  double max_correcting_vel = 1.0;           // [m/s] ODE contact max correcting velocity
  double surface_layer = 0.001;              // [m] ODE contact surface layer
  std::uint32_t seed = 1;                    // dRandSetSeed and sensor noise
};

struct InitialState
{
  double x = 0.0;              // [m] base_link in world
  double y = 0.0;              // [m]
  double yaw = 0.0;            // [rad]
  double height = 0.15;        // [m] base_link above the highest terrain point under the feet
  double drop = 0.0;           // [m] extra clearance: the robot is released this high
  std::vector<double> joints;  // [rad] initial positions = initial servo targets (joint order)
  bool fix_base = false;       // base_link welded to the world (servo tests, bench)
};

// What the robot carries: a uniform box rigidly on the trunk (base_link). Defaults: nothing.
struct PayloadConfig
{
  double mass = 0.0;                                         // [kg] 0: no payload
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();          // [m] box centre in base_link
  Eigen::Vector3d size = Eigen::Vector3d(0.10, 0.10, 0.05);  // [m] box edge lengths (its inertia)
};

struct SimConfig
{
  PhysicsConfig physics;
  ServoConfig servo;
  ImuConfig imu;
  LoadCellConfig loadcell;
  HumanConfig human;
  PayloadConfig payload;
  InitialState initial;
  double fall_tilt = 1.0471975511965976;  // [rad] tilt beyond which the robot counts as fallen
  std::string imu_frame = "imu_link";
  std::string loadcell_frame = "loadcell_link";
};

struct GroundTruth
{
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // base_link in world
  Eigen::Vector3d linear = Eigen::Vector3d::Zero();        // [m/s] base_link origin, in base_link
  Eigen::Vector3d angular = Eigen::Vector3d::Zero();       // [rad/s] in base_link
};

struct SimCounters
{
  std::uint64_t steps = 0;
  std::uint64_t commands = 0;
  std::uint64_t clamped = 0;           // command values outside the joint limits, clamped
  std::uint64_t non_finite = 0;        // NaN/inf command values, replaced by the previous target
  std::uint64_t latency_overflow = 0;  // commands dropped because the latency queue was full
};

class Simulator
{
public:
  // Throws std::invalid_argument on inconsistent configuration (naming the parameter).
  Simulator(RobotModel model, Terrain terrain, SimConfig config);
  ~Simulator();
  Simulator(const Simulator&) = delete;
  Simulator& operator=(const Simulator&) = delete;

  // Back to the initial state: world rebuilt, time 0, seeds restored, targets = initial joints.
  void reset();

  // Servo targets in joint order [rad] (velocity optional, may be null or empty). They reach the
  // motors after servo.latency. Out-of-range values are clamped to the URDF limits, NaN/inf keep the
  // previous target; both are counted. Returns the number of values changed. Throws
  // std::invalid_argument only for a size mismatch.
  int setCommand(const std::vector<double>& position, const std::vector<double>* velocity = nullptr);

  void setTorqueEnabled(bool on);
  bool torqueEnabled() const
  {
    return servo_.torqueEnabled();
  }
  // Force [N] and torque [N m] (world axes) on base_link's centre of mass for `duration` seconds, from sim
  // time start_ns (at once if that is not in the future). Both ends fall on the physics substeps.
  void applyWrench(const Eigen::Vector3d& force, const Eigen::Vector3d& torque, double duration,
                   std::int64_t start_ns = 0);
  // Test hook: external torque [N m] about joint j's axis, on the child (reaction on the parent), until changed.
  void setExternalJointTorque(int joint, double torque);

  // One control period: physics substeps, then sensors at the new time.
  void step();
  // Bare physics substep of the same world (collision + quickstep, no servo/sensor work): benchmark baseline.
  void stepPhysicsOnly();

  std::int64_t timeNs() const
  {
    return time_ns_;
  }
  double time() const
  {
    return 1e-9 * static_cast<double>(time_ns_);
  }
  const RobotModel& model() const
  {
    return model_;
  }
  const Terrain& terrain() const
  {
    return terrain_;
  }
  const SimConfig& config() const
  {
    return config_;
  }
  std::size_t jointCount() const
  {
    return model_.joints().size();
  }

  // /joint_states as the servo reports them (quantised) and the true values.
  const std::vector<double>& jointPositions() const
  {
    return q_meas_;
  }
  const std::vector<double>& jointVelocities() const
  {
    return dq_meas_;
  }
  // [N m] as Present Current reports it (servo.current_quantisation), else the true value.
  const std::vector<double>& jointEfforts() const
  {
    return effort_meas_;
  }
  const std::vector<double>& trueJointEfforts() const
  {
    return effort_;
  }
  const std::vector<double>& trueJointPositions() const
  {
    return q_true_;
  }
  const std::vector<double>& targets() const
  {
    return servo_.targets();
  }
  const ServoModel& servo() const
  {
    return servo_;
  }
  const ImuSample& imu() const
  {
    return imu_model_.sample();
  }
  double imuGyroStd() const;
  double imuAccelStd() const;
  double loadcellForce() const
  {
    return loadcell_model_.value();
  }
  // Whether the last step took a new load-cell / magnetometer sample (the drivers publish only those).
  bool loadcellFresh() const
  {
    return loadcell_model_.fresh();
  }
  bool magFresh() const
  {
    return imu_model_.magFresh();
  }
  // Held load-cell wrench (force x [N], force y [N], torque z [N m]) in loadcell_link.
  const Eigen::Vector3d& loadcellWrench() const
  {
    return loadcell_model_.wrench();
  }
  double trueHandleForce() const
  {
    return handle_wrench_.x();
  }
  // True wrench of the hand on the handle (force x, force y, torque z) in loadcell_link.
  const Eigen::Vector3d& trueHandleWrench() const
  {
    return handle_wrench_;
  }
  // The worker holds the handle's dead-man button.
  bool buttonHeld() const
  {
    return human_.buttonHeld(time());
  }
  double handHeading() const
  {
    return human_.handHeading();
  }
  const Eigen::Vector3d& handPosition() const
  {
    return human_.handPosition();
  }
  const GroundTruth& groundTruth() const
  {
    return truth_;
  }
  bool fallen() const
  {
    return fallen_;
  }
  bool trunkContact() const
  {
    return trunk_contact_;
  }
  double tilt() const
  {
    return tilt_;
  }
  const SimCounters& counters() const
  {
    return counters_;
  }
  // World pose of a model frame (FrameSpec index) or of a body's link frame.
  Eigen::Isometry3d framePose(int frame) const;
  Eigen::Isometry3d linkPose(int body) const;
  // Height [m] of the ODE terrain geometry at (x, y), found with a vertical ray (NaN if it misses):
  // checks the geometry ODE collides with against Terrain::height, e.g. the heightfield orientation.
  double probeTerrainHeight(double x, double y) const;
  // Deepest penetration [m, >= 0] of any contact in the last substep.
  double maxPenetration() const
  {
    return max_penetration_;
  }

private:
  struct Ode;
  // The ODE world builder, in the order reset() calls it: world and contact surface, terrain geometry,
  // the root pose that puts the robot at its initial height above the ground, then bodies and hinges.
  void build();
  void buildWorld();
  void buildTerrain();
  Eigen::Isometry3d initialRootPose() const;
  void buildRobot(const Eigen::Isometry3d& root);
  void destroy();
  void addPayload();
  void servoUpdate();
  void substep(double t, double dt);
  void worldStep(double dt);
  void sense(double dt);

  RobotModel model_;
  Terrain terrain_;
  SimConfig config_;
  std::unique_ptr<Ode> ode_;
  Rng rng_;
  unsigned long ode_rand_ = 1;  // this simulator's state of ODE's global dRand generator
  ImuModel imu_model_;
  LoadCellModel loadcell_model_;
  HumanModel human_;

  ServoModel servo_;
  std::vector<double> ext_torque_;
  std::vector<double> q_true_, q_meas_, dq_meas_, effort_, effort_meas_;
  std::int64_t time_ns_ = 0;
  Eigen::Vector3d wrench_force_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d wrench_torque_ = Eigen::Vector3d::Zero();
  std::int64_t wrench_start_ns_ = 0;
  std::int64_t wrench_end_ns_ = 0;
  Eigen::Vector3d handle_wrench_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d imu_vel_prev_ = Eigen::Vector3d::Zero();
  GroundTruth truth_;
  bool fallen_ = false;
  bool trunk_contact_ = false;
  double tilt_ = 0.0;
  double max_penetration_ = 0.0;
  int imu_frame_ = -1;
  int loadcell_frame_ = -1;
  SimCounters counters_;
};
}  // namespace quadruped_sim
