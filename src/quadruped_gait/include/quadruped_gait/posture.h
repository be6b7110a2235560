// Posture and sway control (issue 13, not in the paper): offsets added to the gait's foot targets so that
//  - the body attitude follows a reference: level (relative to gravity, from the IMU roll/pitch) or parallel to
//    the ground under the stance feet (slope: the plane of the measured stance feet, FK, turned into the gravity
//    frame with the IMU attitude and low-passed). The correction rotates the foot targets about base_link by
//    u = kp e + ki integral(e) (e = attitude - reference): a foot fixed on the ground then turns the body back.
//  - the centre of mass (base_link origin, xy) moves toward the support line of the diagonal pair that carries
//    the body next (during the four-foot overlap: the pair that just touched down), so the body does not tip
//    about that line while the other pair swings: all feet are shifted by -com_gain * (nearest point of the
//    line to the COM), low-passed.
// ROS-free: one update() per control cycle with the time and the inputs of that cycle.
#pragma once

#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <string>

#include "quadruped_gait/phase_generator.h"  // kLegs

namespace quadruped_gait
{
enum class PostureMode
{
  kLevel,  // body level relative to gravity
  kSlope   // body parallel to the ground under the stance feet
};
// "level" or "slope"; throws std::invalid_argument naming the parameter otherwise.
PostureMode parsePostureMode(const std::string& name);
const char* postureModeName(PostureMode mode);

struct PostureParams
{
  bool enable = false;
  PostureMode mode = PostureMode::kLevel;
  double attitude_gain = 1.0;           // kp [-]: 1 turns the feet by the whole measured attitude error
  double attitude_integral_gain = 0.0;  // ki [1/s]: removes a steady error (e.g. level on a slope); 0: off
  double max_correction = 0.15;         // [rad] limit of the correction angle u about each of x and y
  double max_rate = 2.0;                // [rad/s] rate limit of u (a lost IMU fades the correction out)
  double ground_time_constant = 1.0;    // [s] low-pass of the ground slope estimated from the stance feet
  double com_gain = 0.0;                // [-] fraction of the COM-to-support-line offset shifted; 0: off
  double com_time_constant = 0.05;      // [s] low-pass of that shift
  double max_shift = 0.015;             // [m] limit of the COM shift (norm, xy)
  double max_offset = 0.02;             // [m] limit of each foot's total offset (norm)
};
// Throws std::invalid_argument naming the bad parameter (as its gait.yaml key posture/...).
void validatePostureParams(const PostureParams& params);

struct PostureInput
{
  // Body attitude relative to gravity (IMU, REP-103 roll and pitch) [rad]; attitude_valid false (stale IMU) or
  // a non-finite value: no attitude correction (it fades out at max_rate).
  bool attitude_valid = false;
  double roll = 0.0;
  double pitch = 0.0;
  // Measured foot positions in base_link (FK of /joint_states) [m]; non-finite entries are ignored.
  std::array<Eigen::Vector3d, kLegs> measured{};
  // Planned foot targets in base_link [m] (before these offsets), stance flags and leg phases of the gait.
  std::array<Eigen::Vector3d, kLegs> planned{};
  std::array<bool, kLegs> in_stance{};
  std::array<double, kLegs> phase{};
  // False (standing up, sitting): no offsets, state reset.
  bool active = false;
};

class Posture
{
public:
  explicit Posture(const PostureParams& params);

  // One control cycle at time t [s]: the offsets [m, base_link] to add to the planned targets. All zero when
  // disabled or inactive; each bounded by max_offset; never NaN.
  std::array<Eigen::Vector3d, kLegs> update(double t, const PostureInput& in);
  void reset();  // forget the ground estimate, the integral and the corrections (e.g. a gait restart)

  const PostureParams& params() const
  {
    return params_;
  }
  // State after the last update (for diagnostics and tests).
  double referenceRoll() const  // the attitude reference [rad] (0 in level mode)
  {
    return ref_roll_;
  }
  double referencePitch() const
  {
    return ref_pitch_;
  }
  bool groundKnown() const  // a ground plane was seen (slope mode falls back to level until then)
  {
    return have_ground_;
  }
  double groundRoll() const  // low-passed ground slope relative to gravity, as a body attitude parallel to it
  {
    return ground_roll_;
  }
  double groundPitch() const
  {
    return ground_pitch_;
  }
  const Eigen::Vector2d& correction() const  // u (roll, pitch) [rad]
  {
    return u_;
  }
  const Eigen::Vector2d& comShift() const  // body shift (xy) [m]; the feet move by minus this
  {
    return shift_;
  }
  std::size_t rejectedInputs() const  // cycles with a non-finite attitude
  {
    return rejected_;
  }

  // Pieces of update(), public for the tests.
  // Plane z = a + b x + c y through the given feet (at least three, not collinear); false otherwise.
  static bool fitPlane(const std::array<Eigen::Vector3d, kLegs>& feet, const std::array<bool, kLegs>& use, double& b,
                       double& c);
  // The point of the support that carries the body next nearest to the COM (origin) [m]; false: no line to
  // shift to (not exactly two legs carrying the body next).
  static bool supportTarget(const std::array<Eigen::Vector3d, kLegs>& planned, const std::array<bool, kLegs>& stance,
                            const std::array<double, kLegs>& phase, Eigen::Vector2d& target);

private:
  void updateGround(double dt, const PostureInput& in);
  Eigen::Vector2d attitudeCommand(double dt, const PostureInput& in);

  PostureParams params_;
  bool have_t_ = false;
  double t_prev_ = 0.0;
  bool have_ground_ = false;
  double ground_roll_ = 0.0;
  double ground_pitch_ = 0.0;
  double ref_roll_ = 0.0;
  double ref_pitch_ = 0.0;
  Eigen::Vector2d integral_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d u_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d shift_ = Eigen::Vector2d::Zero();
  std::size_t rejected_ = 0;
};
}  // namespace quadruped_gait
