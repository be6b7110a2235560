// Leg kinematics from the URDF: kdl_parser builds the chains, urdfdom supplies the joint limits
// (kdl_parser drops them), KDL solves FK and IK.
//
// IK strategy (why):
// 1. KDL::ChainIkSolverPos_NR_JL, warm-started from the caller's q: Newton-Raphson with the URDF
//    limits enforced by clamping after every step. A leg has 3 joints but NR_JL works on 6-D
//    twists, so it is given a position-only view: an FK adapter that reports every frame with the
//    identity rotation (NR_JL's convergence test then sees only the position error) and a
//    position-only velocity solver (3 rows of the KDL Jacobian, SVD with damping near the
//    straight-knee singularity, step length bounded so clamping cannot throw the leg onto the
//    other knee branch; it also stops NR_JL once Newton stops making progress, which NR_JL
//    itself never does, so an unreachable target costs a few iterations instead of all of them).
//    KDL's own ChainIkSolverVel_wdls with a task-space weight could do the
//    second part, but for chains with fewer than 6 joints it indexes a 6x6 block of a 6xN matrix
//    (orocos_kinematics_dynamics issue #77), so it is not used.
// 2. If NR_JL ends more than 10 x tolerance away (damped Newton converges only linearly near the
//    straight knee; unreachable target; Newton stalled against a limit), a projected
//    Levenberg-Marquardt descent of |FK(q) - target|^2 inside the joint box continues from its
//    result: steps are accepted only when they reduce the distance and joints pinned at a limit by
//    the gradient are held, so it polishes a reachable solution to the tolerance and otherwise
//    converges to the nearest reachable point (a local minimum of the distance within the limits).
//    Clamped NR alone can stop anywhere on the boundary; KDL's LMA ignores the limits, and
//    projecting its answer onto them afterwards is not the nearest point.
// 3. If still not within reach_tolerance: the distance has local minima against the limits (hip
//    roll pinned on the wrong side, straight knee where the Jacobian loses the radial direction),
//    so Newton restarts from the 4 of 21 fixed seeds spread over the joint box whose feet are
//    closest to the target, then stage 2 from the best. This costs time only for targets the warm
//    start does not reach (cold start, unreachable): ~60-70 us per unreachable leg here.
// The best candidate is returned; reached only if it is within reach_tolerance.
#include "quadruped_ik/leg_kinematics.h"

