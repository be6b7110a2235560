#include "quadruped_common/latency_stats.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace quadruped_common
{
LatencyStats::LatencyStats(std::size_t window) : window_(window)
{
  if (window == 0)
    throw std::invalid_argument("LatencyStats: window must be > 0");
  samples_.reserve(window);
}

void LatencyStats::add(double value)
{
  if (!std::isfinite(value))
  {
    ++rejected_;
    return;
  }
  ++total_;
  if (samples_.size() < window_)
  {
    samples_.push_back(value);
    return;
  }
  samples_[next_] = value;
  next_ = (next_ + 1) % window_;
}

double LatencyStats::percentile(double p) const
{
  if (samples_.empty() || !std::isfinite(p))
    return std::numeric_limits<double>::quiet_NaN();
  std::vector<double> v = samples_;  // a copy: at diagnostics rate, not per cycle
  const double clamped = std::min(100.0, std::max(0.0, p));
  // Nearest rank: the smallest value with at least p % of the samples at or below it.
  const auto rank = static_cast<std::size_t>(std::ceil(clamped / 100.0 * static_cast<double>(v.size())));
  const std::size_t k = rank == 0 ? 0 : rank - 1;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

double LatencyStats::max() const
{
  if (samples_.empty())
    return std::numeric_limits<double>::quiet_NaN();
  return *std::max_element(samples_.begin(), samples_.end());
}

void LatencyStats::clear()
{
  samples_.clear();
  next_ = 0;
  total_ = rejected_ = 0;
}
}  // namespace quadruped_common
