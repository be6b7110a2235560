#include "quadruped_sim/simulator.h"

#include <ode/ode.h>
#include <quadruped_common/validate.h>
#include <quadruped_dynamixel/xm430.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <stdexcept>

namespace quadruped_sim
{
using quadruped_common::requirePositive;

namespace
{
constexpr unsigned long kRobotCategory = 1u;
constexpr unsigned long kTerrainCategory = 2u;
constexpr int kMaxContactsPerPair = 4;

void initOdeOnce()
{
  static std::once_flag once;
  std::call_once(once, [] {
    dInitODE2(0);
    dAllocateODEDataForThread(dAllocateMaskAll);
  });
}

void toOde(const Eigen::Matrix3d& r, dMatrix3 out)
{
  for (int i = 0; i < 3; ++i)
  {
    for (int j = 0; j < 3; ++j)
      out[4 * i + j] = r(i, j);
    out[4 * i + 3] = 0.0;
  }
}

Eigen::Matrix3d fromOde(const dReal* r)
{
  Eigen::Matrix3d m;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      m(i, j) = r[4 * i + j];
  return m;
}

Eigen::Vector3d vec(const dReal* v)
{
  return Eigen::Vector3d(v[0], v[1], v[2]);
}

double quantise(double v, double step)
{
  return step > 0.0 ? step * std::round(v / step) : v;
}
}  // namespace

struct Simulator::Ode
{
  dWorldID world = nullptr;
  dSpaceID space = nullptr;
  dJointGroupID contacts = nullptr;
  std::vector<dGeomID> terrain;  // plane, heightfield, or plane + box (step)
  dHeightfieldDataID heightfield = nullptr;
  std::vector<dBodyID> bodies;
  std::vector<dGeomID> geoms;
  std::vector<dJointID> hinges;
  std::vector<dJointFeedback> feedback;
  dJointID weld = nullptr;
  dSurfaceParameters surface{};
  // Written by the collision callback during one substep.
  bool trunk_contact = false;
  double max_penetration = 0.0;

