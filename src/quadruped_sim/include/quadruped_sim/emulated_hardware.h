// The simulated robot behind the real drivers (ROS-free): its 12 servos as emulated XM430s on a Protocol 2.0
// bus (quadruped_dynamixel's PtyBusEmulator on a pseudo-terminal, motion model = the ODE joints) and its load
// cell as the Nano firmware's lc_frame sample frames on a second pseudo-terminal. sim_node uses it when
// ~servo_bus (and ~loadcell_port) are set: dynamixel_node and loadcell_bridge then run unchanged against it.
#pragma once

#include "quadruped_sim/simulator.h"

#include <quadruped_dynamixel/bus_emulator.h>
#include <quadruped_dynamixel/servo_model.h>

#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace quadruped_sim
{
// One servo of the bus: its ID and the driver's mapping q = direction * servo_angle + zero_offset
// (servo_angle from the centre, ticks 2048), the same numbers as dynamixel.yaml's mapping.
struct ServoChannel
{
  int id = 0;
  int joint = 0;             // index in the simulator's joint order
  double direction = 1.0;    // +1 or -1
  double zero_offset = 0.0;  // [rad]
};

// The hand-over between the bus emulator's thread (ServoMotionModel calls, 1 ms ticks) and the simulator's
// thread (once per control period). Thread-safe.
class ServoLink
{
public:
  // initial: joint targets [rad] (simulator joint order) held until the bus first enables torque (the robot
  // on its stand before the driver starts). Throws std::invalid_argument on a bad channel.
  ServoLink(std::vector<ServoChannel> channels, std::vector<double> initial);

  // Emulator side, one entry per channel: goals in (a Profile Velocity > 0 rate-limits the target like the
  // servo's profile), present state out (position, velocity and current = direction * effort / 1.304 N m/A).
  void exchange(double dt, const std::vector<quadruped_dynamixel::ServoInput>& in,
                std::vector<quadruped_dynamixel::ServoOutput>& out);

  // The present state per channel (servo units).
  void present(std::vector<quadruped_dynamixel::ServoOutput>& out) const;
  // Simulator side: joint targets (joint order) and whether the servos hold torque. Before the bus first
  // enabled torque: the initial targets, torque on.
  void targets(std::vector<double>& joint_targets, bool& torque) const;
  // Simulator side: the joints' state after a step (joint order).
  void setState(const std::vector<double>& q, const std::vector<double>& dq, const std::vector<double>& effort);

  const std::vector<ServoChannel>& channels() const
  {
    return channels_;
  }

private:
  std::vector<ServoChannel> channels_;
  mutable std::mutex mutex_;
  std::vector<double> joint_targets_;                    // [rad] joint order
  std::vector<double> ramp_;                             // [rad] servo angle: profile-limited target per channel
  std::vector<bool> torque_;                             // per channel
  bool driven_ = false;                                  // the bus has enabled torque at least once
  std::vector<quadruped_dynamixel::ServoOutput> state_;  // per channel, servo units
};

// ServoMotionModel of the bus emulator backed by a ServoLink.
class LinkedServoModel : public quadruped_dynamixel::ServoMotionModel
{
public:
  explicit LinkedServoModel(std::shared_ptr<ServoLink> link) : link_(std::move(link))
  {
  }
  void reset(std::vector<quadruped_dynamixel::ServoOutput>& out) override;
  void step(double dt, const std::vector<quadruped_dynamixel::ServoInput>& in,
            std::vector<quadruped_dynamixel::ServoOutput>& out) override;

private:
  std::shared_ptr<ServoLink> link_;
};

// Counts of the load-cell frames: inverse of loadcell.yaml's force = sign * scale * (counts - offset).
struct LoadCellCalibration
{
  double scale = 1.0e-4;  // [N/count]
  double offset = 0.0;    // [counts]
  double sign = 1.0;      // +1 or -1
};

// Raw HX711 counts for a force [N], clamped to the 24-bit range (saturated flag set when clamped).
std::int32_t forceToCounts(double force, const LoadCellCalibration& c, bool* saturated);
// One lc_frame sample frame (LC_SAMPLE_FRAME bytes) appended to out.
void encodeLoadCellSample(std::uint16_t seq, std::uint32_t time_us, std::int32_t counts, std::uint8_t flags,
                          std::vector<std::uint8_t>& out);

struct EmulatedHardwareOptions
{
  std::string servo_bus;               // symlink to the bus pty's slave (required)
  int baud = 3000000;                  // [baud] the servos' rate (dynamixel.yaml's baud)
  std::vector<ServoChannel> channels;  // 12 servos
  std::string loadcell_port;           // symlink to the load-cell pty's slave ("" = no load cell)
  LoadCellCalibration loadcell;
};

class EmulatedHardware
{
public:
  // Opens the pseudo-terminals and their symlinks; throws std::runtime_error if that fails.
  EmulatedHardware(const EmulatedHardwareOptions& o, const std::vector<double>& initial_joints);
  ~EmulatedHardware();
  EmulatedHardware(const EmulatedHardware&) = delete;
  EmulatedHardware& operator=(const EmulatedHardware&) = delete;

  // Before Simulator::step(): the bus's goals and torque become the simulator's servo targets.
  void apply(Simulator& sim);
  // After Simulator::step(): present state to the bus; a fresh load-cell sample goes out as a frame.
  void update(const Simulator& sim);

  std::string servoBusPath() const
  {
    return bus_->slavePath();
  }
  std::uint64_t loadcellFrames() const
  {
    return frames_;
  }
  std::uint64_t loadcellDropped() const
  {
    return dropped_;
  }

private:
  std::shared_ptr<ServoLink> link_;
  std::unique_ptr<quadruped_dynamixel::PtyBusEmulator> bus_;
  std::vector<double> targets_;
  bool torque_ = true;
  int lc_master_ = -1, lc_slave_ = -1;
  std::string lc_link_;
  LoadCellCalibration cal_;
  std::uint16_t seq_ = 0;
  std::uint64_t frames_ = 0, dropped_ = 0;
  std::vector<std::uint8_t> buf_;
};
}  // namespace quadruped_sim
