// Percentiles of the last N samples of a latency (or any duration), for diagnostics and benchmarks.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace quadruped_common
{
class LatencyStats
{
public:
  // Keeps the last `window` samples (> 0; std::invalid_argument otherwise).
  explicit LatencyStats(std::size_t window = 3000);
  // A non-finite sample is not kept (counted in rejected()).
  void add(double value);
  // The p-th percentile (0..100, nearest rank) of the kept samples; NaN if there are none.
  double percentile(double p) const;
  double max() const;
  std::size_t size() const
  {
    return samples_.size();
  }
  std::uint64_t total() const
  {
    return total_;
  }
  std::uint64_t rejected() const
  {
    return rejected_;
  }
  void clear();

private:
  std::size_t window_;
  std::vector<double> samples_;  // a ring once full
  std::size_t next_ = 0;
  std::uint64_t total_ = 0, rejected_ = 0;
};
}  // namespace quadruped_common
