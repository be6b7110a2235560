#include "quadruped_sim/servo_model.h"

#include <quadruped_common/validate.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace quadruped_sim
{
ServoModel::ServoModel(const ServoConfig& c, const std::vector<JointSpec>& joints, std::int64_t control_period_ns)
  : c_(c)
{
  using quadruped_common::requireFinite;
  quadruped_common::requirePositive(c.position_gain, "servo/position_gain");
  quadruped_common::requireNonNegative(c.latency, "servo/latency");
  requireFinite(c.back_emf_damping, "servo/back_emf_damping");
  requireFinite(c.max_torque, "servo/max_torque");
  requireFinite(c.max_velocity, "servo/max_velocity");
  quadruped_common::requireNonNegative(c.velocity_resolution, "servo/velocity_resolution");
  quadruped_common::requireNonNegative(c.current_noise_std, "servo/current_noise_std");
  if (c.current_noise_std > 0.0 && !c.current_quantisation)
    throw std::invalid_argument("servo/current_noise_std > 0 needs servo/current_quantisation: true");
  quadruped_common::requireAtLeast(c.position_resolution, 0, "servo/position_resolution");
  if (c.latency * 1e9 > (kQueue - 2) * static_cast<double>(control_period_ns))
    throw std::invalid_argument("servo/latency exceeds the command queue (" + std::to_string(kQueue - 2) +
                                " control periods)");
  latency_ns_ = static_cast<std::int64_t>(std::llround(c.latency * 1e9));
  for (const auto& j : joints)
  {
    names_.push_back(j.name);
    kp_.push_back(c.position_gain);
    vmax_.push_back(c.max_velocity < 0.0 ? j.velocity : c.max_velocity);
    tmax_.push_back(c.max_torque < 0.0 ? j.effort : c.max_torque);
    const double b = c.back_emf_damping < 0.0 ? j.damping : c.back_emf_damping;
    cfm_.push_back(b > 0.0 ? 1.0 / b : 0.0);
    lower_.push_back(j.lower);
    upper_.push_back(j.upper);
  }
  const std::size_t n = joints.size();
  target_cmd_.assign(n, 0.0);
  vel_cmd_.assign(n, 0.0);
  target_active_.assign(n, 0.0);
  vel_active_.assign(n, 0.0);
  queue_pos_.assign(kQueue * n, 0.0);
  queue_vel_.assign(kQueue * n, 0.0);
}

void ServoModel::reset(const std::vector<double>& initial)
{
  const std::size_t n = names_.size();
  if (initial.size() != n)
    throw std::invalid_argument("initial joints: " + std::to_string(initial.size()) + " values for " +
                                std::to_string(n) + " joints");
  for (std::size_t i = 0; i < n; ++i)
  {
    if (!std::isfinite(initial[i]) || initial[i] < lower_[i] || initial[i] > upper_[i])
      throw std::invalid_argument("initial joint '" + names_[i] + "' outside its URDF limits");
    target_cmd_[i] = target_active_[i] = initial[i];
    vel_cmd_[i] = vel_active_[i] = 0.0;
  }
  queue_head_ = queue_size_ = 0;
  torque_on_ = true;
  counters_ = ServoCounters();
}

int ServoModel::setCommand(const std::vector<double>& position, const std::vector<double>* velocity,
                           std::int64_t now_ns)
{
  const std::size_t n = names_.size();
  if (position.size() != n)
    throw std::invalid_argument("command: " + std::to_string(position.size()) + " positions for " + std::to_string(n) +
                                " joints");
  const bool has_vel = velocity && !velocity->empty();
  if (has_vel && velocity->size() != n)
    throw std::invalid_argument("command: " + std::to_string(velocity->size()) + " velocities for " +
                                std::to_string(n) + " joints");
  int changed = 0;
  for (std::size_t i = 0; i < n; ++i)
  {
    double q = position[i];
    if (!std::isfinite(q))
    {
      ++counters_.non_finite;
      ++changed;
      q = target_cmd_[i];
    }
    else if (q < lower_[i] || q > upper_[i])
    {
      ++counters_.clamped;
      ++changed;
      q = std::clamp(q, lower_[i], upper_[i]);
    }
    target_cmd_[i] = q;
    double v = has_vel ? (*velocity)[i] : 0.0;
    if (!std::isfinite(v))
    {
      ++counters_.non_finite;
      ++changed;
      v = 0.0;
    }
    vel_cmd_[i] = std::clamp(v, -vmax_[i], vmax_[i]);
  }
  ++counters_.commands;
  // Queue for the latency; a full queue (cannot happen with a valid latency) drops the oldest entry.
  if (queue_size_ == kQueue)
  {
    queue_head_ = (queue_head_ + 1) % kQueue;
    --queue_size_;
    ++counters_.latency_overflow;
  }
  const int slot = (queue_head_ + queue_size_) % kQueue;
  queue_time_[slot] = now_ns + latency_ns_;
  std::copy(target_cmd_.begin(), target_cmd_.end(), queue_pos_.begin() + slot * n);
  std::copy(vel_cmd_.begin(), vel_cmd_.end(), queue_vel_.begin() + slot * n);
  ++queue_size_;
  return changed;
}

void ServoModel::setTorqueEnabled(bool on, const std::vector<double>& q)
{
  torque_on_ = on;
  if (on)
  {
    // Like the XM430 after Torque Enable: hold where the joint is instead of jumping to an old goal.
    for (std::size_t i = 0; i < q.size() && i < names_.size(); ++i)
      target_cmd_[i] = target_active_[i] = std::clamp(q[i], lower_[i], upper_[i]);
    queue_size_ = 0;
  }
}

void ServoModel::advance(std::int64_t now_ns)
{
  const std::size_t n = names_.size();
  while (queue_size_ > 0 && queue_time_[queue_head_] <= now_ns)
  {
    std::copy(queue_pos_.begin() + queue_head_ * n, queue_pos_.begin() + (queue_head_ + 1) * n, target_active_.begin());
    std::copy(queue_vel_.begin() + queue_head_ * n, queue_vel_.begin() + (queue_head_ + 1) * n, vel_active_.begin());
    queue_head_ = (queue_head_ + 1) % kQueue;
    --queue_size_;
  }
}

MotorRow ServoModel::row(std::size_t i, double q, double w) const
{
  MotorRow r;
  if (!torque_on_)
    return r;  // limp: no torque, no velocity target
  // A P-law velocity target saturated at the no-load speed, reached with at most the stall torque; the row
  // CFM (1/b) gives the DC motor's torque-speed line.
  double v = kp_[i] * (target_active_[i] - q) + (c_.velocity_feedforward ? vel_active_[i] : 0.0);
  v = std::clamp(v, -vmax_[i], vmax_[i]);
  double cfm = cfm_[i];
  // At the no-load speed the soft row would let an assisting load (gravity on the leg) push the joint a
  // little faster; the servo's speed limit is a hard ceiling there (row made rigid at vmax).
  if (std::abs(w) >= vmax_[i] && w * v >= 0.0)
  {
    v = std::copysign(vmax_[i], w);
    cfm = 0.0;
  }
  r.velocity = v;
  r.max_torque = tmax_[i];
  r.cfm = cfm;
  return r;
}
}  // namespace quadruped_sim
