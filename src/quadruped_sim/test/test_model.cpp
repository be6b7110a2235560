// URDF import: masses, centres of mass and inertias against urdfdom, lumping of fixed children,
// joint conventions against KDL forward kinematics, and errors that name the offending link.
#include "quadruped_sim/robot_model.h"
#include "quadruped_sim/simulator.h"
#include "test_util.h"

#include <gtest/gtest.h>
#include <urdf_model/model.h>
#include <urdf_parser/urdf_parser.h>

#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/tree.hpp>
#include <kdl_parser/kdl_parser.hpp>

#include <cmath>
#include <functional>
#include <regex>

using quadruped_sim::RobotModel;
using quadruped_sim::SimConfig;
using quadruped_sim::Simulator;
using quadruped_sim::Terrain;
using quadruped_sim::TerrainConfig;
using namespace quadruped_sim_test;

namespace
{
Eigen::Isometry3d pose(const urdf::Pose& p)
{
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() << p.position.x, p.position.y, p.position.z;
  double w, x, y, z;
  p.rotation.getQuaternion(x, y, z, w);
  t.linear() = Eigen::Quaterniond(w, x, y, z).toRotationMatrix();
  return t;
}

Eigen::Isometry3d kdlToEigen(const KDL::Frame& f)
{
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  for (int i = 0; i < 3; ++i)
  {
    t.translation()(i) = f.p(i);
    for (int j = 0; j < 3; ++j)
      t.linear()(i, j) = f.M(i, j);
  }
  return t;
}
}  // namespace

TEST(Model, MassesComAndInertiaMatchUrdfdom)
{
  const std::string xml = urdfXml();
  const RobotModel m = RobotModel::fromUrdf(xml);
  const auto u = urdf::parseURDF(xml);
  ASSERT_TRUE(u);
  std::vector<urdf::LinkSharedPtr> links;
  u->getLinks(links);
  double total = 0.0;
  for (const auto& l : links)
    if (l->inertial)
      total += l->inertial->mass;
  EXPECT_NEAR(m.totalMass(), total, 1e-12);
  EXPECT_NEAR(m.totalMass(), 3.1, 1e-9);  // docs/architecture.md, The robot
  EXPECT_EQ(m.bodies().size(), 13u);
  EXPECT_EQ(m.joints().size(), 12u);

  for (const auto& b : m.bodies())
  {
    // Expected: this link plus every link reached through fixed joints, summed with urdfdom's numbers.
    double mass = 0.0;
    Eigen::Vector3d first = Eigen::Vector3d::Zero();
    std::vector<std::pair<double, Eigen::Vector3d>> points;
    std::vector<Eigen::Matrix3d> inertias;
    std::function<void(const urdf::LinkConstSharedPtr&, const Eigen::Isometry3d&)> add =
        [&](const urdf::LinkConstSharedPtr& l, const Eigen::Isometry3d& t) {
          if (l->inertial)
          {
            const Eigen::Isometry3d c = t * pose(l->inertial->origin);
            const auto& i = *l->inertial;
            Eigen::Matrix3d im;
            im << i.ixx, i.ixy, i.ixz, i.ixy, i.iyy, i.iyz, i.ixz, i.iyz, i.izz;
            mass += i.mass;
            first += i.mass * c.translation();
            points.emplace_back(i.mass, c.translation());
            inertias.push_back(c.linear() * im * c.linear().transpose());
          }
          for (const auto& j : l->child_joints)
            if (j->type == urdf::Joint::FIXED)
              add(u->getLink(j->child_link_name), t * pose(j->parent_to_joint_origin_transform));
        };
    add(u->getLink(b.name), Eigen::Isometry3d::Identity());
    const Eigen::Vector3d com = first / mass;
    Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
    for (std::size_t k = 0; k < points.size(); ++k)
    {
      const Eigen::Vector3d d = points[k].second - com;
      inertia += inertias[k] + points[k].first * (d.dot(d) * Eigen::Matrix3d::Identity() - d * d.transpose());
    }
    EXPECT_NEAR(b.mass, mass, 1e-12) << b.name;
    EXPECT_LT((b.com - com).norm(), 1e-12) << b.name;
    EXPECT_LT((b.inertia - inertia).norm(), 1e-12) << b.name;
  }
  // Hand-checked lumping: shank 0.04 kg at z -0.05 plus foot 0.01 kg at z -0.1 -> 0.05 kg at z -0.06.
  const auto& shank = m.bodies()[m.bodyIndex("fr_shank")];
  EXPECT_NEAR(shank.mass, 0.05, 1e-12);
  EXPECT_NEAR(shank.com.z(), -0.06, 1e-12);
  EXPECT_NEAR(shank.inertia(0, 0), 3.4083e-05 + 4.0e-07 + 0.04 * 0.01 * 0.01 + 0.01 * 0.04 * 0.04, 1e-12);
  // Fixed children become frames of their parent body; the foot sphere is a collision of the shank.
  EXPECT_EQ(m.frames()[m.frameIndex("imu_link")].body, 0);
  EXPECT_EQ(m.frames()[m.frameIndex("fr_foot")].body, m.bodyIndex("fr_shank"));
  ASSERT_EQ(shank.collisions.size(), 1u);
  EXPECT_NEAR(shank.collisions[0].origin.translation().z(), -0.1, 1e-12);
  EXPECT_EQ(m.bodies()[0].collisions.size(), 1u);
  EXPECT_EQ(m.bodies()[0].collisions[0].type, quadruped_sim::CollisionSpec::Type::kBox);
}

