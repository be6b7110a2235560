// rostest of ik_node / IkNodelet: foot targets in, /joint_commands out with the same stamps, FK of
// the published angles (core library, URDF from /robot_description) reproduces the targets, a cycle
// with an unreachable leg is answered with the nearest reachable angles (flagged in /diagnostics),
// malformed input (NaN, a missing leg, a wrong frame_id) is not answered and counted, and the foot
// target rate bounds reach the rate diagnostics (~expected_min_rate, ~expected_max_rate: 0 = none).
#include "quadruped_ik/leg_kinematics.h"

#include <diagnostic_msgs/DiagnosticArray.h>
#include <gtest/gtest.h>
#include <quadruped_msgs/FootTargets.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>

#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

using quadruped_ik::kLegCount;
using quadruped_ik::kLegNames;
using quadruped_ik::LegKinematics;

namespace
{
class IkNodeTest : public ::testing::Test
{
protected:
  void SetUp() override
  {
    std::string urdf;
    ASSERT_TRUE(nh_.getParam("robot_description", urdf));
    kin_ = std::make_unique<LegKinematics>(urdf);
    pub_ = nh_.advertise<quadruped_msgs::FootTargets>("gait/foot_targets", 100);
    sub_ = nh_.subscribe("joint_commands", 100, &IkNodeTest::onCommand, this);
    diag_sub_ = nh_.subscribe("diagnostics", 100, &IkNodeTest::onDiagnostics, this);
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(20.0);
    while ((pub_.getNumSubscribers() == 0 || sub_.getNumPublishers() == 0) && ros::WallTime::now() < deadline)
      ros::WallDuration(0.05).sleep();
    ASSERT_GT(pub_.getNumSubscribers(), 0u) << "ik node does not subscribe to gait/foot_targets";
    ASSERT_GT(sub_.getNumPublishers(), 0u) << "ik node does not publish joint_commands";
    spinner_.start();
    // "Connected" can precede the first delivered message: probe (stamps below kProbeEnd, not
    // recorded) until the node's answer comes back, so no test message is lost to the handshake.
    bool answered = false;
    for (int k = 0; k < 200 && !answered; ++k)
    {
      pub_.publish(targets(1.0 + 0.001 * k, 0.0, 0.0));
      const ros::WallTime until = ros::WallTime::now() + ros::WallDuration(0.05);
      while (!answered && ros::WallTime::now() < until)
      {
        ros::WallDuration(0.002).sleep();
        std::lock_guard<std::mutex> lock(mutex_);
        answered = probe_answered_;
      }
    }
    ASSERT_TRUE(answered) << "ik node never answered a probe";
  }
  void onCommand(const sensor_msgs::JointState::ConstPtr& msg)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (msg->header.stamp.toSec() < kProbeEnd)
      probe_answered_ = true;
    else
      commands_[msg->header.stamp.toNSec()] = *msg;
  }
  void onDiagnostics(const diagnostic_msgs::DiagnosticArray::ConstPtr& msg)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& s : msg->status)
    {
      if (s.name.find("Foot target rate") != std::string::npos)
      {
        rate_status_seen_ = true;
        for (const auto& kv : s.values)
        {
          if (kv.key == "Minimum acceptable frequency (Hz)")
            min_rate_reported_ = std::stod(kv.value);
          else if (kv.key == "Maximum acceptable frequency (Hz)")
            max_rate_reported_ = std::stod(kv.value);
        }
      }
      if (s.name.find("IK solver") == std::string::npos)
        continue;
      for (const auto& kv : s.values)
      {
        if (kv.key == "failed cycles")
          failed_cycles_reported_ = std::stoi(kv.value);
        else if (kv.key == "unreachable cycles")
          unreachable_reported_ = std::stoi(kv.value);
        else if (kv.key == "seeded from joint_states")
          reseeds_reported_ = std::stoi(kv.value);
      }
    }
  }
  // Feet near their nominal positions (FK of the middle of the joint ranges) with an offset per stamp.
  quadruped_msgs::FootTargets targets(double t, double dx, double dz) const
  {
    quadruped_msgs::FootTargets m;
    m.header.stamp = ros::Time(t);
    m.header.frame_id = "base_link";
    for (std::size_t leg = 0; leg < kLegCount; ++leg)
    {
      const Eigen::Vector3d p = kin_->forward(leg, kin_->midRange(leg)) + Eigen::Vector3d(dx, 0.0, dz);
      m.name.push_back(kLegNames[leg]);
      geometry_msgs::Point pt;
      pt.x = p.x();
      pt.y = p.y();
      pt.z = p.z();
      m.position.push_back(pt);
      m.in_stance.push_back(leg == 0 || leg == 3);
      m.phase.push_back(0.0);
    }
    return m;
  }
  bool waitFor(std::uint64_t stamp_ns, double timeout)
  {
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(timeout);
    while (ros::WallTime::now() < deadline)
    {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        if (commands_.count(stamp_ns))
          return true;
      }
      ros::WallDuration(0.005).sleep();
    }
    return false;
  }
  void expectReproduces(const quadruped_msgs::FootTargets& sent)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto it = commands_.find(sent.header.stamp.toNSec());
    ASSERT_NE(it, commands_.end());
    const sensor_msgs::JointState& cmd = it->second;
    ASSERT_EQ(cmd.name.size(), 12u);
    ASSERT_EQ(cmd.position.size(), 12u);
    for (std::size_t leg = 0; leg < kLegCount; ++leg)
    {
      Eigen::Vector3d q;
      for (std::size_t j = 0; j < 3; ++j)
      {
        EXPECT_EQ(cmd.name[leg * 3 + j], kin_->jointNames(leg)[j]);
        q(j) = cmd.position[leg * 3 + j];
        EXPECT_GE(q(j), kin_->lowerLimits(leg)(j));
        EXPECT_LE(q(j), kin_->upperLimits(leg)(j));
      }
      const Eigen::Vector3d p = kin_->forward(leg, q);
      const auto& target = sent.position[leg];
      EXPECT_LT((p - Eigen::Vector3d(target.x, target.y, target.z)).norm(), 1e-6) << kLegNames[leg];
    }
  }

  ros::NodeHandle nh_;
  ros::AsyncSpinner spinner_{1};
  std::unique_ptr<LegKinematics> kin_;
  ros::Publisher pub_;
  ros::Subscriber sub_, diag_sub_;
  std::mutex mutex_;
  std::map<std::uint64_t, sensor_msgs::JointState> commands_;
  int failed_cycles_reported_ = -1;
  int unreachable_reported_ = -1;
  bool rate_status_seen_ = false;
  double min_rate_reported_ = 0.0, max_rate_reported_ = 0.0;  // 0: the key was absent (no bound)
  int reseeds_reported_ = -1;
  bool probe_answered_ = false;
  static constexpr double kProbeEnd = 50.0;  // [s] stamps of the probes are below this
};

