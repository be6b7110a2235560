// Leg statics shared by the leg odometry (quadruped_estimation) and the gait's touchdown detection
// (quadruped_gait): the ground reaction on a foot from the measured joint torques (header only).
#pragma once

#include <Eigen/Dense>

namespace quadruped_ik
{
// Force [N] the ground exerts on the foot, in the frame of the translational Jacobian J = d p_foot / d q
// (base_link for LegKinematics chains), from the joint torques tau [N m] the servos report. Quasi-static:
// tau = J^T f_env with f_env the force the foot exerts on the environment, and the ground pushes back with
// -f_env. Full-pivot LU: a singular J (stretched leg) gives a finite least-effort answer, not NaN.
inline Eigen::Vector3d groundReaction(const Eigen::Matrix3d& J, const Eigen::Vector3d& tau)
{
  return -J.transpose().fullPivLu().solve(tau);
}
}  // namespace quadruped_ik
