#!/usr/bin/env python3
"""Simulator trial: command a constant /cmd_vel and measure the motion on /sim/ground_truth.

Parameters (private):
  vx, vy, wz      command [m/s, m/s, rad/s]
  settle          [s] sim time from the first commanded cycle before measuring (default 2)
  duration        [s] measured window (default 6)
  speed_tol       relative tolerance of the mean planar speed (default 0.15)
  drift_ratio     sideways drift allowed as a fraction of the distance (default 0.05)
  yaw_rate_tol    relative tolerance of the mean yaw rate (default 0.2)
  max_drift       [m] for a zero command: largest displacement allowed over the window (default 0.01)
  stand_time      [s] wait this long after the gait reports "standing" before commanding (default 1)
Prints the measured figures (they end up in the test log) and asserts on them.
"""
import math
import threading
import time
import unittest

import rospy
import rostest
from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry
from quadruped_msgs.msg import GaitState
from std_msgs.msg import Bool


def yaw_of(q):
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


def tilt_of(q):
    # Angle between the body z axis and the world z axis.
    zz = 1.0 - 2.0 * (q.x * q.x + q.y * q.y)
    return math.acos(max(-1.0, min(1.0, zz)))


class SimWalk(unittest.TestCase):
    def setUp(self):
        self.lock = threading.Lock()
        self.samples = []  # (t, x, y, z, yaw, tilt)
        self.fallen = False
        self.mode = None
        rospy.Subscriber("sim/ground_truth", Odometry, self.on_truth, queue_size=100)
        rospy.Subscriber("sim/fallen", Bool, self.on_fallen)
        rospy.Subscriber("gait/state", GaitState, self.on_state)
        self.pub = rospy.Publisher("cmd_vel", Twist, queue_size=1)

    def on_truth(self, msg):
        p = msg.pose.pose
        with self.lock:
            self.samples.append((msg.header.stamp.to_sec(), p.position.x, p.position.y, p.position.z,
                                 yaw_of(p.orientation), tilt_of(p.orientation)))

    def on_fallen(self, msg):
        self.fallen = self.fallen or msg.data

    def on_state(self, msg):
        self.mode = msg.mode

    def sleep_sim(self, duration, cmd=None):
        end = rospy.Time.now() + rospy.Duration(duration)
        rate = rospy.Rate(20.0)
        while not rospy.is_shutdown() and rospy.Time.now() < end:
            if cmd is not None:
                self.pub.publish(cmd)
            rate.sleep()

    def test_walk(self):
        vx = rospy.get_param("~vx", 0.0)
        vy = rospy.get_param("~vy", 0.0)
        wz = rospy.get_param("~wz", 0.0)
        settle = rospy.get_param("~settle", 2.0)
        duration = rospy.get_param("~duration", 6.0)
        speed_tol = rospy.get_param("~speed_tol", 0.15)
        drift_ratio = rospy.get_param("~drift_ratio", 0.05)
        yaw_tol = rospy.get_param("~yaw_rate_tol", 0.2)
        max_drift = rospy.get_param("~max_drift", 0.01)
        stand_time = rospy.get_param("~stand_time", 1.0)

        wall_end = time.monotonic() + 120.0
        while not rospy.is_shutdown() and self.mode != "standing":
            self.assertLess(time.monotonic(), wall_end, "gait never reached 'standing' (mode %s)" % self.mode)
            time.sleep(0.05)
        self.sleep_sim(stand_time)

        cmd = Twist()
        cmd.linear.x, cmd.linear.y, cmd.angular.z = vx, vy, wz
        self.sleep_sim(settle, cmd)
        with self.lock:
            start = len(self.samples)
        self.sleep_sim(duration, cmd)
        with self.lock:
            window = self.samples[start:]
        self.assertGreater(len(window), 10, "no ground truth received")
        t0, x0, y0, _, yaw0, _ = window[0]
        t1, x1, y1, _, _, _ = window[-1]
        dt = t1 - t0
        # Unwrapped yaw over the window.
        yaw_total = 0.0
        for a, b in zip(window, window[1:]):
            d = b[4] - a[4]
            yaw_total += math.atan2(math.sin(d), math.cos(d))
        # Displacement in the heading at the start of the window (and, for turning, total path).
        dx, dy = x1 - x0, y1 - y0
        along = math.cos(yaw0) * dx + math.sin(yaw0) * dy
        across = -math.sin(yaw0) * dx + math.cos(yaw0) * dy
        min_z = min(s[3] for s in window)
        max_tilt = max(s[5] for s in window)
        rospy.loginfo("trial vx %.3f vy %.3f wz %.3f over %.2f s: along %.4f m across %.4f m (%.4f %.4f m/s), "
                      "yaw rate %.4f rad/s, min z %.3f m, max tilt %.1f deg, fallen %s",
                      vx, vy, wz, dt, along, across, along / dt, across / dt, yaw_total / dt, min_z,
                      math.degrees(max_tilt), self.fallen)
        print("RESULT vx=%.3f vy=%.3f wz=%.3f t=%.2f along=%.4f across=%.4f v_along=%.4f v_across=%.4f "
              "yaw_rate=%.4f min_z=%.3f max_tilt_deg=%.1f fallen=%s" % (
                  vx, vy, wz, dt, along, across, along / dt, across / dt, yaw_total / dt, min_z,
                  math.degrees(max_tilt), self.fallen))

        self.assertGreaterEqual(dt, duration - 0.1)
        self.assertFalse(self.fallen, "the robot fell")
        self.assertLess(max_tilt, math.radians(30.0), "body tilted too far")
        if vx == 0.0 and vy == 0.0 and wz == 0.0:
            self.assertLess(math.hypot(dx, dy), max_drift, "drift %.4f m with a zero command" % math.hypot(dx, dy))
            return
        if wz != 0.0:
            rate = yaw_total / dt
            self.assertLess(abs(rate - wz), yaw_tol * abs(wz), "yaw rate %.3f rad/s for %.3f commanded" % (rate, wz))
        if wz == 0.0:
            v_cmd = math.hypot(vx, vy)
            # Velocity in the commanded direction, in the body's heading frame.
            ux, uy = vx / v_cmd, vy / v_cmd
            v_meas = (along * ux + across * uy) / dt
            side = abs(-along * uy + across * ux)
            self.assertLess(abs(v_meas - v_cmd), speed_tol * v_cmd,
                            "speed %.4f m/s for %.4f commanded" % (v_meas, v_cmd))
            dist = math.hypot(along, across)
            self.assertLess(side, drift_ratio * dist, "sideways drift %.4f m over %.4f m" % (side, dist))


if __name__ == "__main__":
    rospy.init_node("test_sim_walk")
    rostest.rosrun("quadruped_gait", "sim_walk", SimWalk)
