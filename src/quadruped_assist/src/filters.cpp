#include "quadruped_assist/filters.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <stdexcept>

#include "quadruped_common/validate.h"

namespace quadruped_assist
{
using quadruped_common::requireNonNegative;
using quadruped_common::requirePositive;

void Biquad::setPassThrough()
{
  b0_ = 1.0;
  b1_ = b2_ = a1_ = a2_ = 0.0;
}

void Biquad::setNotch(double f0, double fs, double q)
{
  const double w0 = 2.0 * M_PI * f0 / fs;
  const double alpha = std::sin(w0) / (2.0 * q);
  const double a0 = 1.0 + alpha;
  b0_ = 1.0 / a0;
  b1_ = -2.0 * std::cos(w0) / a0;
  b2_ = 1.0 / a0;
  a1_ = -2.0 * std::cos(w0) / a0;
  a2_ = (1.0 - alpha) / a0;
}

void Biquad::setLowpass(double f0, double fs, double q)
{
  const double w0 = 2.0 * M_PI * f0 / fs;
  const double alpha = std::sin(w0) / (2.0 * q);
  const double c = std::cos(w0);
  const double a0 = 1.0 + alpha;
  b0_ = (1.0 - c) / 2.0 / a0;
  b1_ = (1.0 - c) / a0;
  b2_ = (1.0 - c) / 2.0 / a0;
  a1_ = -2.0 * c / a0;
  a2_ = (1.0 - alpha) / a0;
}

double Biquad::step(double x)
{
  const double y = b0_ * x + b1_ * x1_ + b2_ * x2_ - a1_ * y1_ - a2_ * y2_;
  x2_ = x1_;
  x1_ = x;
  y2_ = y1_;
  y1_ = y;
  return y;
}

void Biquad::reset(double x)
{
  // Both designs have unity DC gain: a constant input x gives the constant output x.
  x1_ = x2_ = y1_ = y2_ = x;
}

double Biquad::magnitude(double f, double fs) const
{
  const std::complex<double> z1 = std::polar(1.0, -2.0 * M_PI * f / fs);  // z^-1
  const std::complex<double> z2 = z1 * z1;
  return std::abs((b0_ + b1_ * z1 + b2_ * z2) / (1.0 + a1_ * z1 + a2_ * z2));
}

SwayFilterType swayFilterTypeFromString(const std::string& name)
{
  if (name == "none")
    return SwayFilterType::kNone;
  if (name == "notch")
    return SwayFilterType::kNotch;
  if (name == "lowpass")
    return SwayFilterType::kLowpass;
  throw std::invalid_argument("sway_filter/type must be none, notch or lowpass (got '" + name + "')");
}

const char* swayFilterTypeName(SwayFilterType type)
{
  switch (type)
  {
    case SwayFilterType::kNone:
      return "none";
    case SwayFilterType::kNotch:
      return "notch";
    case SwayFilterType::kLowpass:
      return "lowpass";
  }
  return "?";
}

void validate(const SwayFilterConfig& c)
{
  requirePositive(c.q, "sway_filter/q");
  requirePositive(c.lowpass_ratio, "sway_filter/lowpass_ratio");
  requirePositive(c.max_fraction, "sway_filter/max_fraction");
  if (c.max_fraction >= 0.5)
    throw std::invalid_argument("sway_filter/max_fraction must be < 0.5 (Nyquist)");
}

SwayFilter::SwayFilter(const SwayFilterConfig& config) : config_(config)
{
  validate(config_);
}

bool SwayFilter::tune(double gait_period, double sample_period)
{
  if (!(gait_period > 0.0) || !(sample_period > 0.0) || !std::isfinite(gait_period) || !std::isfinite(sample_period))
    return false;
  const auto changed = [](double a, double b) {
    return b <= 0.0 || std::abs(a - b) > kRetuneTolerance * b;
  };
  if (!changed(gait_period, period_) && !changed(sample_period, sample_period_))
    return false;
  period_ = gait_period;
  sample_period_ = sample_period;
  fs_ = 1.0 / sample_period;
  const double sway = 2.0 / gait_period;  // [Hz]
  frequency_ = config_.type == SwayFilterType::kLowpass ? config_.lowpass_ratio * sway : sway;
  active_ = config_.type != SwayFilterType::kNone && frequency_ < config_.max_fraction * fs_;
  if (!active_)
    biquad_.setPassThrough();
  else if (config_.type == SwayFilterType::kNotch)
    biquad_.setNotch(frequency_, fs_, config_.q);
  else
    biquad_.setLowpass(frequency_, fs_, config_.q);
  // The state (past inputs and outputs) is kept: a small redesign gives a small transient.
  return true;
}

Deadband::Deadband(double band, double hysteresis) : band_(band), hysteresis_(hysteresis)
{
  requireNonNegative(band, "deadband");
  requireNonNegative(hysteresis, "hysteresis");
}

double Deadband::apply(double f)
{
  const double a = std::abs(f);
  if (engaged_ && a < band_)
    engaged_ = false;
  else if (!engaged_ && a > band_ + hysteresis_)
    engaged_ = true;
  return engaged_ ? std::copysign(a - band_, f) : 0.0;
}

bool Deadband::inside(double f) const
{
  return std::abs(f) <= band_;
}

void validate(const AdmittanceConfig& c, const std::string& what)
{
  requirePositive(c.gain, what + "gain");
  requireNonNegative(c.mass, what + "mass");
  requireNonNegative(c.max_forward, what + "max_forward");
  requireNonNegative(c.max_backward, what + "max_backward");
  requireNonNegative(c.max_accel, what + "max_accel");
  requireNonNegative(c.max_decel, what + "max_decel");
}

Admittance::Admittance(const AdmittanceConfig& config) : config_(config)
{
  validate(config_, "");
}

double Admittance::step(double force, double dt)
{
  if (!(dt > 0.0) || !std::isfinite(force) || !std::isfinite(dt))
    return v_;
  const double v_ss = config_.gain * force;
  // tau = M / D = M * gain; M = 0 is the pure damper of eq. (12).
  const double tau = config_.mass * config_.gain;
  double v = tau > 0.0 ? v_ss + (v_ - v_ss) * std::exp(-dt / tau) : v_ss;
  const bool speeding_up = v * v_ >= 0.0 && std::abs(v) > std::abs(v_);
  const double rate = speeding_up ? config_.max_accel : config_.max_decel;
  if (rate > 0.0)
    v = std::clamp(v, v_ - rate * dt, v_ + rate * dt);
  v_ = std::clamp(v, -config_.max_backward, config_.max_forward);
  return v_;
}
}  // namespace quadruped_assist
