// Parameter checks of the core configs (throw std::invalid_argument naming the parameter).
// quadruped_common will provide the same helpers for every package; switch to them once it is merged.
#pragma once

#include <cmath>
#include <stdexcept>
#include <string>

namespace quadruped_assist
{
namespace detail
{
inline void requireFinite(double v, const std::string& name)
{
  if (!std::isfinite(v))
    throw std::invalid_argument(name + " must be finite");
}
inline void requirePositive(double v, const std::string& name)
{
  if (!std::isfinite(v) || !(v > 0.0))
    throw std::invalid_argument(name + " must be finite and > 0 (got " + std::to_string(v) + ")");
}
inline void requireNonNegative(double v, const std::string& name)
{
  if (!std::isfinite(v) || v < 0.0)
    throw std::invalid_argument(name + " must be finite and >= 0 (got " + std::to_string(v) + ")");
}
}  // namespace detail
}  // namespace quadruped_assist
