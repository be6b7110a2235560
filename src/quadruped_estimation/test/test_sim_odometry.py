#!/usr/bin/env python3
"""Simulator trial of the odometry: walk with a constant command and compare /odom_legs (leg odometry) and
/odom (gait_node's commanded-velocity odometry) with /sim/ground_truth.

The trial is reproducible (quadruped_gait README "Identical runs"): quadruped_gait.trial restarts the
simulator (/sim/reset: sim, attitude filter, gait and leg odometry start over at t = 0) and sends the
command as a stamped profile that takes effect at defined cycles; the leg odometry takes each joint sample
with its own IMU sample and gait state, so two runs print the same figures.

Both estimates are compared over the walk (from the first command to the end): the displacement each one
reports, turned by its heading offset to the truth at the start, against the true displacement.
  drift = |R(yaw_true0 - yaw_est0) (p_est1 - p_est0) - (p_true1 - p_true0)|   (planar; 3-D printed too)
  ratio = drift / distance walked (true planar path length)
Parameters (private): vx, wz [m/s, rad/s]; duration [s] of walking; max_drift_ratio (leg odometry);
max_heading_error [rad] (leg odometry); start [s] sim time of the first command after the reset (default 3:
stand-up 1.5 s, then standing).
Prints RESULT lines (in the test log) and asserts on the leg odometry only.
"""
import bisect
import math
import threading
import unittest

import rospy
import rostest
from nav_msgs.msg import Odometry
from std_msgs.msg import Bool
from diagnostic_msgs.msg import DiagnosticArray
from quadruped_gait.trial import TrialDriver


def yaw_of(q):
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


def wrap(a):
    return math.atan2(math.sin(a), math.cos(a))


class Track:
    """Time-ordered (t, x, y, z, yaw) samples of one Odometry topic."""

    def __init__(self):
        self.t = []
        self.s = []
        self.last = None  # the last message
        self.lock = threading.Lock()

    def add(self, msg):
        p = msg.pose.pose
        with self.lock:
            if self.t and msg.header.stamp.to_sec() < self.t[-1]:
                self.t, self.s = [], []  # time went back (/sim/reset): the old timeline is of no use
            self.last = msg
            self.t.append(msg.header.stamp.to_sec())
            self.s.append((p.position.x, p.position.y, p.position.z, yaw_of(p.orientation)))

    def at(self, t):
        with self.lock:
            i = bisect.bisect_left(self.t, t)
            if not self.t:
                return None
            i = min(max(i, 0), len(self.t) - 1)
            if i > 0 and abs(self.t[i - 1] - t) < abs(self.t[i] - t):
                i -= 1
            return self.t[i], self.s[i]

    def between(self, t0, t1):
        with self.lock:
            return [s for t, s in zip(self.t, self.s) if t0 <= t <= t1]


