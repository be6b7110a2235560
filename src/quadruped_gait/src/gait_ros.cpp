#include "quadruped_gait/gait_ros.h"

#include <quadruped_common/ros_params.h>
#include <quadruped_common/validate.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace quadruped_gait
{
namespace
{
const char* const kYamlHint = "load quadruped_bringup/config/gait.yaml into the node's namespace";

template <typename T>
T required(const ros::NodeHandle& pnh, const std::string& name)
{
  return quadruped_common::required<T>(pnh, name, kYamlHint);
}

double xmlDouble(XmlRpc::XmlRpcValue& v, const std::string& what)
{
  if (v.getType() == XmlRpc::XmlRpcValue::TypeDouble)
  {
    return static_cast<double>(v);
  }
  if (v.getType() == XmlRpc::XmlRpcValue::TypeInt)
  {
    return static_cast<int>(v);
  }
  throw std::runtime_error(what + " must be a number");
}
}  // namespace

GaitParams loadParams(const ros::NodeHandle& pnh, const quadruped_ik::LegKinematics& kinematics,
                      std::map<std::string, GaitPattern>& presets)
{
  GaitParams p;
  // Gait presets: ~gaits/<name>/{offsets/{fr,fl,br,bl}, duty_factor}; ~gait selects one.
  XmlRpc::XmlRpcValue gaits;
  if (!pnh.getParam("gaits", gaits) || gaits.getType() != XmlRpc::XmlRpcValue::TypeStruct)
  {
    throw std::runtime_error("parameter " + pnh.resolveName("gaits") + " (gait presets) is missing or not a map");
  }
  for (auto& entry : gaits)
  {
    GaitPattern pattern;
    pattern.name = entry.first;
    const std::string where = pnh.resolveName("gaits/" + entry.first);
    XmlRpc::XmlRpcValue& g = entry.second;
    if (g.getType() != XmlRpc::XmlRpcValue::TypeStruct || !g.hasMember("offsets") || !g.hasMember("duty_factor"))
    {
      throw std::runtime_error(where + " needs offsets and duty_factor");
    }
    pattern.duty_factor = xmlDouble(g["duty_factor"], where + "/duty_factor");
    for (std::size_t i = 0; i < kLegs; ++i)
    {
      const std::string leg = quadruped_ik::kLegNames[i];
      if (!g["offsets"].hasMember(leg))
      {
        throw std::runtime_error(where + "/offsets/" + leg + " is missing");
      }
      pattern.offsets[i] = xmlDouble(g["offsets"][leg], where + "/offsets/" + leg);
    }
    try
    {
      validatePattern(pattern);
    }
    catch (const std::invalid_argument& e)
    {
      throw std::runtime_error(where + ": " + e.what());
    }
    presets[pattern.name] = pattern;
  }
  const std::string gait = required<std::string>(pnh, "gait");
  if (presets.count(gait) == 0)
  {
    throw std::runtime_error("parameter " + pnh.resolveName("gait") + " = '" + gait + "' is not one of ~gaits");
  }
  p.pattern = presets[gait];

  p.period = required<double>(pnh, "period");
  p.step_height = required<double>(pnh, "step_height");
  p.body_height = required<double>(pnh, "body_height");
  try
  {
    p.foot_radius = kinematics.footRadius();  // from the URDF's foot spheres
  }
  catch (const std::invalid_argument& e)
  {
    throw std::runtime_error(std::string("robot_description: ") + e.what());
  }
  p.heading_gain = required<double>(pnh, "heading_gain");
  p.heading_correction = required<bool>(pnh, "heading_correction");
  p.imu_timeout = required<double>(pnh, "imu_timeout");
  p.cmd_timeout = required<double>(pnh, "cmd_timeout");
  p.limits.max_forward = required<double>(pnh, "limits/max_forward");
  p.limits.max_backward = required<double>(pnh, "limits/max_backward");
  p.limits.max_lateral = required<double>(pnh, "limits/max_lateral");
  p.limits.max_yaw_rate = required<double>(pnh, "limits/max_yaw_rate");
  p.limits.max_linear_acc = required<double>(pnh, "limits/max_linear_acc");
  p.limits.max_angular_acc = required<double>(pnh, "limits/max_angular_acc");
  p.max_yaw_rate_demand = required<double>(pnh, "limits/max_yaw_rate_demand");
  p.stand_up_duration = required<double>(pnh, "stand_up_duration");
  p.sit_down_duration = required<double>(pnh, "sit_down_duration");
  p.sit_body_height = required<double>(pnh, "sit_body_height");
  p.body_height_rate = required<double>(pnh, "body_height_rate");
  p.max_dt = required<double>(pnh, "max_dt");
  p.servo_lag_compensation = required<double>(pnh, "servo_lag_compensation");
  p.touchdown_at_liftoff_height = required<bool>(pnh, "touchdown_at_liftoff_height");
  p.liftoff_from_measured = required<bool>(pnh, "liftoff_from_measured");
  p.attitude_gain = required<double>(pnh, "attitude/gain");
  p.attitude_reference_time = required<double>(pnh, "attitude/reference_time");
  p.attitude_max_offset = required<double>(pnh, "attitude/max_offset");
  p.touchdown.enable = required<bool>(pnh, "touchdown/enable");
  p.touchdown.load_threshold = required<double>(pnh, "touchdown/load_threshold");
  p.touchdown.max_extra_reach = required<double>(pnh, "touchdown/max_extra_reach");
  p.touchdown.extend_speed = required<double>(pnh, "touchdown/extend_speed");
  p.touchdown.return_rate = required<double>(pnh, "touchdown/return_rate");
  p.speed_tracking.enable = required<bool>(pnh, "speed_tracking/enable");
  p.speed_tracking.filter_time = required<double>(pnh, "speed_tracking/filter_time");
  p.speed_tracking.integral_time = required<double>(pnh, "speed_tracking/integral_time");
  p.speed_tracking.max_correction = required<double>(pnh, "speed_tracking/max_correction");
  p.speed_tracking.max_reduction = required<double>(pnh, "speed_tracking/max_reduction");
  p.speed_tracking.min_speed = required<double>(pnh, "speed_tracking/min_speed");
  p.speed_tracking.stance_margin = required<double>(pnh, "speed_tracking/stance_margin");
  p.speed_tracking.slip_gate = required<double>(pnh, "speed_tracking/slip_gate");
  p.period_schedule.enable = required<bool>(pnh, "period_schedule/enable");
  p.period_schedule.speed_low = required<double>(pnh, "period_schedule/speed_low");
  p.period_schedule.speed_high = required<double>(pnh, "period_schedule/speed_high");
  p.period_schedule.period_ratio = required<double>(pnh, "period_schedule/period_ratio");
  p.posture.enable = required<bool>(pnh, "posture/enable");
  p.posture.mode = parsePostureMode(required<std::string>(pnh, "posture/mode"));
  p.posture.attitude_gain = required<double>(pnh, "posture/attitude_gain");
  p.posture.attitude_integral_gain = required<double>(pnh, "posture/attitude_integral_gain");
  p.posture.max_correction = required<double>(pnh, "posture/max_correction");
  p.posture.max_rate = required<double>(pnh, "posture/max_rate");
  p.posture.ground_time_constant = required<double>(pnh, "posture/ground_time_constant");
  p.posture.com_gain = required<double>(pnh, "posture/com_gain");
  p.posture.com_time_constant = required<double>(pnh, "posture/com_time_constant");
  p.posture.max_shift = required<double>(pnh, "posture/max_shift");
  p.posture.max_offset = required<double>(pnh, "posture/max_offset");

  // Nominal stance x, y: FK of the nominal joint angles (quadruped_description/config/nominal_stance.yaml).
  const auto stance = required<std::map<std::string, double>>(pnh, "nominal_stance");
  try
  {
    const auto feet = kinematics.footPositions(stance);
    for (std::size_t i = 0; i < kLegs; ++i)
      p.nominal_xy[i] = feet[i].head<2>();
  }
  catch (const std::invalid_argument& e)
  {
    throw std::runtime_error("parameter " + pnh.resolveName("nominal_stance") + ": " + e.what());
  }
  try
  {
    validateParams(p);
  }
  catch (const std::invalid_argument& e)
  {
    throw std::runtime_error(std::string("bad gait parameters: ") + e.what());
  }
  if (p.touchdown.enable && p.touchdown.max_extra_reach > 0.0)
  {
    // The deepest search target, below every nominal stance foot, must be inside the IK workspace.
    for (std::size_t i = 0; i < kLegs; ++i)
    {
      const Eigen::Vector3d deepest(p.nominal_xy[i].x(), p.nominal_xy[i].y(),
                                    -(p.body_height - p.foot_radius) - p.touchdown.max_extra_reach);
      Eigen::Vector3d q = kinematics.midRange(i);
      if (!kinematics.inverse(i, deepest, q).reached)
        throw std::runtime_error("parameter " + pnh.resolveName("touchdown/max_extra_reach") + ": the nominal " +
                                 quadruped_ik::kLegNames[i] + " foot lowered by it is out of the leg's reach");
    }
  }
  return p;
}

GaitRos::GaitRos(ros::NodeHandle nh, ros::NodeHandle pnh) : nh_(nh), pnh_(pnh), diagnostics_(nh, pnh)
{
  std::string urdf_xml;
  if (!nh_.getParam("robot_description", urdf_xml))
  {
    throw std::runtime_error("parameter " + nh_.resolveName("robot_description") + " (URDF) is missing");
  }
  kinematics_ = std::make_unique<quadruped_ik::LegKinematics>(urdf_xml);
  const GaitParams params = loadParams(pnh_, *kinematics_, presets_);
  std::vector<std::string> joints;
  for (std::size_t i = 0; i < kLegs; ++i)
    for (const std::string& name : kinematics_->jointNames(i))
      joints.push_back(name);
  joint_index_ = quadruped_common::JointIndex(joints);
  const quadruped_ik::LegKinematics* kin = kinematics_.get();
  gait_ = std::make_unique<GaitController>(params, [kin](std::size_t leg, const Eigen::Vector3d& q) {
    return kin->forward(leg, q);
  });

  odom_frame_ = required<std::string>(pnh_, "odom_frame");
  base_frame_ = required<std::string>(pnh_, "base_frame");
  publish_tf_ = required<bool>(pnh_, "publish_tf");
  const double marker_rate = required<double>(pnh_, "marker_rate");        // [Hz] rviz markers are throttled to this
  const double control_period = required<double>(pnh_, "control_period");  // Table 1 Delta t
  try
  {
    quadruped_common::requireNonNegative(marker_rate, pnh_.resolveName("marker_rate") + " [Hz]");
    quadruped_common::requirePositive(control_period, pnh_.resolveName("control_period") + " [s]");
  }
  catch (const std::invalid_argument& e)
  {
    throw std::runtime_error(e.what());
  }
  marker_period_ = marker_rate > 0.0 ? 1.0 / marker_rate : 0.0;
  expected_rate_ = 1.0 / control_period;
  lockstep_ = required<bool>(pnh_, "lockstep");
  lockstep_imu_wait_ = required<double>(pnh_, "lockstep_imu_wait");
  if (!std::isfinite(lockstep_imu_wait_) || lockstep_imu_wait_ <= 0.0)
  {
    throw std::runtime_error("parameter ~lockstep_imu_wait must be > 0 [s]");
  }
  pnh_.param("lockstep_cmd_gap", lockstep_cmd_gap_, lockstep_cmd_gap_);
  if (!std::isfinite(lockstep_cmd_gap_) || lockstep_cmd_gap_ < 0.0)
  {
    throw std::runtime_error("parameter ~lockstep_cmd_gap must be >= 0 [s]");
  }
  const double imu_lag = required<double>(pnh_, "lockstep_imu_lag");
  if (!std::isfinite(imu_lag) || imu_lag < 0.0)
  {
    throw std::runtime_error("parameter ~lockstep_imu_lag must be >= 0 [s]");
  }
  // Half a period of slack: the simulator's stamps are whole nanoseconds of a non-integer period.
  lockstep_imu_lag_ = imu_lag + 0.5 * control_period;
  min_rate_ = 0.8 * expected_rate_;
  max_rate_ = 1.2 * expected_rate_;

  targets_pub_ = nh_.advertise<quadruped_msgs::FootTargets>("gait/foot_targets", quadruped_common::kStreamQueue);
  state_pub_ = nh_.advertise<quadruped_msgs::GaitState>("gait/state", quadruped_common::kStreamQueue);
  odom_pub_ = nh_.advertise<nav_msgs::Odometry>("odom", quadruped_common::kStreamQueue);
  marker_pub_ = nh_.advertise<visualization_msgs::MarkerArray>("gait/markers", 1);
  sit_srv_ = nh_.advertiseService("gait/sit_down", &GaitRos::sitDown, this);
  stand_srv_ = nh_.advertiseService("gait/stand_up", &GaitRos::standUp, this);
  enable_srv_ = nh_.advertiseService("gait/enable_walking", &GaitRos::enableWalking, this);

  // Seed dynamic_reconfigure with the YAML values so that its own defaults never apply.
  pnh_.setParam("duty_factor", params.pattern.duty_factor);
  reconfigure_ = std::make_unique<dynamic_reconfigure::Server<GaitConfig>>(reconfigure_mutex_, pnh_);
  GaitConfig config;
  config.period = params.period;
  config.duty_factor = params.pattern.duty_factor;
  config.step_height = params.step_height;
  config.body_height = params.body_height;
  config.heading_gain = params.heading_gain;
  config.posture_enable = params.posture.enable;
  reconfigure_->updateConfig(config);
  reconfigure_->setCallback([this](GaitConfig& c, uint32_t level) {
    reconfigure(c, level);
  });

  diagnostics_.setHardwareID("gait");
  rate_ = std::make_unique<diagnostic_updater::FrequencyStatus>(
      diagnostic_updater::FrequencyStatusParam(&min_rate_, &max_rate_, 0.1, 10), "joint_states answered");
  diagnostics_.add("gait", this, &GaitRos::diagnose);
  diagnostics_.add(*rate_);

  // The wall bound of a held cycle: a periodic check of its deadline, never stopped or restarted. Stopping a roscpp
  // timer waits for its running callback, which waits for mutex_: under mutex_ (where a cycle is held or released)
  // that deadlocks the multi-threaded nodelet.
  if (lockstep_)
  {
    imu_wait_timer_ = nh_.createWallTimer(ros::WallDuration(std::min(0.05, 0.25 * lockstep_imu_wait_)),
                                          &GaitRos::imuWaitTimeout, this);
  }
  joint_sub_ =
      nh_.subscribe("joint_states", 10, &GaitRos::jointStatesCallback, this, ros::TransportHints().tcpNoDelay());
  cmd_sub_ = nh_.subscribe("cmd_vel", 10, &GaitRos::cmdVelCallback, this);
  imu_sub_ = nh_.subscribe("imu/data", 10, &GaitRos::imuCallback, this, ros::TransportHints().tcpNoDelay());
  estop_sub_ = nh_.subscribe("estop", 1, &GaitRos::estopCallback, this);
  // A trial sends its whole profile ahead of time: a deep queue.
  cmd_stamped_sub_ = nh_.subscribe("cmd_vel_stamped", 10000, &GaitRos::cmdVelStampedCallback, this,
                                   ros::TransportHints().tcpNoDelay());
  // The same schedule with a reply: a trial driver learns whether all its commands came in time.
  schedule_srv_ = nh_.advertiseService("gait/schedule_commands", &GaitRos::scheduleCommands, this);
  ROS_INFO(
      "gait: gait '%s', T %.3f s, beta %.2f, h %.3f m, step %.3f m, K_theta %.2f, heading correction %s, "
      "lockstep %s",
      params.pattern.name.c_str(), params.period, params.pattern.duty_factor, params.body_height, params.step_height,
      params.heading_gain, params.heading_correction ? "on" : "off", lockstep_ ? "on" : "off");
}

void GaitRos::reconfigure(GaitConfig& c, uint32_t /*level*/)
{
  std::lock_guard<std::mutex> lock(mutex_);
  try
  {
    gait_->setPeriod(c.period);
    gait_->setDutyFactor(c.duty_factor);
    gait_->setStepHeight(c.step_height);
    gait_->setBodyHeight(c.body_height);
    gait_->setHeadingGain(c.heading_gain);
    if (c.posture_enable != gait_->params().posture.enable)
      gait_->setPostureEnabled(c.posture_enable);
  }
  catch (const std::invalid_argument& e)
  {
    ROS_ERROR("gait: reconfigure rejected: %s", e.what());
  }
  // The reply says what is in use: a refused posture switch stays off (the others apply at a cycle boundary).
  c.posture_enable = gait_->params().posture.enable;
}

bool GaitRos::extractJoints(const sensor_msgs::JointState& msg, LegJoints& joints)
{
  // The index is rebuilt only when the name list changes; a short position[] is incomplete too.
  if (!joint_index_.update(msg.name) || !joint_index_.gather(msg.position, joint_buffer_))
    return false;
  for (std::size_t i = 0; i < kLegs; ++i)
    for (std::size_t j = 0; j < quadruped_ik::kJointsPerLeg; ++j)
      joints[i][static_cast<int>(j)] = joint_buffer_[i * quadruped_ik::kJointsPerLeg + j];
  return true;
}

bool GaitRos::extractEffort(const sensor_msgs::JointState& msg, LegJoints& effort)
{
  // Called after extractJoints() on the same message: the index already matches msg.name.
  if (!joint_index_.gather(msg.effort, joint_buffer_))
    return false;
  for (std::size_t i = 0; i < kLegs; ++i)
    for (std::size_t j = 0; j < quadruped_ik::kJointsPerLeg; ++j)
      effort[i][static_cast<int>(j)] = joint_buffer_[i * quadruped_ik::kJointsPerLeg + j];
  return true;
}

void GaitRos::jointStatesCallback(const sensor_msgs::JointState::ConstPtr& msg)
{
  // A zero stamp means "now", except in lockstep: there it is the simulator's t = 0 (after /sim/reset), and taking
  // ROS time instead (the old timeline's, until /clock has jumped back here too) left that state unanswered.
  const ros::Time stamp = (msg->header.stamp.isZero() && !lockstep_) ? ros::Time::now() : msg->header.stamp;
  CycleMessages held;
  CycleMessages messages;
  bool have_held = false;
  bool have = false;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (pending_ && stamp < pending_->stamp)
    {
      // Time jumped back (simulator reset) while a cycle was held: it belongs to the old timeline, which the
      // restart drops (as its scheduled commands); running it now would count a fallback that is none.
      pending_.reset();
    }
    if (pending_)
    {
      // The next state came before the held one's /imu/data (the simulator gave up waiting): finish it first.
      ++imu_wait_preempted_;
      have_held = runHeldCycle(held);
    }
    const bool wait_imu = lockstep_ && imuPending(stamp);
    const bool wait_cmd = lockstep_ && cmdPending(stamp);
    if (wait_imu || wait_cmd)
    {
      pending_ = PendingCycle{msg, stamp};
      imu_waits_ += wait_imu ? 1 : 0;
      cmd_waits_ += wait_cmd ? 1 : 0;
      hold_deadline_ = ros::WallTime::now() + ros::WallDuration(lockstep_imu_wait_);
    }
    else
    {
      have = runCycle(*msg, stamp, messages);
    }
  }
  if (have_held)
  {
    finishCycle(held);
  }
  if (have)
  {
    finishCycle(messages);
  }
}

