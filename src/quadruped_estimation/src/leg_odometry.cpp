#include "quadruped_estimation/leg_odometry.h"

#include <quadruped_common/validate.h>
#include <quadruped_ik/leg_statics.h>

#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl/jacobian.hpp>
#include <kdl/jntarray.hpp>

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <stdexcept>
#include <utility>
#include <vector>

namespace quadruped_estimation
{
namespace
{
using Matrix9d = Eigen::Matrix<double, 9, 9>;
using Vector9d = Eigen::Matrix<double, 9, 1>;

// State layout: position (world), velocity (world), accelerometer bias (world).
constexpr int kP = 0;
constexpr int kV = 3;
constexpr int kB = 6;

Eigen::Matrix3d skew(const Eigen::Vector3d& v)
{
  Eigen::Matrix3d m;
  m << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return m;
}

bool finite(const Eigen::Vector3d& v)
{
  return v.allFinite();
}
}  // namespace

void validate(const LegOdometryConfig& c)
{
  using quadruped_common::requireInRange;
  using quadruped_common::requireNonNegative;
  using quadruped_common::requirePositive;
  requirePositive(c.gravity, "gravity");
  if (!c.imu_rotation.coeffs().allFinite() || std::abs(c.imu_rotation.norm() - 1.0) > 1e-6)
    throw std::invalid_argument("imu_rotation must be a unit quaternion");
  requireNonNegative(c.foot_radius, "foot_radius");
  if (!c.imu_position.allFinite())
    throw std::invalid_argument("imu_position must be finite");
  requirePositive(c.accel_noise, "accel_noise");
  requireNonNegative(c.accel_bias_walk, "accel_bias_walk");
  requireNonNegative(c.position_noise, "position_noise");
  requirePositive(c.stale_accel_noise, "stale_accel_noise");
  requirePositive(c.imu_timeout, "imu_timeout");
  requirePositive(c.max_dt, "max_dt");
  requireNonNegative(c.max_measurement_lag, "max_measurement_lag");
  requirePositive(c.reset_on_time_jump, "reset_on_time_jump");
  requireNonNegative(c.joint_velocity_noise, "joint_velocity_noise");
  requireNonNegative(c.gyro_noise, "gyro_noise");
  requirePositive(c.foot_velocity_noise, "foot_velocity_noise");
  requireInRange(c.transition_fraction, 0.0, 0.5, "transition_fraction");
  if (!(std::isfinite(c.transition_inflation) && c.transition_inflation >= 1.0))
    throw std::invalid_argument("transition_inflation must be >= 1, got " + std::to_string(c.transition_inflation));
  requirePositive(c.soft_gate, "soft_gate");
  if (!(std::isfinite(c.reject_gate) && c.reject_gate >= c.soft_gate))
    throw std::invalid_argument("reject_gate must be >= soft_gate");
  requirePositive(c.max_reject_time, "max_reject_time");
  quadruped_common::requireAtLeast(c.min_stance_feet, 1, "min_stance_feet");
  if (c.min_stance_feet > static_cast<int>(kLegs))
    throw std::invalid_argument("min_stance_feet must be <= 4");
  requireNonNegative(c.contact_force_min, "contact_force_min");
  if (!(std::isfinite(c.contact_force_full) && c.contact_force_full >= c.contact_force_min))
    throw std::invalid_argument("contact_force_full must be >= contact_force_min");
  requirePositive(c.initial_velocity_sigma, "initial_velocity_sigma");
  requirePositive(c.initial_bias_sigma, "initial_bias_sigma");
  requirePositive(c.initial_height_sigma, "initial_height_sigma");
}

struct LegOdometry::Impl
{
  LegOdometryConfig c;
  quadruped_ik::LegKinematics kin;
  mutable std::vector<KDL::ChainJntToJacSolver> jac_solvers;  // KDL solvers are stateful
  mutable std::vector<KDL::ChainFkSolverPos_recursive> fk_solvers;
  mutable KDL::JntArray q_kdl{3};
  mutable KDL::Jacobian jac_kdl{3};

