// Angle helpers shared by the gait, attitude and simulator cores (REP-103: radians, yaw counter-clockwise
// seen from above). Quaternions are (w, x, y, z), unit length, rotating body (FLU) into world (ENU).
#pragma once

namespace quadruped_common
{
// Paper eq. (10): yaw = atan2(2 (w z + x y), 1 - 2 (y^2 + z^2)) of the ZYX (yaw-pitch-roll) decomposition.
double yawFromQuaternion(double w, double x, double y, double z);
// Roll of the same decomposition: atan2(2 (w x + y z), 1 - 2 (x^2 + y^2)).
double rollFromQuaternion(double w, double x, double y, double z);
// Pitch of the same decomposition: asin(2 (w y - z x)), the argument clamped to [-1, 1].
double pitchFromQuaternion(double w, double x, double y, double z);
// a wrapped to (-pi, pi]: the heading error of eq. (11) takes the short way round.
double wrapAngle(double a);
}  // namespace quadruped_common
