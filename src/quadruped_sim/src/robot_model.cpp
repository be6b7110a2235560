#include "quadruped_sim/robot_model.h"

#include <urdf_model/model.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <functional>
#include <stdexcept>

namespace quadruped_sim
{
namespace
{
Eigen::Isometry3d toIsometry(const urdf::Pose& p)
{
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  t.linear() =
      Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z).normalized().toRotationMatrix();
  return t;
}

bool finite(const Eigen::Isometry3d& t)
{
  return t.matrix().allFinite();
}

struct MassProps
{
  double mass = 0.0;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  // about com
};

// Mass properties of a URDF link, in the frame `in_body` (link frame -> body frame).
MassProps linkMass(const urdf::Link& link, const Eigen::Isometry3d& in_body)
{
  MassProps m;
  if (!link.inertial)
    return m;
  const auto& in = *link.inertial;
  const std::string where = "link '" + link.name + "': ";
  if (!std::isfinite(in.mass) || in.mass < 0.0)
    throw std::invalid_argument(where + "mass must be finite and >= 0, got " + std::to_string(in.mass));
  Eigen::Matrix3d i;
  i << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  if (!i.allFinite())
    throw std::invalid_argument(where + "inertia is not finite");
  const Eigen::Isometry3d origin = toIsometry(in.origin);
  if (!finite(origin))
    throw std::invalid_argument(where + "inertial origin is not finite");
  if (in.mass > 0.0)
  {
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(i);
    const Eigen::Vector3d ev = es.eigenvalues();
    if (ev.minCoeff() <= 0.0)
      throw std::invalid_argument(where + "inertia is not positive definite");
    const double tol = 1e-9 * ev.sum();
    if (ev(0) + ev(1) < ev(2) - tol || ev(0) + ev(2) < ev(1) - tol || ev(1) + ev(2) < ev(0) - tol)
      throw std::invalid_argument(where + "inertia violates the triangle inequality");
  }
  const Eigen::Isometry3d t = in_body * origin;
  m.mass = in.mass;
  m.com = t.translation();
  m.inertia = t.linear() * i * t.linear().transpose();
  return m;
}

MassProps combine(const MassProps& a, const MassProps& b)
{
  MassProps m;
  m.mass = a.mass + b.mass;
  if (m.mass <= 0.0)
    return m;
  m.com = (a.mass * a.com + b.mass * b.com) / m.mass;
  auto shifted = [&m](const MassProps& p) {
    const Eigen::Vector3d d = p.com - m.com;
    return Eigen::Matrix3d(p.inertia + p.mass * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose()));
  };
  m.inertia = shifted(a) + shifted(b);
  return m;
}

void addCollisions(const urdf::Link& link, const Eigen::Isometry3d& in_body, std::vector<CollisionSpec>& out)
{
  for (const auto& c : link.collision_array)
  {
    if (!c || !c->geometry)
      continue;
    const std::string where = "link '" + link.name + "': collision ";
    CollisionSpec s;
    s.link = link.name;
    s.origin = in_body * toIsometry(c->origin);
    if (!finite(s.origin))
      throw std::invalid_argument(where + "origin is not finite");
    switch (c->geometry->type)
    {
      case urdf::Geometry::BOX:
      {
        const auto& b = static_cast<const urdf::Box&>(*c->geometry);
        s.type = CollisionSpec::Type::kBox;
        s.size = Eigen::Vector3d(b.dim.x, b.dim.y, b.dim.z);
        break;
      }
      case urdf::Geometry::SPHERE:
      {
        const auto& b = static_cast<const urdf::Sphere&>(*c->geometry);
        s.type = CollisionSpec::Type::kSphere;
        s.size = Eigen::Vector3d(b.radius, 0.0, 0.0);
        break;
      }
      case urdf::Geometry::CYLINDER:
      {
        const auto& b = static_cast<const urdf::Cylinder&>(*c->geometry);
        s.type = CollisionSpec::Type::kCylinder;
        s.size = Eigen::Vector3d(b.radius, b.length, 0.0);
        break;
      }
      default:
        throw std::invalid_argument(where + "type not supported (only box, sphere, cylinder)");
    }
    const int n = s.type == CollisionSpec::Type::kBox ? 3 : (s.type == CollisionSpec::Type::kSphere ? 1 : 2);
    for (int k = 0; k < n; ++k)
      if (!std::isfinite(s.size(k)) || s.size(k) <= 0.0)
        throw std::invalid_argument(where + "sizes must be finite and > 0");
    out.push_back(s);
  }
}
}  // namespace

