// Parameter validators for the cores' config structs: each throws std::invalid_argument naming the
// parameter and the value it got, so a node can log it at the ROS boundary and refuse to start.
#pragma once

#include <string>

namespace quadruped_common
{
void requireFinite(double value, const std::string& name);
// Finite and > 0.
void requirePositive(double value, const std::string& name);
// Finite and >= 0.
void requireNonNegative(double value, const std::string& name);
// Finite and in [lower, upper].
void requireInRange(double value, double lower, double upper, const std::string& name);
// An integer >= minimum.
void requireAtLeast(long long value, long long minimum, const std::string& name);
// Any other rule: throws std::invalid_argument("invalid parameter: " + what) unless ok.
void requireThat(bool ok, const std::string& what);
}  // namespace quadruped_common
