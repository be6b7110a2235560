// ROS-free description of the robot as rigid bodies for the simulator, imported from a URDF with
// urdfdom: fixed-joint children lumped into their parent, inertials expressed about the centre of
// mass, movable joints with their URDF zero, axis, limits and damping. Validation happens here,
// before ODE sees any number (ODE aborts the process on a bad mass).
#pragma once

#include <Eigen/Geometry>

#include <string>
#include <vector>

namespace quadruped_sim
{
struct CollisionSpec
{
  enum class Type
  {
    kBox,
    kSphere,
    kCylinder
  };
  Type type = Type::kSphere;
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  // box: full lengths; sphere: (r, 0, 0); cylinder: (r, length, 0) [m]
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  // in the body's link frame
  std::string link;                                          // URDF link it came from (before lumping)
};

struct BodySpec
{
  std::string name;                               // link name of the movable link (fixed children are lumped into it)
  int parent_joint = -1;                          // index into RobotModel::joints(), -1 for the root
  double mass = 0.0;                              // [kg]
  Eigen::Vector3d com = Eigen::Vector3d::Zero();  // centre of mass in the link frame [m]
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();            // about the com, link-frame axes [kg m^2]
  Eigen::Isometry3d pose_zero = Eigen::Isometry3d::Identity();  // link frame in the root frame at q = 0
  std::vector<CollisionSpec> collisions;
};

struct JointSpec
{
  std::string name;
  int parent_body = -1;
  int child_body = -1;
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  // child link frame in the parent link frame at q = 0
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();           // unit axis in the child link frame
  double lower = 0.0;                                        // [rad]
  double upper = 0.0;                                        // [rad]
  double effort = 0.0;                                       // [N m] URDF <limit effort>
  double velocity = 0.0;                                     // [rad/s] URDF <limit velocity>
  double damping = 0.0;                                      // [N m s/rad] URDF <dynamics damping>
};

// A named frame (including lumped links such as imu_link or <leg>_foot) rigidly attached to a body.
struct FrameSpec
{
  std::string name;
  int body = -1;
  Eigen::Isometry3d offset = Eigen::Isometry3d::Identity();  // frame in the body's link frame
};

class RobotModel
{
public:
  // Parses `urdf_xml`. `joint_order` (optional) fixes the order of the movable joints (it must name
  // each revolute/continuous joint exactly once); empty keeps a depth-first order.
  // Throws std::invalid_argument with the offending link or joint named: unparsable URDF, a prismatic,
  // floating or planar joint, a movable link without mass, a non-finite or non-positive mass, an
  // inertia that is not positive definite or violates the triangle inequality, a mesh collision or a
  // non-positive geometry size.
  static RobotModel fromUrdf(const std::string& urdf_xml, const std::vector<std::string>& joint_order = {});

  const std::vector<BodySpec>& bodies() const
  {
    return bodies_;
  }
  const std::vector<JointSpec>& joints() const
  {
    return joints_;
  }
  const std::vector<FrameSpec>& frames() const
  {
    return frames_;
  }
  double totalMass() const;
  // Replace a body's inertial (mass [kg], com in the link frame [m], inertia about the com [kg m^2]), e.g. to
  // add a payload. Throws std::invalid_argument on a bad body index, mass or inertia.
  void setInertial(int body, double mass, const Eigen::Vector3d& com, const Eigen::Matrix3d& inertia);
  int bodyIndex(const std::string& link) const;  // -1 if not a body
  int jointIndex(const std::string& joint) const;
  int frameIndex(const std::string& frame) const;

  // Link-frame poses of every body for root pose `root` and joint angles `q` (joint order), in the
  // frame `root` is given in. Throws std::invalid_argument if q has the wrong size.
  std::vector<Eigen::Isometry3d> forwardKinematics(const Eigen::Isometry3d& root, const std::vector<double>& q) const;

private:
  std::vector<BodySpec> bodies_;
  std::vector<JointSpec> joints_;
  std::vector<FrameSpec> frames_;
};
}  // namespace quadruped_sim