RobotModel RobotModel::fromUrdf(const std::string& urdf_xml, const std::vector<std::string>& joint_order)
{
  const urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDF(urdf_xml);
  if (!urdf)
    throw std::invalid_argument("robot_description: urdfdom could not parse the URDF");
  const urdf::LinkConstSharedPtr root = urdf->getRoot();
  if (!root)
    throw std::invalid_argument("robot_description: URDF has no root link");

  RobotModel model;
  std::vector<MassProps> mass;
  // Depth-first walk; children sorted by joint name so that the order does not depend on urdfdom.
  std::function<void(const urdf::Link&, int, const Eigen::Isometry3d&, const Eigen::Isometry3d&)> walk;
  walk = [&](const urdf::Link& link, int body, const Eigen::Isometry3d& in_body, const Eigen::Isometry3d& body_pose) {
    mass[body] = combine(mass[body], linkMass(link, in_body));
    addCollisions(link, in_body, model.bodies_[body].collisions);
    model.frames_.push_back({link.name, body, in_body});
    std::vector<urdf::LinkSharedPtr> children = link.child_links;
    std::sort(children.begin(), children.end(), [](const urdf::LinkSharedPtr& a, const urdf::LinkSharedPtr& b) {
      return a->name < b->name;
    });
    for (const auto& child : children)
    {
      const urdf::JointSharedPtr& j = child->parent_joint;
      const Eigen::Isometry3d origin = toIsometry(j->parent_to_joint_origin_transform);
      if (!finite(origin))
        throw std::invalid_argument("joint '" + j->name + "': origin is not finite");
      if (j->type == urdf::Joint::FIXED)
      {
        walk(*child, body, in_body * origin, body_pose);
        continue;
      }
      if (j->type != urdf::Joint::REVOLUTE && j->type != urdf::Joint::CONTINUOUS)
        throw std::invalid_argument("joint '" + j->name +
                                    "': only revolute, continuous and fixed joints are supported");
      JointSpec js;
      js.name = j->name;
      js.parent_body = body;
      js.origin = in_body * origin;
      js.axis = Eigen::Vector3d(j->axis.x, j->axis.y, j->axis.z);
      if (!js.axis.allFinite() || js.axis.norm() < 1e-9)
        throw std::invalid_argument("joint '" + j->name + "': axis is zero or not finite");
      js.axis.normalize();
      if (j->type == urdf::Joint::REVOLUTE)
      {
        if (!j->limits)
          throw std::invalid_argument("joint '" + j->name + "': revolute joint without <limit>");
        js.lower = j->limits->lower;
        js.upper = j->limits->upper;
      }
      else
      {
        js.lower = -INFINITY;
        js.upper = INFINITY;
      }
      if (j->limits)
      {
        js.effort = j->limits->effort;
        js.velocity = j->limits->velocity;
      }
      if (j->dynamics)
        js.damping = j->dynamics->damping;
      if (!(js.lower <= js.upper) || !std::isfinite(js.effort) || js.effort <= 0.0 || !std::isfinite(js.velocity) ||
          js.velocity <= 0.0 || !std::isfinite(js.damping) || js.damping < 0.0)
        throw std::invalid_argument("joint '" + j->name +
                                    "': needs lower <= upper, effort > 0, velocity > 0 and damping >= 0");
      BodySpec b;
      b.name = child->name;
      b.parent_joint = static_cast<int>(model.joints_.size());
      b.pose_zero = body_pose * js.origin;
      js.child_body = static_cast<int>(model.bodies_.size());
      model.joints_.push_back(js);
      model.bodies_.push_back(b);
      mass.emplace_back();
      const Eigen::Isometry3d child_pose = b.pose_zero;  // copy: bodies_ may grow during the walk
      walk(*child, js.child_body, Eigen::Isometry3d::Identity(), child_pose);
    }
  };
  BodySpec base;
  base.name = root->name;
  model.bodies_.push_back(base);
  mass.emplace_back();
  walk(*root, 0, Eigen::Isometry3d::Identity(), Eigen::Isometry3d::Identity());

  for (std::size_t i = 0; i < model.bodies_.size(); ++i)
  {
    if (!(mass[i].mass > 0.0))
      throw std::invalid_argument("link '" + model.bodies_[i].name +
                                  "': a moving link (or the root) needs a positive mass in <inertial>");
    model.bodies_[i].mass = mass[i].mass;
    model.bodies_[i].com = mass[i].com;
    model.bodies_[i].inertia = mass[i].inertia;
  }

  if (!joint_order.empty())
  {
    if (joint_order.size() != model.joints_.size())
      throw std::invalid_argument("joint_names: " + std::to_string(joint_order.size()) + " names given, the URDF has " +
                                  std::to_string(model.joints_.size()) + " movable joints");
    std::vector<JointSpec> sorted;
    std::vector<int> new_index(model.joints_.size(), -1);
    for (const auto& name : joint_order)
    {
      const int old = model.jointIndex(name);
      if (old < 0)
        throw std::invalid_argument("joint_names: '" + name + "' is not a movable joint of the URDF");
      if (new_index[old] >= 0)
        throw std::invalid_argument("joint_names: '" + name + "' listed twice");
      new_index[old] = static_cast<int>(sorted.size());
      sorted.push_back(model.joints_[old]);
    }
    for (auto& b : model.bodies_)
      if (b.parent_joint >= 0)
        b.parent_joint = new_index[b.parent_joint];
    model.joints_ = sorted;
  }
  return model;
}

