// Shared fixtures of the core tests: a trot like the paper's Table 1 and a fake FK.
#pragma once

#include "quadruped_gait/gait_controller.h"

namespace quadruped_gait::test
{
inline GaitPattern trot()
{
  GaitPattern p;
  p.name = "trot";
  p.offsets = {0.0, 0.5, 0.5, 0.0};  // fr, fl, br, bl
  p.duty_factor = 0.6;
  return p;
}

inline GaitPattern walk()
{
  GaitPattern p;
  p.name = "walk";
  p.offsets = {0.0, 0.5, 0.75, 0.25};
  p.duty_factor = 0.75;
  return p;
}

inline GaitParams params()
{
  GaitParams p;
  p.period = 0.5;
  p.pattern = trot();
  p.step_height = 0.03;
  p.body_height = 0.15;
  p.foot_radius = 0.01;
  p.nominal_xy = {Eigen::Vector2d(0.09, -0.09), Eigen::Vector2d(0.09, 0.09), Eigen::Vector2d(-0.09, -0.09),
                  Eigen::Vector2d(-0.09, 0.09)};
  p.heading_gain = 2.0;
  p.heading_correction = true;
  p.imu_timeout = 0.2;
  p.cmd_timeout = 0.5;
  p.limits.max_forward = 0.3;
  p.limits.max_backward = 0.2;
  p.limits.max_lateral = 0.1;
  p.limits.max_yaw_rate = 1.0;
  p.limits.max_linear_acc = 0.5;
  p.limits.max_angular_acc = 2.0;
  p.max_yaw_rate_demand = 1.5;
  p.stand_up_duration = 1.0;
  p.sit_down_duration = 1.0;
  p.sit_body_height = 0.07;
  p.body_height_rate = 0.05;
  p.max_dt = 0.05;
  return p;
}

// Fake FK: the "joint angles" of a leg are its foot position (so a perfect servo reports exactly the
// last target).
inline ForwardKinematics identityFk()
{
  return [](std::size_t, const Eigen::Vector3d& q) {
    return q;
  };
}

constexpr double kDt = 0.0033;
}  // namespace quadruped_gait::test
