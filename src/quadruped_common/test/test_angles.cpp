#include "quadruped_common/angles.h"

#include <gtest/gtest.h>

#include <cmath>

namespace quadruped_common
{
namespace
{
// Quaternion of R = Rz(yaw) Ry(pitch) Rx(roll), composed from the three elementary rotations.
void fromEuler(double roll, double pitch, double yaw, double q[4])
{
  const double cr = std::cos(roll / 2), sr = std::sin(roll / 2);
  const double cp = std::cos(pitch / 2), sp = std::sin(pitch / 2);
  const double cy = std::cos(yaw / 2), sy = std::sin(yaw / 2);
  q[0] = cr * cp * cy + sr * sp * sy;
  q[1] = sr * cp * cy - cr * sp * sy;
  q[2] = cr * sp * cy + sr * cp * sy;
  q[3] = cr * cp * sy - sr * sp * cy;
}

TEST(Angles, PureYawIsCounterClockwisePositive)
{
  for (double yaw : {-3.0, -1.0, 0.0, 0.5, 2.0, 3.1})
  {
    EXPECT_NEAR(yawFromQuaternion(std::cos(yaw / 2), 0, 0, std::sin(yaw / 2)), yaw, 1e-12);
  }
}

TEST(Angles, EulerRoundTrip)
{
  const double angles[][3] = {{0.1, -0.2, 1.0}, {-0.4, 0.3, -2.5}, {0.0, 1.2, 3.0}, {1.0, 0.0, 0.0}};
  for (const auto& a : angles)
  {
    double q[4];
    fromEuler(a[0], a[1], a[2], q);
    EXPECT_NEAR(rollFromQuaternion(q[0], q[1], q[2], q[3]), a[0], 1e-12);
    EXPECT_NEAR(pitchFromQuaternion(q[0], q[1], q[2], q[3]), a[1], 1e-12);
    EXPECT_NEAR(yawFromQuaternion(q[0], q[1], q[2], q[3]), a[2], 1e-12);
  }
}

TEST(Angles, PitchClampsSlightlyDenormalisedQuaternions)
{
  // 2 (w y - z x) a hair above 1 must not give NaN.
  const double s = std::sqrt(0.5) * (1.0 + 1e-12);
  EXPECT_NEAR(pitchFromQuaternion(s, 0, s, 0), M_PI / 2, 1e-6);
}

TEST(Angles, WrapIsHalfOpenInterval)
{
  EXPECT_NEAR(wrapAngle(3 * M_PI / 2), -M_PI / 2, 1e-12);
  EXPECT_DOUBLE_EQ(wrapAngle(-M_PI), M_PI);  // (-pi, pi]
  EXPECT_DOUBLE_EQ(wrapAngle(M_PI), M_PI);
  EXPECT_NEAR(wrapAngle(6.2 - 2 * M_PI), 6.2 - 2 * M_PI, 1e-12);
  EXPECT_NEAR(wrapAngle(10 * M_PI + 0.25), 0.25, 1e-9);
  EXPECT_TRUE(std::isnan(wrapAngle(NAN)));
}
}  // namespace
}  // namespace quadruped_common
