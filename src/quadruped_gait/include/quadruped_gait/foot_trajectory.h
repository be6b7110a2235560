// Foot trajectories of the paper's section 3.2, all in base_link (x forward, y left, z up):
// touchdown point (eq. 3, extended by the yaw turned in half a stance), swing (eqs. 4-8) and the
// stance update (eq. 9). The body moves with planar velocity v (base_link, m/s) and yaw rate w
// (rad/s, counter-clockwise positive as in REP-103).
#pragma once

#include <Eigen/Core>

namespace quadruped_gait
{
// Rotation about z by angle a applied to the x-y part of p.
Eigen::Vector2d rotateZ(double a, const Eigen::Vector2d& p);

// Displacement of the body after time t moving with constant v, w, expressed in the body frame at
// the start (exact arc; equals v t when w = 0).
Eigen::Vector2d bodyDisplacement(const Eigen::Vector2d& v, double w, double t);

// One stance step (eq. 9 with the REP-103 sign): the foot stays on the ground while the body moves by
// v dt and turns by w dt, so seen from the body p <- Rz(-w dt) (p - v dt). z is left unchanged.
Eigen::Vector3d stanceStep(const Eigen::Vector3d& p, const Eigen::Vector2d& v, double w, double dt);

// Touchdown point (eq. 3): where the foot must land so that it passes p_nominal at mid-stance,
// half_stance = beta T / 2 later: p_d = Rz(w tau) p_nominal + c(tau). With w = 0 this is the paper's
// p_ini + (beta/2) T V_d. z = p_nominal.z.
Eigen::Vector3d touchdownPoint(const Eigen::Vector3d& p_nominal, const Eigen::Vector2d& v, double w,
                               double half_stance);

struct SwingPlan
{
  Eigen::Vector3d p0 = Eigen::Vector3d::Zero();  // foot at lift-off (FK of the measured joints)
  Eigen::Vector3d pd = Eigen::Vector3d::Zero();  // touchdown point in the body frame at touchdown
  Eigen::Vector2d v = Eigen::Vector2d::Zero();   // body velocity during the swing [m/s]
  double w = 0.0;                                // body yaw rate during the swing [rad/s]
  double duration = 0.0;                         // T_sw [s] (eq. 5)
  double ground_z = 0.0;                         // stance foot height in base_link [m]
  double step_height = 0.0;                      // Delta h [m] (eq. 8)
};

// Foot position at swing phase s in [0, 1] (eq. 4). In the ground frame (the body frame at lift-off)
// the foot moves on a half cosine from p0 to the world point of the touchdown, so its ground-relative
// velocity is zero at s = 0 and s = 1; seen from the moving body it is p = Rz(-w t)(w(t) - c(t)).
// With w = 0 this is exactly eqs. (6)(7). z: eq. (8) on top of a half-cosine blend from p0.z to ground_z.
Eigen::Vector3d swingPosition(const SwingPlan& plan, double s);
}  // namespace quadruped_gait
