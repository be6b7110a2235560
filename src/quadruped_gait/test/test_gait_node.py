#!/usr/bin/env python3
"""rostest of gait_node's ROS interface, with this test as the joint source (perfect servos: the
measured joints are the nominal stance)."""
import math
import threading
import unittest

import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry
from quadruped_msgs.msg import FootTargets, GaitState
from sensor_msgs.msg import JointState
from std_srvs.srv import SetBool, Trigger


class GaitNodeTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_gait_node")
        stance = rospy.get_param("~nominal_stance")
        cls.names = sorted(stance.keys())
        cls.positions = [stance[n] for n in cls.names]
        cls.lock = threading.Lock()
        cls.targets = []  # (sent stamp, FootTargets)
        cls.state = None
        cls.odom = None
        cls.diag = []
        cls.sent = set()
        cls.cmd = None
        rospy.Subscriber("gait/foot_targets", FootTargets, cls.on_targets)
        rospy.Subscriber("gait/state", GaitState, cls.on_state)
        rospy.Subscriber("odom", Odometry, cls.on_odom)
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
            cls.js_pub.publish(msg)
            if cmd is not None:
                cls.cmd_pub.publish(cmd)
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
        cls.state = msg

    @classmethod
    def on_odom(cls, msg):
        cls.odom = msg

    @classmethod
    def on_diag(cls, msg):
        cls.diag.extend(msg.status)

    def set_cmd(self, vx, vy=0.0, wz=0.0):
        if vx is None:
            self.__class__.cmd = None
            return
        t = Twist()
        t.linear.x, t.linear.y, t.angular.z = vx, vy, wz
        self.__class__.cmd = t

    def wait_until(self, predicate, timeout):
        end = rospy.Time.now() + rospy.Duration(timeout)
        while rospy.Time.now() < end and not rospy.is_shutdown():
            if self.state is not None and predicate():
                return True
            rospy.sleep(0.02)
        return False

    def wait_mode(self, modes, timeout):
        return self.wait_until(lambda: self.state.mode in modes, timeout)

    def test_interface(self):
        self.assertTrue(self.wait_mode(["standing"], 20.0), "did not stand up: %s" % (self.state and self.state.mode))
        rospy.sleep(0.3)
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

        # Walk forward: legs swing, odometry advances.
        self.set_cmd(0.1)
        self.assertTrue(self.wait_mode(["walking"], 5.0))
        # The acceleration limit ramps the command up; how long that takes in wall time depends on how
        # fast the joint_states stream runs, so wait for the ramp rather than for a fixed time.
        self.assertTrue(self.wait_until(lambda: abs(self.state.cmd_vel.linear.x - 0.1) < 1e-6, 10.0),
                        "commanded speed never reached 0.1 m/s: %.4f" % self.state.cmd_vel.linear.x)
        rospy.sleep(1.0)
        with self.lock:
            recent = self.targets[-100:]
        self.assertTrue(any(not all(m.in_stance) for m in recent), "no leg ever in swing")
        self.assertGreater(self.odom.pose.pose.position.x, 0.05)
        self.assertEqual(self.odom.header.frame_id, "odom")
        self.assertAlmostEqual(self.state.cmd_vel.linear.x, 0.1, delta=1e-6)

        # Non-finite commands are rejected: the last valid one is held ...
        self.set_cmd(float("nan"))
        rospy.sleep(0.2)
        self.assertEqual(self.state.mode, "walking")
        self.assertAlmostEqual(self.state.cmd_vel.linear.x, 0.1, delta=1e-6)
        # ... and times out: stop, feet back to the nominal stance.
        self.assertTrue(self.wait_mode(["stopping", "standing"], 2.0))
        self.set_cmd(None)
        self.assertTrue(self.wait_mode(["standing"], 5.0))
        rospy.sleep(0.1)
        with self.lock:
            last = self.targets[-1]
        self.assertTrue(all(last.in_stance))
        for p in last.position:
            self.assertAlmostEqual(abs(p.x), 0.09, delta=1e-3)

        # Disabled walking ignores commands.
        enable = rospy.ServiceProxy("gait/enable_walking", SetBool)
        self.assertTrue(enable(False).success)
        self.set_cmd(0.1)
        rospy.sleep(1.0)
        self.assertEqual(self.state.mode, "standing")
        self.assertTrue(enable(True).success)
        self.assertTrue(self.wait_mode(["walking"], 3.0))
        self.set_cmd(None)
        self.assertTrue(self.wait_mode(["standing"], 5.0))

        # Sit down and stand up.
        sit = rospy.ServiceProxy("gait/sit_down", Trigger)
        stand = rospy.ServiceProxy("gait/stand_up", Trigger)
        self.assertTrue(sit().success)
        self.assertTrue(self.wait_mode(["sat"], 5.0))
        with self.lock:
            last = self.targets[-1]
        for p in last.position:
            self.assertAlmostEqual(p.z, -0.06, delta=1e-6)
        self.assertTrue(stand().success)
        self.assertTrue(self.wait_mode(["standing"], 5.0))

        # Diagnostics: the gait status and the rate check are published.
        names = set(s.name for s in self.diag)
        self.assertTrue(any("gait" in n for n in names), names)
        self.assertTrue(math.isfinite(self.odom.pose.pose.orientation.w))


if __name__ == "__main__":
    rostest.rosrun("quadruped_gait", "gait_node_interface", GaitNodeTest)
