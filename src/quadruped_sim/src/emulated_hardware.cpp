// EmulatedHardware: see emulated_hardware.h.
#include "quadruped_sim/emulated_hardware.h"

#include <quadruped_dynamixel/xm430.h>
#include <quadruped_loadcell/lc_frame.h>

#include <fcntl.h>
#include <pty.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace quadruped_sim
{
namespace dxl = quadruped_dynamixel;

ServoLink::ServoLink(std::vector<ServoChannel> channels, std::vector<double> initial)
  : channels_(std::move(channels)), joint_targets_(std::move(initial))
{
  for (const ServoChannel& c : channels_)
  {
    if (c.joint < 0 || static_cast<std::size_t>(c.joint) >= joint_targets_.size())
      throw std::invalid_argument("servo ID " + std::to_string(c.id) + ": joint index out of range");
    if (c.direction != 1.0 && c.direction != -1.0)
      throw std::invalid_argument("servo ID " + std::to_string(c.id) + ": direction must be +1 or -1");
    if (!std::isfinite(c.zero_offset))
      throw std::invalid_argument("servo ID " + std::to_string(c.id) + ": zero_offset must be finite");
  }
  ramp_.assign(channels_.size(), 0.0);
  torque_.assign(channels_.size(), false);
  state_.resize(channels_.size());
  for (std::size_t k = 0; k < channels_.size(); ++k)
  {
    const ServoChannel& c = channels_[k];
    state_[k].position = c.direction * (joint_targets_[c.joint] - c.zero_offset);
    ramp_[k] = state_[k].position;
  }
}

void ServoLink::exchange(double dt, const std::vector<dxl::ServoInput>& in, std::vector<dxl::ServoOutput>& out)
{
  std::lock_guard<std::mutex> lock(mutex_);
  const std::size_t n = std::min(in.size(), channels_.size());
  for (std::size_t k = 0; k < n; ++k)
  {
    const ServoChannel& c = channels_[k];
    if (in[k].torque_enabled && !torque_[k])
      ramp_[k] = state_[k].position;  // torque on holds where the servo is, then follows the goal
    if (in[k].torque_enabled)
      driven_ = true;
    torque_[k] = in[k].torque_enabled;
    const double goal = std::isfinite(in[k].goal) ? in[k].goal : ramp_[k];
    if (in[k].profile_velocity > 0.0 && dt > 0.0)
    {
      const double step = in[k].profile_velocity * dt;
      ramp_[k] += std::clamp(goal - ramp_[k], -step, step);
    }
    else
    {
      ramp_[k] = goal;
    }
    if (driven_)
      joint_targets_[c.joint] = c.direction * ramp_[k] + c.zero_offset;
  }
  out.resize(in.size());
  for (std::size_t k = 0; k < n; ++k)
    out[k] = state_[k];
}

void ServoLink::present(std::vector<dxl::ServoOutput>& out) const
{
  std::lock_guard<std::mutex> lock(mutex_);
  out = state_;
}

void ServoLink::targets(std::vector<double>& joint_targets, bool& torque) const
{
  std::lock_guard<std::mutex> lock(mutex_);
  joint_targets = joint_targets_;
  // The simulator has one torque switch: limp only when every servo is off (e-stop, shutdown).
  torque = !driven_ || std::any_of(torque_.begin(), torque_.end(), [](bool b) {
    return b;
  });
}

void ServoLink::setState(const std::vector<double>& q, const std::vector<double>& dq, const std::vector<double>& effort)
{
  std::lock_guard<std::mutex> lock(mutex_);
  for (std::size_t k = 0; k < channels_.size(); ++k)
  {
    const ServoChannel& c = channels_[k];
    const std::size_t j = static_cast<std::size_t>(c.joint);
    if (j < q.size())
      state_[k].position = c.direction * (q[j] - c.zero_offset);
    if (j < dq.size())
      state_[k].velocity = c.direction * dq[j];
    if (j < effort.size())
      state_[k].current = c.direction * effort[j] / dxl::xm430::kTorqueConstant;
  }
}

void LinkedServoModel::reset(std::vector<dxl::ServoOutput>& out)
{
  link_->present(out);
}

void LinkedServoModel::step(double dt, const std::vector<dxl::ServoInput>& in, std::vector<dxl::ServoOutput>& out)
{
  link_->exchange(dt, in, out);
}

std::int32_t forceToCounts(double force, const LoadCellCalibration& c, bool* saturated)
{
  double counts = c.offset + (std::isfinite(force) ? force : 0.0) / (c.sign * c.scale);
  bool sat = false;
  if (counts >= static_cast<double>(LC_RAW_MAX))
  {
    counts = static_cast<double>(LC_RAW_MAX);
    sat = true;
  }
  else if (counts <= static_cast<double>(LC_RAW_MIN))
  {
    counts = static_cast<double>(LC_RAW_MIN);
    sat = true;
  }
  if (saturated)
    *saturated = sat;
  return static_cast<std::int32_t>(std::lround(counts));
}

void encodeLoadCellSample(std::uint16_t seq, std::uint32_t time_us, std::int32_t counts, std::uint8_t flags,
                          std::vector<std::uint8_t>& out)
{
  lc_sample_t s;
  s.seq = seq;
  s.time_us = time_us;
  s.raw = counts;
  s.flags = flags;
  std::uint8_t frame[LC_SAMPLE_FRAME];
  const std::uint8_t n = lc_encode_sample(&s, frame);
  out.insert(out.end(), frame, frame + n);
}

namespace
{
std::vector<int> idsOf(const std::vector<ServoChannel>& ch)
{
  std::vector<int> ids;
  for (const ServoChannel& c : ch)
    ids.push_back(c.id);
  return ids;
}
}  // namespace

EmulatedHardware::EmulatedHardware(const EmulatedHardwareOptions& o, const std::vector<double>& initial_joints)
  : link_(std::make_shared<ServoLink>(o.channels, initial_joints)), targets_(initial_joints), cal_(o.loadcell)
{
  if (o.servo_bus.empty())
    throw std::invalid_argument("servo_bus: a path for the emulated bus is required");
  if (!(std::isfinite(cal_.scale) && cal_.scale > 0.0) || (cal_.sign != 1.0 && cal_.sign != -1.0) ||
      !std::isfinite(cal_.offset))
    throw std::invalid_argument("load cell calibration: scale must be > 0, sign +1 or -1, offset finite");
  dxl::EmulatorOptions eo;
  eo.ids = idsOf(o.channels);
  eo.baud = o.baud;
  eo.return_delay_units = 0;  // as dynamixel_setup leaves them
  bus_ = std::make_unique<dxl::PtyBusEmulator>(eo, std::make_unique<LinkedServoModel>(link_), o.servo_bus);
  if (!o.loadcell_port.empty())
  {
    char name[256];
    if (openpty(&lc_master_, &lc_slave_, name, nullptr, nullptr) != 0)
      throw std::runtime_error(std::string("openpty (load cell): ") + std::strerror(errno));
    struct termios t;
    tcgetattr(lc_slave_, &t);
    cfmakeraw(&t);
    tcsetattr(lc_slave_, TCSANOW, &t);
    fcntl(lc_master_, F_SETFL, fcntl(lc_master_, F_GETFL) | O_NONBLOCK);
    lc_link_ = o.loadcell_port;
    ::unlink(lc_link_.c_str());
    if (::symlink(name, lc_link_.c_str()) != 0)
    {
      const std::string err = std::strerror(errno);
      ::close(lc_master_);
      ::close(lc_slave_);
      throw std::runtime_error("cannot create symlink " + lc_link_ + ": " + err);
    }
  }
}

EmulatedHardware::~EmulatedHardware()
{
  bus_.reset();
  if (!lc_link_.empty())
    ::unlink(lc_link_.c_str());
  if (lc_master_ >= 0)
    ::close(lc_master_);
  if (lc_slave_ >= 0)
    ::close(lc_slave_);
}

void EmulatedHardware::apply(Simulator& sim)
{
  bool torque = true;
  link_->targets(targets_, torque);
  if (torque != torque_)
  {
    sim.setTorqueEnabled(torque);
    torque_ = torque;
  }
  sim.setCommand(targets_);
}

void EmulatedHardware::update(const Simulator& sim)
{
  link_->setState(sim.jointPositions(), sim.jointVelocities(), sim.trueJointEfforts());
  if (lc_master_ < 0)
    return;
  // Commands from the bridge (rate, gain) are read and dropped: the emulated firmware runs at 80 SPS, gain 128.
  std::uint8_t sink[256];
  while (::read(lc_master_, sink, sizeof(sink)) > 0)
  {
  }
  if (!sim.loadcellFresh())
    return;
  bool saturated = false;
  const std::int32_t counts = forceToCounts(sim.loadcellForce(), cal_, &saturated);
  std::uint8_t flags = LC_FLAG_RATE_80;
  if (saturated)
    flags |= LC_FLAG_SATURATED;
  buf_.clear();
  encodeLoadCellSample(seq_++, static_cast<std::uint32_t>(sim.timeNs() / 1000), counts, flags, buf_);
  if (::write(lc_master_, buf_.data(), buf_.size()) == static_cast<ssize_t>(buf_.size()))
    ++frames_;
  else
    ++dropped_;  // nobody reading (buffer full) or a short write: the bridge counts the gap by sequence
}
}  // namespace quadruped_sim