bool GaitRos::runCycle(const sensor_msgs::JointState& msg, const ros::Time& stamp, CycleMessages& messages)
{
  if (have_cycle_ && stamp.toSec() < last_t_)
  {
    restart(stamp);
  }
  LegJoints joints;
  const bool complete = extractJoints(msg, joints);
  if (!complete)
  {
    ++incomplete_joint_states_;
    ROS_WARN_THROTTLE(5.0, "gait: /joint_states lacks some of the 12 leg joints; lift-off uses the last targets");
  }
  last_t_ = stamp.toSec();
  have_cycle_ = true;
  for (const StampedCommand& c : schedule_.due(last_t_))
  {
    if (estop_)
    {
      continue;  // the e-stop holds the zero command: due commands are consumed, not applied
    }
    gait_->setCommand(c.stamp, c.vx, c.vy, c.wz);  // finite: checked by the schedule; its timeout counts from c.stamp
  }
  // Joint torques for the touchdown detection (when on): the same name order; a short effort[] means none.
  LegJoints effort;
  const bool have_effort = complete && gait_->params().touchdown.enable && extractEffort(msg, effort);
  const std::optional<FootTargets> targets =
      gait_->update(last_t_, complete ? &joints : nullptr, have_effort ? &effort : nullptr);
  if (!targets)
  {
    return false;
  }
  buildMessages(stamp, *targets, messages);
  return true;
}

