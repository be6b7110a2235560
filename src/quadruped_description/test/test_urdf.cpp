// Checks quadruped.urdf against docs/architecture.md, The robot: names, mass, limits, inertials, and the nominal
// stance bounding box. Parsed with urdfdom; the stance pose is computed with KDL from the URDF.
#include <gtest/gtest.h>
#include <urdf_model/model.h>
#include <urdf_parser/urdf_parser.h>
#include <yaml-cpp/yaml.h>
#include <kdl/frames.hpp>
#include <kdl/tree.hpp>
#include <kdl_parser/kdl_parser.hpp>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace
{
const std::vector<std::string> kLegs = {"fr", "fl", "br", "bl"};
const std::vector<std::string> kJointSuffix = {"_hip_roll", "_hip_pitch", "_knee"};

std::string readFile(const std::string& path)
{
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::map<std::string, double> readStance(const std::string& path)
{
  return YAML::LoadFile(path).as<std::map<std::string, double>>();
}

class UrdfTest : public ::testing::Test
{
protected:
  void SetUp() override
  {
    xml_ = readFile(URDF_PATH);
    model_ = urdf::parseURDF(xml_);
    ASSERT_TRUE(model_) << "urdfdom could not parse " << URDF_PATH;
  }
  std::string xml_;
  urdf::ModelInterfaceSharedPtr model_;
};

TEST_F(UrdfTest, HasAllJointsAndFrames)
{
  EXPECT_EQ(model_->getRoot()->name, "base_link");
  const std::map<std::string, urdf::Vector3> axes = {
      {"_hip_roll", urdf::Vector3(1, 0, 0)}, {"_hip_pitch", urdf::Vector3(0, 1, 0)}, {"_knee", urdf::Vector3(0, 1, 0)}};
  int revolute = 0;
  for (const auto& j : model_->joints_)
    revolute += j.second->type == urdf::Joint::REVOLUTE;
  EXPECT_EQ(revolute, 12);
  for (const auto& leg : kLegs)
  {
    for (const auto& suffix : kJointSuffix)
    {
      const auto joint = model_->getJoint(leg + suffix);
      ASSERT_TRUE(joint) << leg + suffix;
      EXPECT_EQ(joint->type, urdf::Joint::REVOLUTE) << joint->name;
      const auto& want = axes.at(suffix);
      EXPECT_DOUBLE_EQ(joint->axis.x, want.x) << joint->name;
      EXPECT_DOUBLE_EQ(joint->axis.y, want.y) << joint->name;
      EXPECT_DOUBLE_EQ(joint->axis.z, want.z) << joint->name;
    }
    const auto foot = model_->getLink(leg + "_foot");
    ASSERT_TRUE(foot) << leg << "_foot";
    ASSERT_TRUE(foot->collision) << "foot needs a collision";
    EXPECT_EQ(foot->collision->geometry->type, urdf::Geometry::SPHERE);
  }
  EXPECT_TRUE(model_->getLink("imu_link"));
  EXPECT_TRUE(model_->getLink("loadcell_link"));
  // The load cell sits at the rear handle.
  EXPECT_LT(model_->getLink("loadcell_link")->parent_joint->parent_to_joint_origin_transform.position.x, -0.1);
}

TEST_F(UrdfTest, TotalMassIsPaperMass)
{
  double mass = 0.0;
  for (const auto& l : model_->links_)
    if (l.second->inertial)
      mass += l.second->inertial->mass;
  EXPECT_NEAR(mass, 3.1, 0.031);
}

TEST_F(UrdfTest, InertialsArePhysical)
{
  for (const auto& l : model_->links_)
  {
    const auto& in = l.second->inertial;
    if (!in)
      continue;
    EXPECT_GT(in->mass, 0.0) << l.first;
    Eigen::Matrix3d inertia;
    inertia << in->ixx, in->ixy, in->ixz, in->ixy, in->iyy, in->iyz, in->ixz, in->iyz, in->izz;
    const Eigen::Vector3d ev = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(inertia).eigenvalues();
    EXPECT_GT(ev.minCoeff(), 0.0) << l.first << " inertia not positive definite";
    // Principal moments of a real body obey the triangle inequality.
    EXPECT_LE(ev(2), ev(0) + ev(1) + 1e-12) << l.first;
  }
}

TEST_F(UrdfTest, LimitsAreXm430AndContainStance)
{
  const auto stance = readStance(STANCE_PATH);
  for (const auto& leg : kLegs)
  {
    for (const auto& suffix : kJointSuffix)
    {
      const auto joint = model_->getJoint(leg + suffix);
      ASSERT_TRUE(joint && joint->limits);
      EXPECT_DOUBLE_EQ(joint->limits->effort, 3.0) << joint->name;      // stall torque at 12 V [N m]
      EXPECT_NEAR(joint->limits->velocity, 8.06, 0.01) << joint->name;  // 77 rpm [rad/s]
      EXPECT_LT(joint->limits->lower, joint->limits->upper);
      EXPECT_LE(joint->limits->upper - joint->limits->lower, 2 * M_PI) << "range beyond one turn";
      ASSERT_TRUE(stance.count(joint->name)) << joint->name << " missing from the stance file";
      EXPECT_GE(stance.at(joint->name), joint->limits->lower) << joint->name;
      EXPECT_LE(stance.at(joint->name), joint->limits->upper) << joint->name;
    }
  }
}

// Pose every link at the nominal stance with KDL and bound all visual geometry.
TEST_F(UrdfTest, NominalStanceBoundingBox)
{
  KDL::Tree tree;
  ASSERT_TRUE(kdl_parser::treeFromString(xml_, tree));
  const auto stance = readStance(STANCE_PATH);

  std::map<std::string, KDL::Frame> pose;  // link -> base_link
  std::function<void(const KDL::SegmentMap::const_iterator&, const KDL::Frame&)> walk =
      [&](const KDL::SegmentMap::const_iterator& it, const KDL::Frame& parent) {
        const KDL::Segment& seg = it->second.segment;
        const auto q = stance.count(seg.getJoint().getName()) ? stance.at(seg.getJoint().getName()) : 0.0;
        const KDL::Frame f = parent * seg.pose(q);
        pose[seg.getName()] = f;
        for (const auto& child : it->second.children)
          walk(child, f);
      };
  walk(tree.getRootSegment(), KDL::Frame::Identity());

  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (const auto& l : model_->links_)
  {
    for (const auto& vis : l.second->visual_array)
    {
      Eigen::Vector3d half;
      switch (vis->geometry->type)
      {
        case urdf::Geometry::BOX:
        {
          const auto& d = std::static_pointer_cast<urdf::Box>(vis->geometry)->dim;
          half = Eigen::Vector3d(d.x, d.y, d.z) / 2;
          break;
        }
        case urdf::Geometry::SPHERE:
          half.setConstant(std::static_pointer_cast<urdf::Sphere>(vis->geometry)->radius);
          break;
        default:
          FAIL() << l.first << ": unexpected visual geometry type";
      }
      const auto& o = vis->origin;
      double qx, qy, qz, qw;
      o.rotation.getQuaternion(qx, qy, qz, qw);
      const KDL::Frame local(KDL::Rotation::Quaternion(qx, qy, qz, qw),
                             KDL::Vector(o.position.x, o.position.y, o.position.z));
      const KDL::Frame f = pose.at(l.first) * local;
      for (int corner = 0; corner < 8; ++corner)
      {
        const KDL::Vector c(corner & 1 ? half.x() : -half.x(), corner & 2 ? half.y() : -half.y(),
                            corner & 4 ? half.z() : -half.z());
        // A sphere's box corners overestimate it: bound a sphere by its centre plus radius instead.
        const KDL::Vector p =
            vis->geometry->type == urdf::Geometry::SPHERE ? f.p + KDL::Vector(c.x(), c.y(), c.z()) : f * c;
        for (int i = 0; i < 3; ++i)
        {
          lo(i) = std::min(lo(i), p(i));
          hi(i) = std::max(hi(i), p(i));
        }
      }
    }
  }
  const Eigen::Vector3d size = hi - lo;
  EXPECT_NEAR(size.x(), 0.25, 0.01);
  EXPECT_NEAR(size.y(), 0.20, 0.01);
  EXPECT_NEAR(size.z(), 0.20, 0.01);
  EXPECT_NEAR(-lo.z(), 0.15, 0.01) << "body height above the ground";
  for (const auto& leg : kLegs)
  {
    const KDL::Vector foot = pose.at(leg + "_foot").p;
    EXPECT_NEAR(foot.z(), -0.14, 1e-4) << leg << ": foot-sphere centre at the nominal stance";
    const KDL::Vector hip = pose.at(leg + "_thigh").p;
    EXPECT_NEAR(foot.x(), hip.x(), 1e-4) << leg << ": foot below the hip pitch axis";
  }
}
}  // namespace

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
