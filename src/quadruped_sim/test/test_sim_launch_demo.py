#!/usr/bin/env python3
"""sim.launch demo:=true imu_from_truth:=true: the scripted demo drives the robot (it ends far from where it
started), and /imu/data is the simulator's true attitude relayed by ground_truth_to_imu (same stamp, same
orientation as /sim/ground_truth). Judged in sim time."""
import math
import threading
import time
import unittest

import rospy
import rostest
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
        rospy.Subscriber("/sim/ground_truth", Odometry, cls.on_truth, queue_size=100)
        rospy.Subscriber("/imu/data", Imu, cls.on_imu, queue_size=100)

    @classmethod
    def on_truth(cls, msg):
        with cls.lock:
            cls.truth[msg.header.stamp.to_nsec()] = msg
            cls.last_truth = msg

    @classmethod
    def on_imu(cls, msg):
        with cls.lock:
            cls.imu.append(msg)

    def wait_sim(self, t):
        end = time.time() + 300.0  # bounds a hung launch only
        while time.time() < end and (self.last_truth is None or self.last_truth.header.stamp.to_sec() < t):
            time.sleep(0.05)
        self.assertIsNotNone(self.last_truth)
        self.assertGreaterEqual(self.last_truth.header.stamp.to_sec(), t, "sim did not reach %.1f s" % t)
        return self.last_truth

    def moved(self):
        p = self.last_truth.pose.pose.position if self.last_truth is not None else None
        return math.hypot(p.x, p.y) if p is not None else 0.0

    def test_demo_walks_and_imu_is_the_truth(self):
        # demo_walk's script lasts 28 s of sim time from when demo_walk has the stack (on a loaded machine the
        # uncapped sim may be 30 s on by then): the robot walks away from where it started (0.9 m forward, a left
        # turn, sideways, back, a right turn end about 0.2 m from the start; without the demo it stays within a
        # few mm), then stands.
        end = time.time() + 300.0  # bounds a hung launch only
        while time.time() < end and self.moved() <= 0.1:
            time.sleep(0.05)
        self.assertGreater(self.moved(), 0.1, "the demo moved the robot only %.3f m" % self.moved())
        end = self.wait_sim(self.last_truth.header.stamp.to_sec() + 30.0)  # the script is over
        self.assertGreater(end.pose.pose.position.z, 0.1, "the robot is not standing after the demo")
        self.assertGreater(self.moved(), 0.1, "the robot is back where it started (%.3f m)" % self.moved())
        with self.lock:
            pairs = [(m, self.truth.get(m.header.stamp.to_nsec())) for m in self.imu]
        pairs = [(m, t) for m, t in pairs if t is not None]
        # Under CPU load this node drops most of both 303 Hz streams: a few matching stamps suffice, every one equal.
        self.assertGreater(len(pairs), 10, "too few /imu/data samples matching a /sim/ground_truth stamp")
        for m, t in pairs:
            self.assertEqual(m.orientation, t.pose.pose.orientation)
            self.assertEqual(m.angular_velocity, t.twist.twist.angular)


if __name__ == "__main__":
    rostest.rosrun("quadruped_sim", "sim_launch_demo", SimLaunchDemoTest)
