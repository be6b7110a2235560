#!/usr/bin/env python3
"""rostest of command_mux with real topics in sim time driven by this test: priorities (teleop over
follower over demo), timeouts, the e-stop, mux/active."""
import threading
import time
import unittest

import rospy
import rostest
from geometry_msgs.msg import Twist
from rosgraph_msgs.msg import Clock
from std_msgs.msg import Bool, String


class CommandMuxNodeTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_command_mux_node")
        cls.lock = threading.Lock()
        cls.t = 500.0
        cls.out = []
        cls.active = None
        cls.clock_pub = rospy.Publisher("/clock", Clock, queue_size=10)
        cls.pubs = {name: rospy.Publisher(topic, Twist, queue_size=10)
                    for name, topic in [("teleop", "teleop/cmd_vel"), ("follower", "assist/cmd_vel"),
                                        ("demo", "demo/cmd_vel")]}
        cls.estop_pub = rospy.Publisher("estop", Bool, queue_size=1, latch=True)
        rospy.Subscriber("cmd_vel", Twist, cls.on_out)
        rospy.Subscriber("mux/active", String, cls.on_active)
        cls.tick(0.0)
        deadline = time.time() + 30.0
        while time.time() < deadline and (any(p.get_num_connections() == 0 for p in cls.pubs.values()) or
                                          cls.active is None):
            cls.tick(0.0)
            time.sleep(0.05)

    @classmethod
    def tick(cls, dt):
        cls.t += dt
        msg = Clock()
        msg.clock = rospy.Time.from_sec(cls.t)
        cls.clock_pub.publish(msg)

    @classmethod
    def on_out(cls, msg):
        with cls.lock:
            cls.out.append(msg.linear.x)

    @classmethod
    def on_active(cls, msg):
        cls.active = msg.data

    def run_for(self, seconds, senders):
        """Advance sim time in 20 ms steps, each sender publishing its vx every step."""
        for _ in range(int(round(seconds / 0.02))):
            self.tick(0.02)
            for name, vx in senders.items():
                t = Twist()
                t.linear.x = vx
                self.pubs[name].publish(t)
            time.sleep(0.01)
        time.sleep(0.2)

    def latest(self):
        with self.lock:
            return self.out[-1]

    def test_mux(self):
        self.assertEqual(self.active, "none")
        self.run_for(0.3, {"demo": 0.05})
        self.assertEqual(self.active, "demo")
        self.assertEqual(self.latest(), 0.05)
        self.run_for(0.3, {"demo": 0.05, "follower": 0.15})
        self.assertEqual(self.active, "follower")
        self.assertEqual(self.latest(), 0.15)
        self.run_for(0.3, {"demo": 0.05, "follower": 0.15, "teleop": -0.1})
        self.assertEqual(self.active, "teleop")
        self.assertEqual(self.latest(), -0.1)
        # teleop stops: after its 0.5 s timeout the follower wins again.
        self.run_for(0.3, {"demo": 0.05, "follower": 0.15})
        self.assertEqual(self.active, "teleop")
        self.run_for(0.4, {"demo": 0.05, "follower": 0.15})
        self.assertEqual(self.active, "follower")
        self.assertEqual(self.latest(), 0.15)
        # Everyone stops: none, and zeros from the idle timer.
        self.run_for(1.0, {})
        self.assertEqual(self.active, "none")
        self.assertEqual(self.latest(), 0.0)
        # E-stop: zero even with teleop publishing; released: teleop again.
        self.estop_pub.publish(Bool(data=True))
        time.sleep(0.3)
        self.run_for(0.4, {"teleop": 0.2})
        self.assertEqual(self.active, "estop")
        self.assertEqual(self.latest(), 0.0)
        self.estop_pub.publish(Bool(data=False))
        time.sleep(0.3)
        self.run_for(0.2, {"teleop": 0.2})
        self.assertEqual(self.active, "teleop")
        self.assertEqual(self.latest(), 0.2)


if __name__ == "__main__":
    rostest.rosrun("quadruped_assist", "command_mux_node", CommandMuxNodeTest)
