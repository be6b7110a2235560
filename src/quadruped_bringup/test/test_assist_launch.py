#!/usr/bin/env python3
"""assist.launch (bridge:=false, require_button:=false): a push on /loadcell/force reaches /cmd_vel
through force_follower and command_mux (mux/active = follower); /estop true zeroes /cmd_vel."""
import threading
import time
import unittest

import rospy
import rostest
from geometry_msgs.msg import Twist, WrenchStamped
from std_msgs.msg import Bool, String


class AssistLaunchTest(unittest.TestCase):
    def setUp(self):
        rospy.init_node("test_assist_launch")
        self.lock = threading.Lock()
        self.cmd = None
        self.active = None
        rospy.Subscriber("cmd_vel", Twist, self.on_cmd)
        rospy.Subscriber("mux/active", String, self.on_active)
        self.force_pub = rospy.Publisher("loadcell/force", WrenchStamped, queue_size=10)
        self.estop_pub = rospy.Publisher("estop", Bool, queue_size=1, latch=True)

    def on_cmd(self, msg):
        with self.lock:
            self.cmd = msg

    def on_active(self, msg):
        self.active = msg.data

    def push(self, fx, seconds):
        end = time.time() + seconds
        while time.time() < end:
            msg = WrenchStamped()
            msg.header.stamp = rospy.Time.now()
            msg.header.frame_id = "loadcell_link"
            msg.wrench.force.x = fx
            self.force_pub.publish(msg)
            time.sleep(0.0125)

    def test_push_reaches_cmd_vel(self):
        deadline = time.time() + 20.0
        while time.time() < deadline and (self.force_pub.get_num_connections() == 0 or self.active is None):
            time.sleep(0.05)
        self.assertEqual(self.active, "none")
        self.push(0.0, 0.3)
        self.push(10.0, 2.0)
        self.assertEqual(self.active, "follower")
        self.assertAlmostEqual(self.cmd.linear.x, 0.18, delta=0.01)
        self.estop_pub.publish(Bool(data=True))
        self.push(10.0, 0.5)
        self.assertEqual(self.active, "estop")
        self.assertEqual(self.cmd.linear.x, 0.0)


if __name__ == "__main__":
    rostest.rosrun("quadruped_bringup", "assist_launch", AssistLaunchTest)