class SimOdometry(unittest.TestCase):
    def setUp(self):
        self.truth, self.legs, self.command = Track(), Track(), Track()
        self.fallen = False
        # One subscriber per topic: rospy shares one queue between the subscribers of a topic in a process,
        # and a short one would drop samples when the callbacks fall behind the lockstep loop.
        rospy.Subscriber("sim/ground_truth", Odometry, self.truth.add, queue_size=100000, tcp_nodelay=True)
        rospy.Subscriber("odom_legs", Odometry, self.legs.add, queue_size=100000, tcp_nodelay=True)
        rospy.Subscriber("odom", Odometry, self.command.add, queue_size=100000, tcp_nodelay=True)
        rospy.Subscriber("sim/fallen", Bool, self.on_fallen)
        self.driver = TrialDriver()
        self.diag = {}
        rospy.Subscriber("diagnostics", DiagnosticArray, self.on_diag, queue_size=20)

    def on_diag(self, msg):
        for s in msg.status:
            if s.name.endswith("leg odometry"):
                self.diag = {kv.key: kv.value for kv in s.values}

    def on_fallen(self, msg):
        self.fallen = self.fallen or msg.data

    def drift(self, track, t0, t1, name):
        a, b = track.at(t0), track.at(t1)
        ta, tb = self.truth.at(t0), self.truth.at(t1)
        self.assertIsNotNone(a, "no %s received" % name)
        self.assertLess(abs(a[0] - t0), 0.02, "%s: no sample near the start" % name)
        self.assertLess(abs(b[0] - t1), 0.02, "%s: no sample near the end" % name)
        (x0, y0, z0, yaw0), (x1, y1, z1, yaw1) = a[1], b[1]
        (X0, Y0, Z0, YAW0), (X1, Y1, Z1, YAW1) = ta[1], tb[1]
        d = YAW0 - yaw0
        ex, ey = x1 - x0, y1 - y0
        rx, ry = math.cos(d) * ex - math.sin(d) * ey, math.sin(d) * ex + math.cos(d) * ey
        planar = math.hypot(rx - (X1 - X0), ry - (Y1 - Y0))
        full = math.sqrt(planar ** 2 + ((z1 - z0) - (Z1 - Z0)) ** 2)
        heading = abs(wrap((yaw1 - yaw0) - (YAW1 - YAW0)))
        # Error along and across the true start heading (scale error vs sideways error).
        ux, uy = math.cos(YAW0), math.sin(YAW0)
        ex, ey = rx - (X1 - X0), ry - (Y1 - Y0)
        self.components = (ux * ex + uy * ey, -uy * ex + ux * ey, (z1 - z0) - (Z1 - Z0))
        return planar, full, heading

    def test_odometry(self):
        vx = rospy.get_param("~vx", 0.0)
        wz = rospy.get_param("~wz", 0.0)
        duration = rospy.get_param("~duration", 8.0)
        max_ratio = rospy.get_param("~max_drift_ratio")
        max_heading = rospy.get_param("~max_heading_error", 0.05)
        start = rospy.get_param("~start", 3.0)

        d = self.driver
        d.wait_for_stack()
        t0 = start
        t1 = d.start_trial([(duration, vx, 0.0, wz)], start)
        self.fallen = False  # (the latched /sim/fallen of the reset has arrived: it precedes t = 0.1 s)
        d.wait_until(t1 + 0.05)
        # /clock runs ahead of the subscribers, and the estimators beside the lockstep loop may lag it.
        d.wait_for(lambda: all(tr.t and tr.t[-1] >= t1 for tr in (self.truth, self.legs, self.command)),
                   "ground truth and both odometries up to t = %.3f s" % t1)

        path = self.truth.between(t0, t1)
        self.assertGreater(len(path), 100, "no ground truth received")
        dist = sum(math.hypot(b[0] - a[0], b[1] - a[1]) for a, b in zip(path, path[1:]))
        climb = path[-1][2] - path[0][2]
        figures = {}
        for name, track in (("legs", self.legs), ("command", self.command)):
            planar, full, heading = self.drift(track, t0, t1, name)
            figures[name] = (planar, full, heading)
            print("RESULT %s odometry=%s vx=%.3f wz=%.3f t=%.2f distance=%.4f climb=%.4f drift=%.4f ratio=%.4f "
                  "drift3d=%.4f ratio3d=%.4f heading_error=%.4f err_along=%.4f err_across=%.4f err_z=%.4f" % (
                      self._testMethodName, name, vx, wz, t1 - t0, dist, climb, planar, planar / dist, full,
                      full / dist, heading, *self.components))
            rospy.loginfo("%s odometry: drift %.4f m over %.4f m (%.2f %%), 3-D %.4f m, heading error %.4f rad",
                          name, planar, dist, 100.0 * planar / dist, full, heading)
        print("DIAG leg odometry: %s" % ", ".join("%s=%s" % kv for kv in sorted(self.diag.items())))
        print("fallbacks (cumulative since start): %s" % d.fallback_report())
        msg = self.legs.last
        self.assertIsNotNone(msg)
        self.assertEqual(msg.header.frame_id, "odom")
        self.assertEqual(msg.child_frame_id, "base_link")
        for i in (0, 7, 14, 21, 28, 35):
            self.assertGreater(msg.pose.covariance[i], 0.0, "pose covariance[%d] not filled" % i)
        for i in (0, 7, 14, 35):
            self.assertGreater(msg.twist.covariance[i], 0.0, "twist covariance[%d] not filled" % i)

        self.assertFalse(self.fallen, "the robot fell")
        self.assertGreater(dist, 0.5 * abs(vx) * duration, "the robot hardly walked")
        planar, _, heading = figures["legs"]
        self.assertLess(planar / dist, max_ratio, "leg odometry drift %.4f m over %.4f m" % (planar, dist))
        self.assertLess(heading, max_heading, "leg odometry heading error %.4f rad" % heading)


if __name__ == "__main__":
    rospy.init_node("test_sim_odometry")
    rostest.rosrun("quadruped_estimation", "sim_odometry", SimOdometry)
