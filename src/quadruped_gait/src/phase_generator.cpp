#include "quadruped_gait/phase_generator.h"

#include <quadruped_common/validate.h>

#include <cmath>
#include <stdexcept>

namespace quadruped_gait
{
void validatePeriod(double period)
{
  quadruped_common::requirePositive(period, "gait period [s]");
}

void validatePattern(const GaitPattern& pattern)
{
  if (pattern.name.empty())
  {
    throw std::invalid_argument("gait pattern needs a name");
  }
  if (!std::isfinite(pattern.duty_factor) || pattern.duty_factor <= 0.0 || pattern.duty_factor >= 1.0)
  {
    throw std::invalid_argument("gait '" + pattern.name + "': duty_factor must be in (0, 1), got " +
                                std::to_string(pattern.duty_factor));
  }
  for (std::size_t i = 0; i < kLegs; ++i)
  {
    const double o = pattern.offsets[i];
    if (!std::isfinite(o) || o < 0.0 || o >= 1.0)
    {
      throw std::invalid_argument("gait '" + pattern.name + "': phase offset of leg " + std::to_string(i) +
                                  " must be in [0, 1), got " + std::to_string(o));
    }
  }
}

double wrapUnit(double x)
{
  double w = x - std::floor(x);
  if (w >= 1.0)  // floor rounding for x just below an integer
  {
    w = 0.0;
  }
  return w;
}

PhaseGenerator::PhaseGenerator(double period, const GaitPattern& pattern) : period_(period), pattern_(pattern)
{
  validatePeriod(period);
  validatePattern(pattern);
}

void PhaseGenerator::applyPending()
{
  if (pending_period_)
  {
    period_ = *pending_period_;
    pending_period_.reset();
  }
  if (pending_pattern_)
  {
    pattern_ = *pending_pattern_;
    pending_pattern_.reset();
  }
}

void PhaseGenerator::start(double t)
{
  applyPending();
  t0_ = t;
  phase_ = 0.0;
  running_ = true;
}

bool PhaseGenerator::update(double t)
{
  if (!running_ || t < t0_)
  {
    start(t);
    return false;
  }
  double phi = (t - t0_) / period_;
  if (phi < 1.0)
  {
    phase_ = phi;
    return false;
  }
  // Cycle boundary (eq. 1: t0 = t when phi reaches 1); pending changes apply from here.
  t0_ += period_;
  applyPending();
  phi = (t - t0_) / period_;
  if (phi >= 1.0)  // a gap of more than one period: skip whole cycles
  {
    const double n = std::floor(phi);
    t0_ += n * period_;
    phi -= n;
  }
  phase_ = wrapUnit(phi);
  return true;
}

double PhaseGenerator::legPhase(std::size_t leg) const
{
  return wrapUnit(phase_ + pattern_.offsets.at(leg));  // eq. 2
}

bool PhaseGenerator::inStance(std::size_t leg) const
{
  return legPhase(leg) < pattern_.duty_factor;
}

double PhaseGenerator::swingPhase(std::size_t leg) const
{
  const double beta = pattern_.duty_factor;
  return (legPhase(leg) - beta) / (1.0 - beta);
}

double PhaseGenerator::swingDuration() const
{
  return period_ * (1.0 - pattern_.duty_factor);
}

double PhaseGenerator::stanceDuration() const
{
  return period_ * pattern_.duty_factor;
}

void PhaseGenerator::requestPeriod(double period)
{
  validatePeriod(period);
  pending_period_ = period;
  if (!running_)
  {
    applyPending();
  }
}

void PhaseGenerator::requestPattern(const GaitPattern& pattern)
{
  validatePattern(pattern);
  pending_pattern_ = pattern;
  if (!running_)
  {
    applyPending();
  }
}
}  // namespace quadruped_gait