  // Filter.
  bool initialised = false;
  double t = std::numeric_limits<double>::quiet_NaN();
  Vector9d x = Vector9d::Zero();
  Matrix9d P = Matrix9d::Identity();

  // Latest IMU, in base_link.
  bool have_imu = false;
  double imu_t = -std::numeric_limits<double>::infinity();
  Eigen::Quaterniond q_wb = Eigen::Quaterniond::Identity();
  Eigen::Vector3d omega_b = Eigen::Vector3d::Zero();
  Eigen::Vector3d acc_w = Eigen::Vector3d::Zero();  // specific force rotated into the world, g removed
  Eigen::Matrix3d orientation_cov = Eigen::Matrix3d::Zero();

  double all_rejected_since = std::numeric_limits<double>::quiet_NaN();
  std::array<FootStatus, kLegs> status{};
  std::array<double, kLegs> d2{};
  std::array<Eigen::Vector3d, kLegs> feet{};
  std::array<Eigen::Vector3d, kLegs> leg_v{};
  std::array<double, kLegs> force{};
  LegOdometryCounters counters;

  Impl(const LegOdometryConfig& config, quadruped_ik::LegKinematics k) : c(config), kin(std::move(k))
  {
    validate(c);
    c.imu_rotation.normalize();
    jac_solvers.reserve(kLegs);
    fk_solvers.reserve(kLegs);
    for (std::size_t i = 0; i < kLegs; ++i)
    {
      if (kin.chain(i).getNrOfJoints() != 3)
        throw std::invalid_argument("leg chain " + std::string(quadruped_ik::kLegNames[i]) + " needs 3 joints");
      jac_solvers.emplace_back(kin.chain(i));
      fk_solvers.emplace_back(kin.chain(i));
    }
    for (auto& f : feet)
      f.setZero();
    for (auto& v : leg_v)
      v.setZero();
  }

  static constexpr std::size_t kMaxImuQueue = 100;  // 0.33 s at 300 Hz
  std::deque<std::pair<double, ImuInput>> imu_queue;
  double last_imu_stamp = -std::numeric_limits<double>::infinity();

  // Bring the state to the sample's time with the previous acceleration, then hold this sample's.
  void applyImu(double stamp, const ImuInput& imu)
  {
    if (initialised)
      predict(stamp);
    const Eigen::Matrix3d Rbi = c.imu_rotation.toRotationMatrix();
    q_wb = imu.orientation.normalized() * c.imu_rotation.conjugate();
    omega_b = Rbi * imu.angular_velocity;
    // Specific force at the IMU -> at the body origin: minus the centripetal term omega x (omega x r)
    // (the angular-acceleration term needs a differentiated gyro and is left in the process noise).
    const Eigen::Vector3d& r = c.imu_position;
    const Eigen::Vector3d f_b = Rbi * imu.linear_acceleration - omega_b.cross(omega_b.cross(r));
    acc_w = q_wb * f_b - Eigen::Vector3d(0.0, 0.0, c.gravity);
    orientation_cov = imu.orientation_covariance;
    imu_t = have_imu ? std::max(imu_t, stamp) : stamp;
    have_imu = true;
  }

  // Apply the queued IMU samples up to time `to`, in order.
  void drainImu(double to)
  {
    while (!imu_queue.empty() && imu_queue.front().first <= to)
    {
      applyImu(imu_queue.front().first, imu_queue.front().second);
      imu_queue.pop_front();
    }
  }

  void clearFilter()
  {
    initialised = false;
    t = std::numeric_limits<double>::quiet_NaN();
    x.setZero();
    P.setIdentity();
    all_rejected_since = std::numeric_limits<double>::quiet_NaN();
  }

  void kinematics(std::size_t leg, const Eigen::Vector3d& q, Eigen::Vector3d& p, Eigen::Matrix3d& J,
                  Eigen::Matrix3d* Jw = nullptr) const
  {
    for (int j = 0; j < 3; ++j)
      q_kdl(static_cast<unsigned>(j)) = q[j];
    KDL::Frame f;
    // The two solvers of one chain: the Jacobian's translational rows are d p_foot / d q in base_link
    // (reference point at the foot), which LegKinematics does not expose.
    fk_solvers[leg].JntToCart(q_kdl, f);
    jac_solvers[leg].JntToJac(q_kdl, jac_kdl);
    p = Eigen::Vector3d(f.p.x(), f.p.y(), f.p.z());
    J = jac_kdl.data.topRows<3>();
    if (Jw)
      *Jw = jac_kdl.data.bottomRows<3>();  // angular velocity of the foot (shank) relative to base_link
  }

