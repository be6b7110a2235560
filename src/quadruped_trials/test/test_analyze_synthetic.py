#!/usr/bin/env python3
"""analyze_trial on synthetic bags whose metrics are known by construction (no simulator), a bag lacking
topics, a truncated bag, an empty file, a non-bag file; the metric formulas and the URDF FK."""
import json
import math
import os
import shutil
import subprocess
import tempfile
import unittest

import numpy as np
import rosbag
import rospkg
import rospy
import rostest
import yaml
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import Point, Twist, TwistStamped, WrenchStamped
from nav_msgs.msg import Odometry
from quadruped_msgs.msg import FootTargets, GaitState
from sensor_msgs.msg import Imu, JointState
from std_msgs.msg import Bool, String

from quadruped_trials import kinematics, metrics

DT = 1.0 / 300.0
LEGS = ["fr", "fl", "br", "bl"]
JOINTS = ["%s_%s" % (leg, j) for leg in LEGS for j in ("hip_roll", "hip_pitch", "knee")]
SPEED = 0.2          # [m/s] true forward speed
YAW0 = 0.3           # [rad] constant heading of the synthetic trial
HEADING_OFFSET = 0.05  # [rad] theta_ref - theta in /gait/state
FORCE_MEAN, FORCE_AMP, FORCE_HZ = 10.0, 2.0, 4.0  # [N], [N], [Hz]
DROPPED = (1000, 1500, 2000)  # cycles without /joint_commands


def quat_yaw(yaw):
    return (0.0, 0.0, math.sin(yaw / 2.0), math.cos(yaw / 2.0))


def write_bag(path, duration=6.0, topics=None, compression="lz4", chunk_threshold=768 * 1024):
    """A synthetic trial: cmd 0 for 1 s then SPEED; the robot walks at SPEED along YAW0 (with a lateral sway
    that averages out over a gait period) from t = 1 s."""
    with open(os.path.join(rospkg.RosPack().get_path("quadruped_description"), "urdf", "quadruped.urdf")) as f:
        urdf = f.read()
    want = (lambda t: True) if topics is None else (lambda t: t in topics)
    t0 = 100.0
    with rosbag.Bag(path, "w", compression=compression, chunk_threshold=chunk_threshold) as bag:
        if want("/trial/info"):
            bag.write("/trial/info", String(data=yaml.safe_dump({"git": {"revision": "synthetic"},
                                                                 "params": {"robot_description": urdf,
                                                                            "gait_node": {"period": 0.5}}})),
                      rospy.Time.from_sec(t0))
        if want("/sim/fallen"):
            bag.write("/sim/fallen", Bool(False), rospy.Time.from_sec(t0))
        n = int(duration / DT)
        s = 0.0
        for k in range(n):
            t = t0 + k * DT
            st = rospy.Time.from_sec(t)
            moving = t - t0 >= 1.0
            if moving:
                s += SPEED * DT
            sway = 0.005 * math.sin(2 * math.pi * 2.0 * (t - t0))  # [m] lateral, 2 Hz
            if want("/sim/ground_truth"):
                o = Odometry()
                o.header.stamp = st
                o.header.frame_id = "world"
                o.pose.pose.position.x = s * math.cos(YAW0) - sway * math.sin(YAW0)
                o.pose.pose.position.y = s * math.sin(YAW0) + sway * math.cos(YAW0)
                q = quat_yaw(YAW0)
                o.pose.pose.orientation.x, o.pose.pose.orientation.y = q[0], q[1]
                o.pose.pose.orientation.z, o.pose.pose.orientation.w = q[2], q[3]
                bag.write("/sim/ground_truth", o, st)
            if want("/joint_states"):
                js = JointState()
                js.header.stamp = st
                js.name = JOINTS
                js.position = [0.0] * 12
                bag.write("/joint_states", js, st)
            if want("/joint_commands") and k not in DROPPED:
                jc = JointState()
                jc.header.stamp = st
                jc.name = JOINTS
                jc.position = [0.0] * 12
                bag.write("/joint_commands", jc, st)
            if want("/gait/state"):
                g = GaitState()
                g.header.stamp = st
                g.mode = "walking" if moving else "standing"
                g.period, g.duty_factor = 0.5, 0.6
                g.heading = YAW0
                g.heading_ref = YAW0 + HEADING_OFFSET
                bag.write("/gait/state", g, st)
            if want("/gait/foot_targets"):
                ft = FootTargets()
                ft.header.stamp = st
                ft.name = LEGS
                ft.position = [Point(0.09, -0.09, -0.2)] * 4
                phase = ((t - t0) / 0.5) % 1.0
                ft.in_stance = [phase < 0.6, (phase + 0.5) % 1.0 < 0.6, (phase + 0.5) % 1.0 < 0.6, phase < 0.6]
                ft.phase = [phase] * 4
                bag.write("/gait/foot_targets", ft, st)
            if want("/imu/data"):
                imu = Imu()
                imu.header.stamp = st
                q = quat_yaw(0.01)  # the filter's yaw frame: 0.01 off the world's, removed by the alignment
                imu.orientation.z, imu.orientation.w = q[2], q[3]
                bag.write("/imu/data", imu, st)
            if k % 4 == 0 and want("/loadcell/force"):  # 75 Hz
                w = WrenchStamped()
                w.header.stamp = st
                w.wrench.force.x = FORCE_MEAN + FORCE_AMP * math.sin(2 * math.pi * FORCE_HZ * (t - t0))
                bag.write("/loadcell/force", w, st)
            if k % 15 == 0 and want("/cmd_vel"):  # 20 Hz, no stamp: bag time
                c = Twist()
                c.linear.x = SPEED if moving else 0.0
                bag.write("/cmd_vel", c, st)
            if k % 15 == 0 and want("/cmd_vel_stamped"):  # 20 Hz, stamped at the cycle it takes effect
                c = TwistStamped()
                c.header.stamp = st
                c.twist.linear.x = SPEED if moving else 0.0
                bag.write("/cmd_vel_stamped", c, st)
            if k % 300 == 0 and want("/diagnostics"):
                d = DiagnosticArray()
                d.header.stamp = st
                d.status = [DiagnosticStatus(name="sim_node: simulator", values=[
                    KeyValue("missed deadlines", str(5 + (3 if t - t0 > 3.0 else 0)))])]
                bag.write("/diagnostics", d, st)
            if k == n - 300 and want("/sim/fallen"):
                bag.write("/sim/fallen", Bool(True), st)


