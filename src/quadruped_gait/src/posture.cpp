#include "quadruped_gait/posture.h"

#include <quadruped_common/angles.h>
#include <quadruped_common/validate.h>

#include <Eigen/Dense>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace quadruped_gait
{
namespace
{
std::string key(const char* name)
{
  return std::string("gait parameter posture/") + name;
}
// One step of a first-order low-pass with time constant tau (stable for any dt >= 0).
double lowPass(double y, double x, double dt, double tau)
{
  return y + std::min(1.0, dt / tau) * (x - y);
}
}  // namespace

PostureMode parsePostureMode(const std::string& name)
{
  if (name == "level")
    return PostureMode::kLevel;
  if (name == "slope")
    return PostureMode::kSlope;
  throw std::invalid_argument(key("mode") + " must be 'level' or 'slope', got '" + name + "'");
}

const char* postureModeName(PostureMode mode)
{
  return mode == PostureMode::kSlope ? "slope" : "level";
}

void validatePostureParams(const PostureParams& p)
{
  quadruped_common::requireNonNegative(p.attitude_gain, key("attitude_gain"));
  quadruped_common::requireNonNegative(p.attitude_integral_gain, key("attitude_integral_gain"));
  quadruped_common::requireInRange(p.max_correction, 0.0, 0.5, key("max_correction"));
  quadruped_common::requirePositive(p.max_rate, key("max_rate"));
  quadruped_common::requirePositive(p.ground_time_constant, key("ground_time_constant"));
  quadruped_common::requireInRange(p.com_gain, 0.0, 1.0, key("com_gain"));
  quadruped_common::requirePositive(p.com_time_constant, key("com_time_constant"));
  quadruped_common::requireNonNegative(p.max_shift, key("max_shift"));
  quadruped_common::requireNonNegative(p.max_offset, key("max_offset"));
}

Posture::Posture(const PostureParams& params) : params_((validatePostureParams(params), params))
{
}

void Posture::reset()
{
  have_t_ = false;
  have_ground_ = false;
  ground_roll_ = ground_pitch_ = 0.0;
  ref_roll_ = ref_pitch_ = 0.0;
  integral_.setZero();
  u_.setZero();
  shift_.setZero();
}

bool Posture::fitPlane(const std::array<Eigen::Vector3d, kLegs>& feet, const std::array<bool, kLegs>& use, double& b,
                       double& c)
{
  // Least squares z = a + b x + c y (normal equations; four points at most).
  Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
  Eigen::Vector3d atz = Eigen::Vector3d::Zero();
  int n = 0;
  for (std::size_t i = 0; i < kLegs; ++i)
  {
    if (!use[i] || !feet[i].allFinite())
      continue;
    const Eigen::Vector3d row(1.0, feet[i].x(), feet[i].y());
    ata += row * row.transpose();
    atz += row * feet[i].z();
    ++n;
  }
  if (n < 3)
    return false;
  // Collinear feet (e.g. a diagonal pair and a foot on its line) leave the tilt about that line unknown.
  const Eigen::FullPivLU<Eigen::Matrix3d> lu(ata);
  constexpr double kMinPivot = 1e-8;  // [m^2]: feet at least ~0.1 mm off a common line
  if (lu.rank() < 3 || std::abs(lu.matrixLU()(2, 2)) < kMinPivot)
    return false;
  const Eigen::Vector3d s = lu.solve(atz);
  if (!s.allFinite())
    return false;
  b = s[1];
  c = s[2];
  return true;
}

bool Posture::supportTarget(const std::array<Eigen::Vector3d, kLegs>& planned, const std::array<bool, kLegs>& stance,
                            const std::array<double, kLegs>& phase, Eigen::Vector2d& target)
{
  // The legs that carry the body next: the stance legs, without those lifting off first when more than two stand
  // (in a trot's four-foot overlap: the pair that just touched down).
  std::array<bool, kLegs> next = stance;
  int count = 0;
  double latest = -1.0;
  for (std::size_t i = 0; i < kLegs; ++i)
  {
    if (!stance[i])
      continue;
    ++count;
    latest = std::max(latest, phase[i]);
  }
  if (count > 2)
  {
    constexpr double kSamePhase = 1e-6;  // legs of one pair share their phase
    int remaining = 0;
    std::array<bool, kLegs> rest = stance;
    for (std::size_t i = 0; i < kLegs; ++i)
    {
      if (rest[i] && phase[i] >= latest - kSamePhase)
        rest[i] = false;
      remaining += rest[i] ? 1 : 0;
    }
    if (remaining >= 2)
    {
      next = rest;
      count = remaining;
    }
  }
  if (count != 2)
    return false;
  std::size_t a = kLegs;
  std::size_t b = kLegs;
  for (std::size_t i = 0; i < kLegs; ++i)
  {
    if (!next[i])
      continue;
    (a == kLegs ? a : b) = i;
  }
  const Eigen::Vector2d pa = planned[a].head<2>();
  const Eigen::Vector2d d = planned[b].head<2>() - pa;
  const double len2 = d.squaredNorm();
  if (!pa.allFinite() || !std::isfinite(len2) || len2 < 1e-8)
    return false;
  // Nearest point of the segment a-b to the COM at the origin.
  const double s = std::clamp(-pa.dot(d) / len2, 0.0, 1.0);
  target = pa + s * d;
  return true;
}

void Posture::updateGround(double dt, const PostureInput& in)
{
  double b = 0.0;
  double c = 0.0;
  if (!fitPlane(in.measured, in.in_stance, b, c))
    return;
  // Ground normal in base_link, turned into the heading frame (gravity-aligned) with the body roll and pitch.
  const Eigen::Vector3d n_body = Eigen::Vector3d(-b, -c, 1.0).normalized();
  const Eigen::Vector3d n = Eigen::AngleAxisd(in.pitch, Eigen::Vector3d::UnitY()) *
                            (Eigen::AngleAxisd(in.roll, Eigen::Vector3d::UnitX()) * n_body);
  // The body attitude with its z axis along that normal (z-y-x angles: z_body = (sin p cos r, -sin r, cos p cos r)).
  const double roll = std::asin(std::clamp(-n.y(), -1.0, 1.0));
  const double pitch = std::atan2(n.x(), n.z());
  if (!std::isfinite(roll) || !std::isfinite(pitch))
    return;
  if (!have_ground_)
  {
    ground_roll_ = roll;
    ground_pitch_ = pitch;
    have_ground_ = true;
    return;
  }
  ground_roll_ = lowPass(ground_roll_, roll, dt, params_.ground_time_constant);
  ground_pitch_ = lowPass(ground_pitch_, pitch, dt, params_.ground_time_constant);
}

Eigen::Vector2d Posture::attitudeCommand(double dt, const PostureInput& in)
{
  const bool finite = std::isfinite(in.roll) && std::isfinite(in.pitch);
  if (in.attitude_valid && !finite)
    ++rejected_;
  if (!in.attitude_valid || !finite)
  {
    integral_.setZero();
    return Eigen::Vector2d::Zero();  // no attitude: the correction fades out (rate limit)
  }
  updateGround(dt, in);
  const bool slope = params_.mode == PostureMode::kSlope && have_ground_;
  ref_roll_ = slope ? ground_roll_ : 0.0;
  ref_pitch_ = slope ? ground_pitch_ : 0.0;
  const Eigen::Vector2d e(quadruped_common::wrapAngle(in.roll - ref_roll_),
                          quadruped_common::wrapAngle(in.pitch - ref_pitch_));
  const double lim = params_.max_correction;
  integral_ = (integral_ + params_.attitude_integral_gain * dt * e).cwiseMax(-lim).cwiseMin(lim);
  return (params_.attitude_gain * e + integral_).cwiseMax(-lim).cwiseMin(lim);
}

std::array<Eigen::Vector3d, kLegs> Posture::update(double t, const PostureInput& in)
{
  std::array<Eigen::Vector3d, kLegs> out;
  out.fill(Eigen::Vector3d::Zero());
  if (!params_.enable || !in.active || !std::isfinite(t))
  {
    reset();
    return out;
  }
  const double dt = have_t_ ? std::max(0.0, t - t_prev_) : 0.0;
  have_t_ = true;
  t_prev_ = t;

  const Eigen::Vector2d u_cmd = attitudeCommand(dt, in);
  const double step = params_.max_rate * dt;
  u_ += (u_cmd - u_).cwiseMax(-step).cwiseMin(step);

  Eigen::Vector2d shift_cmd = Eigen::Vector2d::Zero();
  Eigen::Vector2d target;
  if (params_.com_gain > 0.0 && supportTarget(in.planned, in.in_stance, in.phase, target))
  {
    shift_cmd = params_.com_gain * target;
    if (shift_cmd.norm() > params_.max_shift)
      shift_cmd *= params_.max_shift / shift_cmd.norm();
  }
  shift_.x() = lowPass(shift_.x(), shift_cmd.x(), dt, params_.com_time_constant);
  shift_.y() = lowPass(shift_.y(), shift_cmd.y(), dt, params_.com_time_constant);

  // Feet turned by u about base_link (a foot fixed on the ground turns the body by -u) and shifted by -shift
  // (the body moves by +shift over them).
  const Eigen::Matrix3d rot =
      (Eigen::AngleAxisd(u_.x(), Eigen::Vector3d::UnitX()) * Eigen::AngleAxisd(u_.y(), Eigen::Vector3d::UnitY()))
          .toRotationMatrix();
  for (std::size_t i = 0; i < kLegs; ++i)
  {
    const Eigen::Vector3d& p = in.planned[i];
    if (!p.allFinite())
      continue;
    Eigen::Vector3d d = rot * p - p;
    d.head<2>() -= shift_;
    const double norm = d.norm();
    if (norm > params_.max_offset)
      d *= params_.max_offset / norm;
    out[i] = d.allFinite() ? d : Eigen::Vector3d::Zero();
  }
  return out;
}
}  // namespace quadruped_gait