  // Propagate the state to time `to` with the held IMU acceleration (zero-order hold).
  void predict(double to)
  {
    double dt = to - t;
    if (!(dt > 0.0))
      return;
    t = to;
    dt = std::min(dt, c.max_dt);
    const bool fresh = have_imu && to - imu_t <= c.imu_timeout;
    Eigen::Vector3d a = Eigen::Vector3d::Zero();
    double sa = c.stale_accel_noise;
    if (fresh)
    {
      a = acc_w - x.segment<3>(kB);
      sa = c.accel_noise;
    }
    else
    {
      ++counters.stale_imu_predictions;
    }
    x.segment<3>(kP) += x.segment<3>(kV) * dt + 0.5 * a * dt * dt;
    x.segment<3>(kV) += a * dt;
    Matrix9d F = Matrix9d::Identity();
    const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
    F.block<3, 3>(kP, kV) = dt * I;
    if (fresh)
    {
      F.block<3, 3>(kP, kB) = -0.5 * dt * dt * I;
      F.block<3, 3>(kV, kB) = -dt * I;
    }
    // Discrete white-noise acceleration (continuous density sa^2) plus bias random walk.
    Matrix9d Q = Matrix9d::Zero();
    const double qa = sa * sa;
    Q.block<3, 3>(kP, kP) = (qa * dt * dt * dt / 3.0 + c.position_noise * c.position_noise * dt) * I;
    Q.block<3, 3>(kP, kV) = Q.block<3, 3>(kV, kP) = qa * dt * dt / 2.0 * I;
    Q.block<3, 3>(kV, kV) = qa * dt * I;
    Q.block<3, 3>(kB, kB) = c.accel_bias_walk * c.accel_bias_walk * dt * I;
    P = F * P * F.transpose() + Q;
    P = 0.5 * (P + P.transpose());
  }