TEST_F(IkNodeTest, AnswersEveryCycleWithItsStampAndTheAnglesReachTheTargets)
{
  // Lockstep like the simulator: the next cycle is sent once this one is answered, so a loaded machine
  // (a starved node dropping queued messages) cannot make a cycle vanish.
  std::vector<quadruped_msgs::FootTargets> sent;
  for (int k = 0; k < 50; ++k)
  {
    // A forward sweep with a little lift: every cycle a different target.
    sent.push_back(targets(100.0 + 0.0033 * k, -0.025 + 0.001 * k, 0.01 * std::sin(0.2 * k)));
    pub_.publish(sent.back());
    ASSERT_TRUE(waitFor(sent.back().header.stamp.toNSec(), 5.0))
        << "no /joint_commands for stamp " << sent.back().header.stamp;
  }
  for (const auto& m : sent)
    expectReproduces(m);
  std::lock_guard<std::mutex> lock(mutex_);
  EXPECT_EQ(commands_.size(), sent.size());  // one answer per cycle, no others
}

TEST_F(IkNodeTest, UnreachableLegIsAnsweredAndMalformedInputIsNot)
{
  quadruped_msgs::FootTargets good1 = targets(200.0, 0.0, 0.0);
  quadruped_msgs::FootTargets unreachable = targets(200.0033, 0.0, 0.0);
  unreachable.position[2].z = -1.0;  // br far below its reach
  quadruped_msgs::FootTargets nan = targets(200.0066, 0.0, 0.0);
  nan.position[1].x = std::numeric_limits<double>::quiet_NaN();
  quadruped_msgs::FootTargets missing = targets(200.0099, 0.0, 0.0);
  missing.name.pop_back();
  missing.position.pop_back();
  quadruped_msgs::FootTargets wrong_frame = targets(200.0115, 0.0, 0.0);
  wrong_frame.header.frame_id = "odom";
  quadruped_msgs::FootTargets good2 = targets(200.0132, 0.005, 0.0);
  for (const auto* m : {&good1, &unreachable, &nan, &missing, &wrong_frame, &good2})
  {
    pub_.publish(*m);
    ros::WallDuration(0.01).sleep();
  }
  ASSERT_TRUE(waitFor(good2.header.stamp.toNSec(), 5.0));
  expectReproduces(good1);
  expectReproduces(good2);
  {
    // Messages arrive in order: once good2 is answered, the rejected cycles will not be.
    std::lock_guard<std::mutex> lock(mutex_);
    EXPECT_EQ(commands_.count(nan.header.stamp.toNSec()), 0u);
    EXPECT_EQ(commands_.count(missing.header.stamp.toNSec()), 0u);
    EXPECT_EQ(commands_.count(wrong_frame.header.stamp.toNSec()), 0u);
    // The unreachable cycle is answered: the three reachable legs exactly, br within its limits and
    // as far down as it goes (short of the target), so the joint source is never left waiting.
    const auto it = commands_.find(unreachable.header.stamp.toNSec());
    ASSERT_NE(it, commands_.end()) << "no /joint_commands for the cycle with an unreachable leg";
    const sensor_msgs::JointState& cmd = it->second;
    ASSERT_EQ(cmd.position.size(), 12u);
    for (std::size_t leg = 0; leg < kLegCount; ++leg)
    {
      Eigen::Vector3d q;
      for (std::size_t j = 0; j < 3; ++j)
      {
        q(j) = cmd.position[leg * 3 + j];
        EXPECT_GE(q(j), kin_->lowerLimits(leg)(j));
        EXPECT_LE(q(j), kin_->upperLimits(leg)(j));
      }
      const auto& t = unreachable.position[leg];
      const double miss = (kin_->forward(leg, q) - Eigen::Vector3d(t.x, t.y, t.z)).norm();
      if (leg == 2)
      {
        EXPECT_GT(miss, 0.5) << "br cannot reach 1 m below the body";
        EXPECT_LT(kin_->forward(leg, q).z(), -0.18) << "br should be stretched towards its target";
      }
      else
      {
        EXPECT_LT(miss, 1e-6) << kLegNames[leg];
      }
    }
  }
  // Counted in /diagnostics (published about once a second): 3 rejected, 1 answered short.
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(10.0);
  int failed = -1, short_cycles = -1;
  while (ros::WallTime::now() < deadline)
  {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      failed = failed_cycles_reported_;
      short_cycles = unreachable_reported_;
    }
    if (failed >= 3 && short_cycles >= 1)
      break;
    ros::WallDuration(0.05).sleep();
  }
  EXPECT_EQ(failed, 3);
  EXPECT_EQ(short_cycles, 1);
}