void GaitRos::finishCycle(const CycleMessages& messages)
{
  publish(messages);
  rate_->tick();
  // Once a second of ROS time; Updater::update() alone would stay silent after a /sim/reset took the time back
  // until it passed its last report again (a restarted trial would see no counters).
  const ros::Time now = ros::Time::now();
  std::lock_guard<std::mutex> lock(diag_mutex_);  // nodelet managers may finish cycles on two threads
  if (now < last_diag_ || now >= last_diag_ + ros::Duration(1.0))
  {
    last_diag_ = now;
    diagnostics_.force_update();
  }
}

bool GaitRos::imuLive(const ros::Time& stamp) const
{
  // The attitude filter answers every /imu/data_raw (without an orientation while it starts); before its first
  // answer, and after a reset while the last sample is from the old timeline, there is nothing to wait for.
  return have_imu_stamp_ && std::abs((stamp - last_imu_stamp_).toSec()) <= gait_->params().imu_timeout;
}

bool GaitRos::imuPending(const ros::Time& stamp) const
{
  return imuLive(stamp) && !imuAnswers(stamp);
}

bool GaitRos::cmdPending(const ros::Time& stamp) const
{
  if (lockstep_cmd_gap_ <= 0.0 || !have_cmd_stamp_)
  {
    return false;
  }
  const double behind = stamp.toSec() - newest_cmd_stamp_;
  return behind > 0.0 && behind <= lockstep_cmd_gap_;
}

