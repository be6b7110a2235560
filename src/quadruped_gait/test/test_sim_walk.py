#!/usr/bin/env python3
"""Simulator trial: a constant command profile, measured on /sim/ground_truth.

The trial restarts the simulator (/sim/reset: sim, attitude filter and gait start over at t = 0) and sends
its whole command profile ahead of time on cmd_vel_stamped (quadruped_gait.trial), so that the same seed
gives the same trial (README "Identical runs"). All times are sim time from the reset.

Parameters (private):
  vx, vy, wz      command [m/s, m/s, rad/s] from `start`
  start           [s] first commanded cycle (default 3: stand-up 1.5 s, then standing)
  settle          [s] from the start before measuring (default 2)
  duration        [s] measured window (default 6)
  Physical checks (always): no fall, tilt < 30 deg, and
  speed_tol       relative tolerance of the mean speed against the command (default 0.15)
  drift_ratio     sideways drift allowed as a fraction of the distance (default 0.05)
  yaw_rate_tol    relative tolerance of the mean yaw rate against the command (default 0.2)
  max_drift       [m] zero command or turning on the spot: largest displacement over the window (default 0.01
                  standing; turning: 0.05)
  Regression checks (the figures measured with this seed, README "Trials"): each given expect_<figure> is
  asserted within its margin: expect_v_along, expect_v_across [m/s] (margin_v, default 0.003 m/s),
  expect_yaw_rate [rad/s] (margin_yaw_rate, default 0.01 rad/s), expect_drift [m] (margin_drift,
  default 0.003 m).
  min_final_x     [m] optional: base_link world x at the end of the window must reach it (e.g. past a step's
                  edge); not checked by default
Prints the measured figures (they end up in the test log).
"""
import math
import unittest

import rospy
import rostest
from nav_msgs.msg import Odometry
from quadruped_gait.trial import Timeline, TrialDriver
from std_msgs.msg import Bool


def yaw_of(q):
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


def tilt_of(q):
    # Angle between the body z axis and the world z axis.
    zz = 1.0 - 2.0 * (q.x * q.x + q.y * q.y)
    return math.acos(max(-1.0, min(1.0, zz)))


class SimWalk(unittest.TestCase):
    def setUp(self):
        self.fallen = False
        self.truth = Timeline("sim/ground_truth", Odometry, lambda m: (
            m.header.stamp.to_sec(), m.pose.pose.position.x, m.pose.pose.position.y, m.pose.pose.position.z,
            yaw_of(m.pose.pose.orientation), tilt_of(m.pose.pose.orientation)))  # (t, x, y, z, yaw, tilt)
        rospy.Subscriber("sim/fallen", Bool, self.on_fallen)
        self.driver = TrialDriver()

    def on_fallen(self, msg):
        self.fallen = self.fallen or msg.data

    def check_expected(self, name, value):
        expected = rospy.get_param("~expect_" + name, None)
        if expected is None:
            return
        margin = rospy.get_param("~margin_" + {"v_along": "v", "v_across": "v"}.get(name, name),
                                 {"v_along": 0.003, "v_across": 0.003, "yaw_rate": 0.01, "drift": 0.003}[name])
        self.assertLessEqual(abs(value - expected), margin, "%s %.4f, recorded %.4f +- %.4f" % (
            name, value, expected, margin))

    def test_walk(self):
        vx = rospy.get_param("~vx", 0.0)
        vy = rospy.get_param("~vy", 0.0)
        wz = rospy.get_param("~wz", 0.0)
        start = rospy.get_param("~start", 3.0)
        settle = rospy.get_param("~settle", 2.0)
        duration = rospy.get_param("~duration", 6.0)
        speed_tol = rospy.get_param("~speed_tol", 0.15)
        drift_ratio = rospy.get_param("~drift_ratio", 0.05)
        yaw_tol = rospy.get_param("~yaw_rate_tol", 0.2)
        turning_on_spot = vx == 0.0 and vy == 0.0 and wz != 0.0
        max_drift = rospy.get_param("~max_drift", 0.05 if turning_on_spot else 0.01)

        d = self.driver
        d.wait_for_stack()
        d.start_trial([(settle + duration, vx, vy, wz)], start)
        self.fallen = False  # (the latched /sim/fallen of the reset has arrived: it precedes t = 0.1 s)
        t0, t1 = start + settle, start + settle + duration
        d.wait_until(t1 + 0.01)
        d.wait_for(lambda: self.truth.last_stamp() >= t1 - 0.0034, "ground truth up to t = %.3f s" % t1)
        window = self.truth.between(t0, t1)
        self.assertGreater(len(window), 10, "no ground truth received")
        expected = int(round(duration / 0.0033))
        self.assertGreaterEqual(len(window), expected, "ground truth incomplete: %d of %d samples (recorder fell "
                                "behind)" % (len(window), expected))
        t0, x0, y0, _, yaw0, _ = window[0]
        t1, x1, y1, _, _, _ = window[-1]
        dt = t1 - t0
        # Unwrapped yaw over the window.
        yaw_total = 0.0
        for a, b in zip(window, window[1:]):
            dyaw = b[4] - a[4]
            yaw_total += math.atan2(math.sin(dyaw), math.cos(dyaw))
        # Displacement in the heading at the start of the window.
        dx, dy = x1 - x0, y1 - y0
        along = math.cos(yaw0) * dx + math.sin(yaw0) * dy
        across = -math.sin(yaw0) * dx + math.cos(yaw0) * dy
        drift = math.hypot(dx, dy)
        min_z = min(s[3] for s in window)
        max_tilt = max(s[5] for s in window)
        print("RESULT vx=%.3f vy=%.3f wz=%.3f t=%.2f along=%.4f across=%.4f v_along=%.4f v_across=%.4f "
              "yaw_rate=%.4f drift=%.5f min_z=%.4f max_tilt_deg=%.2f samples=%d fallen=%s" % (
                  vx, vy, wz, dt, along, across, along / dt, across / dt, yaw_total / dt, drift, min_z,
                  math.degrees(max_tilt), len(window), self.fallen))

        print("fallbacks (cumulative since start): %s" % d.fallback_report())
        min_final_x = rospy.get_param("~min_final_x", None)
        if min_final_x is not None:
            print("RESULT final_x=%.4f (needed %.4f)" % (x1, min_final_x))
        self.assertGreaterEqual(dt, duration - 0.01)
        self.assertFalse(self.fallen, "the robot fell")
        self.assertLess(max_tilt, math.radians(30.0), "body tilted too far")
        if min_final_x is not None:
            self.assertGreaterEqual(x1, min_final_x, "final x %.4f m, needed %.4f m" % (x1, min_final_x))
        self.check_expected("v_along", along / dt)
        self.check_expected("v_across", across / dt)
        self.check_expected("yaw_rate", yaw_total / dt)
        self.check_expected("drift", drift)
        if vx == 0.0 and vy == 0.0:
            # Standing, or turning on the spot: the body stays where it is.
            self.assertLess(drift, max_drift, "drift %.4f m (allowed %.4f m)" % (drift, max_drift))
        if wz != 0.0:
            rate = yaw_total / dt
            self.assertLess(abs(rate - wz), yaw_tol * abs(wz), "yaw rate %.3f rad/s for %.3f commanded" % (rate, wz))
        elif vx != 0.0 or vy != 0.0:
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
