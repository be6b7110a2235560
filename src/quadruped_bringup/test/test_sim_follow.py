#!/usr/bin/env python3
"""Simulator trial of force following: the walker human model pulls the handle at a constant speed;
the robot (force_follower -> command_mux -> gait) must follow it. Measured on /sim/ground_truth in sim
time; prints the figures.

Parameters (private):
  walker_speed  [m/s] the walker's speed (as given to sim_node)
  start_time    [s] sim time the walker starts
  settle        [s] after the start, before measuring (default 6)
  duration      [s] measured window (default 8)
  speed_tol     relative tolerance of the robot's mean forward speed (default 0.1)
"""
import math
import threading
import unittest

import rospy
import rostest
from geometry_msgs.msg import Twist, WrenchStamped
from nav_msgs.msg import Odometry
from quadruped_msgs.msg import GaitState
from std_msgs.msg import Bool, String


class SimFollow(unittest.TestCase):
    def setUp(self):
        self.lock = threading.Lock()
        self.truth = []  # (t, x, y)
        self.forces = []  # (t, fx)
        self.cmds = []  # (sim time of arrival, vx)
        self.active = set()
        self.fallen = False
        rospy.Subscriber("sim/ground_truth", Odometry, self.on_truth, queue_size=100)
        rospy.Subscriber("loadcell/force", WrenchStamped, self.on_force, queue_size=100)
        rospy.Subscriber("cmd_vel", Twist, self.on_cmd, queue_size=100)
        rospy.Subscriber("mux/active", String, self.on_active)
        rospy.Subscriber("sim/fallen", Bool, self.on_fallen)
        rospy.Subscriber("gait/state", GaitState, self.on_gait)
        self.mode_at_start = None
        self.start = rospy.get_param("~start_time")

    def on_truth(self, msg):
        p = msg.pose.pose.position
        with self.lock:
            self.truth.append((msg.header.stamp.to_sec(), p.x, p.y))

    def on_force(self, msg):
        with self.lock:
            self.forces.append((msg.header.stamp.to_sec(), msg.wrench.force.x))

    def on_cmd(self, msg):
        with self.lock:
            self.cmds.append((rospy.get_time(), msg.linear.x))

    def on_active(self, msg):
        self.active.add(msg.data)

    def on_gait(self, msg):
        if self.mode_at_start is None and msg.header.stamp.to_sec() >= self.start:
            self.mode_at_start = msg.mode

    def on_fallen(self, msg):
        self.fallen = self.fallen or msg.data

    def test_follow(self):
        v_walk = rospy.get_param("~walker_speed")
        start = rospy.get_param("~start_time")
        settle = rospy.get_param("~settle", 6.0)
        duration = rospy.get_param("~duration", 8.0)
        tol = rospy.get_param("~speed_tol", 0.1)
        t0, t1 = start + settle, start + settle + duration
        while not rospy.is_shutdown():
            with self.lock:
                if self.truth and self.truth[-1][0] >= t1:
                    break
            rospy.sleep(0.1)
        with self.lock:
            window = [s for s in self.truth if t0 <= s[0] <= t1]
            f_window = [f for t, f in self.forces if t0 <= t <= t1]
            c_window = [v for t, v in self.cmds if t0 <= t <= t1]
            vmax = max(v for _, v in self.cmds) if self.cmds else 0.0
        self.assertGreater(len(window), 100, "too few ground-truth samples in the window")
        a, b = window[0], window[-1]
        v = math.hypot(b[1] - a[1], b[2] - a[2]) / (b[0] - a[0])
        f_mean = sum(f_window) / len(f_window)
        f_std = math.sqrt(sum((f - f_mean) ** 2 for f in f_window) / len(f_window))
        c_mean = sum(c_window) / max(1, len(c_window))
        c_std = math.sqrt(sum((c - c_mean) ** 2 for c in c_window) / max(1, len(c_window)))
        print("sim_assist_walker: walker %.3f m/s, robot %.3f m/s (%.1f %%), push %.2f +- %.2f N (std), /cmd_vel vx "
              "%.4f +- %.4f m/s (std), max %.3f m/s, mux inputs seen %s" %
              (v_walk, v, 100.0 * (v / v_walk - 1.0), f_mean, f_std, c_mean, c_std, vmax, sorted(self.active)))
        self.assertIn(self.mode_at_start, ("standing", "walking"),
                      "the gait was not standing when the walker started (nodes up too late?)")
        self.assertFalse(self.fallen, "the robot fell")
        self.assertIn("follower", self.active)
        self.assertGreater(b[1] - a[1], 0.0, "the robot must move forward (+x)")
        self.assertAlmostEqual(v, v_walk, delta=tol * v_walk)
        # The push that drives it is eq. (12)'s gain on the dead-band-reduced force: about v/K_f + 1 N.
        self.assertGreater(f_mean, 1.0)
        self.assertLess(f_mean, 50.0)


if __name__ == "__main__":
    rospy.init_node("test_sim_follow")
    rostest.rosrun("quadruped_bringup", "sim_assist_walker", SimFollow)