TEST_F(IkNodeTest, RateDiagnosticsUseTheConfiguredBounds)
{
  ros::NodeHandle pnh("~");
  double expected_min = -1.0, expected_max = -1.0;
  ASSERT_TRUE(pnh.getParam("expected_min_rate", expected_min)) << "the .test file sets ~expected_min_rate";
  ASSERT_TRUE(pnh.getParam("expected_max_rate", expected_max)) << "the .test file sets ~expected_max_rate";
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(10.0);
  bool seen = false;
  while (!seen && ros::WallTime::now() < deadline)
  {
    ros::WallDuration(0.05).sleep();
    std::lock_guard<std::mutex> lock(mutex_);
    seen = rate_status_seen_;
  }
  ASSERT_TRUE(seen) << "no \"Foot target rate\" status in /diagnostics";
  std::lock_guard<std::mutex> lock(mutex_);
  EXPECT_DOUBLE_EQ(min_rate_reported_, expected_min);
  EXPECT_DOUBLE_EQ(max_rate_reported_, expected_max);
}

TEST_F(IkNodeTest, SeedsFromJointStatesAfterAPause)
{
  // Measured angles: the middle of the joint ranges, slightly off.
  ros::Publisher js_pub = nh_.advertise<sensor_msgs::JointState>("joint_states", 10);
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(10.0);
  while (js_pub.getNumSubscribers() == 0 && ros::WallTime::now() < deadline)
    ros::WallDuration(0.05).sleep();
  ASSERT_GT(js_pub.getNumSubscribers(), 0u) << "ik node does not subscribe to joint_states";
  sensor_msgs::JointState js;
  js.header.stamp = ros::Time(499.0);
  for (std::size_t leg = 0; leg < kLegCount; ++leg)
    for (std::size_t j = 0; j < 3; ++j)
    {
      js.name.push_back(kin_->jointNames(leg)[j]);
      js.position.push_back(kin_->midRange(leg)(static_cast<Eigen::Index>(j)) + 0.01);
    }
  js.velocity.assign(12, 0.0);
  js.effort.assign(12, 0.0);
  js_pub.publish(js);
  ros::WallDuration(0.2).sleep();
  // Long after the previous solution (> reseed_after): this solve starts from the measurement.
  const quadruped_msgs::FootTargets m = targets(500.0, 0.01, 0.0);
  pub_.publish(m);
  ASSERT_TRUE(waitFor(m.header.stamp.toNSec(), 5.0));
  expectReproduces(m);
  const ros::WallTime diag_deadline = ros::WallTime::now() + ros::WallDuration(10.0);
  int reported = -1;
  while (ros::WallTime::now() < diag_deadline)
  {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      reported = reseeds_reported_;
    }
    if (reported >= 1)
      break;
    ros::WallDuration(0.05).sleep();
  }
  EXPECT_EQ(reported, 1);
}
}  // namespace

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_ik_node");
  ros::NodeHandle nh;  // keep the node alive for the fixtures
  return RUN_ALL_TESTS();
}