  // Body velocity measured by one stance foot, in the world, with its covariance.
  void legMeasurement(std::size_t leg, const LegInput& in, Eigen::Vector3d& z, Eigen::Matrix3d& R)
  {
    Eigen::Vector3d p;
    Eigen::Matrix3d J, Jw;
    kinematics(leg, in.q[leg], p, J, &Jw);
    feet[leg] = p;
    const Eigen::Matrix3d Rwb = q_wb.toRotationMatrix();
    // A foot sphere (centre p) rolling without slipping on the ground: its contact point, rho below the centre
    // along the world vertical, is at rest. The centre then moves at w_foot x (rho up) over the ground:
    //   v_b + w x p + J dq = rho (w + Jw dq) x up   =>   v_b = -(J dq + w x p) + rho (w + Jw dq) x up.
    // (rho = 0: a point foot fixed on the ground.)
    const Eigen::Vector3d up = Rwb.transpose().col(2);
    const Eigen::Vector3d v_b =
        -(J * in.dq[leg] + omega_b.cross(p)) + c.foot_radius * (omega_b + Jw * in.dq[leg]).cross(up);
    z = Rwb * v_b;
    const double sq = c.joint_velocity_noise * c.joint_velocity_noise;
    const double sw = c.gyro_noise * c.gyro_noise;
    const Eigen::Matrix3d Sp = skew(p);
    Eigen::Matrix3d Rb = sq * J * J.transpose() + sw * Sp * Sp.transpose() +
                         c.foot_velocity_noise * c.foot_velocity_noise * Eigen::Matrix3d::Identity();
    const double s = in.stance_progress[leg];
    if (s >= 0.0 && (s < c.transition_fraction || s > 1.0 - c.transition_fraction))
      Rb *= c.transition_inflation * c.transition_inflation;
    const double f = force[leg];
    if (std::isfinite(f) && c.contact_force_full > 0.0 && f < c.contact_force_full)
    {
      const double k = c.contact_force_full / std::max(f, 1e-3);
      Rb *= k * k;  // a lightly loaded foot (touching down, lifting off) rolls and skids more
    }
    // Attitude uncertainty rotates the measured velocity: d(R v) = -[R v]x dtheta.
    const Eigen::Matrix3d Sv = skew(z);
    R = Rwb * Rb * Rwb.transpose() + Sv * orientation_cov * Sv.transpose();
  }
};

LegOdometry::LegOdometry(const LegOdometryConfig& config, quadruped_ik::LegKinematics kinematics)
  : impl_(std::make_unique<Impl>(config, std::move(kinematics)))
{
}
LegOdometry::~LegOdometry() = default;
LegOdometry::LegOdometry(LegOdometry&&) noexcept = default;
LegOdometry& LegOdometry::operator=(LegOdometry&&) noexcept = default;

void LegOdometry::reset()
{
  Impl& m = *impl_;
  m.clearFilter();
  m.have_imu = false;
  m.imu_t = -std::numeric_limits<double>::infinity();
  m.imu_queue.clear();
  m.last_imu_stamp = -std::numeric_limits<double>::infinity();
  ++m.counters.resets;
}

ImuResult LegOdometry::addImu(double t, const ImuInput& imu)
{
  Impl& m = *impl_;
  ++m.counters.imu_samples;
  const double qn = imu.orientation.norm();
  if (!std::isfinite(t) || !imu.orientation.coeffs().allFinite() || std::abs(qn - 1.0) > 1e-3 ||
      !finite(imu.angular_velocity) || !finite(imu.linear_acceleration) || !imu.orientation_covariance.allFinite())
  {
    ++m.counters.imu_rejected;
    return ImuResult::kRejected;
  }
  ImuResult result = ImuResult::kAccepted;
  if (std::isfinite(m.last_imu_stamp) && t < m.last_imu_stamp - m.c.reset_on_time_jump)
  {
    reset();
    result = ImuResult::kReset;
  }
  else if (t <= m.last_imu_stamp)
  {
    ++m.counters.imu_rejected;  // duplicate or out of order
    return ImuResult::kRejected;
  }
  m.last_imu_stamp = t;
  if (!m.initialised || t <= m.t)
  {
    // Not running yet, or older than the state: only the attitude and rate are of use.
    m.applyImu(t, imu);
    return result;
  }
  // The filter runs on the legs' clock: IMU samples ahead of it wait until a leg sample passes them (the
  // two streams arrive on separate connections and either may lag under load).
  m.imu_queue.emplace_back(t, imu);
  while (m.imu_queue.size() > Impl::kMaxImuQueue)
  {
    m.applyImu(m.imu_queue.front().first, m.imu_queue.front().second);
    m.imu_queue.pop_front();
  }
  return result;
}

LegResult LegOdometry::addLegs(double t, const LegInput& in)
{
  Impl& m = *impl_;
  ++m.counters.leg_samples;
  for (auto& s : m.status)
    s = FootStatus::kSwing;
  m.d2.fill(0.0);
  if (!std::isfinite(t))
  {
    ++m.counters.leg_rejected;
    return LegResult::kRejected;
  }
  LegResult result = LegResult::kUpdated;
  if (m.initialised && t < m.t - m.c.reset_on_time_jump)
  {
    reset();
    return LegResult::kReset;
  }
  if (m.initialised && t < m.t - m.c.max_measurement_lag)
  {
    ++m.counters.leg_late;
    return LegResult::kLate;
  }
  // Legs with finite joints; the others are skipped this cycle. Scheduled stance feet without load too.
  std::array<bool, kLegs> usable{};
  int stance = 0;
  for (std::size_t i = 0; i < kLegs; ++i)
  {
    const bool ok = in.valid[i] && finite(in.q[i]) && finite(in.dq[i]);
    m.force[i] = std::numeric_limits<double>::quiet_NaN();
    if (!ok)
    {
      m.status[i] = FootStatus::kInvalid;
      ++m.counters.invalid_legs;
    }
    usable[i] = ok && in.in_stance[i];
    if (usable[i] && in.has_effort[i] && finite(in.effort[i]) && m.have_imu)
    {
      Eigen::Vector3d p;
      Eigen::Matrix3d J;
      m.kinematics(i, in.q[i], p, J);
      const Eigen::Vector3d f_b = quadruped_ik::groundReaction(J, in.effort[i]);
      m.force[i] = (m.q_wb * f_b).z();
      if (m.c.contact_force_min > 0.0 && !(m.force[i] >= m.c.contact_force_min))
      {
        usable[i] = false;
        m.status[i] = FootStatus::kUnloaded;
        ++m.counters.foot_unloaded;
      }
    }
    stance += usable[i] ? 1 : 0;
  }
  if (!m.initialised)
  {
    if (!m.have_imu || stance < m.c.min_stance_feet)
      return LegResult::kNotInitialised;
    // Start: position (0, 0, height of the body above the ground under the mean stance foot), velocity from the legs.
    Eigen::Vector3d v = Eigen::Vector3d::Zero();
    double height = 0.0;
    for (std::size_t i = 0; i < kLegs; ++i)
    {
      if (!usable[i])
        continue;
      Eigen::Vector3d z;
      Eigen::Matrix3d R;
      m.legMeasurement(i, in, z, R);
      v += z;
      height += m.c.foot_radius - (m.q_wb * m.feet[i]).z();
      m.status[i] = FootStatus::kUsed;
    }
    m.x.setZero();
    m.x.segment<3>(kV) = v / stance;
    m.x[kP + 2] = height / stance;
    m.P.setZero();
    m.P.block<3, 3>(kP, kP).diagonal() << 0.0, 0.0, m.c.initial_height_sigma * m.c.initial_height_sigma;
    m.P.block<3, 3>(kV, kV).diagonal().setConstant(m.c.initial_velocity_sigma * m.c.initial_velocity_sigma);
    m.P.block<3, 3>(kB, kB).diagonal().setConstant(m.c.initial_bias_sigma * m.c.initial_bias_sigma);
    m.t = t;
    m.initialised = true;
    return LegResult::kInitialised;
  }
  m.drainImu(t);
  m.predict(t);
  if (stance < m.c.min_stance_feet)
  {
    ++m.counters.no_contact_cycles;
    return LegResult::kNoContact;
  }
  int used = 0;
  Eigen::Vector3d v_sum = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R_sum = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < kLegs; ++i)
  {
    if (!usable[i])
      continue;
    Eigen::Vector3d z;
    Eigen::Matrix3d R;
    m.legMeasurement(i, in, z, R);
    m.leg_v[i] = z;
    v_sum += z;
    R_sum += R;
    // Innovation of the velocity (H = [0 I 0]): the foot's velocity over the ground as the filter sees it.
    const Eigen::Vector3d y = z - m.x.segment<3>(kV);
    Eigen::Matrix3d S = m.P.block<3, 3>(kV, kV) + R;
    double d2 = y.dot(S.ldlt().solve(y));
    m.d2[i] = d2;
    if (!(d2 <= m.c.reject_gate))
    {
      m.status[i] = FootStatus::kSlipping;
      ++m.counters.foot_slips;
      continue;
    }
    m.status[i] = FootStatus::kUsed;
    if (d2 > m.c.soft_gate)
    {
      // Down-weight: inflate the noise so this foot's d^2 would sit at the soft gate.
      R *= d2 / m.c.soft_gate;
      S = m.P.block<3, 3>(kV, kV) + R;
      m.status[i] = FootStatus::kDownWeighted;
      ++m.counters.foot_down_weighted;
    }
    const Eigen::Matrix<double, 9, 3> PHt = m.P.middleCols<3>(kV);
    const Eigen::Matrix<double, 9, 3> K = S.ldlt().solve(PHt.transpose()).transpose();
    m.x += K * y;
    // Joseph form keeps P symmetric positive definite.
    Matrix9d IKH = Matrix9d::Identity();
    IKH.middleCols<3>(kV) -= K;
    m.P = IKH * m.P * IKH.transpose() + K * R * K.transpose();
    m.P = 0.5 * (m.P + m.P.transpose());
    ++used;
    ++m.counters.foot_updates;
  }
  if (used > 0)
  {
    m.all_rejected_since = std::numeric_limits<double>::quiet_NaN();
    return result;
  }
  // Every stance foot disagrees with the prediction. Briefly that is slip; for longer it is the
  // prediction that is wrong (bias, a jolt): restart the velocity from the legs' mean.
  if (std::isnan(m.all_rejected_since))
    m.all_rejected_since = t;
  if (t - m.all_rejected_since >= m.c.max_reject_time)
  {
    m.x.segment<3>(kV) = v_sum / stance;
    m.P.block<3, 3>(kV, kV) = R_sum / (stance * stance);
    m.P.block<3, 3>(kV, kP).setZero();
    m.P.block<3, 3>(kP, kV).setZero();
    m.P.block<3, 3>(kV, kB).setZero();
    m.P.block<3, 3>(kB, kV).setZero();
    m.all_rejected_since = std::numeric_limits<double>::quiet_NaN();
    ++m.counters.velocity_resets;
  }
  return LegResult::kNoContact;
}