bool GaitRos::heldCycleReady() const
{
  return pending_ && !imuPending(pending_->stamp) && !cmdPending(pending_->stamp);
}

bool GaitRos::runHeldCycle(CycleMessages& messages)
{
  const PendingCycle p = *pending_;
  pending_.reset();
  return runCycle(*p.msg, p.stamp, messages);
}

bool GaitRos::imuAnswers(const ros::Time& stamp) const
{
  // The /imu/data published with the /joint_states of `stamp` carries `stamp` minus the IMU's stamp lag
  // (the simulator stamps a sample one DLPF delay early, like mpu9250_node), or a later stamp.
  return have_imu_stamp_ && (stamp - last_imu_stamp_).toSec() <= lockstep_imu_lag_;
}

void GaitRos::restart(const ros::Time& stamp)
{
  // Time jumped back (simulator reset, bag loop): start over as at launch (stand up from the measured pose),
  // keeping the live-tuned parameters; commands scheduled on the old timeline are dropped.
  const quadruped_ik::LegKinematics* kin = kinematics_.get();
  gait_ = std::make_unique<GaitController>(gait_->params(), [kin](std::size_t leg, const Eigen::Vector3d& q) {
    return kin->forward(leg, q);
  });
  gait_->setWalkingEnabled(walking_requested_ && !estop_);  // the e-stop outlives a restart
  schedule_.clear();
  // The old timeline's stream is no reference for the new one. With the stream hold on, the stream is taken as
  // live from the restart: the simulator's force chain answers from its first step on (a load-cell sample at the
  // first step after /sim/reset), and its first commands must not arrive after their cycles either.
  have_cmd_stamp_ = lockstep_cmd_gap_ > 0.0;
  newest_cmd_stamp_ = stamp.toSec();
  last_marker_ = ros::Time();
  ++restarts_;
  ROS_WARN("gait: /joint_states stamp jumped back from %.4f to %.4f s: gait restarted", last_t_, stamp.toSec());
}