TEST(Model, JointsCarryUrdfLimitsAndOrder)
{
  const std::vector<std::string> order = {"fr_hip_roll",  "fr_hip_pitch", "fr_knee",      "fl_hip_roll",
                                          "fl_hip_pitch", "fl_knee",      "br_hip_roll",  "br_hip_pitch",
                                          "br_knee",      "bl_hip_roll",  "bl_hip_pitch", "bl_knee"};
  const RobotModel m = RobotModel::fromUrdf(urdfXml(), order);
  for (std::size_t i = 0; i < order.size(); ++i)
  {
    const auto& j = m.joints()[i];
    EXPECT_EQ(j.name, order[i]);
    EXPECT_DOUBLE_EQ(j.effort, 3.0);
    EXPECT_DOUBLE_EQ(j.velocity, 8.06);
    EXPECT_DOUBLE_EQ(j.damping, 0.37);
    EXPECT_EQ(m.bodies()[j.child_body].parent_joint, static_cast<int>(i));
  }
  EXPECT_THROW(RobotModel::fromUrdf(urdfXml(), {"fr_knee"}), std::invalid_argument);
  auto dup = order;
  dup[1] = "fr_knee";
  EXPECT_THROW(RobotModel::fromUrdf(urdfXml(), dup), std::invalid_argument);
}

namespace
{
// Replace the first `what` after `<link name="link"` and expect an error naming the link.
void expectErrorNaming(const std::string& link, const std::string& what, const std::string& with)
{
  std::string xml = urdfXml();
  const auto at = xml.find("<link name=\"" + link + "\"");
  ASSERT_NE(at, std::string::npos);
  const auto w = xml.find(what, at);
  ASSERT_NE(w, std::string::npos);
  xml.replace(w, what.size(), with);
  try
  {
    RobotModel::fromUrdf(xml);
    ADD_FAILURE() << "no error for " << with << " in " << link;
  }
  catch (const std::invalid_argument& e)
  {
    EXPECT_NE(std::string(e.what()).find(link), std::string::npos) << e.what();
  }
}
}  // namespace

