// Driver core of the 12-servo bus (ROS-free): start-up, one bus cycle (Sync Read of current, velocity and
// position, Sync Write of goals), the safety state machine (e-stop, lost servo, low voltage, over-temperature,
// torque on/off) and the figures diagnostics report. Time comes in as an argument.
#pragma once

#include "quadruped_dynamixel/bus.h"
#include "quadruped_dynamixel/joint_mapping.h"

#include <cstdint>
#include <string>
#include <vector>

namespace quadruped_dynamixel
{
enum class StopMode
{
  kHold,       // keep the torque on, goal = present position
  kTorqueOff,  // torque off (the robot goes limp)
};
StopMode parseStopMode(const std::string& s);  // "hold" or "torque_off" (else std::invalid_argument)

struct DriverConfig
{
  std::vector<JointMapping> joints;   // in /joint_states order
  std::uint16_t model_number = 1030;  // XM430-W210
  bool fast_sync_read = true;         // Fast Sync Read (firmware >= 45) instead of Sync Read
  int position_p_gain = 800;          // XM430 units (factory 800/0/0)
  int position_i_gain = 0;
  int position_d_gain = 0;
  double startup_velocity = 0.5;        // [rad/s] profile velocity of the move to the first command
  double startup_tolerance = 0.03;      // [rad] first command reached when every joint is this close
  double startup_timeout_margin = 2.0;  // [s] added to distance / velocity before walking starts anyway
  int lost_after_cycles = 10;           // consecutive cycles without a reply: the servo is lost
  StopMode lost_servo_stop = StopMode::kHold;
  StopMode estop_stop = StopMode::kTorqueOff;  // after estop_hold_time of holding
  double estop_hold_time = 0.5;                // [s]
  double status_period = 0.5;                  // [s] Bulk Read of voltage and temperature
  double min_voltage = 10.5;                   // [V] below: sit down, then torque off (XM430 range 9.5-14.8 V)
  double max_temperature = 70.0;               // [deg C] above: sit down, then torque off (servo limit 80)
  double sit_down_time = 2.0;                  // [s] from the sit-down request to torque off
  double factory_return_delay = 0.0005;        // [s] assumed until Return Delay Time is written 0
};

enum class DriverState
{
  kStopped,        // not started or torque off
  kHolding,        // torque on, holding, waiting for the first command
  kMovingToStart,  // moving to the first command with the start-up profile velocity
  kRunning,        // writing every command
  kHoldStop,       // e-stop or fault: holding the position of the stop
  kSittingDown,    // power fault: following commands (gait sits down) until torque off
};
const char* stateName(DriverState s);

struct JointStatus
{
  bool answered = false;  // in the last cycle
  int silent_cycles = 0;  // consecutive cycles without a reply
  bool lost = false;
  std::uint64_t missed = 0;
  std::uint8_t error = 0;                               // last status error byte
  std::uint8_t hw_error = 0;                            // Hardware Error Status
  double voltage = 0.0;                                 // [V]
  double temperature = 0.0;                             // [deg C]
  double position = 0.0, velocity = 0.0, effort = 0.0;  // joint space [rad, rad/s, N m]
  double goal = 0.0;                                    // [rad] last goal written (after clamping)
  std::int32_t goal_ticks = 0;
  bool clamped = false;  // last command outside the joint limits
};

struct CycleResult
{
  bool all_answered = false;
  bool request_sit_down = false;  // true in the one cycle where the power fault starts
  std::string event;              // non-empty when the state changed (for the log)
};

struct DriverCounters
{
  std::uint64_t cycles = 0;
  std::uint64_t incomplete_cycles = 0;
  std::uint64_t bad_commands = 0;  // non-finite joint positions (goal kept)
  std::uint64_t clamped = 0;
};

class Driver
{
public:
  Driver(Bus& bus, const DriverConfig& config);

  // Pings every ID, checks the model number and hardware errors, writes Return Delay Time 0, position mode
  // and gains, reads the present positions and enables the torque holding them. Throws std::runtime_error
  // naming every missing or wrong servo (joint and ID).
  void start(double now);
  // One bus cycle at time `now` [s]. `command`: one joint position per joint [rad] (NaN: keep that goal), or
  // nullptr when no new command arrived.
  const CycleResult& cycle(double now, const double* command);
  void setEstop(bool on, double now);
  // User torque switch: off = torque off now; on = clear stops and faults, torque on holding the present
  // position, next command reached with the start-up profile. Returns false (and why) if a servo is lost.
  bool setTorque(bool on, double now, std::string* why);
  void torqueOffAll();

  DriverState state() const
  {
    return state_;
  }
  bool torqueOn() const
  {
    return torque_on_;
  }
  bool estop() const
  {
    return estop_;
  }
  const std::string& fault() const
  {
    return fault_;
  }
  const std::vector<JointStatus>& joints() const
  {
    return status_;
  }
  const DriverConfig& config() const
  {
    return config_;
  }
  const DriverCounters& counters() const
  {
    return counters_;
  }
  const std::vector<std::uint8_t>& ids() const
  {
    return ids_;
  }
  // Wire-time estimate of one cycle (Sync Read + Sync Write) [s].
  double cycleTime() const;

private:
  void readState();
  void readStatusRegisters(double now);
  void writeGoals();
  void holdPresent();
  void enterTorqueOff(const std::string& why);
  void writeProfileVelocity(double rad_per_s);
  std::string describe(std::size_t k) const;

  Bus& bus_;
  DriverConfig config_;
  std::vector<std::uint8_t> ids_;
  std::vector<JointStatus> status_;
  std::vector<ServoReply> replies_;
  std::vector<std::uint8_t> write_buf_;
  DriverState state_ = DriverState::kStopped;
  bool torque_on_ = false;
  bool estop_ = false;
  double estop_since_ = 0.0;
  std::string fault_;
  bool power_fault_ = false;
  double sit_since_ = 0.0;
  double move_started_ = 0.0, move_timeout_ = 0.0;
  double last_status_ = -1e9;
  bool alert_ = false;
  CycleResult result_;
  DriverCounters counters_;
};
}  // namespace quadruped_dynamixel