void GaitRos::buildMessages(const ros::Time& stamp, const FootTargets& targets, CycleMessages& m)
{
  quadruped_msgs::FootTargets& out = m.targets;
  out.header.stamp = stamp;
  out.header.frame_id = base_frame_;
  quadruped_msgs::GaitState& state = m.state;
  state.header.stamp = stamp;
  state.gait = gait_->phaseGenerator().pattern().name;
  state.mode = modeName(gait_->mode());
  state.period = gait_->phaseGenerator().period();
  state.duty_factor = gait_->phaseGenerator().pattern().duty_factor;
  state.phase = gait_->phaseGenerator().phase();
  for (std::size_t i = 0; i < kLegs; ++i)
  {
    geometry_msgs::Point p;
    p.x = targets.position[i].x();
    p.y = targets.position[i].y();
    p.z = targets.position[i].z();
    out.name.emplace_back(quadruped_ik::kLegNames[i]);
    out.position.push_back(p);
    out.in_stance.push_back(targets.in_stance[i]);
    out.phase.push_back(targets.phase[i]);
    state.leg_name.emplace_back(quadruped_ik::kLegNames[i]);
    state.in_stance.push_back(targets.in_stance[i]);
    state.leg_phase.push_back(targets.phase[i]);
  }
  const PlanarTwist& cmd = gait_->command();
  state.cmd_vel.linear.x = cmd.v.x();
  state.cmd_vel.linear.y = cmd.v.y();
  state.cmd_vel.angular.z = cmd.w;
  state.yaw_rate_demand = gait_->yawRateDemand();
  state.heading_ref = gait_->heading().thetaRef();
  state.heading = gait_->heading().theta();
  state.heading_correction_active = gait_->heading().active();

  const GaitOdometry& o = gait_->odometry();
  nav_msgs::Odometry& odom = m.odom;
  odom.header.stamp = stamp;
  odom.header.frame_id = odom_frame_;
  odom.child_frame_id = base_frame_;
  odom.pose.pose.position.x = o.position().x();
  odom.pose.pose.position.y = o.position().y();
  odom.pose.pose.orientation.z = std::sin(o.yaw() / 2.0);
  odom.pose.pose.orientation.w = std::cos(o.yaw() / 2.0);
  // Dead reckoning from commands: uncertainty grows, z/roll/pitch are not estimated.
  odom.pose.covariance[0] = odom.pose.covariance[7] = 0.01;
  odom.pose.covariance[14] = odom.pose.covariance[21] = odom.pose.covariance[28] = 1e6;
  odom.pose.covariance[35] = gait_->imuFresh(last_t_) ? 0.01 : 0.1;
  odom.twist.twist.linear.x = o.velocity().x();
  odom.twist.twist.linear.y = o.velocity().y();
  odom.twist.twist.angular.z = o.yawRate();
  odom.twist.covariance[0] = odom.twist.covariance[7] = 0.0025;
  odom.twist.covariance[14] = odom.twist.covariance[21] = odom.twist.covariance[28] = 1e6;
  odom.twist.covariance[35] = 0.01;
  if (marker_period_ > 0.0 && marker_pub_.getNumSubscribers() > 0 &&
      (stamp < last_marker_ || (stamp - last_marker_).toSec() >= marker_period_))
  {
    last_marker_ = stamp;
    m.markers = buildMarkers(stamp, targets);
  }
}

