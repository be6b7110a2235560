#!/usr/bin/env python3
"""Trunk sway of a simulated trot, posture control off then on (issue 13 "Posture and sway").

Two runs in one simulator (/sim/reset before each, so both start from the same state and are bit-identical run to
run): the gait's posture control is switched by dynamic_reconfigure (gait_node posture_enable) before the reset, the
robot walks a constant command, and /sim/ground_truth gives the trunk's roll and pitch.

Sway (the figure): the RMS of roll and of pitch after removing their running mean over one gait period T (a
centred moving average over [t - T/2, t + T/2]: it keeps the trot frequency 1/T and its harmonics, whose
average over a period is zero, and removes the steady tilt and slow drift). sway = sqrt(rms_roll^2 + rms_pitch^2).

Parameters (private):
  vx              [m/s] command (default 0.15)
  start, settle, duration  [s] first commanded cycle, settling, measured window (defaults 3, 2, 6)
  gait_period     [s] T of the moving average (default 0.5, gait.yaml's period)
  runs            posture_enable of each run, in order (default [false, true])
  max_ratio       the last run's sway must be at most this times the first's (default 0.5)
  expect_sway     optional list, the recorded sway [rad] of each run, asserted within margin_sway (default 0.0005 rad)
  expect_v_along  optional list, recorded mean speeds [m/s], asserted within margin_v (default 0.003 m/s)
Prints the figures (they end up in the test log).
"""
import bisect
import math
import unittest

import dynamic_reconfigure.client
import rospy
import rostest
from nav_msgs.msg import Odometry
from quadruped_gait.trial import Timeline, TrialDriver
from std_msgs.msg import Bool


def roll_pitch_yaw(q):
    roll = math.atan2(2.0 * (q.w * q.x + q.y * q.z), 1.0 - 2.0 * (q.x * q.x + q.y * q.y))
    pitch = math.asin(max(-1.0, min(1.0, 2.0 * (q.w * q.y - q.z * q.x))))
    yaw = math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))
    return roll, pitch, yaw


def sway_rms(times, values, t0, t1, period):
    """RMS over [t0, t1] of values minus their centred moving average over one period (samples by time)."""
    prefix = [0.0]
    for v in values:
        prefix.append(prefix[-1] + v)
    acc = 0.0
    n = 0
    for i, t in enumerate(times):
        if t < t0 or t > t1:
            continue
        lo = bisect.bisect_left(times, t - 0.5 * period)
        hi = bisect.bisect_right(times, t + 0.5 * period)
        mean = (prefix[hi] - prefix[lo]) / (hi - lo)
        acc += (values[i] - mean) ** 2
        n += 1
    return math.sqrt(acc / n) if n else float("nan")


class SimSway(unittest.TestCase):
    def setUp(self):
        self.fallen = False
        self.truth = Timeline("sim/ground_truth", Odometry, lambda m: (
            m.header.stamp.to_sec(), m.pose.pose.position.x, m.pose.pose.position.y)
            + roll_pitch_yaw(m.pose.pose.orientation))  # (t, x, y, roll, pitch, yaw)
        rospy.Subscriber("sim/fallen", Bool, self.on_fallen)
        self.driver = TrialDriver()

    def on_fallen(self, msg):
        self.fallen = self.fallen or msg.data

    def run_once(self, posture, client):
        vx = rospy.get_param("~vx", 0.15)
        start = rospy.get_param("~start", 3.0)
        settle = rospy.get_param("~settle", 2.0)
        duration = rospy.get_param("~duration", 6.0)
        period = rospy.get_param("~gait_period", 0.5)
        config = client.update_configuration({"posture_enable": posture})
        self.assertEqual(bool(config["posture_enable"]), posture, "gait_node did not take posture_enable")
        d = self.driver
        # The profile runs half a period past the window, for the moving average at its end.
        d.start_trial([(settle + duration + period, vx, 0.0, 0.0)], start)
        self.fallen = False
        t0, t1 = start + settle, start + settle + duration
        t_end = t1 + 0.5 * period
        d.wait_until(t_end + 0.01)
        d.wait_for(lambda: self.truth.last_stamp() >= t_end - 0.0034, "ground truth up to t = %.3f s" % t_end)
        samples = self.truth.between(t0 - 0.5 * period - 0.01, t_end)
        window = [s for s in samples if t0 <= s[0] <= t1]
        expected = int(round(duration / 0.0033))
        self.assertGreaterEqual(len(window), expected, "ground truth incomplete: %d of %d samples" % (
            len(window), expected))
        times = [s[0] for s in samples]
        rms_roll = sway_rms(times, [s[3] for s in samples], t0, t1, period)
        rms_pitch = sway_rms(times, [s[4] for s in samples], t0, t1, period)
        sway = math.hypot(rms_roll, rms_pitch)
        ta, xa, ya, _, _, yaw0 = window[0]
        tb, xb, yb, _, _, _ = window[-1]
        v_along = (math.cos(yaw0) * (xb - xa) + math.sin(yaw0) * (yb - ya)) / (tb - ta)
        max_tilt = max(math.hypot(s[3], s[4]) for s in window)
        print("RESULT posture=%s vx=%.3f sway_rad=%.5f sway_deg=%.3f rms_roll_deg=%.3f rms_pitch_deg=%.3f "
              "v_along=%.4f max_tilt_deg=%.2f samples=%d fallen=%s" % (
                  posture, vx, sway, math.degrees(sway), math.degrees(rms_roll), math.degrees(rms_pitch), v_along,
                  math.degrees(max_tilt), len(window), self.fallen))
        print("fallbacks (cumulative since start): %s" % d.fallback_report())
        self.assertFalse(self.fallen, "the robot fell (posture %s)" % posture)
        return sway, v_along

    def test_sway(self):
        runs = rospy.get_param("~runs", [False, True])
        max_ratio = rospy.get_param("~max_ratio", 0.5)
        expect_sway = rospy.get_param("~expect_sway", None)
        expect_v = rospy.get_param("~expect_v_along", None)
        margin_sway = rospy.get_param("~margin_sway", 0.0005)
        margin_v = rospy.get_param("~margin_v", 0.003)
        self.driver.wait_for_stack()
        client = dynamic_reconfigure.client.Client("gait_node", timeout=60.0)
        figures = [self.run_once(bool(r), client) for r in runs]
        client.update_configuration({"posture_enable": False})
        ratio = figures[-1][0] / figures[0][0]
        print("RESULT sway ratio last/first = %.3f (at most %.2f)" % (ratio, max_ratio))
        for i, (sway, v) in enumerate(figures):
            if expect_sway is not None:
                self.assertLessEqual(abs(sway - expect_sway[i]), margin_sway, "run %d: sway %.5f rad, recorded %.5f +- "
                                     "%.5f" % (i, sway, expect_sway[i], margin_sway))
            if expect_v is not None:
                self.assertLessEqual(abs(v - expect_v[i]), margin_v, "run %d: v_along %.4f, recorded %.4f +- %.4f" % (
                    i, v, expect_v[i], margin_v))
        self.assertLessEqual(ratio, max_ratio, "sway %.5f rad with posture control, %.5f without: ratio %.3f" % (
            figures[-1][0], figures[0][0], ratio))


if __name__ == "__main__":
    rospy.init_node("test_sim_sway")
    rostest.rosrun("quadruped_bringup", "sim_sway", SimSway)
