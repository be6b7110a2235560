#include "quadruped_common/validate.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace quadruped_common
{
namespace
{
[[noreturn]] void fail(const std::string& name, const char* rule, double value)
{
  std::ostringstream s;
  s << name << " must be " << rule << ", got " << value;
  throw std::invalid_argument(s.str());
}
}  // namespace

void requireFinite(double value, const std::string& name)
{
  if (!std::isfinite(value))
    fail(name, "finite", value);
}

void requirePositive(double value, const std::string& name)
{
  if (!std::isfinite(value) || value <= 0.0)
    fail(name, "finite and > 0", value);
}

void requireNonNegative(double value, const std::string& name)
{
  if (!std::isfinite(value) || value < 0.0)
    fail(name, "finite and >= 0", value);
}

void requireInRange(double value, double lower, double upper, const std::string& name)
{
  if (!std::isfinite(value) || value < lower || value > upper)
  {
    std::ostringstream rule;
    rule << "in [" << lower << ", " << upper << "]";
    fail(name, rule.str().c_str(), value);
  }
}

void requireAtLeast(long long value, long long minimum, const std::string& name)
{
  if (value < minimum)
  {
    std::ostringstream rule;
    rule << ">= " << minimum;
    fail(name, rule.str().c_str(), static_cast<double>(value));
  }
}

void requireThat(bool ok, const std::string& what)
{
  if (!ok)
    throw std::invalid_argument("invalid parameter: " + what);
}
}  // namespace quadruped_common