TEST(Model, InvalidInertialOrGeometryNamesTheLink)
{
  expectErrorNaming("fr_thigh", "<mass value=\"0.1\"/>", "<mass value=\"-0.1\"/>");
  expectErrorNaming("fl_shank", "ixx=\"3.4083e-05\"", "ixx=\"-3.4083e-05\"");
  expectErrorNaming("br_shank", "ixx=\"3.4083e-05\"", "ixx=\"1.0\"");  // triangle inequality
  expectErrorNaming("bl_foot", "<sphere radius=\"0.01\"/></geometry>\n    </collision>",
                    "<sphere radius=\"0\"/></geometry>\n    </collision>");
  expectErrorNaming("base_link", "<box size=\"0.25 0.12 0.1\"/></geometry>\n    </collision>",
                    "<mesh filename=\"x.stl\"/></geometry>\n    </collision>");
  expectErrorNaming("fr_hip", "<mass value=\"0.1\"/>", "<mass value=\"0\"/>");  // moving link without mass
  EXPECT_THROW(RobotModel::fromUrdf("<robot"), std::invalid_argument);
}

// +0.1 rad on each joint (servo-driven, base welded, no gravity): the measured angle is 0.1, and every
// link frame of the sim matches KDL's forward kinematics of the URDF within 0.5 mm.
TEST(Conventions, PlusPointOneRadMovesChildAsUrdfAxisSays)
{
  const std::string xml = urdfXml();
  const RobotModel m = RobotModel::fromUrdf(xml);
  KDL::Tree tree;
  ASSERT_TRUE(kdl_parser::treeFromString(xml, tree));
  SimConfig c;
  c.initial.fix_base = true;
  c.initial.drop = 0.2;  // feet clear of the ground
  c.physics.gravity = 0.0;
  c.servo.position_resolution = 0;
  Simulator sim(m, Terrain(TerrainConfig()), c);
  for (std::size_t j = 0; j < m.joints().size(); ++j)
  {
    sim.reset();
    std::vector<double> q(m.joints().size(), 0.0);
    // Inside the limits (knees: [-2.6, 0] or [0, 2.6]): +0.1 from a mid-range start.
    const double q0 = std::clamp(0.0, m.joints()[j].lower + 0.2, m.joints()[j].upper - 0.2);
    q[j] = q0;
    sim.setCommand(q);
    for (int k = 0; k < 300; ++k)
      sim.step();
    const Eigen::Isometry3d child_before = sim.linkPose(m.joints()[j].child_body);
    q[j] = q0 + 0.1;
    sim.setCommand(q);
    for (int k = 0; k < 300; ++k)
      sim.step();
    const auto& meas = sim.trueJointPositions();
    EXPECT_NEAR(meas[j], q0 + 0.1, 2e-3) << m.joints()[j].name;
    // The child turned by +0.1 rad about the URDF axis (expressed in the world).
    const Eigen::Isometry3d child_after = sim.linkPose(m.joints()[j].child_body);
    const Eigen::AngleAxisd turn(child_after.linear() * child_before.linear().transpose());
    const Eigen::Vector3d axis_world = child_after.linear() * m.joints()[j].axis;
    EXPECT_NEAR(turn.angle(), 0.1, 3e-3) << m.joints()[j].name;
    EXPECT_GT(turn.axis().dot(axis_world), 0.999) << m.joints()[j].name;
    // Every body against KDL, base_link frame, at the measured angles.
    const Eigen::Isometry3d base_inv = sim.linkPose(0).inverse();
    for (std::size_t b = 1; b < m.bodies().size(); ++b)
    {
      KDL::Chain chain;
      ASSERT_TRUE(tree.getChain("base_link", m.bodies()[b].name, chain));
      KDL::JntArray qa(chain.getNrOfJoints());
      unsigned idx = 0;
      for (const auto& seg : chain.segments)
        if (seg.getJoint().getType() != KDL::Joint::None)
          qa(idx++) = meas[m.jointIndex(seg.getJoint().getName())];
      KDL::Frame f;
      KDL::ChainFkSolverPos_recursive(chain).JntToCart(qa, f);
      const Eigen::Isometry3d sim_pose = base_inv * sim.linkPose(static_cast<int>(b));
      const Eigen::Isometry3d kdl_pose = kdlToEigen(f);
      EXPECT_LT((sim_pose.translation() - kdl_pose.translation()).norm(), 5e-4) << m.bodies()[b].name;
      EXPECT_LT(Eigen::AngleAxisd(sim_pose.linear() * kdl_pose.linear().transpose()).angle(), 1e-3)
          << m.bodies()[b].name;
    }
  }
}
