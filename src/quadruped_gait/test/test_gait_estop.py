#!/usr/bin/env python3
"""rostest of gait_node's /estop (std_msgs/Bool, latched): true zeroes the command and stops walking
even while /cmd_vel keeps coming; the robot stays stopped until /estop is false. This test is the
joint source (perfect servos: the measured joints are the nominal stance)."""
import threading
import unittest

import rospy
import rostest
from geometry_msgs.msg import Twist
from quadruped_msgs.msg import GaitState
from sensor_msgs.msg import JointState
from std_msgs.msg import Bool


class GaitEstopTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_gait_estop")
        stance = rospy.get_param("~nominal_stance")
        cls.names = sorted(stance.keys())
        cls.positions = [stance[n] for n in cls.names]
        cls.lock = threading.Lock()
        cls.state = None
        cls.cmd = None
        rospy.Subscriber("gait/state", GaitState, cls.on_state)
        cls.js_pub = rospy.Publisher("joint_states", JointState, queue_size=10)
        cls.cmd_pub = rospy.Publisher("cmd_vel", Twist, queue_size=10)
        cls.estop_pub = rospy.Publisher("estop", Bool, queue_size=1, latch=True)
        cls.timer = rospy.Timer(rospy.Duration(0.01), cls.tick)

    @classmethod
    def tearDownClass(cls):
        cls.timer.shutdown()

    @classmethod
    def tick(cls, _event):
        msg = JointState()
        msg.header.stamp = rospy.Time.now()
        msg.name = cls.names
        msg.position = cls.positions
        with cls.lock:
            cmd = cls.cmd
        try:
            cls.js_pub.publish(msg)
            if cmd is not None:
                cls.cmd_pub.publish(cmd)
        except rospy.ROSException:
            pass  # shutting down: the timer fired after the topics were closed

    @classmethod
    def on_state(cls, msg):
        cls.state = msg

    def wait_until(self, predicate, timeout):
        end = rospy.Time.now() + rospy.Duration(timeout)
        while rospy.Time.now() < end and not rospy.is_shutdown():
            if self.state is not None and predicate():
                return True
            rospy.sleep(0.02)
        return False

    def test_estop_stops_and_holds(self):
        self.assertTrue(self.wait_until(lambda: self.state.mode == "standing", 20.0))
        cmd = Twist()
        cmd.linear.x = 0.1
        with self.lock:
            self.__class__.cmd = cmd
        self.assertTrue(self.wait_until(lambda: abs(self.state.cmd_vel.linear.x - 0.1) < 1e-6, 10.0))

        self.estop_pub.publish(Bool(data=True))
        self.assertTrue(self.wait_until(lambda: self.state.mode == "standing", 5.0),
                        "did not stop on /estop: %s" % self.state.mode)
        self.assertEqual(self.state.cmd_vel.linear.x, 0.0)
        # /cmd_vel keeps arriving: still stopped a second later.
        rospy.sleep(1.0)
        self.assertEqual(self.state.mode, "standing")
        self.assertEqual(self.state.cmd_vel.linear.x, 0.0)

        self.estop_pub.publish(Bool(data=False))
        self.assertTrue(self.wait_until(lambda: self.state.mode == "walking", 5.0),
                        "did not walk again after /estop false: %s" % self.state.mode)
        with self.lock:
            self.__class__.cmd = None
        self.assertTrue(self.wait_until(lambda: self.state.mode == "standing", 5.0))


if __name__ == "__main__":
    rostest.rosrun("quadruped_gait", "gait_estop", GaitEstopTest)
