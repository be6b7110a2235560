#include "quadruped_dynamixel/driver.h"

#include "quadruped_dynamixel/xm430.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace quadruped_dynamixel
{
using protocol::getU16;
using protocol::getU32;

StopMode parseStopMode(const std::string& s)
{
  if (s == "hold")
    return StopMode::kHold;
  if (s == "torque_off")
    return StopMode::kTorqueOff;
  throw std::invalid_argument("stop mode '" + s + "' is neither 'hold' nor 'torque_off'");
}

const char* stateName(DriverState s)
{
  switch (s)
  {
    case DriverState::kStopped:
      return "torque off";
    case DriverState::kHolding:
      return "holding, waiting for the first command";
    case DriverState::kMovingToStart:
      return "moving to the first command";
    case DriverState::kRunning:
      return "running";
    case DriverState::kHoldStop:
      return "stopped, holding";
    case DriverState::kSittingDown:
      return "sitting down (power fault)";
  }
  return "?";
}

Driver::Driver(Bus& bus, const DriverConfig& config) : bus_(bus), config_(config)
{
  validateMapping(config_.joints);
  if (config_.lost_after_cycles < 1)
    throw std::invalid_argument("lost_after_cycles must be >= 1");
  if (!(config_.startup_velocity > 0) || !std::isfinite(config_.startup_velocity))
    throw std::invalid_argument("startup_velocity must be > 0 rad/s");
  for (const auto& j : config_.joints)
    ids_.push_back(static_cast<std::uint8_t>(j.id));
  status_.resize(ids_.size());
  write_buf_.resize(ids_.size() * 4);
}

std::string Driver::describe(std::size_t k) const
{
  return config_.joints[k].name + " (ID " + std::to_string(ids_[k]) + ")";
}

double Driver::cycleTime() const
{
  return bus_.cycleTime(ids_.size(), xm430::kStateLength, 4, config_.fast_sync_read);
}

void Driver::start(double now)
{
  state_ = DriverState::kStopped;
  torque_on_ = false;
  fault_.clear();
  power_fault_ = false;
  bus_.options().return_delay = config_.factory_return_delay;
  std::vector<std::string> problems;
  for (std::size_t k = 0; k < ids_.size(); ++k)
  {
    std::uint16_t model = 0;
    std::uint8_t fw = 0, err = 0;
    const Result r = bus_.ping(ids_[k], &model, &fw, &err);
    if (r != Result::kOk)
      problems.push_back("no reply from " + describe(k) + " (" + resultName(r) + ")");
    else if (model != config_.model_number)
      problems.push_back(describe(k) + " is model " + std::to_string(model) + ", expected " +
                         std::to_string(config_.model_number));
    else if (config_.fast_sync_read && fw < 45)
      problems.push_back(describe(k) + " firmware " + std::to_string(fw) +
                         " has no Fast Sync Read (needs >= 45): update it or set fast_sync_read false");
  }
  if (!problems.empty())
  {
    std::ostringstream s;
    s << "start-up failed at " << bus_.port().baud() << " baud: ";
    for (std::size_t i = 0; i < problems.size(); ++i)
      s << (i ? "; " : "") << problems[i];
    throw std::runtime_error(s.str());
  }
  auto must = [&](Result r, std::size_t k, const char* what) {
    if (r != Result::kOk)
      throw std::runtime_error("start-up failed: " + describe(k) + ": " + what + ": " + resultName(r));
  };
  std::vector<std::uint8_t> data;
  for (std::size_t k = 0; k < ids_.size(); ++k)
  {
    const std::uint8_t id = ids_[k];
    std::uint8_t err = 0;
    must(bus_.write1(id, xm430::kTorqueEnable, 0, &err), k, "torque off");  // EEPROM writes need it
    must(bus_.read(id, xm430::kHardwareErrorStatus, 1, data, &err), k, "read Hardware Error Status");
    if (data[0] != 0)
      throw std::runtime_error("start-up failed: " + describe(k) +
                               " reports hardware error: " + protocol::hardwareErrorName(data[0]) +
                               " (remove the cause, then power-cycle or reboot the servo)");
    must(bus_.write1(id, xm430::kReturnDelayTime, 0, &err), k, "Return Delay Time 0");
    must(bus_.write1(id, xm430::kOperatingMode, xm430::kOperatingModePosition, &err), k, "position mode");
    must(bus_.write2(id, xm430::kPositionPGain, static_cast<std::uint16_t>(config_.position_p_gain), &err), k,
         "Position P Gain");
    must(bus_.write2(id, xm430::kPositionIGain, static_cast<std::uint16_t>(config_.position_i_gain), &err), k,
         "Position I Gain");
    must(bus_.write2(id, xm430::kPositionDGain, static_cast<std::uint16_t>(config_.position_d_gain), &err), k,
         "Position D Gain");
    must(bus_.write4(id, xm430::kProfileAcceleration, 0, &err), k, "Profile Acceleration 0");
  }
  bus_.options().return_delay = 0.0;
  readState();
  for (std::size_t k = 0; k < ids_.size(); ++k)
    if (!status_[k].answered)
      throw std::runtime_error("start-up failed: no present position from " + describe(k));
  std::string why;
  if (!setTorque(true, now, &why))
    throw std::runtime_error("start-up failed: " + why);
  readStatusRegisters(now);
}

void Driver::readState()
{
  bus_.syncRead(config_.fast_sync_read, xm430::kStateAddress, xm430::kStateLength, ids_, replies_);
  bool all = true;
  for (std::size_t k = 0; k < ids_.size(); ++k)
  {
    JointStatus& s = status_[k];
    const ServoReply& r = replies_[k];
    s.answered = r.ok;
    if (!r.ok)
    {
      all = false;
      ++s.missed;
      ++s.silent_cycles;
      continue;
    }
    s.silent_cycles = 0;
    s.error = r.error;
    if (r.error & protocol::kAlertBit)
      alert_ = true;
    const JointMapping& j = config_.joints[k];
    const auto cur = static_cast<std::int16_t>(getU16(r.data.data()));
    const auto vel = static_cast<std::int32_t>(getU32(r.data.data() + 2));
    const auto pos = static_cast<std::int32_t>(getU32(r.data.data() + 6));
    s.position = ticksToJoint(j, pos);
    s.velocity = velocityToJoint(j, vel);
    s.effort = currentToEffort(j, cur);
  }
  result_.all_answered = all;
  if (!all)
    ++counters_.incomplete_cycles;
}

void Driver::readStatusRegisters(double now)
{
  last_status_ = now;
  std::vector<protocol::BulkReadItem> items;
  for (auto id : ids_)
    items.push_back({id, xm430::kPresentInputVoltage, 3});
  std::vector<ServoReply> replies;
  bus_.bulkRead(items, replies);
  for (std::size_t k = 0; k < ids_.size(); ++k)
  {
    if (!replies[k].ok)
      continue;
    status_[k].voltage = 0.1 * getU16(replies[k].data.data());
    status_[k].temperature = replies[k].data[2];
  }
  if (alert_)
  {
    // A status alert bit: find which servo and why (Hardware Error Status).
    alert_ = false;
    std::vector<std::uint8_t> data;
    for (std::size_t k = 0; k < ids_.size(); ++k)
    {
      std::uint8_t err = 0;
      if ((status_[k].error & protocol::kAlertBit) &&
          bus_.read(ids_[k], xm430::kHardwareErrorStatus, 1, data, &err) == Result::kOk)
        status_[k].hw_error = data[0];
    }
  }
}

void Driver::writeProfileVelocity(double rad_per_s)
{
  const std::uint32_t units = rad_per_s > 0 ? profileVelocityUnits(rad_per_s) : 0;
  for (std::size_t k = 0; k < ids_.size(); ++k)
    protocol::putU32(write_buf_.data() + 4 * k, units);
  bus_.syncWrite(xm430::kProfileVelocity, 4, ids_, write_buf_.data());
}

void Driver::writeGoals()
{
  for (std::size_t k = 0; k < ids_.size(); ++k)
    protocol::putU32(write_buf_.data() + 4 * k, static_cast<std::uint32_t>(status_[k].goal_ticks));
  bus_.syncWrite(xm430::kGoalPosition, 4, ids_, write_buf_.data());
}

void Driver::holdPresent()
{
  for (std::size_t k = 0; k < ids_.size(); ++k)
  {
    JointStatus& s = status_[k];
    if (!s.answered)
      continue;  // a silent servo keeps the goal it has
    // Hold exactly where it is, even outside the URDF limits: snapping to a limit would be a jump. The next
    // command (clamped) is then reached with the start-up profile.
    s.goal = s.position;
    s.goal_ticks = static_cast<std::int32_t>(
        xm430::kCentreTicks +
        std::lround(config_.joints[k].direction * (s.position - config_.joints[k].zero_offset) * xm430::kTicksPerRad));
  }
  writeGoals();
}

void Driver::torqueOffAll()
{
  std::vector<std::uint8_t> zeros(ids_.size(), 0);
  // Twice: a Sync Write has no reply to confirm it.
  bus_.syncWrite(xm430::kTorqueEnable, 1, ids_, zeros.data());
  bus_.syncWrite(xm430::kTorqueEnable, 1, ids_, zeros.data());
  torque_on_ = false;
}

void Driver::enterTorqueOff(const std::string& why)
{
  torqueOffAll();
  state_ = DriverState::kStopped;
  result_.event = "torque off: " + why;
}

bool Driver::setTorque(bool on, double now, std::string* why)
{
  if (!on)
  {
    enterTorqueOff("requested");
    return true;
  }
  for (std::size_t k = 0; k < ids_.size(); ++k)
    if (status_[k].lost && !status_[k].answered)
    {
      if (why)
        *why = describe(k) + " does not answer";
      return false;
    }
  readState();
  for (std::size_t k = 0; k < ids_.size(); ++k)
    if (!status_[k].answered)
    {
      if (why)
        *why = describe(k) + " does not answer";
      return false;
    }
  // Goal = present before the torque comes on: no jump.
  holdPresent();
  writeProfileVelocity(config_.startup_velocity);
  for (std::size_t k = 0; k < ids_.size(); ++k)
  {
    std::uint8_t err = 0;
    const Result r = bus_.write1(ids_[k], xm430::kTorqueEnable, 1, &err);
    if (r != Result::kOk)
    {
      torqueOffAll();
      if (why)
        *why =
            "torque on failed for " + describe(k) + ": " + resultName(r) + " (" + protocol::statusErrorName(err) + ")";
      return false;
    }
    status_[k].lost = false;
    status_[k].silent_cycles = 0;
  }
  torque_on_ = true;
  fault_.clear();
  power_fault_ = false;
  estop_ = false;
  state_ = DriverState::kHolding;
  (void)now;
  return true;
}

void Driver::setEstop(bool on, double now)
{
  if (on == estop_)
    return;
  estop_ = on;
  if (on)
  {
    estop_since_ = now;
    if (torque_on_)
    {
      holdPresent();
      state_ = DriverState::kHoldStop;
    }
    result_.event = "e-stop: holding";
  }
  else if (fault_.empty() && !power_fault_)
  {
    // Released: back to holding, the next command is reached with the start-up profile.
    std::string why;
    if (torque_on_)
    {
      holdPresent();
      writeProfileVelocity(config_.startup_velocity);
      state_ = DriverState::kHolding;
      result_.event = "e-stop released";
    }
    else if (setTorque(true, now, &why))
      result_.event = "e-stop released: torque on";
    else
      result_.event = "e-stop released, torque stays off: " + why;
    estop_ = false;
  }
}

const CycleResult& Driver::cycle(double now, const double* command)
{
  result_.request_sit_down = false;
  result_.event.clear();
  ++counters_.cycles;
  readState();
  if (now - last_status_ >= config_.status_period || alert_)
    readStatusRegisters(now);

  // Lost servos: a fault latched until the torque is switched on again.
  for (std::size_t k = 0; k < ids_.size(); ++k)
  {
    JointStatus& s = status_[k];
    if (!s.lost && s.silent_cycles >= config_.lost_after_cycles)
    {
      s.lost = true;
      if (fault_.empty())
        fault_ = describe(k) + " stopped answering";
      if (torque_on_)
      {
        if (config_.lost_servo_stop == StopMode::kTorqueOff)
          enterTorqueOff(fault_);
        else
        {
          holdPresent();
          state_ = DriverState::kHoldStop;
          result_.event = "safe stop (hold): " + fault_;
        }
      }
    }
    if (s.hw_error && fault_.empty())
    {
      fault_ = describe(k) + " hardware error: " + protocol::hardwareErrorName(s.hw_error);
      if (torque_on_ && state_ != DriverState::kStopped)
        enterTorqueOff(fault_);  // the servo itself has shut down; the others must not fight it
    }
  }

  // Power: low voltage or over-temperature -> sit down, then torque off.
  if (!power_fault_ && torque_on_)
  {
    std::string why;
    for (std::size_t k = 0; k < ids_.size(); ++k)
    {
      const JointStatus& s = status_[k];
      if (s.voltage > 0 && s.voltage < config_.min_voltage)
        why = describe(k) + " supply " + std::to_string(s.voltage).substr(0, 4) + " V below " +
              std::to_string(config_.min_voltage).substr(0, 4) + " V";
      else if (s.temperature > config_.max_temperature)
        why = describe(k) + " at " + std::to_string(static_cast<int>(s.temperature)) + " deg C";
      if (!why.empty())
        break;
    }
    if (!why.empty())
    {
      power_fault_ = true;
      sit_since_ = now;
      fault_ = why;
      result_.request_sit_down = true;
      result_.event = "power fault, sitting down: " + why;
      if (state_ == DriverState::kRunning || state_ == DriverState::kMovingToStart)
        state_ = DriverState::kSittingDown;
    }
  }
  if (power_fault_ && torque_on_ && now - sit_since_ >= config_.sit_down_time)
    enterTorqueOff("power fault: " + fault_);

  if (estop_ && torque_on_ && config_.estop_stop == StopMode::kTorqueOff &&
      now - estop_since_ >= config_.estop_hold_time)
    enterTorqueOff("e-stop");

  // Take the new command.
  const bool follow = torque_on_ && !estop_ &&
                      (state_ == DriverState::kHolding || state_ == DriverState::kMovingToStart ||
                       state_ == DriverState::kRunning || state_ == DriverState::kSittingDown);
  if (command && follow)
  {
    for (std::size_t k = 0; k < ids_.size(); ++k)
    {
      const JointMapping& j = config_.joints[k];
      if (!std::isfinite(command[k]))
      {
        ++counters_.bad_commands;
        continue;  // keep this joint's goal
      }
      const double q = clampToLimits(j, command[k]);
      status_[k].clamped = q != command[k];
      if (status_[k].clamped)
        ++counters_.clamped;
      status_[k].goal = q;
      status_[k].goal_ticks = jointToTicks(j, q);
    }
    if (state_ == DriverState::kHolding)
    {
      double dist = 0;
      for (std::size_t k = 0; k < ids_.size(); ++k)
        dist = std::max(dist, std::abs(status_[k].goal - status_[k].position));
      move_started_ = now;
      move_timeout_ = dist / config_.startup_velocity + config_.startup_timeout_margin;
      state_ = DriverState::kMovingToStart;
      result_.event =
          "first command: moving to it at " + std::to_string(config_.startup_velocity).substr(0, 4) + " rad/s";
    }
    writeGoals();
  }
  if (state_ == DriverState::kMovingToStart)
  {
    bool reached = true;
    for (std::size_t k = 0; k < ids_.size(); ++k)
      reached = reached && std::abs(status_[k].goal - status_[k].position) <= config_.startup_tolerance;
    if (reached || now - move_started_ >= move_timeout_)
    {
      writeProfileVelocity(0.0);  // walking: no profile, the goals are the trajectory
      state_ = DriverState::kRunning;
      result_.event = reached ? "first command reached: running" : "start-up move timed out: running";
    }
  }
  return result_;
}
}  // namespace quadruped_dynamixel