void GaitRos::publish(const CycleMessages& m)
{
  targets_pub_.publish(m.targets);
  state_pub_.publish(m.state);
  odom_pub_.publish(m.odom);
  if (publish_tf_)
  {
    geometry_msgs::TransformStamped tf;
    tf.header = m.odom.header;
    tf.child_frame_id = base_frame_;
    tf.transform.translation.x = m.odom.pose.pose.position.x;
    tf.transform.translation.y = m.odom.pose.pose.position.y;
    tf.transform.rotation = m.odom.pose.pose.orientation;
    tf_.sendTransform(tf);
  }
  if (m.markers)
    marker_pub_.publish(*m.markers);
}

visualization_msgs::MarkerArray GaitRos::buildMarkers(const ros::Time& stamp, const FootTargets& targets) const
{
  visualization_msgs::MarkerArray array;
  visualization_msgs::Marker feet;
  feet.header.stamp = stamp;
  feet.header.frame_id = base_frame_;
  feet.ns = "foot_targets";
  feet.id = 0;
  feet.type = visualization_msgs::Marker::SPHERE_LIST;
  feet.pose.orientation.w = 1.0;
  feet.scale.x = feet.scale.y = feet.scale.z = 2.0 * gait_->params().foot_radius + 0.005;
  for (std::size_t i = 0; i < kLegs; ++i)
  {
    geometry_msgs::Point p;
    p.x = targets.position[i].x();
    p.y = targets.position[i].y();
    p.z = targets.position[i].z();
    std_msgs::ColorRGBA c;
    c.a = 1.0;
    c.g = targets.in_stance[i] ? 0.8f : 0.2f;
    c.r = targets.in_stance[i] ? 0.1f : 0.9f;
    feet.points.push_back(p);
    feet.colors.push_back(c);
  }
  array.markers.push_back(feet);
  for (std::size_t i = 0; i < kLegs; ++i)
  {
    visualization_msgs::Marker path;
    path.header = feet.header;
    path.ns = "swing_paths";
    path.id = static_cast<int>(i);
    path.pose.orientation.w = 1.0;
    const std::optional<SwingPlan> plan = gait_->swingPlan(i);
    if (!plan)
    {
      path.action = visualization_msgs::Marker::DELETE;
      array.markers.push_back(path);
      continue;
    }
    path.type = visualization_msgs::Marker::LINE_STRIP;
    path.scale.x = 0.003;
    path.color.a = 0.8f;
    path.color.b = 1.0f;
    path.lifetime = ros::Duration(1.0);
    for (int k = 0; k <= 20; ++k)
    {
      const Eigen::Vector3d q = swingPosition(*plan, k / 20.0);
      geometry_msgs::Point p;
      p.x = q.x();
      p.y = q.y();
      p.z = q.z();
      path.points.push_back(p);
    }
    array.markers.push_back(path);
  }
  return array;
}

void GaitRos::cmdVelCallback(const geometry_msgs::Twist::ConstPtr& msg)
{
  std::lock_guard<std::mutex> lock(mutex_);
  if (estop_)
  {
    return;  // the e-stop holds the zero command until it is released
  }
  if (!gait_->setCommand(ros::Time::now().toSec(), msg->linear.x, msg->linear.y, msg->angular.z))
  {
    ROS_WARN_THROTTLE(1.0, "gait: rejected a non-finite /cmd_vel (holding the last valid command, which times out)");
  }
}

void GaitRos::estopCallback(const std_msgs::Bool::ConstPtr& msg)
{
  std::lock_guard<std::mutex> lock(mutex_);
  if (msg->data && !estop_)
  {
    ROS_WARN("gait: /estop: zero command, stopping (stays stopped until /estop is false)");
  }
  else if (!msg->data && estop_)
  {
    ROS_INFO("gait: /estop released");
  }
  estop_ = msg->data;
  if (estop_)
  {
    // Zero target and walking disabled: the gait decelerates at its limits and stops on a full
    // stance (freezing mid-swing would drop the robot on two legs).
    gait_->setCommand(ros::Time::now().toSec(), 0.0, 0.0, 0.0);
  }
  gait_->setWalkingEnabled(walking_requested_ && !estop_);
}