  static void nearCallback(void* data, dGeomID a, dGeomID b)
  {
    Ode& o = *static_cast<Ode*>(data);
    const dBodyID b1 = dGeomGetBody(a);
    const dBodyID b2 = dGeomGetBody(b);
    if (b1 && b2 && dAreConnectedExcluding(b1, b2, dJointTypeContact))
      return;
    dContactGeom cg[kMaxContactsPerPair];
    const int n = dCollide(a, b, kMaxContactsPerPair, cg, sizeof(dContactGeom));
    for (int i = 0; i < n; ++i)
    {
      dContact c;
      c.surface = o.surface;
      c.geom = cg[i];
      const dJointID j = dJointCreateContact(o.world, o.contacts, &c);
      dJointAttach(j, b1, b2);
      o.max_penetration = std::max(o.max_penetration, static_cast<double>(cg[i].depth));
    }
    if (n > 0 && ((b1 && b1 == o.bodies[0]) || (b2 && b2 == o.bodies[0])))
      o.trunk_contact = true;
  }
};

Simulator::Simulator(RobotModel model, Terrain terrain, SimConfig config)
  : model_(std::move(model)),
    terrain_(std::move(terrain)),
    config_(std::move(config)),
    imu_model_(config_.imu),
    loadcell_model_(config_.loadcell),
    human_(config_.human),
    servo_(config_.servo, model_.joints(), config_.physics.control_period_ns)
{
  initOdeOnce();
  const PhysicsConfig& p = config_.physics;
  if (p.control_period_ns <= 0 || p.substeps < 1 || p.control_period_ns % p.substeps != 0)
    throw std::invalid_argument("physics: control_period must be > 0 and a whole number of ns per substep");
  if (p.iterations < 1)
    throw std::invalid_argument("physics/iterations must be >= 1");
  requirePositive(p.sor, "physics/sor");
  requirePositive(p.erp, "physics/erp");
  requirePositive(p.contact_erp, "contact/erp");
  requirePositive(p.max_correcting_vel, "contact/max_correcting_vel");
  if (!std::isfinite(p.gravity) || !std::isfinite(p.cfm) || p.cfm < 0.0 || !std::isfinite(p.contact_cfm) ||
      p.contact_cfm < 0.0 || !std::isfinite(p.contact_mu) || p.contact_mu < 0.0 || !std::isfinite(p.surface_layer) ||
      p.surface_layer < 0.0)
    throw std::invalid_argument("physics: gravity, cfm, contact cfm, mu and surface_layer must be finite (and >= 0)");
  if (!std::isfinite(config_.fall_tilt) || config_.fall_tilt <= 0.0)
    throw std::invalid_argument("fall_tilt must be > 0");

  const std::size_t n = model_.joints().size();
  if (config_.initial.joints.empty())
    config_.initial.joints.assign(n, 0.0);
  if (config_.initial.joints.size() != n)
    throw std::invalid_argument("initial joints: " + std::to_string(config_.initial.joints.size()) + " values for " +
                                std::to_string(n) + " joints");
  const InitialState& in = config_.initial;
  if (!std::isfinite(in.x + in.y + in.yaw + in.height + in.drop) || in.height <= 0.0)
    throw std::invalid_argument("initial pose must be finite with height > 0");

  servo_.reset(in.joints);  // checks the initial joints against the limits
  imu_frame_ = model_.frameIndex(config_.imu_frame);
  loadcell_frame_ = model_.frameIndex(config_.loadcell_frame);
  if (imu_frame_ < 0 || model_.frames()[imu_frame_].body != 0)
    throw std::invalid_argument("imu frame '" + config_.imu_frame + "' is not a frame on the root link");
  if (loadcell_frame_ < 0 || model_.frames()[loadcell_frame_].body != 0)
    throw std::invalid_argument("loadcell frame '" + config_.loadcell_frame + "' is not a frame on the root link");

  addPayload();
  ext_torque_.assign(n, 0.0);
  q_true_.assign(n, 0.0);
  q_meas_.assign(n, 0.0);
  dq_meas_.assign(n, 0.0);
  effort_.assign(n, 0.0);
  effort_meas_.assign(n, 0.0);
  reset();
}

Simulator::~Simulator()
{
  destroy();
}

void Simulator::destroy()
{
  if (!ode_)
    return;
  if (ode_->contacts)
    dJointGroupDestroy(ode_->contacts);
  if (ode_->space)
    dSpaceDestroy(ode_->space);  // destroys the geoms it holds (cleanup mode on by default)
  if (ode_->heightfield)
    dGeomHeightfieldDataDestroy(ode_->heightfield);
  if (ode_->world)
    dWorldDestroy(ode_->world);  // destroys bodies and joints
  ode_.reset();
}

void Simulator::build()
{
  ode_ = std::make_unique<Ode>();
  buildWorld();
  buildTerrain();
  buildRobot(initialRootPose());
}

void Simulator::buildWorld()
{
  const PhysicsConfig& p = config_.physics;
  Ode& o = *ode_;
  o.world = dWorldCreate();
  dWorldSetGravity(o.world, 0, 0, -p.gravity);
  dWorldSetERP(o.world, p.erp);
  dWorldSetCFM(o.world, p.cfm);
  dWorldSetQuickStepNumIterations(o.world, p.iterations);
  dWorldSetQuickStepW(o.world, p.sor);
  dWorldSetContactMaxCorrectingVel(o.world, p.max_correcting_vel);
  dWorldSetContactSurfaceLayer(o.world, p.surface_layer);
  dWorldSetAutoDisableFlag(o.world, 0);
  // A simple space collides in insertion order: deterministic, and cheap for a handful of geoms.
  o.space = dSimpleSpaceCreate(nullptr);
  o.contacts = dJointGroupCreate(0);
  o.surface.mode = dContactApprox1 | dContactSoftERP | dContactSoftCFM;
  o.surface.mu = p.contact_mu;
  o.surface.soft_erp = p.contact_erp;
  o.surface.soft_cfm = p.contact_cfm;
}

void Simulator::buildTerrain()
{
  Ode& o = *ode_;
  switch (terrain_.type())
  {
    case TerrainConfig::Type::kFlat:
      o.terrain.push_back(dCreatePlane(o.space, 0, 0, 1, 0));
      break;
    case TerrainConfig::Type::kSlope:
    {
      const double a = terrain_.slopeAngle();
      o.terrain.push_back(dCreatePlane(o.space, -std::sin(a), 0, std::cos(a), 0));
      break;
    }
    case TerrainConfig::Type::kStep:
    {
      // The lower level is a plane; the higher side of the edge is a box whose top face is the upper level and
      // whose bottom reaches below the plane (no gap for a foot to fall into). A box rather than a heightfield:
      // a sharp vertical edge at exactly x = step_x, independent of any grid resolution.
      const double h = terrain_.stepHeight();
      const double low = std::min(0.0, h), high = std::max(0.0, h);
      constexpr double kLength = 100.0;  // [m] along x and y: far beyond any trial
      const double thickness = high - low + 1.0;
      o.terrain.push_back(dCreatePlane(o.space, 0, 0, 1, low));
      const dGeomID box = dCreateBox(o.space, kLength, kLength, thickness);
      const double cx = h > 0.0 ? terrain_.stepX() + 0.5 * kLength : terrain_.stepX() - 0.5 * kLength;
      dGeomSetPosition(box, cx, 0.0, high - 0.5 * thickness);
      o.terrain.push_back(box);
      break;
    }
    default:
    {
      const HeightGrid& g = *terrain_.grid();
      o.heightfield = dGeomHeightfieldDataCreate();
      // ODE samples: index = depth_index * width_samples + width_index, local X = width, local Z = depth.
      // Local Z maps to world -y below, so depth row d holds world row iy = ny - 1 - d.
      dGeomHeightfieldDataBuildCallback(
          o.heightfield, const_cast<HeightGrid*>(&g),
          [](void* data, int x, int z) -> dReal {
            const HeightGrid& hg = *static_cast<const HeightGrid*>(data);
            return hg.at(x, hg.ny() - 1 - z);
          },
          (g.nx() - 1) * g.resolution(), (g.ny() - 1) * g.resolution(), g.nx(), g.ny(), 1.0, 0.0, 0.05, 0);
      dGeomHeightfieldDataSetBounds(o.heightfield, g.minHeight(), g.maxHeight());
      const dGeomID hf = dCreateHeightfield(o.space, o.heightfield, 1);
      // ODE heightfields are Y-up: rotate +90 degrees about x so that local y is world z.
      dMatrix3 r;
      dRFromAxisAndAngle(r, 1, 0, 0, M_PI / 2);
      dGeomSetRotation(hf, r);
      dGeomSetPosition(hf, 0, 0, 0);
      o.terrain.push_back(hf);
      break;
    }
  }
  for (const dGeomID g : o.terrain)
  {
    dGeomSetCategoryBits(g, kTerrainCategory);
    dGeomSetCollideBits(g, kRobotCategory);
  }
}

// base_link's initial pose: at (x, y, yaw), `height` above the highest terrain point under the feet (or the
// base), lifted further if any collision geometry would start inside the ground, then `drop` higher.
Eigen::Isometry3d Simulator::initialRootPose() const
{
  const InitialState& in = config_.initial;
  Eigen::Isometry3d root = Eigen::Isometry3d::Identity();
  root.linear() = Eigen::AngleAxisd(in.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  root.translation() = Eigen::Vector3d(in.x, in.y, 0.0);
  // Height above the highest terrain point under the feet (frames with a sphere collision) or the base.
  double ground = terrain_.height(in.x, in.y);
  {
    const auto poses = model_.forwardKinematics(root, in.joints);
    for (std::size_t b = 0; b < model_.bodies().size(); ++b)
      for (const auto& c : model_.bodies()[b].collisions)
      {
        const Eigen::Vector3d w = poses[b] * c.origin.translation();
        ground = std::max(ground, terrain_.height(w.x(), w.y()));
      }
  }
  root.translation().z() = ground + in.height;
  {
    // Never start inside the ground (e.g. straight legs with the default height): lift until clear.
    const auto poses = model_.forwardKinematics(root, in.joints);
    double clearance = INFINITY;
    for (std::size_t b = 0; b < model_.bodies().size(); ++b)
      for (const auto& c : model_.bodies()[b].collisions)
      {
        const Eigen::Isometry3d w = poses[b] * c.origin;
        if (c.type == CollisionSpec::Type::kSphere)
        {
          const Eigen::Vector3d p = w.translation();
          clearance = std::min(clearance, p.z() - c.size.x() - terrain_.height(p.x(), p.y()));
        }
        else if (c.type == CollisionSpec::Type::kBox)
        {
          for (int k = 0; k < 8; ++k)
          {
            const Eigen::Vector3d corner(((k & 1) ? 0.5 : -0.5) * c.size.x(), ((k & 2) ? 0.5 : -0.5) * c.size.y(),
                                         ((k & 4) ? 0.5 : -0.5) * c.size.z());
            const Eigen::Vector3d p = w * corner;
            clearance = std::min(clearance, p.z() - terrain_.height(p.x(), p.y()));
          }
        }
      }
    if (clearance < 0.0)
      root.translation().z() -= clearance;
  }
  root.translation().z() += in.drop;
  return root;
}

// Bodies at q = 0 (the hinges take their zero there), then moved to the initial configuration.
void Simulator::buildRobot(const Eigen::Isometry3d& root)
{
  Ode& o = *ode_;
  const InitialState& in = config_.initial;
  const auto zero = model_.forwardKinematics(root, std::vector<double>(model_.joints().size(), 0.0));
  for (std::size_t i = 0; i < model_.bodies().size(); ++i)
  {
    const BodySpec& bs = model_.bodies()[i];
    const dBodyID body = dBodyCreate(o.world);
    dMass m;
    dMassSetParameters(&m, bs.mass, 0, 0, 0, bs.inertia(0, 0), bs.inertia(1, 1), bs.inertia(2, 2), bs.inertia(0, 1),
                       bs.inertia(0, 2), bs.inertia(1, 2));
    dBodySetMass(body, &m);
    const Eigen::Vector3d c = zero[i] * bs.com;
    dBodySetPosition(body, c.x(), c.y(), c.z());
    dMatrix3 r;
    toOde(zero[i].linear(), r);
    dBodySetRotation(body, r);
    o.bodies.push_back(body);
    for (const auto& cs : bs.collisions)
    {
      dGeomID g = nullptr;
      switch (cs.type)
      {
        case CollisionSpec::Type::kBox:
          g = dCreateBox(o.space, cs.size.x(), cs.size.y(), cs.size.z());
          break;
        case CollisionSpec::Type::kSphere:
          g = dCreateSphere(o.space, cs.size.x());
          break;
        case CollisionSpec::Type::kCylinder:
          g = dCreateCylinder(o.space, cs.size.x(), cs.size.y());
          break;
      }
      dGeomSetBody(g, body);
      // Body origin is the centre of mass: geometry offsets are relative to it.
      const Eigen::Vector3d off = cs.origin.translation() - bs.com;
      dGeomSetOffsetPosition(g, off.x(), off.y(), off.z());
      dMatrix3 gr;
      toOde(cs.origin.linear(), gr);
      dGeomSetOffsetRotation(g, gr);
      // Robot geoms only collide with the terrain (no self-collision; jointed pairs are excluded anyway).
      dGeomSetCategoryBits(g, kRobotCategory);
      dGeomSetCollideBits(g, kTerrainCategory);
      o.geoms.push_back(g);
    }
  }
  o.feedback.resize(model_.joints().size());
  for (std::size_t i = 0; i < model_.joints().size(); ++i)
  {
    const JointSpec& js = model_.joints()[i];
    const dJointID h = dJointCreateHinge(o.world, nullptr);
    // Child first: the hinge angle and the motor velocity are then child relative to parent, as in URDF.
    dJointAttach(h, o.bodies[js.child_body], o.bodies[js.parent_body]);
    const Eigen::Isometry3d& child = zero[js.child_body];
    const Eigen::Vector3d anchor = child.translation();
    const Eigen::Vector3d axis = child.linear() * js.axis;
    dJointSetHingeAnchor(h, anchor.x(), anchor.y(), anchor.z());
    dJointSetHingeAxis(h, axis.x(), axis.y(), axis.z());
    if (std::isfinite(js.lower))
    {
      dJointSetHingeParam(h, dParamLoStop, js.lower);
      dJointSetHingeParam(h, dParamHiStop, js.upper);
    }
    dJointSetFeedback(h, &o.feedback[i]);
    o.hinges.push_back(h);
  }
  if (in.fix_base)
  {
    o.weld = dJointCreateFixed(o.world, nullptr);
    dJointAttach(o.weld, o.bodies[0], nullptr);
    dJointSetFixed(o.weld);
  }
  const auto poses = model_.forwardKinematics(root, in.joints);
  for (std::size_t i = 0; i < model_.bodies().size(); ++i)
  {
    const Eigen::Vector3d c = poses[i] * model_.bodies()[i].com;
    dBodySetPosition(o.bodies[i], c.x(), c.y(), c.z());
    dMatrix3 r;
    toOde(poses[i].linear(), r);
    dBodySetRotation(o.bodies[i], r);
  }
  if (in.fix_base)
    dJointSetFixed(o.weld);
}

// The payload box joins the trunk's mass (ODE dMassAdd), re-centred so body 0's origin stays at the combined
// centre of mass (ODE requires it); the model's com then places base_link correctly everywhere.
void Simulator::addPayload()
{
  const PayloadConfig& pl = config_.payload;
  quadruped_common::requireNonNegative(pl.mass, "payload/mass");
  if (!pl.offset.allFinite())
    throw std::invalid_argument("payload/offset must be finite");
  for (int k = 0; k < 3; ++k)
    requirePositive(pl.size[k], "payload/size");
  if (pl.mass == 0.0)
    return;
  const BodySpec& b = model_.bodies()[0];
  dMass trunk, box;
  dMassSetParameters(&trunk, b.mass, 0, 0, 0, b.inertia(0, 0), b.inertia(1, 1), b.inertia(2, 2), b.inertia(0, 1),
                     b.inertia(0, 2), b.inertia(1, 2));
  dMassTranslate(&trunk, b.com.x(), b.com.y(), b.com.z());  // now about the link origin
  dMassSetBoxTotal(&box, pl.mass, pl.size.x(), pl.size.y(), pl.size.z());
  dMassTranslate(&box, pl.offset.x(), pl.offset.y(), pl.offset.z());
  dMassAdd(&trunk, &box);
  const Eigen::Vector3d com(trunk.c[0], trunk.c[1], trunk.c[2]);
  dMassTranslate(&trunk, -com.x(), -com.y(), -com.z());  // inertia about the combined com
  Eigen::Matrix3d inertia;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      inertia(r, c) = trunk.I[4 * r + c];
  model_.setInertial(0, trunk.mass, com, inertia);
}

void Simulator::reset()
{
  destroy();
  ode_rand_ = config_.physics.seed;
  rng_.seed(config_.physics.seed);
  build();
  time_ns_ = 0;
  servo_.reset(config_.initial.joints);
  std::fill(ext_torque_.begin(), ext_torque_.end(), 0.0);
  wrench_force_.setZero();
  wrench_torque_.setZero();
  wrench_start_ns_ = 0;
  wrench_end_ns_ = 0;
  handle_wrench_.setZero();
  fallen_ = trunk_contact_ = false;
  max_penetration_ = 0.0;
  counters_ = SimCounters();
  imu_model_.reset(rng_);
  loadcell_model_.reset();
  const Eigen::Isometry3d lc = framePose(loadcell_frame_);
  human_.reset(lc.translation(), std::atan2(lc.linear()(1, 0), lc.linear()(0, 0)));
  imu_vel_prev_.setZero();
  sense(1e-9 * config_.physics.control_period_ns);
}

int Simulator::setCommand(const std::vector<double>& position, const std::vector<double>* velocity)
{
  const int changed = servo_.setCommand(position, velocity, time_ns_);
  const ServoCounters& s = servo_.counters();
  counters_.commands = s.commands;
  counters_.clamped = s.clamped;
  counters_.non_finite = s.non_finite;
  counters_.latency_overflow = s.latency_overflow;
  return changed;
}

void Simulator::setTorqueEnabled(bool on)
{
  servo_.setTorqueEnabled(on, q_true_);
}

void Simulator::applyWrench(const Eigen::Vector3d& force, const Eigen::Vector3d& torque, double duration,
                            std::int64_t start_ns)
{
  if (!force.allFinite() || !torque.allFinite() || !std::isfinite(duration) || duration < 0.0)
    throw std::invalid_argument("applyWrench: force, torque and duration must be finite, duration >= 0");
  wrench_force_ = force;
  wrench_torque_ = torque;
  wrench_start_ns_ = std::max(start_ns, time_ns_);
  wrench_end_ns_ = wrench_start_ns_ + static_cast<std::int64_t>(std::llround(duration * 1e9));
}

void Simulator::setExternalJointTorque(int joint, double torque)
{
  if (joint < 0 || static_cast<std::size_t>(joint) >= ext_torque_.size() || !std::isfinite(torque))
    throw std::invalid_argument("setExternalJointTorque: bad joint index or torque");
  ext_torque_[joint] = torque;
}

void Simulator::servoUpdate()
{
  servo_.advance(time_ns_);
  for (std::size_t i = 0; i < ode_->hinges.size(); ++i)
  {
    const dJointID h = ode_->hinges[i];
    const MotorRow r = servo_.row(i, dJointGetHingeAngle(h), dJointGetHingeAngleRate(h));
    dJointSetHingeParam(h, dParamVel, r.velocity);
    dJointSetHingeParam(h, dParamFMax, r.max_torque);
    if (r.max_torque > 0.0)
      dJointSetHingeParam(h, dParamCFM, r.cfm);
  }
}

void Simulator::worldStep(double dt)
{
  if (config_.physics.solver == PhysicsConfig::Solver::kDirect)
    dWorldStep(ode_->world, dt);
  else
    dWorldQuickStep(ode_->world, dt);
}

void Simulator::substep(double t, double dt)
{
  Ode& o = *ode_;
  servoUpdate();
  const std::size_t n = model_.joints().size();
  for (std::size_t i = 0; i < n; ++i)
  {
    if (ext_torque_[i] == 0.0)
      continue;
    dVector3 a;
    dJointGetHingeAxis(o.hinges[i], a);
    const JointSpec& js = model_.joints()[i];
    const double tau = ext_torque_[i];
    dBodyAddTorque(o.bodies[js.child_body], tau * a[0], tau * a[1], tau * a[2]);
    dBodyAddTorque(o.bodies[js.parent_body], -tau * a[0], -tau * a[1], -tau * a[2]);
  }
  if (time_ns_ >= wrench_start_ns_ && time_ns_ < wrench_end_ns_)
  {
    dBodyAddForce(o.bodies[0], wrench_force_.x(), wrench_force_.y(), wrench_force_.z());
    dBodyAddTorque(o.bodies[0], wrench_torque_.x(), wrench_torque_.y(), wrench_torque_.z());
  }
  // Human at the handle: planar wrench at the load-cell point.
  if (config_.human.mode != HumanConfig::Mode::kOff)
  {
    const Eigen::Isometry3d lc = framePose(loadcell_frame_);
    const Eigen::Vector3d p = lc.translation();
    dVector3 v;
    dBodyGetPointVel(o.bodies[0], p.x(), p.y(), p.z(), v);
    const Eigen::Matrix3d& r = lc.linear();
    const double yaw = std::atan2(r(1, 0), r(0, 0));
    const double yaw_rate = dBodyGetAngularVel(o.bodies[0])[2];
    const HandWrench w = human_.update(t, dt, p, yaw, vec(v), yaw_rate, r.col(0));
    dBodyAddForceAtPos(o.bodies[0], w.force.x(), w.force.y(), w.force.z(), p.x(), p.y(), p.z());
    dBodyAddTorque(o.bodies[0], 0.0, 0.0, w.torque_z);
    handle_wrench_ = Eigen::Vector3d(w.force.dot(r.col(0)), w.force.dot(r.col(1)), w.torque_z * r(2, 2));
  }
  else
  {
    handle_wrench_.setZero();
  }
  o.trunk_contact = false;
  o.max_penetration = 0.0;
  dSpaceCollide(o.space, &o, &Ode::nearCallback);
  worldStep(dt);
  dJointGroupEmpty(o.contacts);
  trunk_contact_ = trunk_contact_ || o.trunk_contact;
  max_penetration_ = o.max_penetration;
}

void Simulator::stepPhysicsOnly()
{
  Ode& o = *ode_;
  const double dt = 1e-9 * static_cast<double>(config_.physics.control_period_ns / config_.physics.substeps);
  dRandSetSeed(ode_rand_);
  dSpaceCollide(o.space, &o, &Ode::nearCallback);
  worldStep(dt);
  dJointGroupEmpty(o.contacts);
  ode_rand_ = dRandGetSeed();
}

void Simulator::step()
{
  // ODE's random generator (quickstep row order) is global: give each simulator its own stream.
  dRandSetSeed(ode_rand_);
  const PhysicsConfig& p = config_.physics;
  const std::int64_t sub_ns = p.control_period_ns / p.substeps;
  const double dt = 1e-9 * static_cast<double>(sub_ns);
  trunk_contact_ = false;
  for (int k = 0; k < p.substeps; ++k)
  {
    substep(time(), dt);
    time_ns_ += sub_ns;
  }
  ode_rand_ = dRandGetSeed();
  ++counters_.steps;
  sense(1e-9 * static_cast<double>(p.control_period_ns));
}

void Simulator::sense(double dt)
{
  Ode& o = *ode_;
  const std::size_t n = model_.joints().size();
  const double q_step = config_.servo.position_resolution > 0 ? 2.0 * M_PI / config_.servo.position_resolution : 0.0;
  for (std::size_t i = 0; i < n; ++i)
  {
    const dJointID h = o.hinges[i];
    q_true_[i] = dJointGetHingeAngle(h);
    q_meas_[i] = quantise(q_true_[i], q_step);
    dq_meas_[i] = quantise(dJointGetHingeAngleRate(h), config_.servo.velocity_resolution);
    // Torque on the child about the axis; remove the moment of the joint force about the child's com.
    const dJointFeedback& fb = o.feedback[i];
    dVector3 anchor, axis;
    dJointGetHingeAnchor(h, anchor);
    dJointGetHingeAxis(h, axis);
    const Eigen::Vector3d com = vec(dBodyGetPosition(o.bodies[model_.joints()[i].child_body]));
    const Eigen::Vector3d r = vec(anchor) - com;
    const Eigen::Vector3d tau = vec(fb.t1) - r.cross(vec(fb.f1));
    effort_[i] = tau.dot(vec(axis));
    effort_meas_[i] = effort_[i];
    if (config_.servo.current_quantisation)
    {
      // Torque -> current units, noise, round (the register is an integer), back to torque.
      namespace xm = quadruped_dynamixel::xm430;
      constexpr double kNmPerUnit = xm::kAmpsPerCurrentUnit * xm::kTorqueConstant;
      double units = effort_[i] / kNmPerUnit;
      if (config_.servo.current_noise_std > 0.0)
        units += config_.servo.current_noise_std * std::normal_distribution<double>()(rng_);
      effort_meas_[i] = kNmPerUnit * std::round(units);
    }
  }
  // Ground truth of base_link (body 0 sits at its centre of mass).
  const dBodyID base = o.bodies[0];
  const Eigen::Matrix3d r = fromOde(dBodyGetRotation(base));
  const Eigen::Vector3d com = vec(dBodyGetPosition(base));
  const Eigen::Vector3d w = vec(dBodyGetAngularVel(base));
  truth_.pose.linear() = r;
  truth_.pose.translation() = com - r * model_.bodies()[0].com;
  dVector3 vo;
  dBodyGetPointVel(base, truth_.pose.translation().x(), truth_.pose.translation().y(), truth_.pose.translation().z(),
                   vo);
  truth_.linear = r.transpose() * vec(vo);
  truth_.angular = r.transpose() * w;
  tilt_ = std::acos(std::clamp(r(2, 2), -1.0, 1.0));
  fallen_ = fallen_ || trunk_contact_ || tilt_ > config_.fall_tilt;

  // IMU: mean acceleration of the IMU point over the last control period.
  const Eigen::Isometry3d imu = framePose(imu_frame_);
  dVector3 vi;
  dBodyGetPointVel(base, imu.translation().x(), imu.translation().y(), imu.translation().z(), vi);
  const Eigen::Vector3d v_imu = vec(vi);
  const Eigen::Vector3d acc = time_ns_ == 0 ? Eigen::Vector3d::Zero() : Eigen::Vector3d((v_imu - imu_vel_prev_) / dt);
  imu_vel_prev_ = v_imu;
  const Eigen::Vector3d g(0.0, 0.0, -config_.physics.gravity);
  const Eigen::Matrix3d world_to_imu = imu.linear().transpose();
  imu_model_.update(dt, world_to_imu * w, world_to_imu * (acc - g), world_to_imu, rng_);
  loadcell_model_.update(time(), handle_wrench_, rng_);
}

double Simulator::imuGyroStd() const
{
  return imu_model_.gyroStd(1e-9 * static_cast<double>(config_.physics.control_period_ns));
}

double Simulator::imuAccelStd() const
{
  return imu_model_.accelStd(1e-9 * static_cast<double>(config_.physics.control_period_ns));
}

double Simulator::probeTerrainHeight(double x, double y) const
{
  double top = 10.0;
  if (const HeightGrid* g = terrain_.grid())
    top = g->maxHeight() + 1.0;
  else if (terrain_.type() == TerrainConfig::Type::kStep)
    top = std::max(0.0, terrain_.stepHeight()) + 10.0;
  const dGeomID ray = dCreateRay(nullptr, 2.0 * top + 20.0);
  dGeomRaySet(ray, x, y, top, 0.0, 0.0, -1.0);
  dContactGeom cg[kMaxContactsPerPair];
  double h = NAN;
  for (const dGeomID g : ode_->terrain)
  {
    const int n = dCollide(ray, g, kMaxContactsPerPair, cg, sizeof(dContactGeom));
    for (int i = 0; i < n; ++i)
      h = std::isnan(h) ? cg[i].pos[2] : std::max(h, static_cast<double>(cg[i].pos[2]));
  }
  dGeomDestroy(ray);
  return h;
}

Eigen::Isometry3d Simulator::linkPose(int body) const
{
  const dBodyID b = ode_->bodies.at(body);
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = fromOde(dBodyGetRotation(b));
  t.translation() = vec(dBodyGetPosition(b)) - t.linear() * model_.bodies()[body].com;
  return t;
}

Eigen::Isometry3d Simulator::framePose(int frame) const
{
  const FrameSpec& f = model_.frames().at(frame);
  return linkPose(f.body) * f.offset;
}
}  // namespace quadruped_sim