double RobotModel::totalMass() const
{
  double m = 0.0;
  for (const auto& b : bodies_)
    m += b.mass;
  return m;
}

int RobotModel::bodyIndex(const std::string& link) const
{
  for (std::size_t i = 0; i < bodies_.size(); ++i)
    if (bodies_[i].name == link)
      return static_cast<int>(i);
  return -1;
}

int RobotModel::jointIndex(const std::string& joint) const
{
  for (std::size_t i = 0; i < joints_.size(); ++i)
    if (joints_[i].name == joint)
      return static_cast<int>(i);
  return -1;
}

int RobotModel::frameIndex(const std::string& frame) const
{
  for (std::size_t i = 0; i < frames_.size(); ++i)
    if (frames_[i].name == frame)
      return static_cast<int>(i);
  return -1;
}

std::vector<Eigen::Isometry3d> RobotModel::forwardKinematics(const Eigen::Isometry3d& root,
                                                             const std::vector<double>& q) const
{
  if (q.size() != joints_.size())
    throw std::invalid_argument("forwardKinematics: " + std::to_string(q.size()) + " joint angles for " +
                                std::to_string(joints_.size()) + " joints");
  std::vector<Eigen::Isometry3d> poses(bodies_.size(), root);
  // Bodies are stored parent before child (depth-first), so one pass suffices.
  for (std::size_t i = 1; i < bodies_.size(); ++i)
  {
    const JointSpec& j = joints_[bodies_[i].parent_joint];
    poses[i] = poses[j.parent_body] * j.origin * Eigen::AngleAxisd(q[bodies_[i].parent_joint], j.axis);
  }
  return poses;
}
void RobotModel::setInertial(int body, double mass, const Eigen::Vector3d& com, const Eigen::Matrix3d& inertia)
{
  if (body < 0 || static_cast<std::size_t>(body) >= bodies_.size())
    throw std::invalid_argument("setInertial: no body " + std::to_string(body));
  if (!std::isfinite(mass) || mass <= 0.0 || !com.allFinite() || !inertia.allFinite())
    throw std::invalid_argument("setInertial: mass must be > 0, com and inertia finite (body " + bodies_[body].name +
                                ")");
  BodySpec& b = bodies_[body];
  b.mass = mass;
  b.com = com;
  b.inertia = inertia;
}
}  // namespace quadruped_sim
