#include "quadruped_loadcell/bridge_core.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace quadruped_loadcell
{
namespace
{
void require(bool ok, const std::string& what)
{
  if (!ok)
    throw std::invalid_argument("loadcell: invalid parameter: " + what);
}
}  // namespace

void Calibration::validate() const
{
  require(std::isfinite(scale) && scale > 0.0, "calibration/scale must be finite and > 0 N/count");
  require(std::isfinite(offset) && std::fabs(offset) <= 2.0 * 8388608.0,
          "calibration/offset must be finite and within the 24-bit range (counts)");
  require(sign == 1 || sign == -1, "calibration/sign must be +1 or -1");
}

double Calibration::scaleFromKnownForce(double measured, double known) const
{
  if (!std::isfinite(measured) || !std::isfinite(known))
    throw std::invalid_argument("calibration: measured and known forces must be finite");
  if (std::fabs(known) < 1e-6 || std::fabs(measured) < 1e-6)
    throw std::invalid_argument("calibration: measured and known forces must not be zero (was a load applied?)");
  if ((measured > 0.0) != (known > 0.0))
    throw std::invalid_argument("calibration: measured force has the opposite sign: flip calibration/sign");
  return scale * known / measured;
}

SequenceTracker::Step SequenceTracker::update(std::uint16_t seq, bool rebooted)
{
  last_gap_ = 0;
  if (!have_)
  {
    have_ = true;
    last_ = seq;
    return Step::kFirst;
  }
  const std::uint16_t missing = static_cast<std::uint16_t>(seq - last_ - 1u);
  last_ = seq;
  if (missing == 0)
    return Step::kNext;
  if (missing < 0x8000u && !rebooted)
  {
    last_gap_ = missing;
    lost_ += missing;
    return Step::kGap;
  }
  return Step::kRestart;  // a step back (or a repeat): the firmware started again
}

double ClockAligner::update(std::uint32_t fw_us, double host_time)
{
  if (!have_)
  {
    have_ = true;
    last_us_ = fw_us;
    fw_us_ = fw_us;
    offset_ = host_time - static_cast<double>(fw_us_) * 1e-6;
    last_stamp_ = host_time;
    return host_time;
  }
  const std::uint32_t dt_us = fw_us - last_us_;  // modulo 2^32: handles the 71.6 min wrap
  last_us_ = fw_us;
  fw_us_ += dt_us;
  const double fw = static_cast<double>(fw_us_) * 1e-6;
  const double observed = host_time - fw;
  offset_ = std::min(offset_ + max_drift_ * static_cast<double>(dt_us) * 1e-6, observed);
  last_stamp_ = std::max(last_stamp_, fw + offset_);
  return last_stamp_;
}

void TareCollector::start(double now, double duration, double max_spread, double scale)
{
  active_ = true;
  invalid_ = false;
  start_ = now;
  duration_ = duration;
  max_spread_ = max_spread;
  scale_ = scale;
  sum_ = 0.0;
  n_ = 0;
  result_ = Result();
}

bool TareCollector::add(double now, double counts_128, bool valid)
{
  if (!active_)
    return false;
  if (now >= start_ + duration_)
  {
    finish();  // this sample is past the window
    return true;
  }
  if (!valid || !std::isfinite(counts_128))
  {
    invalid_ = true;
  }
  else
  {
    if (n_ == 0)
      min_ = max_ = counts_128;
    min_ = std::min(min_, counts_128);
    max_ = std::max(max_, counts_128);
    sum_ += counts_128;
    ++n_;
  }
  return false;
}

bool TareCollector::expire(double now, double grace)
{
  if (!active_ || now < start_ + duration_ + grace)
    return false;
  finish();
  return true;
}

void TareCollector::finish()
{
  active_ = false;
  result_.samples = n_;
  result_.spread = n_ > 0 ? (max_ - min_) * scale_ : 0.0;
  if (invalid_)
  {
    result_.message = "refused: a saturated, not-ready or settling sample during the tare window";
  }
  else if (n_ < 2)
  {
    result_.message = "refused: " + std::to_string(n_) + " samples in the tare window (is the load cell streaming?)";
  }
  else if (result_.spread > max_spread_)
  {
    result_.message = "refused: readings spread by " + std::to_string(result_.spread) + " N (limit " +
                      std::to_string(max_spread_) + " N): keep the handle still and unloaded";
  }
  else
  {
    result_.ok = true;
    result_.offset = sum_ / static_cast<double>(n_);
    result_.message = "tared: offset " + std::to_string(result_.offset) + " counts from " + std::to_string(n_) +
                      " samples, spread " + std::to_string(result_.spread) + " N";
  }
}

void BridgeConfig::validate() const
{
  calibration.validate();
  require(std::isfinite(max_drift) && max_drift >= 0.0 && max_drift < 0.5, "clock_max_drift must be in [0, 0.5) s/s");
  require(std::isfinite(open_grace) && open_grace >= 0.0, "open_grace must be >= 0 s");
  require(rate_sps == 10 || rate_sps == 80, "rate_sps must be 10 or 80");
  require(gain == 128 || gain == 64, "gain must be 128 or 64");
  require(std::isfinite(command_retry) && command_retry > 0.0, "command_retry must be > 0 s");
}

BridgeCore::BridgeCore(const BridgeConfig& config) : config_(config), clock_(config.max_drift)
{
  config_.validate();
  lc_decoder_init(&decoder_);
}

void BridgeCore::startSession(double now)
{
  lc_decoder_init(&decoder_);
  seq_.reset();
  clock_.reset();
  session_start_ = now;
  have_flags_ = false;
  commands_sent_ = false;
  ++counters_.sessions;
}

void BridgeCore::feed(const std::uint8_t* data, std::size_t n, double now, std::vector<Reading>& out)
{
  counters_.bytes += n;
  const lc_decoder_t before = decoder_;
  lc_frame_t frame;
  for (std::size_t i = 0; i < n; ++i)
  {
    lc_decoder_put(&decoder_, data[i]);
    while (lc_decoder_poll(&decoder_, &frame) == LC_POLL_FRAME)
    {
      ++counters_.frames;
      lc_sample_t s;
      if (lc_sample_unpack(&frame, &s))
        onSample(s, now, out);
      else
        ++counters_.unknown_frames;
    }
  }
  const std::uint64_t crc = decoder_.crc_errors - before.crc_errors;
  const std::uint64_t len = decoder_.len_errors - before.len_errors;
  const std::uint64_t skipped = decoder_.skipped_bytes - before.skipped_bytes;
  if (inGrace(now))
  {
    // The bootloader and a half-sent frame at open are expected here, not faults.
    counters_.grace_discarded += crc + len + skipped;
    return;
  }
  counters_.crc_errors += crc;
  counters_.len_errors += len;
  counters_.skipped_bytes += skipped;
}

void BridgeCore::onSample(const lc_sample_t& s, double now, std::vector<Reading>& out)
{
  ++counters_.samples;
  const bool rebooted = (s.flags & LC_FLAG_RESET) != 0 && s.seq < LC_RESET_FRAMES;
  const SequenceTracker::Step step = seq_.update(s.seq, rebooted);
  if (step == SequenceTracker::Step::kRestart)
  {
    // The Nano rebooted (auto-reset, brown-out): its clock restarted too.
    ++counters_.restarts;
    clock_.reset();
  }
  else if (step == SequenceTracker::Step::kGap)
  {
    ++counters_.gaps;
    counters_.lost += seq_.lastGap();
  }
  have_flags_ = true;
  last_flags_ = s.flags;

  Reading r;
  r.host_time = now;
  r.stamp = clock_.update(s.time_us, now);
  r.seq = s.seq;
  r.raw = s.raw;
  r.flags = s.flags;
  r.button = (s.flags & LC_FLAG_BUTTON) != 0;
  r.saturated = (s.flags & LC_FLAG_SATURATED) != 0;
  if (s.flags & LC_FLAG_NOT_READY)
  {
    ++counters_.not_ready;
  }
  else if (s.flags & LC_FLAG_SETTLING)
  {
    ++counters_.settling;
  }
  else
  {
    const double counts = static_cast<double>(s.raw) * Calibration::gainFactor((s.flags & LC_FLAG_GAIN_64) != 0);
    const double f = config_.calibration.toNewtons(counts);
    if (std::isfinite(f))
    {
      r.has_force = true;
      r.force = f;
      ++counters_.forces;
    }
    else
    {
      ++counters_.nonfinite;
    }
  }
  if (r.saturated)
    ++counters_.saturated;
  out.push_back(r);
}

std::vector<std::uint8_t> BridgeCore::commandsDue(double now)
{
  std::vector<std::uint8_t> bytes;
  if (inGrace(now))
    return bytes;  // the bootloader would swallow them
  const bool want_80 = config_.rate_sps == 80;
  const bool want_64 = config_.gain == 64;
  const bool mismatch = have_flags_ && (((last_flags_ & LC_FLAG_RATE_80) != 0) != want_80 ||
                                        ((last_flags_ & LC_FLAG_GAIN_64) != 0) != want_64);
  if (commands_sent_ && !(mismatch && now >= commands_time_ + config_.command_retry))
    return bytes;
  if (!commands_sent_ && !have_flags_)
    return bytes;  // wait for the firmware to speak first (it is booted then)
  std::uint8_t frame[LC_MAX_FRAME];
  const std::uint8_t rate = want_80 ? 1 : 0;
  std::uint8_t n = lc_encode(LC_TYPE_SET_RATE, &rate, 1, frame);
  bytes.insert(bytes.end(), frame, frame + n);
  const std::uint8_t gain = static_cast<std::uint8_t>(config_.gain);
  n = lc_encode(LC_TYPE_SET_GAIN, &gain, 1, frame);
  bytes.insert(bytes.end(), frame, frame + n);
  commands_sent_ = true;
  commands_time_ = now;
  return bytes;
}
}  // namespace quadruped_loadcell