void GaitRos::imuCallback(const sensor_msgs::Imu::ConstPtr& msg)
{
  const double t = msg->header.stamp.isZero() ? ros::Time::now().toSec() : msg->header.stamp.toSec();
  CycleMessages messages;
  bool have = false;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (lockstep_ && have_cycle_ && t > last_t_ + gait_->params().imu_timeout)
    {
      // A sample of the old timeline delivered after the restart (callbacks of a nodelet manager run in any
      // order): feeding it to the restarted gait would make the run depend on that order.
      return;
    }
    // REP-145: orientation_covariance[0] = -1 means "no orientation" (the attitude filter answers so while it
    // starts): not a fault, and still the answer of its cycle.
    const auto& q = msg->orientation;
    if (msg->orientation_covariance[0] < 0.0)
    {
      ++imu_without_orientation_;
      // The filter starts in init_duration (0.5 s); far longer means raw data on this topic (wiring).
      constexpr double kNoOrientationWarn = 2.0;  // [s]
      if (!unoriented_since_)
        unoriented_since_ = t;
      else if (t - *unoriented_since_ > kNoOrientationWarn)
        ROS_WARN_THROTTLE(5.0,
                          "gait: %s has carried no orientation for %.1f s (raw data on this topic?): heading open "
                          "loop",
                          imu_sub_.getTopic().c_str(), t - *unoriented_since_);
    }
    else
    {
      unoriented_since_.reset();
      if (!gait_->setImuOrientation(t, q.w, q.x, q.y, q.z))
      {
        ++rejected_imu_;
        ROS_WARN_THROTTLE(5.0, "gait: /imu/data with an invalid orientation ignored");
      }
    }
    // Even a rejected sample is the answer a held cycle waits for.
    last_imu_stamp_ = ros::Time(t);
    have_imu_stamp_ = true;
    if (heldCycleReady())
    {
      have = runHeldCycle(messages);
    }
  }
  if (have)
  {
    finishCycle(messages);
  }
}

void GaitRos::imuWaitTimeout(const ros::WallTimerEvent& /*event*/)
{
  CycleMessages messages;
  bool have = false;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!pending_ || ros::WallTime::now() < hold_deadline_)
    {
      return;
    }
    const ros::Time stamp = pending_->stamp;
    if (cmdPending(stamp))
    {
      ++cmd_wait_timeouts_;
      ROS_WARN_THROTTLE(5.0, "gait: cmd_vel_stamped did not reach %.4f within %.3f s (wall): cycle run without it",
                        stamp.toSec(), lockstep_imu_wait_);
    }
    if (imuPending(stamp))
    {
      ++imu_wait_timeouts_;
      ROS_WARN_THROTTLE(5.0, "gait: no /imu/data stamped %.4f within %.3f s (wall): cycle run with the latest sample",
                        stamp.toSec(), lockstep_imu_wait_);
    }
    have = runHeldCycle(messages);
  }
  if (have)
  {
    finishCycle(messages);
  }
}

GaitRos::CommandAdded GaitRos::addStampedCommand(const geometry_msgs::TwistStamped& msg)
{
  StampedCommand c;
  c.stamp = msg.header.stamp.isZero() ? ros::Time::now().toSec() : msg.header.stamp.toSec();
  c.vx = msg.twist.linear.x;
  c.vy = msg.twist.linear.y;
  c.wz = msg.twist.angular.z;
  // A stream command is at most its sender's delay ahead of the cycles (the mux rejects more than its max_lead);
  // one far ahead was sent on the old timeline and delivered after a restart.
  constexpr double kMaxStreamLead = 1.0;  // [s]
  if (lockstep_cmd_gap_ > 0.0 && have_cycle_ && c.stamp > last_t_ + kMaxStreamLead)
  {
    ++stream_dropped_;
    return CommandAdded::kDropped;  // scheduled, it would apply when the new timeline reaches its stamp
  }
  const std::size_t late = schedule_.late();
  if (!schedule_.add(c, have_cycle_ ? last_t_ : -std::numeric_limits<double>::infinity()))
  {
    ROS_WARN_THROTTLE(1.0, "gait: rejected a non-finite stamped command");
    return CommandAdded::kRejected;
  }
  newest_cmd_stamp_ = have_cmd_stamp_ ? std::max(newest_cmd_stamp_, c.stamp) : c.stamp;
  have_cmd_stamp_ = true;
  if (schedule_.late() != late)
  {
    ROS_WARN_THROTTLE(1.0, "gait: stamped command %.4f arrived after the cycle %.4f: applied at the next cycle",
                      c.stamp, last_t_);
    return CommandAdded::kLate;
  }
  return CommandAdded::kScheduled;
}

void GaitRos::cmdVelStampedCallback(const geometry_msgs::TwistStamped::ConstPtr& msg)
{
  CycleMessages messages;
  bool have = false;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    addStampedCommand(*msg);
    // A cycle held for the command stream runs once the stream has reached it (and its /imu/data is in).
    have = heldCycleReady() && runHeldCycle(messages);
  }
  if (have)
  {
    finishCycle(messages);
  }
}

