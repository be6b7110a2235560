#!/usr/bin/env python3
"""sim.launch demo:=true imu_from_truth:=true: the scripted demo drives the robot (it walks forward after
standing), and /imu/data is the simulator's true attitude relayed by ground_truth_to_imu (same stamp, same
orientation as /sim/ground_truth). Judged in sim time."""
import threading
import time
import unittest

import rospy
import rostest
from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry
from sensor_msgs.msg import Imu


class SimLaunchDemoTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_sim_launch_demo")
        cls.lock = threading.Lock()
        cls.truth = {}  # stamp ns -> Odometry
        cls.last_truth = None
        cls.imu = []
        cls.max_vx = 0.0
        cls.forward_start = None
        rospy.Subscriber("/sim/ground_truth", Odometry, cls.on_truth, queue_size=100)
        rospy.Subscriber("/imu/data", Imu, cls.on_imu, queue_size=100)
        rospy.Subscriber("/cmd_vel", Twist, cls.on_cmd, queue_size=10)

    @classmethod
    def on_truth(cls, msg):
        with cls.lock:
            cls.truth[msg.header.stamp.to_nsec()] = msg
            cls.last_truth = msg

    @classmethod
    def on_imu(cls, msg):
        with cls.lock:
            cls.imu.append(msg)

    @classmethod
    def on_cmd(cls, msg):
        if msg.linear.x > 0.1 and cls.forward_start is None and cls.last_truth is not None:
            cls.forward_start = cls.last_truth  # the demo's forward leg begins
        cls.max_vx = max(cls.max_vx, msg.linear.x)

    def wait_sim(self, t):
        end = time.time() + 300.0  # bounds a hung launch only
        while time.time() < end and (self.last_truth is None or self.last_truth.header.stamp.to_sec() < t):
            time.sleep(0.05)
        self.assertIsNotNone(self.last_truth)
        self.assertGreaterEqual(self.last_truth.header.stamp.to_sec(), t, "sim did not reach %.1f s" % t)
        return self.last_truth

    def test_demo_walks_and_imu_is_the_truth(self):
        # demo_walk: 3 s standing, then 6 s at 0.15 m/s forward.
        self.wait_sim(4.0)
        start = self.forward_start
        self.assertIsNotNone(start, "demo_walk sent no forward command")
        end = self.wait_sim(start.header.stamp.to_sec() + 5.0)
        self.assertGreaterEqual(self.max_vx, 0.15 - 1e-9)
        walked = end.pose.pose.position.x - start.pose.pose.position.x
        self.assertGreater(walked, 0.3, "walked %.3f m forward during the demo's forward leg" % walked)
        with self.lock:
            pairs = [(m, self.truth.get(m.header.stamp.to_nsec())) for m in self.imu]
        pairs = [(m, t) for m, t in pairs if t is not None]
        self.assertGreater(len(pairs), 100, "too few /imu/data samples matching a /sim/ground_truth stamp")
        for m, t in pairs:
            self.assertEqual(m.orientation, t.pose.pose.orientation)
            self.assertEqual(m.angular_velocity, t.twist.twist.angular)


if __name__ == "__main__":
    rostest.rosrun("quadruped_sim", "sim_launch_demo", SimLaunchDemoTest)
