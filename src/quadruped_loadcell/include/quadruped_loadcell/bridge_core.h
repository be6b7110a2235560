// ROS-free core of loadcell_bridge: bytes from the serial line and the host time in, decoded
// readings (newtons, firmware-clock stamps aligned to the host clock) and counters out.
// The framing itself is lc_frame.h (shared with the firmware).
#pragma once

#include "quadruped_loadcell/lc_frame.h"

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace quadruped_loadcell
{
// counts -> newtons: force = sign * scale * (counts_at_gain_128 - offset).
struct Calibration
{
  double scale = 1.0e-4;  // [N/count] at channel A gain 128 (> 0; the direction is `sign`)
  double offset = 0.0;    // [counts at gain 128] reading with no force (tare sets it)
  int sign = 1;           // +1 or -1: makes a push along loadcell_link +x positive

  void validate() const;  // throws std::invalid_argument naming the bad field
  // Counts of a gain-64 conversion are doubled so that one calibration serves both gains.
  static double gainFactor(bool gain_64)
  {
    return gain_64 ? 2.0 : 1.0;
  }
  double toNewtons(double counts_128) const
  {
    return static_cast<double>(sign) * scale * (counts_128 - offset);
  }
  double toCounts(double newtons) const
  {
    return offset + newtons / (static_cast<double>(sign) * scale);
  }
  // Scale that makes `measured` [N] (read with this calibration, after a tare) equal `known` [N].
  // Throws std::invalid_argument if either is not finite, |known| or |measured| is below 1e-6 N,
  // or they have opposite signs (then the sign, not the scale, is wrong).
  double scaleFromKnownForce(double measured, double known) const;
};

// Sequence-number bookkeeping (u16, wraps). A step back is a firmware restart, not a gap; so is any
// jump to a frame that carries the firmware's reset flag (`rebooted`).
class SequenceTracker
{
public:
  enum class Step
  {
    kFirst,
    kNext,
    kGap,
    kRestart
  };
  Step update(std::uint16_t seq, bool rebooted = false);
  void reset()
  {
    have_ = false;
  }
  std::uint64_t lost() const
  {
    return lost_;
  }
  std::uint32_t lastGap() const
  {
    return last_gap_;
  }

private:
  bool have_ = false;
  std::uint16_t last_ = 0;
  std::uint64_t lost_ = 0;
  std::uint32_t last_gap_ = 0;
};

// Firmware microsecond clock -> host time [s]. The transport delay is always positive, so the
// host-minus-firmware offset is tracked as a lower envelope: it drops at once to a sample that
// arrived sooner, and rises by at most max_drift per firmware second (crystal/resonator drift).
// A stamp is therefore never later than its host receive time, and stamps never go backwards.
class ClockAligner
{
public:
  explicit ClockAligner(double max_drift = 0.01) : max_drift_(max_drift)
  {
  }
  double update(std::uint32_t fw_us, double host_time);
  void reset()
  {
    have_ = false;
  }
  double offset() const
  {
    return offset_;
  }

private:
  double max_drift_;
  bool have_ = false;
  std::uint32_t last_us_ = 0;
  std::uint64_t fw_us_ = 0;  // unwrapped
  double offset_ = 0.0, last_stamp_ = 0.0;
};

// Tare: averages the counts over a window and refuses when they spread too much.
class TareCollector
{
public:
  struct Result
  {
    bool ok = false;
    double offset = 0.0;  // [counts at gain 128] the mean, when ok
    double spread = 0.0;  // [N] max - min over the window
    std::size_t samples = 0;
    std::string message;
  };
  // duration [s], max_spread [N], scale [N/count] (to express the spread in newtons).
  void start(double now, double duration, double max_spread, double scale);
  bool active() const
  {
    return active_;
  }
  // One reading; invalid readings (not ready, saturated, settling) fail the tare.
  // Returns true when this sample completed the window (result() is then final).
  bool add(double now, double counts_128, bool valid);
  // Ends the window when no sample came in time (now >= start + duration + grace).
  bool expire(double now, double grace);
  const Result& result() const
  {
    return result_;
  }

private:
  void finish();
  bool active_ = false;
  bool invalid_ = false;
  double start_ = 0.0, duration_ = 0.0, max_spread_ = 0.0, scale_ = 0.0;
  double sum_ = 0.0, min_ = 0.0, max_ = 0.0;
  std::size_t n_ = 0;
  Result result_;
};

struct BridgeConfig
{
  Calibration calibration;
  double max_drift = 0.01;     // [s/s] clock alignment: largest firmware-vs-host clock rate error
  double open_grace = 2.5;     // [s] after opening the port: Nano auto-reset and bootloader; errors not counted
  int rate_sps = 80;           // 10 or 80: requested HX711 rate
  int gain = 128;              // 128 or 64: requested channel A gain
  double command_retry = 1.0;  // [s] resend rate/gain while the firmware reports another setting
  void validate() const;
};

struct Reading
{
  double stamp = 0.0;      // [s] host clock, from the firmware clock
  double host_time = 0.0;  // [s] when the bytes were read
  std::uint16_t seq = 0;
  std::int32_t raw = 0;
  std::uint8_t flags = 0;
  bool has_force = false;  // false: not ready or settling (no value to publish)
  double force = 0.0;      // [N] along +x, finite when has_force
  bool button = false;
  bool saturated = false;
};

struct BridgeCounters
{
  std::uint64_t bytes = 0, frames = 0, samples = 0, forces = 0;
  std::uint64_t crc_errors = 0, len_errors = 0, skipped_bytes = 0, unknown_frames = 0;
  std::uint64_t grace_discarded = 0;  // bytes dropped / bad frames inside the open grace period
  std::uint64_t lost = 0, gaps = 0, restarts = 0;
  std::uint64_t not_ready = 0, saturated = 0, settling = 0, nonfinite = 0;
  std::uint64_t sessions = 0;
};

class BridgeCore
{
public:
  explicit BridgeCore(const BridgeConfig& config);  // throws std::invalid_argument

  // The port was (re)opened at `now`: a new session (sequence, clock, decoder start afresh).
  void startSession(double now);
  // Bytes read at host time `now`; appends the decoded readings to `out`.
  void feed(const std::uint8_t* data, std::size_t n, double now, std::vector<Reading>& out);
  // Command bytes to write now (empty if none): rate and gain after the grace period, and again
  // while the firmware reports a different setting.
  std::vector<std::uint8_t> commandsDue(double now);

  void setOffset(double offset)
  {
    config_.calibration.offset = offset;
  }
  const BridgeConfig& config() const
  {
    return config_;
  }
  const BridgeCounters& counters() const
  {
    return counters_;
  }
  bool inGrace(double now) const
  {
    return now < session_start_ + config_.open_grace;
  }

private:
  void onSample(const lc_sample_t& s, double now, std::vector<Reading>& out);

  BridgeConfig config_;
  lc_decoder_t decoder_;
  SequenceTracker seq_;
  ClockAligner clock_;
  BridgeCounters counters_;
  double session_start_ = 0.0;
  bool have_flags_ = false;
  std::uint8_t last_flags_ = 0;
  bool commands_sent_ = false;
  double commands_time_ = 0.0;
};
}  // namespace quadruped_loadcell