bool GaitRos::scheduleCommands(quadruped_msgs::ScheduleCommands::Request& req,
                               quadruped_msgs::ScheduleCommands::Response& res)
{
  CycleMessages messages;
  bool have = false;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    res.last_cycle = have_cycle_ ? last_t_ : std::numeric_limits<double>::quiet_NaN();
    for (const geometry_msgs::TwistStamped& m : req.commands)
    {
      switch (addStampedCommand(m))
      {
        case CommandAdded::kLate:
          ++res.late;
          ++res.scheduled;
          break;
        case CommandAdded::kScheduled:
          ++res.scheduled;
          break;
        case CommandAdded::kRejected:
          ++res.rejected;
          break;
        case CommandAdded::kDropped:
          ++res.dropped;
          break;
      }
    }
    have = heldCycleReady() && runHeldCycle(messages);
  }
  if (have)
  {
    finishCycle(messages);
  }
  return true;
}

bool GaitRos::sitDown(std_srvs::Trigger::Request& /*req*/, std_srvs::Trigger::Response& res)
{
  std::lock_guard<std::mutex> lock(mutex_);
  res.success = gait_->requestSitDown(res.message);
  return true;
}

bool GaitRos::standUp(std_srvs::Trigger::Request& /*req*/, std_srvs::Trigger::Response& res)
{
  std::lock_guard<std::mutex> lock(mutex_);
  res.success = gait_->requestStandUp(res.message);
  return true;
}

bool GaitRos::enableWalking(std_srvs::SetBool::Request& req, std_srvs::SetBool::Response& res)
{
  std::lock_guard<std::mutex> lock(mutex_);
  walking_requested_ = req.data;
  gait_->setWalkingEnabled(req.data && !estop_);
  res.success = true;
  res.message = req.data ? (estop_ ? "walking enabled once /estop is released" : "walking enabled")
                         : "walking disabled: stopping and standing";
  return true;
}

void GaitRos::diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat)
{
  std::lock_guard<std::mutex> lock(mutex_);
  const Mode mode = gait_->mode();
  const bool walking = mode == Mode::kWalking || mode == Mode::kStopping;
  stat.add("mode", modeName(mode));
  stat.add("gait", gait_->phaseGenerator().pattern().name);
  stat.add("period [s]", gait_->phaseGenerator().period());
  stat.add("duty factor", gait_->phaseGenerator().pattern().duty_factor);
  stat.add("walking enabled", gait_->walkingEnabled());
  stat.add("estop", estop_);
  stat.add("cmd_vel timed out", gait_->commandTimedOut(last_t_));
  stat.add("rejected cmd_vel", gait_->rejectedCommands());
  stat.add("rejected imu", rejected_imu_);
  stat.add("imu/data without orientation (filter starting)", imu_without_orientation_);
  stat.add("incomplete joint_states", incomplete_joint_states_);
  stat.add("lockstep", lockstep_);
  stat.add("cycles held for /imu/data", imu_waits_);
  stat.add("held cycles run without their /imu/data (wait bound passed)", imu_wait_timeouts_);
  stat.add("held cycles run without their /imu/data (next /joint_states came)", imu_wait_preempted_);
  stat.add("cmd_vel_stamped received", schedule_.received());
  stat.add("cmd_vel_stamped late (stamp before the last cycle)", schedule_.late());
  stat.add("cycles held for cmd_vel_stamped", cmd_waits_);
  stat.add("cmd_vel_stamped dropped (over 1 s ahead of the stream)", stream_dropped_);
  stat.add("held cycles run without their cmd_vel_stamped (wait bound passed)", cmd_wait_timeouts_);
  stat.add("cmd_vel_stamped rejected", schedule_.rejected());
  stat.add("cmd_vel_stamped pending", schedule_.pending());
  stat.add("restarts (stamp jumped back)", restarts_);
  stat.add("touchdown detection", gait_->params().touchdown.enable);
  stat.add("early touchdowns (loaded in swing)", gait_->earlyTouchdowns());
  stat.add("late touchdowns (searched below the plan)", gait_->lateTouchdowns());
  const SpeedTracker& speed = gait_->speedTracker();
  stat.add("speed tracking", speed.params().enable);
  stat.add("speed tracking stroke gain correction", speed.correction());
  stat.add("speed tracking correction at its bound", speed.saturated());
  stat.add("speed tracking estimated vx [m/s]", speed.estimate().x());
  stat.add("speed tracking samples dropped (stance feet disagree, NaN)", speed.rejectedSamples());
  stat.add("period schedule", gait_->params().period_schedule.enable);
  stat.add("posture", gait_->params().posture.enable ? postureModeName(gait_->params().posture.mode) : "off");
  stat.add("posture correction roll, pitch [rad]", gait_->posture().correction().transpose());
  stat.add("posture COM shift x, y [m]", gait_->posture().comShift().transpose());
  stat.add("posture rejected attitude", gait_->posture().rejectedInputs());
  stat.add("heading correction active", gait_->heading().active());
  stat.add("heading [rad]", gait_->heading().theta());
  stat.add("heading ref [rad]", gait_->heading().thetaRef());
  if (mode == Mode::kWaiting)
  {
    stat.summary(diagnostic_msgs::DiagnosticStatus::WARN, "waiting for /joint_states");
  }
  else if (estop_)
  {
    stat.summary(diagnostic_msgs::DiagnosticStatus::WARN, "e-stop: " + std::string(modeName(mode)));
  }
  else if (gait_->params().heading_correction && walking && !gait_->imuFresh(last_t_))
  {
    stat.summary(diagnostic_msgs::DiagnosticStatus::WARN, "walking open loop: /imu/data stale or missing");
  }
  else
  {
    stat.summary(diagnostic_msgs::DiagnosticStatus::OK, modeName(mode));
  }
}
}  // namespace quadruped_gait