#include <urdf_model/model.h>
#include <urdf_parser/urdf_parser.h>
#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainiksolver.hpp>
#include <kdl/chainiksolverpos_nr_jl.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl/jacobian.hpp>
#include <kdl/jntarray.hpp>
#include <kdl/tree.hpp>
#include <kdl_parser/kdl_parser.hpp>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace quadruped_ik
{
namespace
{
// Solver tuning (numerics, not robot parameters). Jacobian singular values of these legs are of
// the order of the link lengths (0.1 m); below kSigmaDamped the Newton step is damped.
constexpr double kSigmaDamped = 0.01;  // [m]
constexpr double kLambdaMax = 0.01;    // [m] damping at a singular value of zero
constexpr double kMaxStep = 0.5;       // [rad] longest joint step per Newton iteration
constexpr std::size_t kRestarts = 4;   // restart seeds tried (of 21), the closest first
constexpr int kRestartIterations = 20;
constexpr double kStallRatio = 0.9;  // a Newton step must cut the error by 10 % ...
constexpr int kStallIterations = 3;  // ... at least once in this many, or Newton is stopped  // Newton iterations per
                                     // restart: a good basin converges in fewer
constexpr double kMuStart = 1e-4;    // [m^2] initial Levenberg-Marquardt damping
constexpr double kMuMin = 1e-12;     // [m^2]
constexpr double kMuMax = 1e2;       // [m^2] above this no descent step exists: stationary point

void requireFinite(const Eigen::Vector3d& v, const char* what)
{
  if (!v.allFinite())
  {
    std::ostringstream ss;
    ss << "quadruped_ik: " << what << " is not finite (" << v.transpose() << ")";
    throw std::invalid_argument(ss.str());
  }
}

Eigen::Vector3d toEigen(const KDL::Vector& v)
{
  return Eigen::Vector3d(v.x(), v.y(), v.z());
}

// FK that drops the orientation, so that NR_JL's 6-D convergence test measures position only.
class PositionOnlyFk : public KDL::ChainFkSolverPos
{
public:
  explicit PositionOnlyFk(const KDL::Chain& chain) : fk_(chain)
  {
  }
  int JntToCart(const KDL::JntArray& q, KDL::Frame& p, int segment = -1) override
  {
    const int r = fk_.JntToCart(q, p, segment);
    p.M = KDL::Rotation::Identity();
    return r;
  }
  int JntToCart(const KDL::JntArray& q, std::vector<KDL::Frame>& p, int segment = -1) override
  {
    const int r = fk_.JntToCart(q, p, segment);
    for (auto& f : p)
      f.M = KDL::Rotation::Identity();
    return r;
  }
  void updateInternalDataStructures() override
  {
    fk_.updateInternalDataStructures();
  }

private:
  KDL::ChainFkSolverPos_recursive fk_;
};

// Position-only inverse velocity: qdot = J_p^+ v with singular values below kSigmaDamped damped
// (sigma / (sigma^2 + lambda^2)), and the step shortened to kMaxStep.
class PositionOnlyVel : public KDL::ChainIkSolverVel
{
public:
  explicit PositionOnlyVel(const KDL::Chain& chain) : jac_solver_(chain), jac_(chain.getNrOfJoints())
  {
  }
  int CartToJnt(const KDL::JntArray& q, const KDL::Twist& v, KDL::JntArray& qdot) override
  {
    // Stall detection: NR_JL has no progress test of its own and would spend all its iterations
    // on an unreachable target. Failing here ends NR_JL with q_out at the current iterate, which
    // the caller keeps and hands to the Levenberg-Marquardt stage.
    const double err = v.vel.Norm();
    if (calls == 0 || err < kStallRatio * best_error_)
    {
      best_error_ = err;
      stalled_ = 0;
    }
    else if (++stalled_ >= kStallIterations)
      return (error = kStalled);
    ++calls;
    if (jac_solver_.JntToJac(q, jac_) < 0)
      return (error = E_UNDEFINED);
    const Eigen::Matrix3d jp = jac_.data.topRows<3>();
    const Eigen::JacobiSVD<Eigen::Matrix3d> svd(jp, Eigen::ComputeFullU | Eigen::ComputeFullV);
    const Eigen::Vector3d& s = svd.singularValues();
    Eigen::Vector3d inv;
    for (int i = 0; i < 3; ++i)
    {
      double lambda2 = 0.0;
      if (s(i) < kSigmaDamped)
        lambda2 = kLambdaMax * kLambdaMax * (1.0 - (s(i) / kSigmaDamped) * (s(i) / kSigmaDamped));
      const double den = s(i) * s(i) + lambda2;
      inv(i) = den > 0.0 ? s(i) / den : 0.0;
    }
    Eigen::Vector3d dq = svd.matrixV() * inv.asDiagonal() * svd.matrixU().transpose() * toEigen(v.vel);
    const double n = dq.cwiseAbs().maxCoeff();
    if (n > kMaxStep)
      dq *= kMaxStep / n;
    qdot.data = dq;
    return (error = E_NOERROR);
  }
  int CartToJnt(const KDL::JntArray&, const KDL::FrameVel&, KDL::JntArrayVel&) override
  {
    return (error = E_NOT_IMPLEMENTED);
  }
  void updateInternalDataStructures() override
  {
    jac_solver_.updateInternalDataStructures();
    jac_.resize(3);
  }
  int calls = 0;                         // Newton iterations of the last solve (reset by the caller)
  static constexpr int kStalled = -200;  // error code: no progress, see CartToJnt

private:
  KDL::ChainJntToJacSolver jac_solver_;
  KDL::Jacobian jac_;
  double best_error_ = 0.0;
  int stalled_ = 0;
};

struct Leg
{
  Leg(const KDL::Chain& c, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, const IkOptions& o)
    : chain(c),
      lower(lo),
      upper(hi),
      q_min(3),
      q_max(3),
      fk(chain),
      jac_solver(chain),
      pos_fk(chain),
      pos_vel(chain),
      nr_jl(chain, q_min, q_max, pos_fk, pos_vel, static_cast<unsigned int>(o.max_iterations), o.tolerance),
      restart_nr(chain, q_min, q_max, pos_fk, pos_vel,
                 static_cast<unsigned int>(std::min(o.max_iterations, kRestartIterations)), o.tolerance),
      q_kdl(3),
      q_out(3),
      jac(3)
  {
    q_min.data = lower;
    q_max.data = upper;
    nr_jl.setJointLimits(q_min, q_max);
    restart_nr.setJointLimits(q_min, q_max);
    // Restart seeds: the middle of the joint box, its 8 quarter points, then 8 points near its
    // corners (straight knee with the hip pitch at a limit is a corner of the workspace).
    restart_seeds.push_back(0.5 * (lower + upper));
    for (const double a : {0.25, 0.05})
      for (int i = 0; i < 8; ++i)
      {
        const Eigen::Vector3d f((i & 1) ? 1.0 - a : a, (i & 2) ? 1.0 - a : a, (i & 4) ? 1.0 - a : a);
        restart_seeds.push_back(lower + (upper - lower).cwiseProduct(f));
      }
    // The pitch/knee corners themselves (roll centred): targets whose only solution has both on a
    // limit are isolated points that are hard to reach from inside the box.
    for (int i = 0; i < 4; ++i)
      restart_seeds.emplace_back(0.5 * (lower(0) + upper(0)), (i & 1) ? upper(1) : lower(1),
                                 (i & 2) ? upper(2) : lower(2));
  }
  KDL::Chain chain;
  Eigen::Vector3d lower, upper;
  KDL::JntArray q_min, q_max;
  std::array<std::string, kJointsPerLeg> joint_names;
  KDL::ChainFkSolverPos_recursive fk;
  KDL::ChainJntToJacSolver jac_solver;
  PositionOnlyFk pos_fk;
  PositionOnlyVel pos_vel;
  KDL::ChainIkSolverPos_NR_JL nr_jl;
  KDL::ChainIkSolverPos_NR_JL restart_nr;  // same, fewer iterations
  KDL::JntArray q_kdl, q_out;              // workspaces
  KDL::Jacobian jac;
  std::vector<Eigen::Vector3d> restart_seeds;

  Eigen::Vector3d clamp(const Eigen::Vector3d& q) const
  {
    return q.cwiseMax(lower).cwiseMin(upper);
  }
  Eigen::Vector3d forward(const Eigen::Vector3d& q)
  {
    q_kdl.data = q;
    KDL::Frame f;
    if (fk.JntToCart(q_kdl, f) < 0)
      throw std::runtime_error("quadruped_ik: KDL forward kinematics failed");
    return toEigen(f.p);
  }
  Eigen::Matrix3d jacobian(const Eigen::Vector3d& q)
  {
    q_kdl.data = q;
    if (jac_solver.JntToJac(q_kdl, jac) < 0)
      throw std::runtime_error("quadruped_ik: KDL Jacobian failed");
    return jac.data.topRows<3>();
  }
};
}  // namespace

struct LegKinematics::Impl
{
  IkOptions options;
  std::array<std::unique_ptr<Leg>, kLegCount> legs;  // pointers: the KDL solvers keep references
  std::array<double, kLegCount> foot_radius{};       // [m] sphere collision of each foot link, 0: none

  Leg& leg(std::size_t i) const
  {
    if (i >= kLegCount)
      throw std::out_of_range("quadruped_ik: leg index " + std::to_string(i) + " out of range (0..3)");
    return *legs[i];
  }

  struct Candidate
  {
    Eigen::Vector3d q;
    double error;
    int iterations;
  };

  // Projected Levenberg-Marquardt on |FK(q) - target|^2 inside the joint box (see file comment).
  Candidate descend(Leg& leg, const Eigen::Vector3d& target, Eigen::Vector3d q) const
  {
    Eigen::Vector3d e = target - leg.forward(q);
    double cost = e.squaredNorm();
    double mu = kMuStart;
    int it = 0;
    const double stop = options.tolerance * options.tolerance;
    for (; it < options.max_iterations && cost > stop; ++it)
    {
      Eigen::Matrix3d j = leg.jacobian(q);
      Eigen::Vector3d g = j.transpose() * e;  // half the negative gradient
      for (int k = 0; k < 3; ++k)
      {
        const bool pinned = (q(k) <= leg.lower(k) && g(k) < 0.0) || (q(k) >= leg.upper(k) && g(k) > 0.0);
        if (pinned)
        {
          j.col(k).setZero();
          g(k) = 0.0;
        }
      }
      if (g.norm() < 1e-15)
        break;  // stationary point within the limits (KKT)
      const Eigen::Matrix3d jtj = j.transpose() * j;
      bool accepted = false;
      while (mu <= kMuMax)
      {
        const Eigen::Vector3d dq = (jtj + mu * Eigen::Matrix3d::Identity()).ldlt().solve(g);
        const Eigen::Vector3d qn = leg.clamp(q + dq);
        const Eigen::Vector3d en = target - leg.forward(qn);
        const double cn = en.squaredNorm();
        if (cn < cost)
        {
          accepted = true;
          // Converged: the step or the relative decrease is negligible (for an unreachable target
          // the residual stays finite and convergence is only linear, so "exact" never comes).
          const bool tiny = (qn - q).norm() < 1e-10 || cost - cn < 1e-9 * cost;
          q = qn;
          e = en;
          cost = cn;
          mu = std::max(mu * 0.3, kMuMin);
          if (tiny)
            mu = kMuMax * 10.0;  // stop
          break;
        }
        mu *= 10.0;
      }
      if (!accepted || mu > kMuMax)
        break;
    }
    return {q, std::sqrt(cost), it};
  }

  Candidate newton(Leg& leg, const Eigen::Vector3d& target, const Eigen::Vector3d& seed, bool restart = false) const
  {
    leg.q_kdl.data = seed;
    leg.pos_vel.calls = 0;
    const KDL::Frame goal(KDL::Vector(target.x(), target.y(), target.z()));
    // The return code only says whether the tolerance was met; the distance is measured below
    // either way, so an E_MAX_ITERATIONS_EXCEEDED result is still a usable candidate.
    const int rc = (restart ? leg.restart_nr : leg.nr_jl).CartToJnt(leg.q_kdl, goal, leg.q_out);
    Eigen::Vector3d q = leg.q_out.data;
    const bool usable = rc >= 0 || rc == KDL::SolverI::E_MAX_ITERATIONS_EXCEEDED ||
                        (rc == KDL::ChainIkSolverPos_NR_JL::E_IKSOLVERVEL_FAILED &&
                         leg.pos_vel.getError() == PositionOnlyVel::kStalled);
    if (!usable || !q.allFinite())
      q = seed;  // defensive: never hand out NaN
    q = leg.clamp(q);
    return {q, (target - leg.forward(q)).norm(), leg.pos_vel.calls};
  }
};

LegKinematics::LegKinematics(const std::string& urdf_xml, const IkOptions& options) : impl_(new Impl)
{
  if (options.max_iterations < 1 || !(options.tolerance > 0.0) || !(options.reach_tolerance > 0.0) ||
      !std::isfinite(options.tolerance) || !std::isfinite(options.reach_tolerance))
    throw std::invalid_argument("quadruped_ik: IkOptions need max_iterations >= 1 and finite tolerances > 0");
  impl_->options = options;
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(urdf_xml);
  if (!model)
    throw std::invalid_argument("quadruped_ik: the robot description does not parse as URDF");
  // KDL has no place for the root link's inertia (kdl_parser warns at every load); the leg chains need
  // only the geometry, so drop it from this private copy of the model.
  if (model->root_link_)
    model->root_link_->inertial.reset();
  KDL::Tree tree;
  if (!kdl_parser::treeFromUrdfModel(*model, tree))
    throw std::invalid_argument("quadruped_ik: kdl_parser could not build a KDL tree from the URDF");
  for (std::size_t i = 0; i < kLegCount; ++i)
  {
    const std::string tip = std::string(kLegNames[i]) + options.foot_suffix;
    KDL::Chain chain;
    if (!tree.getChain(options.base_link, tip, chain))
      throw std::invalid_argument("quadruped_ik: no chain " + options.base_link + " -> " + tip + " in the URDF");
    if (chain.getNrOfJoints() != kJointsPerLeg)
      throw std::invalid_argument("quadruped_ik: chain " + options.base_link + " -> " + tip + " has " +
                                  std::to_string(chain.getNrOfJoints()) + " joints, expected 3");
    std::array<std::string, kJointsPerLeg> names;
    Eigen::Vector3d lower, upper;
    std::size_t k = 0;
    for (const auto& seg : chain.segments)
    {
      if (seg.getJoint().getType() == KDL::Joint::None)
        continue;
      const auto joint = model->getJoint(seg.getJoint().getName());
      if (!joint || joint->type != urdf::Joint::REVOLUTE || !joint->limits ||
          !(joint->limits->lower < joint->limits->upper))
        throw std::invalid_argument("quadruped_ik: joint " + seg.getJoint().getName() +
                                    " must be revolute with limits lower < upper");
      names[k] = joint->name;
      lower(k) = joint->limits->lower;
      upper(k) = joint->limits->upper;
      ++k;
    }
    impl_->legs[i] = std::make_unique<Leg>(chain, lower, upper, options);
    impl_->legs[i]->joint_names = names;
    const auto foot = model->getLink(tip);
    if (foot && foot->collision && foot->collision->geometry &&
        foot->collision->geometry->type == urdf::Geometry::SPHERE)
      impl_->foot_radius[i] = std::static_pointer_cast<const urdf::Sphere>(foot->collision->geometry)->radius;
  }
}

LegKinematics::~LegKinematics() = default;
LegKinematics::LegKinematics(LegKinematics&&) noexcept = default;
LegKinematics& LegKinematics::operator=(LegKinematics&&) noexcept = default;

const std::array<std::string, kJointsPerLeg>& LegKinematics::jointNames(std::size_t leg) const
{
  return impl_->leg(leg).joint_names;
}

Eigen::Vector3d LegKinematics::lowerLimits(std::size_t leg) const
{
  return impl_->leg(leg).lower;
}

Eigen::Vector3d LegKinematics::upperLimits(std::size_t leg) const
{
  return impl_->leg(leg).upper;
}

Eigen::Vector3d LegKinematics::midRange(std::size_t leg) const
{
  const Leg& l = impl_->leg(leg);
  return 0.5 * (l.lower + l.upper);
}

const KDL::Chain& LegKinematics::chain(std::size_t leg) const
{
  return impl_->leg(leg).chain;
}

const IkOptions& LegKinematics::options() const
{
  return impl_->options;
}

double LegKinematics::footRadius() const
{
  const double r = impl_->foot_radius[0];
  for (std::size_t i = 0; i < kLegCount; ++i)
  {
    const std::string tip = std::string(kLegNames[i]) + impl_->options.foot_suffix;
    if (!(impl_->foot_radius[i] > 0.0))
      throw std::invalid_argument("quadruped_ik: link " + tip + " needs a sphere collision (the foot)");
    if (std::abs(impl_->foot_radius[i] - r) > 1e-9)
      throw std::invalid_argument("quadruped_ik: the four foot spheres must have the same radius (" + tip + ")");
  }
  return r;
}

std::array<Eigen::Vector3d, kLegCount> LegKinematics::footPositions(
    const std::map<std::string, double>& joint_angles) const
{
  std::array<Eigen::Vector3d, kLegCount> feet;
  for (std::size_t leg = 0; leg < kLegCount; ++leg)
  {
    Eigen::Vector3d q;
    for (std::size_t j = 0; j < kJointsPerLeg; ++j)
    {
      const std::string& name = jointNames(leg)[j];
      const auto it = joint_angles.find(name);
      if (it == joint_angles.end() || !std::isfinite(it->second))
        throw std::invalid_argument("quadruped_ik: joint angle of " + name + " is missing or not finite");
      q(static_cast<Eigen::Index>(j)) = it->second;
    }
    feet[leg] = forward(leg, q);
  }
  return feet;
}

std::size_t LegKinematics::legIndex(const std::string& name)
{
  for (std::size_t i = 0; i < kLegCount; ++i)
    if (name == kLegNames[i])
      return i;
  throw std::invalid_argument("quadruped_ik: unknown leg name '" + name + "' (expected fr, fl, br or bl)");
}

Eigen::Vector3d LegKinematics::forward(std::size_t leg, const Eigen::Vector3d& q) const
{
  Leg& l = impl_->leg(leg);
  requireFinite(q, "joint angles");
  return l.forward(q);
}

IkResult LegKinematics::inverse(std::size_t leg, const Eigen::Vector3d& target, Eigen::Vector3d& q) const
{
  Leg& l = impl_->leg(leg);
  requireFinite(target, "IK target");
  requireFinite(q, "IK seed");
  // A measured seed may sit slightly outside the limits (servo overshoot): start inside them.
  const double tol = impl_->options.reach_tolerance;
  Impl::Candidate best = impl_->newton(l, target, l.clamp(q));
  int iterations = best.iterations;
  const auto consider = [&](const Impl::Candidate& c) {
    iterations += c.iterations;
    if (c.error < best.error)
      best = {c.q, c.error, 0};
  };
  // Damped Newton converges only linearly near the straight knee; Levenberg-Marquardt (whose damping
  // shrinks as it converges) polishes the result to the solver tolerance, or finds the nearest
  // reachable point if the target is out of reach.
  if (best.error > 10.0 * impl_->options.tolerance)
    consider(impl_->descend(l, target, best.q));
  if (best.error > tol)
  {
    // The distance has local minima against the limits (e.g. hip roll pinned on the wrong side):
    // restart Newton from seeds spread over the joint box, then descend from the best one.
    // Ranked by how close their foot already is, only the best kRestarts seeds are tried: keeps
    // the failure path (unreachable targets) within a fraction of a control cycle.
    std::array<std::pair<double, std::size_t>, 32> ranked;
    const std::size_t n = std::min(ranked.size(), l.restart_seeds.size());
    for (std::size_t k = 0; k < n; ++k)
      ranked[k] = {(l.forward(l.restart_seeds[k]) - target).squaredNorm(), k};
    const std::size_t tries = std::min(n, kRestarts);
    std::partial_sort(ranked.begin(), ranked.begin() + static_cast<std::ptrdiff_t>(tries),
                      ranked.begin() + static_cast<std::ptrdiff_t>(n));
    for (std::size_t k = 0; k < tries && best.error > tol; ++k)
      consider(impl_->newton(l, target, l.restart_seeds[ranked[k].second], true));
    if (best.error > tol)
      consider(impl_->descend(l, target, best.q));
  }
  q = best.q;
  IkResult r;
  r.error = best.error;
  r.reached = best.error <= impl_->options.reach_tolerance;
  r.iterations = iterations;
  return r;
}
}  // namespace quadruped_ik
