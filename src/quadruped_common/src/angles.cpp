#include "quadruped_common/angles.h"

#include <algorithm>
#include <cmath>

namespace quadruped_common
{
double yawFromQuaternion(double w, double x, double y, double z)
{
  return std::atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z));
}

double rollFromQuaternion(double w, double x, double y, double z)
{
  return std::atan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y));
}

double pitchFromQuaternion(double w, double x, double y, double z)
{
  return std::asin(std::clamp(2.0 * (w * y - z * x), -1.0, 1.0));
}

double wrapAngle(double a)
{
  a = std::remainder(a, 2.0 * M_PI);  // [-pi, pi]
  return a <= -M_PI ? a + 2.0 * M_PI : a;
}
}  // namespace quadruped_common
