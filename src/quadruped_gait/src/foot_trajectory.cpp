#include "quadruped_gait/foot_trajectory.h"

#include <cmath>

namespace quadruped_gait
{
Eigen::Vector2d rotateZ(double a, const Eigen::Vector2d& p)
{
  const double c = std::cos(a);
  const double s = std::sin(a);
  return {c * p.x() - s * p.y(), s * p.x() + c * p.y()};
}

Eigen::Vector2d bodyDisplacement(const Eigen::Vector2d& v, double w, double t)
{
  const double a = w * t;
  if (std::abs(a) < 1e-9)
  {
    return v * t;
  }
  // Integral of Rz(w s) v ds over [0, t].
  const double sa = std::sin(a) / w;
  const double ca = (1.0 - std::cos(a)) / w;
  return {sa * v.x() - ca * v.y(), ca * v.x() + sa * v.y()};
}

Eigen::Vector3d stanceStep(const Eigen::Vector3d& p, const Eigen::Vector2d& v, double w, double dt)
{
  const Eigen::Vector2d xy = rotateZ(-w * dt, p.head<2>() - v * dt);
  return {xy.x(), xy.y(), p.z()};
}

Eigen::Vector3d touchdownPoint(const Eigen::Vector3d& p_nominal, const Eigen::Vector2d& v, double w, double half_stance)
{
  const Eigen::Vector2d xy = rotateZ(w * half_stance, p_nominal.head<2>()) + bodyDisplacement(v, w, half_stance);
  return {xy.x(), xy.y(), p_nominal.z()};
}

Eigen::Vector3d swingPosition(const SwingPlan& plan, double s)
{
  s = std::min(1.0, std::max(0.0, s));
  const double t = s * plan.duration;
  // Touchdown point in the ground frame fixed at lift-off.
  const Eigen::Vector2d w1 =
      bodyDisplacement(plan.v, plan.w, plan.duration) + rotateZ(plan.w * plan.duration, plan.pd.head<2>());
  const Eigen::Vector2d w0 = plan.p0.head<2>();
  const double blend = 0.5 * (1.0 - std::cos(M_PI * s));  // eq. (7): A (1 - cos pi phi_sw), A = (w1 - w0) / 2
  const Eigen::Vector2d ground = w0 + (w1 - w0) * blend;
  const Eigen::Vector2d xy = rotateZ(-plan.w * t, ground - bodyDisplacement(plan.v, plan.w, t));
  const double z = plan.p0.z() + (plan.ground_z - plan.p0.z()) * blend +
                   0.5 * plan.step_height * (1.0 - std::cos(2.0 * M_PI * s));  // eq. (8)
  return {xy.x(), xy.y(), z};
}
}  // namespace quadruped_gait
