#!/usr/bin/env python3
"""rostest of gait_node's ROS interface, with this test as the joint source (perfect servos: the
measured joints are the nominal stance) and no /imu/data (heading correction runs open loop).

Checks the README's promises: foot targets answering each /joint_states, walking and odometry values,
tf odom -> base_link, /gait/markers, rejected and timed-out /cmd_vel, services, dynamic_reconfigure,
the contents of /diagnostics, and that a missing parameter stops the node from starting."""
import math
import subprocess
import threading
import unittest

import dynamic_reconfigure.client
import rospy
import rostest
import yaml
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry
from quadruped_msgs.msg import FootTargets, GaitState
from sensor_msgs.msg import JointState
from std_srvs.srv import SetBool, Trigger
from tf2_msgs.msg import TFMessage
from visualization_msgs.msg import Marker, MarkerArray


class GaitNodeTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_gait_node")
        stance = rospy.get_param("~nominal_stance")
        cls.stance = stance
        cls.names = sorted(stance.keys())
        cls.positions = [stance[n] for n in cls.names]
        cls.lock = threading.Lock()
        cls.targets = []  # FootTargets, in arrival order
        cls.states = []   # GaitState, in arrival order
        cls.state = None
        cls.odoms = []
        cls.tfs = {}      # stamp -> odom -> base_link transform
        cls.markers = []
        cls.diag = []
        cls.sent = set()
        cls.cmd = None
        rospy.Subscriber("gait/foot_targets", FootTargets, cls.on_targets)
        rospy.Subscriber("gait/state", GaitState, cls.on_state)
        rospy.Subscriber("odom", Odometry, cls.on_odom)
        rospy.Subscriber("tf", TFMessage, cls.on_tf)
        rospy.Subscriber("gait/markers", MarkerArray, cls.on_markers)
        rospy.Subscriber("diagnostics", DiagnosticArray, cls.on_diag)
        cls.js_pub = rospy.Publisher("joint_states", JointState, queue_size=10)
        cls.cmd_pub = rospy.Publisher("cmd_vel", Twist, queue_size=10)
        cls.timer = rospy.Timer(rospy.Duration(0.01), cls.tick)

    @classmethod
    def tick(cls, _event):
        msg = JointState()
        msg.header.stamp = rospy.Time.now()
        msg.name = cls.names
        msg.position = cls.positions
        msg.velocity = [0.0] * len(cls.names)
        msg.effort = [0.0] * len(cls.names)
        with cls.lock:
            cls.sent.add(msg.header.stamp)
            cmd = cls.cmd
        try:
            if cmd is not None:
                cmd[1].append(rospy.Time.now())  # before sending: the node receives it later
                cls.cmd_pub.publish(cmd[0])
            cls.js_pub.publish(msg)
        except rospy.ROSException:
            pass  # the test is shutting down: the timer fired after its topics were closed

    @classmethod
    def tearDownClass(cls):
        cls.timer.shutdown()

    @classmethod
    def on_targets(cls, msg):
        with cls.lock:
            cls.targets.append(msg)

    @classmethod
    def on_state(cls, msg):
        with cls.lock:
            cls.states.append(msg)
        cls.state = msg

    @classmethod
    def on_odom(cls, msg):
        with cls.lock:
            cls.odoms.append(msg)

    @classmethod
    def on_tf(cls, msg):
        with cls.lock:
            for t in msg.transforms:
                if t.header.frame_id == "odom" and t.child_frame_id == "base_link":
                    cls.tfs[t.header.stamp] = t

    @classmethod
    def on_markers(cls, msg):
        with cls.lock:
            cls.markers.append(msg)

    @classmethod
    def on_diag(cls, msg):
        with cls.lock:
            cls.diag.extend(msg.status)

    def set_cmd(self, vx, vy=0.0, wz=0.0):
        """Publish this command with every /joint_states from now on; returns the list of send times."""
        with self.lock:
            if vx is None:
                self.__class__.cmd = None
                return None
            t = Twist()
            t.linear.x, t.linear.y, t.angular.z = vx, vy, wz
            self.__class__.cmd = (t, [])
            return self.__class__.cmd[1]

    def wait_until(self, predicate, timeout):
        end = rospy.Time.now() + rospy.Duration(timeout)
        while rospy.Time.now() < end and not rospy.is_shutdown():
            if self.state is not None and predicate():
                return True
            rospy.sleep(0.02)
        return False

    def wait_mode(self, modes, timeout):
        return self.wait_until(lambda: self.state.mode in modes, timeout)

    def last_target(self):
        with self.lock:
            return self.targets[-1]

    def diag_status(self, suffix, since):
        """The newest status whose name ends with `suffix`, published after index `since` of self.diag."""
        with self.lock:
            for s in reversed(self.diag[since:]):
                if s.name.endswith(suffix):
                    return s
        return None

    def wait_diag(self, suffix, predicate, timeout):
        """Wait for a status (name ending in `suffix`) that satisfies predicate(status, values)."""
        with self.lock:
            since = len(self.diag)
        end = rospy.Time.now() + rospy.Duration(timeout)
        last = None
        while rospy.Time.now() < end and not rospy.is_shutdown():
            s = self.diag_status(suffix, since)
            if s is not None:
                last = s
                if predicate(s, {kv.key: kv.value for kv in s.values}):
                    return s
            rospy.sleep(0.05)
        self.fail("no %s status matching; last: %s" % (suffix, last))

    def test_1_interface(self):
        self.assertTrue(self.wait_mode(["standing"], 20.0), "did not stand up: %s" % (self.state and self.state.mode))
        self.wait_until(lambda: len(self.targets) > 20, 5.0)
        with self.lock:
            last = self.targets[-1]
            self.assertTrue(all(m.header.stamp in self.sent for m in self.targets[-20:]),
                            "foot targets must carry the stamps of the /joint_states they answer")
        self.assertEqual(list(last.name), ["fr", "fl", "br", "bl"])
        self.assertEqual(last.header.frame_id, "base_link")
        self.assertTrue(all(last.in_stance))
        for name, p in zip(last.name, last.position):
            self.assertAlmostEqual(abs(p.x), 0.09, delta=1e-3, msg=name)
            self.assertAlmostEqual(abs(p.y), 0.09, delta=1e-3, msg=name)
            self.assertAlmostEqual(p.z, -0.14, delta=1e-6, msg=name)
        self.assertGreater(last.position[0].x, 0.0)  # fr is front right
        self.assertLess(last.position[0].y, 0.0)
        self.assertEqual(self.state.gait, "trot")
        self.assertAlmostEqual(self.state.period, 0.5)

        # Diagnostics while standing: the mode, no rejected command, the rate window of ~control_period.
        self.wait_diag(": gait", lambda s, v: v.get("mode") == "standing" and s.level == DiagnosticStatus.OK, 5.0)
        rate = self.wait_diag("joint_states answered", lambda s, v: "Events in window" in v, 5.0)
        values = {kv.key: kv.value for kv in rate.values}
        # 1 / control_period +-20 %, which diagnostic_updater widens by the node's 10 % tolerance.
        expected = 1.0 / rospy.get_param("/gait_node/control_period")
        self.assertAlmostEqual(float(values["Minimum acceptable frequency (Hz)"]), 0.8 * 0.9 * expected, delta=1e-3)
        self.assertAlmostEqual(float(values["Maximum acceptable frequency (Hz)"]), 1.2 * 1.1 * expected, delta=1e-3)
        self.assertGreater(int(values["Events in window"]), 0)

        # Walk forward: legs swing, odometry advances.
        with self.lock:
            odom_start = len(self.odoms)
        self.set_cmd(0.1)
        self.assertTrue(self.wait_mode(["walking"], 5.0))
        # The acceleration limit ramps the command up; how long that takes in wall time depends on how
        # fast the joint_states stream runs, so wait for the ramp rather than for a fixed time.
        self.assertTrue(self.wait_until(lambda: abs(self.state.cmd_vel.linear.x - 0.1) < 1e-6, 10.0),
                        "commanded speed never reached 0.1 m/s: %.4f" % self.state.cmd_vel.linear.x)
        with self.lock:
            steady_from = len(self.odoms)
        self.assertTrue(self.wait_until(lambda: len(self.odoms) > steady_from + 60, 10.0))
        with self.lock:
            recent = self.targets[-100:]
            odoms = list(self.odoms[odom_start:])
            steady = list(self.odoms[steady_from:])
        self.assertTrue(any(not all(m.in_stance) for m in recent), "no leg ever in swing")

        # Odometry values: commanded-velocity dead reckoning. No IMU: yaw stays 0, so between two
        # messages at the steady 0.1 m/s x grows by exactly 0.1 dt and y stays 0.
        self.assertEqual(steady[-1].header.frame_id, "odom")
        self.assertEqual(steady[-1].child_frame_id, "base_link")
        for a, b in zip(steady, steady[1:]):
            dt = (b.header.stamp - a.header.stamp).to_sec()
            self.assertAlmostEqual(b.twist.twist.linear.x, 0.1, delta=1e-9)
            self.assertAlmostEqual(b.pose.pose.position.x - a.pose.pose.position.x, 0.1 * dt, delta=1e-9)
            self.assertAlmostEqual(b.pose.pose.position.y, 0.0, delta=1e-12)
            self.assertAlmostEqual(b.pose.pose.orientation.w, 1.0, delta=1e-12)
            self.assertAlmostEqual(b.pose.pose.orientation.z, 0.0, delta=1e-12)
        # From standing: x is the integral of the commanded speed over the stamps (ramp included).
        x = odoms[0].pose.pose.position.x
        for a, b in zip(odoms, odoms[1:]):
            x += b.twist.twist.linear.x * (b.header.stamp - a.header.stamp).to_sec()
        self.assertAlmostEqual(odoms[-1].pose.pose.position.x, x, delta=1e-6)
        self.assertGreater(odoms[-1].pose.pose.position.x, odoms[0].pose.pose.position.x + 0.05)

        # tf odom -> base_link: the same pose as /odom, at the same stamps.
        with self.lock:
            tfs = dict(self.tfs)
        matched = [o for o in steady if o.header.stamp in tfs]
        self.assertGreater(len(matched), 10, "no odom -> base_link transforms with the /odom stamps")
        for o in matched:
            t = tfs[o.header.stamp].transform
            self.assertAlmostEqual(t.translation.x, o.pose.pose.position.x, delta=1e-12)
            self.assertAlmostEqual(t.translation.y, o.pose.pose.position.y, delta=1e-12)
            self.assertAlmostEqual(t.rotation.w, o.pose.pose.orientation.w, delta=1e-12)
            self.assertAlmostEqual(t.rotation.z, o.pose.pose.orientation.z, delta=1e-12)

        # /gait/markers (throttled to marker_rate): the foot targets of that cycle, swing paths.
        self.assertTrue(self.wait_until(lambda: len(self.markers) > 3, 5.0), "no /gait/markers")
        with self.lock:
            by_stamp = {m.header.stamp: m for m in self.targets}
            arrays = list(self.markers)
        checked = 0
        swing_paths = 0
        for a in arrays:
            feet = [m for m in a.markers if m.ns == "foot_targets"]
            self.assertEqual(len(feet), 1)
            f = feet[0]
            self.assertEqual(f.type, Marker.SPHERE_LIST)
            self.assertEqual(f.header.frame_id, "base_link")
            swing_paths += sum(1 for m in a.markers if m.ns == "swing_paths" and m.action == Marker.ADD
                               and len(m.points) > 2)
            t = by_stamp.get(f.header.stamp)
            if t is None:
                continue
            checked += 1
            for p, q in zip(f.points, t.position):
                self.assertAlmostEqual(p.x, q.x, delta=1e-12)
                self.assertAlmostEqual(p.z, q.z, delta=1e-12)
        self.assertGreater(checked, 0, "no marker array matched a foot-target stamp")
        self.assertGreater(swing_paths, 0, "no swing path drawn while walking")

        # Walking without /imu/data: diagnostics warn (heading correction open loop) and say the mode.
        self.wait_diag(": gait", lambda s, v: s.level == DiagnosticStatus.WARN and "imu" in s.message.lower()
                       and v.get("mode") == "walking", 5.0)

        # A non-finite command is rejected: the last valid one is held until it times out, so the
        # robot stops no earlier than cmd_timeout after the last valid command was sent.
        cmd_timeout = rospy.get_param("/gait_node/cmd_timeout")
        with self.lock:
            valid_sent = self.cmd[1]
            states_from = len(self.states)
        self.set_cmd(float("nan"))
        self.assertTrue(self.wait_mode(["stopping", "standing"], 10.0))
        last_valid = valid_sent[-1]  # final by now
        with self.lock:
            after = self.states[states_from:]
        first_stop = next(s for s in after if s.mode != "walking")
        self.assertGreaterEqual((first_stop.header.stamp - last_valid).to_sec(), cmd_timeout)
        for s in after:
            if s.mode == "walking":
                self.assertAlmostEqual(s.cmd_vel.linear.x, 0.1, delta=1e-6)  # held, never NaN
        self.wait_diag(": gait", lambda s, v: int(v.get("rejected cmd_vel", "0")) > 0, 5.0)
        self.set_cmd(None)
        self.assertTrue(self.wait_mode(["standing"], 5.0))
        self.wait_until(lambda: all(self.last_target().in_stance), 2.0)
        for p in self.last_target().position:
            self.assertAlmostEqual(abs(p.x), 0.09, delta=1e-3)

        # Disabled walking ignores commands.
        enable = rospy.ServiceProxy("gait/enable_walking", SetBool)
        self.assertTrue(enable(False).success)
        with self.lock:
            states_from = len(self.states)
        sent = self.set_cmd(0.1)
        self.wait_diag(": gait", lambda s, v: v.get("walking enabled") == "False", 5.0)
        self.assertTrue(self.wait_until(lambda: len(sent) > 50, 5.0))
        with self.lock:
            self.assertTrue(all(s.mode == "standing" for s in self.states[states_from:]))
        self.assertTrue(enable(True).success)
        self.assertTrue(self.wait_mode(["walking"], 3.0))
        self.set_cmd(None)
        self.assertTrue(self.wait_mode(["standing"], 5.0))

        # Sit down and stand up.
        sit = rospy.ServiceProxy("gait/sit_down", Trigger)
        stand = rospy.ServiceProxy("gait/stand_up", Trigger)
        self.assertTrue(sit().success)
        self.assertTrue(self.wait_mode(["sat"], 5.0))
        self.wait_diag(": gait", lambda s, v: v.get("mode") == "sat", 5.0)
        for p in self.last_target().position:
            self.assertAlmostEqual(p.z, -0.06, delta=1e-6)
        self.assertTrue(stand().success)
        self.assertTrue(self.wait_mode(["standing"], 5.0))

    def test_2_dynamic_reconfigure(self):
        self.assertTrue(self.wait_mode(["standing"], 20.0))
        # Seeded with the YAML's values (the .cfg defaults are different on purpose).
        with open(rospy.get_param("~gait_config")) as f:
            yaml_values = yaml.safe_load(f)
        client = dynamic_reconfigure.client.Client("gait_node", timeout=10.0)
        config = client.get_configuration(timeout=10.0)
        for key in ("period", "step_height", "body_height", "heading_gain"):
            self.assertAlmostEqual(config[key], yaml_values[key], msg=key)
        self.assertAlmostEqual(config["duty_factor"], yaml_values["gaits"][yaml_values["gait"]]["duty_factor"])

        # Body height: the stance feet move to -(h - r), ramped.
        client.update_configuration({"body_height": 0.16})
        self.assertTrue(self.wait_until(lambda: abs(self.last_target().position[0].z + 0.15) < 1e-6, 10.0),
                        "body_height 0.16 did not lower the feet to z = -0.15: %.4f"
                        % self.last_target().position[0].z)
        # Period and duty factor: reported by /gait/state (they apply at the next cycle boundary).
        client.update_configuration({"period": 0.6, "duty_factor": 0.65, "body_height": 0.15})
        self.assertTrue(self.wait_until(lambda: abs(self.state.period - 0.6) < 1e-9
                                        and abs(self.state.duty_factor - 0.65) < 1e-9, 10.0),
                        "period/duty factor not applied: %.3f %.3f" % (self.state.period, self.state.duty_factor))
        self.assertTrue(self.wait_until(lambda: abs(self.last_target().position[0].z + 0.14) < 1e-6, 10.0))
        client.update_configuration({"period": yaml_values["period"], "duty_factor": config["duty_factor"]})
        self.assertTrue(self.wait_until(lambda: abs(self.state.period - yaml_values["period"]) < 1e-9, 10.0))

    def test_3_missing_parameter_refuses_to_start(self):
        # A second gait_node with gait.yaml minus one required parameter: it must exit non-zero and
        # name the parameter, not start with a default.
        name = "gait_missing_param"
        with open(rospy.get_param("~gait_config")) as f:
            params = yaml.safe_load(f)
        del params["heading_gain"]
        params["nominal_stance"] = self.stance
        rospy.set_param("/" + name, params)
        proc = subprocess.run(["rosrun", "quadruped_gait", "gait_node", "__name:=" + name],
                              stdout=subprocess.PIPE, stderr=subprocess.STDOUT, timeout=60)
        output = proc.stdout.decode(errors="replace")
        self.assertNotEqual(proc.returncode, 0, output)
        self.assertIn("heading_gain", output)
        self.assertIn("missing", output)

    def test_4_touchdown_search_beyond_reach_refuses_to_start(self):
        # Touchdown detection on with a search depth the legs cannot reach: the node must exit and say which
        # parameter (the trials start it with gait.yaml's 0.03 m: the accepted case).
        name = "gait_touchdown_reach"
        with open(rospy.get_param("~gait_config")) as f:
            params = yaml.safe_load(f)
        params["touchdown"]["enable"] = True
        params["touchdown"]["max_extra_reach"] = 0.5
        params["nominal_stance"] = self.stance
        rospy.set_param("/" + name, params)
        proc = subprocess.run(["rosrun", "quadruped_gait", "gait_node", "__name:=" + name],
                              stdout=subprocess.PIPE, stderr=subprocess.STDOUT, timeout=60)
        output = proc.stdout.decode(errors="replace")
        self.assertNotEqual(proc.returncode, 0, output)
        self.assertIn("touchdown/max_extra_reach", output)
        self.assertIn("out of the leg's reach", output)


if __name__ == "__main__":
    rostest.rosrun("quadruped_gait", "gait_node_interface", GaitNodeTest)
