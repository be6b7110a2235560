// ROS-free signal blocks of the force follower: an RBJ-cookbook biquad, the sway filter whose centre
// follows the trot's sway frequency 2/T, a dead-band with hysteresis, and the first-order admittance
// M dv/dt + D v = f discretised exactly (zero-order hold) with speed and acceleration limits.
#pragma once

#include <string>

namespace quadruped_assist
{
// Second-order IIR section, direct form I, coefficients from R. Bristow-Johnson's "Audio EQ Cookbook"
// (normalised a0 = 1). Both designs used here have unity gain at DC.
class Biquad
{
public:
  void setPassThrough();
  // Notch at f0 [Hz] with quality factor q (bandwidth ~ f0 / q) at sample rate fs [Hz]; 0 < f0 < fs/2.
  void setNotch(double f0, double fs, double q);
  // Second-order low-pass with corner f0 [Hz] and quality q (0.707: Butterworth).
  void setLowpass(double f0, double fs, double q);
  double step(double x);
  // State of a filter that has seen the constant input x forever (no start-up transient).
  void reset(double x);
  // |H| at frequency f [Hz] for sample rate fs [Hz] (tests and diagnostics).
  double magnitude(double f, double fs) const;

private:
  double b0_ = 1.0, b1_ = 0.0, b2_ = 0.0, a1_ = 0.0, a2_ = 0.0;
  double x1_ = 0.0, x2_ = 0.0, y1_ = 0.0, y2_ = 0.0;
};

enum class SwayFilterType
{
  kNone,
  kNotch,
  kLowpass
};
SwayFilterType swayFilterTypeFromString(const std::string& name);  // throws std::invalid_argument
const char* swayFilterTypeName(SwayFilterType type);

struct SwayFilterConfig
{
  SwayFilterType type = SwayFilterType::kNotch;
  double q = 1.0;              // notch quality factor (bandwidth 2/T / q); low-pass: its Q
  double lowpass_ratio = 0.5;  // low-pass corner as a fraction of the sway frequency 2/T
  double max_fraction = 0.45;  // the filter is bypassed when its frequency exceeds this fraction of fs
};
void validate(const SwayFilterConfig& c);  // throws std::invalid_argument

// The body of a trot sways at twice the gait frequency (two diagonal stance phases per period T),
// and the handle force with it (the paper's Fig. 12). This filter sits at 2/T and is redesigned
// when the period or the measured sample rate changes by more than `kRetuneTolerance`.
class SwayFilter
{
public:
  static constexpr double kRetuneTolerance = 0.02;  // relative change that triggers a redesign

  explicit SwayFilter(const SwayFilterConfig& config = SwayFilterConfig());
  // Gait period T [s] and sample period [s]; returns true if the coefficients were redesigned.
  bool tune(double gait_period, double sample_period);
  double step(double x)
  {
    return biquad_.step(x);
  }
  void reset(double x)
  {
    biquad_.reset(x);
  }
  // Centre (notch) or corner (low-pass) frequency in use [Hz]; 0 while bypassed.
  double frequency() const
  {
    return active_ ? frequency_ : 0.0;
  }
  bool active() const
  {
    return active_;
  }
  double magnitude(double f) const
  {
    return biquad_.magnitude(f, fs_);
  }

private:
  SwayFilterConfig config_;
  Biquad biquad_;
  double period_ = 0.0, sample_period_ = 0.0, fs_ = 1.0, frequency_ = 0.0;
  bool active_ = false;
};

// Dead-band with hysteresis on |f|: the output engages when |f| exceeds band + hysteresis and
// releases when |f| falls below band; while engaged it is sign(f) (|f| - band), so it is continuous
// at release and the robot never creeps on sensor noise or a hand resting on the handle.
class Deadband
{
public:
  Deadband(double band = 0.0, double hysteresis = 0.0);
  double apply(double f);
  bool engaged() const
  {
    return engaged_;
  }
  // True if |f| is inside the dead-band (the "hands off" condition that re-arms the follower).
  bool inside(double f) const;
  void reset()
  {
    engaged_ = false;
  }

private:
  double band_, hysteresis_;
  bool engaged_ = false;
};

struct AdmittanceConfig
{
  double gain = 0.02;         // 1/D: steady speed per effective force [m/(s N)] or [rad/(s N m)]
  double mass = 10.0;         // virtual mass M [kg] (or inertia [kg m^2]); 0: pure damper (eq. 12)
  double max_forward = 0.25;  // speed limit in the positive direction [m/s] or [rad/s]
  double max_backward = 0.0;  // speed limit in the negative direction (0: forward only)
  double max_accel = 0.5;     // |v| increasing: rate limit [m/s^2] (0: none)
  double max_decel = 1.0;     // |v| decreasing or through zero: rate limit [m/s^2] (0: none)
};
void validate(const AdmittanceConfig& c, const std::string& what);  // throws std::invalid_argument

// M dv/dt + D v = f with D = 1/gain. Exact zero-order-hold discretisation over the actual sample
// interval dt: v <- v_ss + (v - v_ss) exp(-dt D / M), v_ss = gain f. It is stable and exact for any
// dt > 0 (a jittering HX711 or a 10 SPS cell need no retuning); then rate and speed limits.
class Admittance
{
public:
  explicit Admittance(const AdmittanceConfig& config = AdmittanceConfig());
  double step(double force, double dt);
  double velocity() const
  {
    return v_;
  }
  void reset()
  {
    v_ = 0.0;
  }
  const AdmittanceConfig& config() const
  {
    return config_;
  }

private:
  AdmittanceConfig config_;
  double v_ = 0.0;
};
}  // namespace quadruped_assist