bool LegOdometry::initialised() const
{
  return impl_->initialised;
}
double LegOdometry::time() const
{
  return impl_->t;
}
bool LegOdometry::imuFresh(double t) const
{
  return impl_->have_imu && t - impl_->imu_t <= impl_->c.imu_timeout;
}
Eigen::Vector3d LegOdometry::position() const
{
  return impl_->x.segment<3>(kP);
}
Eigen::Vector3d LegOdometry::velocityWorld() const
{
  return impl_->x.segment<3>(kV);
}
Eigen::Vector3d LegOdometry::velocityBody() const
{
  return impl_->q_wb.conjugate() * impl_->x.segment<3>(kV);
}
Eigen::Vector3d LegOdometry::accelBias() const
{
  return impl_->x.segment<3>(kB);
}
Eigen::Quaterniond LegOdometry::orientation() const
{
  return impl_->q_wb;
}
Eigen::Vector3d LegOdometry::angularVelocityBody() const
{
  return impl_->omega_b;
}
Eigen::Matrix3d LegOdometry::positionCovariance() const
{
  return impl_->P.block<3, 3>(kP, kP);
}
Eigen::Matrix3d LegOdometry::velocityCovarianceBody() const
{
  const Eigen::Matrix3d Rwb = impl_->q_wb.toRotationMatrix();
  return Rwb.transpose() * impl_->P.block<3, 3>(kV, kV) * Rwb;
}
Eigen::Matrix3d LegOdometry::orientationCovariance() const
{
  return impl_->orientation_cov;
}
Eigen::Matrix3d LegOdometry::angularVelocityCovariance() const
{
  return impl_->c.gyro_noise * impl_->c.gyro_noise * Eigen::Matrix3d::Identity();
}
const std::array<FootStatus, kLegs>& LegOdometry::footStatus() const
{
  return impl_->status;
}
const std::array<double, kLegs>& LegOdometry::footMahalanobis() const
{
  return impl_->d2;
}
const std::array<Eigen::Vector3d, kLegs>& LegOdometry::footPositions() const
{
  return impl_->feet;
}
const std::array<double, kLegs>& LegOdometry::footForces() const
{
  return impl_->force;
}
const std::array<Eigen::Vector3d, kLegs>& LegOdometry::legVelocities() const
{
  return impl_->leg_v;
}
const LegOdometryCounters& LegOdometry::counters() const
{
  return impl_->counters;
}
const LegOdometryConfig& LegOdometry::config() const
{
  return impl_->c;
}
void LegOdometry::footKinematics(std::size_t leg, const Eigen::Vector3d& q, Eigen::Vector3d& p,
                                 Eigen::Matrix3d& J) const
{
  if (leg >= kLegs)
    throw std::out_of_range("leg index out of range");
  impl_->kinematics(leg, q, p, J);
}
}  // namespace quadruped_estimation