def analyze(bag, out, *extra):
    p = subprocess.run(["rosrun", "quadruped_trials", "analyze_trial", bag, "--out", out] + list(extra),
                       stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, timeout=300)
    return p.returncode, p.stdout, p.stderr


class AnalyzeSynthetic(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.mkdtemp(prefix="analyze_synthetic_")
        cls.full = os.path.join(cls.dir, "full.bag")
        write_bag(cls.full)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.dir, ignore_errors=True)

    def test_full_bag_metrics(self):
        out = os.path.join(self.dir, "full")
        rc, so, se = analyze(self.full, out)
        self.assertEqual(rc, 0, se)
        with open(os.path.join(out, "metrics.json")) as f:
            r = json.load(f)
        m = r["metrics"]
        print("synthetic metrics: %s" % json.dumps(m, sort_keys=True))
        # Window: 1 s settle after the first non-zero /cmd_vel (t = 101 s) to the last one.
        self.assertAlmostEqual(r["window"]["t0"], 102.0, delta=0.06)
        self.assertAlmostEqual(m["mean_speed"], SPEED, delta=2e-3)
        self.assertAlmostEqual(m["mean_cmd_vx"], SPEED, places=6)
        self.assertLess(abs(m["speed_error_rel"]), 0.01)
        self.assertLess(abs(m["mean_lateral_speed"]), 2e-3)
        self.assertAlmostEqual(m["heading_rms_deg"], math.degrees(HEADING_OFFSET), places=6)
        self.assertAlmostEqual(m["heading_drift_deg"], 0.0, places=6)
        # A 4 Hz sinusoid about a moving mean over the 0.5 s period: ripple RMS = A / sqrt(2), p2p = 2 A.
        self.assertAlmostEqual(m["force_ripple_rms"], FORCE_AMP / math.sqrt(2.0), delta=0.02)
        self.assertAlmostEqual(m["force_ripple_p2p"], 2 * FORCE_AMP, delta=0.1)  # 75 Hz samples miss the peaks
        self.assertAlmostEqual(m["force_mean"], FORCE_MEAN, delta=0.05)
        self.assertAlmostEqual(m["cmd_ripple_rms"], 0.0, places=9)
        self.assertAlmostEqual(m["control_rate"], 300.0, delta=0.5)
        self.assertEqual(m["unanswered_cycles"], 2)  # cycles 1000 and 1500 lie in the window, 2000 after it
        self.assertEqual(m["missed_deadlines_reported"], 3)
        self.assertEqual(m["falls"], 1)
        self.assertAlmostEqual(m["attitude_yaw_rms_deg"], 0.0, places=6)
        self.assertAlmostEqual(m["foot_tracking_rms_fr"], 0.0, places=9)  # targets = FK of the zero pose
        for png in ("speed.png", "heading.png", "force_speed.png", "foot_fr.png", "gait_phases.png",
                    "attitude_error.png"):
            self.assertIn(png, r["plots"])
            self.assertGreater(os.path.getsize(os.path.join(out, png)), 1000)
        with open(os.path.join(out, "report.html")) as f:
            html = f.read()
        self.assertIn("mean_speed", html)
        self.assertIn("foot_fr.png", html)
        self.assertIn("follower_command", r["unavailable"])  # no /assist/cmd_vel in this bag

    def test_bag_lacking_topics(self):
        bag = os.path.join(self.dir, "lacking.bag")
        write_bag(bag, duration=3.0, topics={"/joint_states", "/cmd_vel"})
        out = os.path.join(self.dir, "lacking")
        rc, so, se = analyze(bag, out)
        self.assertEqual(rc, 0, se)
        self.assertNotIn("Traceback", se)
        with open(os.path.join(out, "metrics.json")) as f:
            r = json.load(f)
        m, un = r["metrics"], r["unavailable"]
        self.assertAlmostEqual(m["control_rate"], 300.0, delta=0.5)
        for name in ("mean_speed", "heading_rms_deg", "force_ripple_rms", "falls", "attitude_yaw_rms_deg",
                     "unanswered_cycles"):
            self.assertIsNone(m[name], name)
            self.assertIn(name, un)
        self.assertIn("/sim/ground_truth", un["mean_speed"])
        self.assertIn("/gait/state", un["heading_rms_deg"])
        self.assertIn("/loadcell/force", r["topics_missing"])
        self.assertIn("not available", so)

    def analyzed(self, bag, name):
        """analyze_trial BAG --out DIR/name: exit 0, and metrics.json."""
        out = os.path.join(self.dir, name)
        rc, so, se = analyze(bag, out)
        self.assertEqual(rc, 0, se)
        with open(os.path.join(out, "metrics.json")) as f:
            return json.load(f)

    def test_stamped_commands(self):
        # A lockstep trial has only /cmd_vel_stamped (the trial driver's profile or the mux in stamped mode).
        bag = os.path.join(self.dir, "stamped.bag")
        write_bag(bag, duration=4.0, topics={"/joint_states", "/sim/ground_truth", "/cmd_vel_stamped"})
        r = self.analyzed(bag, "stamped")
        self.assertAlmostEqual(r["metrics"]["mean_cmd_vx"], SPEED, places=6)
        self.assertIsNotNone(r["metrics"]["speed_error"])
        self.assertIn("/cmd_vel taken from /cmd_vel_stamped", r["notes"])
        self.assertNotIn("/cmd_vel", r["topics_missing"])

    def test_scheduled_profile(self):
        # Commands scheduled through gait/schedule_commands are on no topic: the trial driver's 'profile' event
        # gives them (from t0 + 1 s, SPEED), ahead of /gait/state's command after the gait's limits.
        bag = os.path.join(self.dir, "profile.bag")
        write_bag(bag, duration=4.0, topics={"/joint_states", "/sim/ground_truth"})
        with rosbag.Bag(bag, "a") as b:
            for t, event in ((100.0, {"event": "profile", "start": 101.0, "steps": [[3.0, SPEED, 0.0, 0.0]]}),
                             (104.0, {"event": "measure", "t0": 102.0, "t1": 103.9})):
                b.write("/trial/event", String(data=yaml.safe_dump(event)), rospy.Time.from_sec(t))
        r = self.analyzed(bag, "profile")
        self.assertAlmostEqual(r["metrics"]["mean_cmd_vx"], SPEED, places=6)
        self.assertIn("/cmd_vel taken from /trial/event (profile)", r["notes"])

    def test_truncated_bag(self):
        bag = os.path.join(self.dir, "truncated.bag")
        write_bag(bag, duration=3.0, topics={"/joint_states", "/sim/ground_truth", "/cmd_vel"},
                  chunk_threshold=32 * 1024)
        size = os.path.getsize(bag)
        with open(bag, "r+b") as f:
            f.truncate(size // 2)
        out = os.path.join(self.dir, "truncated")
        rc, so, se = analyze(bag, out)
        self.assertEqual(rc, 2)
        self.assertIn("unindexed", se)
        self.assertIn("rosbag reindex", se)
        self.assertNotIn("Traceback", se)
        # With --reindex a copy is recovered and what it holds is analysed.
        rc, so, se = analyze(bag, out, "--reindex")
        self.assertEqual(rc, 0, se)
        with open(os.path.join(out, "metrics.json")) as f:
            r = json.load(f)
        self.assertLess(r["bag"]["duration"], 2.5)  # about half of the 3 s
        self.assertAlmostEqual(r["metrics"]["control_rate"], 300.0, delta=0.5)

    def test_empty_and_garbage_files(self):
        empty = os.path.join(self.dir, "empty.bag")
        open(empty, "w").close()
        rc, _, se = analyze(empty, os.path.join(self.dir, "empty"))
        self.assertEqual(rc, 2)
        self.assertIn("empty", se)
        self.assertNotIn("Traceback", se)
        garbage = os.path.join(self.dir, "garbage.bag")
        with open(garbage, "wb") as f:
            f.write(b"#ROSBAG V2.0\n" + os.urandom(5000))
        rc, _, se = analyze(garbage, os.path.join(self.dir, "garbage"))
        self.assertEqual(rc, 2)
        self.assertNotIn("Traceback", se)
        rc, _, se = analyze(os.path.join(self.dir, "none.bag"), os.path.join(self.dir, "none"))
        self.assertEqual(rc, 2)
        self.assertIn("no such file", se)
        # A bag with no messages at all.
        nomsg = os.path.join(self.dir, "nomsg.bag")
        rosbag.Bag(nomsg, "w").close()
        rc, _, se = analyze(nomsg, os.path.join(self.dir, "nomsg"))
        self.assertEqual(rc, 2)
        self.assertIn("no messages", se)

    def test_metric_formulas(self):
        t = np.arange(0.0, 4.0, 0.01)
        # Constant speed 0.1 along a heading of 90 degrees while yawing at 0.2 rad/s around it.
        yaw = math.pi / 2 + 0.2 * t
        x = np.concatenate([[0.0], np.cumsum(0.1 * np.cos(yaw[:-1]) * 0.01)])
        y = np.concatenate([[0.0], np.cumsum(0.1 * np.sin(yaw[:-1]) * 0.01)])
        bv = metrics.body_velocity(t, x, y, yaw)
        self.assertAlmostEqual(bv["forward"], 0.1 * (len(t) - 1) * 0.01 / (t[-1] - t[0]), places=9)
        self.assertAlmostEqual(bv["lateral"], 0.0, places=9)
        self.assertAlmostEqual(bv["yaw_rate"], 0.2, places=9)
        self.assertIsNone(metrics.body_velocity(t[:1], x[:1], y[:1], yaw[:1]))
        self.assertEqual(metrics.falls([False, True, True, False, True]), 2)
        self.assertEqual(metrics.falls([True]), 1)
        self.assertEqual(metrics.unanswered_cycles([1, 2, 3, 4, 5], [2, 3, 5]), (1, 4))  # 1 is before commands
        self.assertAlmostEqual(float(metrics.wrap(math.pi + 0.1)), -math.pi + 0.1, places=12)
        self.assertAlmostEqual(float(metrics.wrap(-math.pi)), math.pi, places=12)
        np.testing.assert_allclose(metrics.hold([1.0, 2.0], [10.0, 20.0], [0.5, 1.0, 1.5, 3.0]), [0, 10, 10, 20])
        d = metrics.yaw_drift(t, 0.3 * t, [0.0], [0.2], 2.0)
        self.assertAlmostEqual(d["drift"], 0.1 * (t[-1] - t[0]), places=9)
        self.assertAlmostEqual(d["per_m"], d["drift"] / 2.0, places=12)

    def test_urdf_forward_kinematics(self):
        with open(os.path.join(rospkg.RosPack().get_path("quadruped_description"), "urdf", "quadruped.urdf")) as f:
            urdf = f.read()
        pos = np.zeros((2, 12))
        pos[1, JOINTS.index("fr_knee")] = -math.pi / 2  # shank horizontal, pointing forward (+x) from the knee
        feet = kinematics.foot_positions(urdf, "fr", JOINTS, pos)
        np.testing.assert_allclose(feet[0], [0.09, -0.09, -0.2], atol=1e-12)
        np.testing.assert_allclose(feet[1], [0.09 + 0.1, -0.09, -0.1], atol=1e-12)
        with self.assertRaises(kinematics.UrdfError):
            kinematics.foot_positions(urdf, "xx", JOINTS, pos)
        with self.assertRaises(kinematics.UrdfError):
            kinematics.foot_positions("<robot", "fr", JOINTS, pos)


if __name__ == "__main__":
    rostest.rosrun("quadruped_trials", "analyze_synthetic", AnalyzeSynthetic)
