// Pattern generator of the paper's section 3.1: one reference oscillator (eq. 1) and per-leg phases
// shifted by constant offsets (eq. 2). A leg is in stance while phi_i < beta (duty factor).
// Changes of period or gait pattern are held until the next cycle boundary (phi wraps to 0), so a
// running gait never jumps in phase.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string>

namespace quadruped_gait
{
constexpr std::size_t kLegs = 4;  // fr, fl, br, bl (quadruped_ik::kLegNames order)

struct GaitPattern
{
  std::string name;                     // e.g. "trot"
  std::array<double, kLegs> offsets{};  // phi_i,offset in [0, 1) (eq. 2)
  double duty_factor = 0.0;             // beta in (0, 1): stance fraction of the cycle
};

// Throws std::invalid_argument naming the bad field.
void validatePattern(const GaitPattern& pattern);
void validatePeriod(double period);

// Wraps x into [0, 1).
double wrapUnit(double x);

class PhaseGenerator
{
public:
  PhaseGenerator(double period, const GaitPattern& pattern);

  // Starts a cycle at time t (phi = 0) and applies pending changes at once.
  void start(double t);
  // Advances to time t [s]. Returns true if a cycle boundary was crossed since the last call.
  // Time going backwards (e.g. a simulator reset) restarts the cycle at t.
  bool update(double t);

  double phase() const
  {
    return phase_;
  }
  double legPhase(std::size_t leg) const;
  bool inStance(std::size_t leg) const;
  // phi_sw = (phi_i - beta) / (1 - beta) (eq. 4); only meaningful while the leg is in swing.
  double swingPhase(std::size_t leg) const;
  double swingDuration() const;  // T_sw = T (1 - beta) (eq. 5)
  double stanceDuration() const;

  // Take effect at the next cycle boundary (or at once when not running).
  void requestPeriod(double period);
  void requestPattern(const GaitPattern& pattern);
  bool changePending() const
  {
    return pending_period_.has_value() || pending_pattern_.has_value();
  }
  void applyPending();

  double period() const
  {
    return period_;
  }
  const GaitPattern& pattern() const
  {
    return pattern_;
  }
  bool running() const
  {
    return running_;
  }
  void stop()
  {
    running_ = false;
  }

private:
  double period_;
  GaitPattern pattern_;
  std::optional<double> pending_period_;
  std::optional<GaitPattern> pending_pattern_;
  double t0_ = 0.0;
  double phase_ = 0.0;
  bool running_ = false;
};
}  // namespace quadruped_gait
