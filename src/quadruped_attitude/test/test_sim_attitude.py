#!/usr/bin/env python3
"""Simulator trials with attitude_node in the loop (sim time, lockstep).

Each trial restarts the simulator (/sim/reset: sim, filter and gait start over at t = 0), stands still
until ~start (the filter learns the gyro bias at rest) and sends its whole command profile ahead of time
(quadruped_gait.trial, cmd_vel_stamped): the same seed gives the same trial (quadruped_gait README
"Identical runs"). Times are sim time from the reset.

mode accuracy: 60 s of trot with turns; /imu/data against /sim/ground_truth: heading RMS <= 2 deg
               (yaw relative to the start: no magnetometer), roll/pitch RMS <= 1 deg.
mode fig7:     the paper's Fig. 7 for a range of pulses (~torques, N m, each for ~pulse_duration s, one after
               another while walking straight, each at a gait cycle start): with heading correction every
               pulse's deviation is back within 3 deg within 3 s; without it, it stays off (> half its peak).
Regression checks: each given expect_<figure> (accuracy: heading_rms, roll_rms, pitch_rms [deg]; fig7: peaks,
settle, final [deg, s, deg] per pulse) is asserted within margin_<figure>.
Prints the measured figures (they end up in the test log) and asserts on them.
"""
import math
import threading
import unittest

import rospy
import rostest
from nav_msgs.msg import Odometry
from diagnostic_msgs.msg import DiagnosticArray
from quadruped_gait.trial import TrialDriver
from quadruped_msgs.srv import ApplyWrench, ApplyWrenchRequest
from sensor_msgs.msg import Imu
from std_msgs.msg import Bool


def rpy(q):
    roll = math.atan2(2 * (q.w * q.x + q.y * q.z), 1 - 2 * (q.x * q.x + q.y * q.y))
    pitch = math.asin(max(-1.0, min(1.0, 2 * (q.w * q.y - q.z * q.x))))
    yaw = math.atan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y * q.y + q.z * q.z))  # eq. (10)
    return roll, pitch, yaw


def wrap(a):
    return math.atan2(math.sin(a), math.cos(a))


class SimAttitude(unittest.TestCase):
    def setUp(self):
        self.lock = threading.Lock()
        self.truth = []  # (t, roll, pitch, yaw) of the current timeline
        self.est = {}    # stamp (ns) -> (roll, pitch, yaw) of the current timeline
        self.last_est = 0
        self.fallen = False
        rospy.Subscriber("sim/ground_truth", Odometry, self.on_truth, queue_size=None, tcp_nodelay=True)
        rospy.Subscriber("imu/data", Imu, self.on_imu, queue_size=None, tcp_nodelay=True)
        rospy.Subscriber("sim/fallen", Bool, self.on_fallen)
        rospy.Subscriber("diagnostics", DiagnosticArray, self.on_diag)
        self.diag = []
        self.driver = TrialDriver()

    def on_truth(self, msg):
        t = msg.header.stamp.to_sec()
        with self.lock:
            if self.truth and t < self.truth[-1][0]:
                self.truth = []  # /sim/reset: a new timeline
            self.truth.append((t,) + rpy(msg.pose.pose.orientation))

    def on_imu(self, msg):
        with self.lock:
            stamp = msg.header.stamp.to_nsec()
            if self.est and stamp < self.last_est:
                self.est = {}  # /sim/reset: a new timeline
            self.last_est = stamp
            if msg.orientation_covariance[0] >= 0.0:  # -1: the filter is still starting (no orientation)
                self.est[stamp] = rpy(msg.orientation)

    def on_diag(self, msg):
        for s in msg.status:
            if s.name.endswith("attitude"):
                v = {x.key: x.value for x in s.values}
                self.diag.append((rospy.Time.now().to_sec(), s.message, v.get("at rest (bias learning)"),
                                  v.get("gyro bias z [rad/s]"), v.get("gaps")))

    def on_fallen(self, msg):
        self.fallen = self.fallen or msg.data

    def wait_truth(self, t):
        """/clock runs ahead of this subscriber: wait until the ground truth up to t [s] has arrived."""
        self.driver.wait_until(t)

        def have():
            with self.lock:
                return bool(self.truth) and self.truth[-1][0] >= t - 0.0034
        self.driver.wait_for(have, "ground truth up to t = %.3f s" % t)

    def check_expected(self, name, value, default_margin):
        expected = rospy.get_param("~expect_" + name, None)
        if expected is None:
            return
        margin = rospy.get_param("~margin_" + name, default_margin)
        self.assertLessEqual(abs(value - expected), margin, "%s %.4f, recorded %.4f +- %.4f" % (
            name, value, expected, margin))

    def pairs(self, t0, t1):
        """(t, truth rpy, estimate rpy) for every truth sample in [t0, t1] with an estimate of the same stamp."""
        with self.lock:
            truth = [s for s in self.truth if t0 <= s[0] <= t1]
            est = dict(self.est)
        out = []
        for s in truth:
            e = est.get(int(round(s[0] * 1e9)))
            if e is not None:
                out.append((s[0], s[1:], e))
        return out

    def test_trial(self):
        mode = rospy.get_param("~mode")
        d = self.driver
        d.wait_for_stack()
        # Stand still until then: the filter sees rest and learns the gyro bias.
        self.start = rospy.get_param("~start", 5.5)
        if mode == "accuracy":
            self.accuracy()
        else:
            self.fig7(rospy.get_param("~heading_correction"))

    def accuracy(self):
        t_start = self.start
        profile = [(10.0, 0.1, 0.0), (10.0, 0.1, 0.3), (10.0, 0.1, 0.0), (10.0, 0.05, -0.4), (10.0, 0.15, 0.0),
                   (10.0, 0.0, 0.3)]
        t_end = self.driver.start_trial([(dur, vx, 0.0, wz) for dur, vx, wz in profile], t_start)
        self.fallen = False
        self.wait_truth(t_end + 0.5)
        p = self.pairs(t_start, t_end)
        self.assertGreater(len(p), 1000, "too few matched /imu/data and /sim/ground_truth samples (%d)" % len(p))
        # Without a magnetometer the filter's yaw is relative to its start: align once, at the start.
        offset = wrap(p[0][2][2] - p[0][1][2])
        eh = [wrap(e[2] - tr[2] - offset) for _, tr, e in p]
        er = [wrap(e[0] - tr[0]) for _, tr, e in p]
        ep = [wrap(e[1] - tr[1]) for _, tr, e in p]
        rms = lambda v: math.sqrt(sum(x * x for x in v) / len(v))
        with self.lock:
            yaws = [s[3] for s in self.truth if t_start <= s[0] <= t_end]
        turned = sum(abs(wrap(b - a)) for a, b in zip(yaws, yaws[1:]))
        result = ("RESULT accuracy: %d samples over %.1f s, turned %.1f deg in total: heading RMS %.3f deg (max %.3f), "
                  "roll RMS %.3f deg (max %.3f), pitch RMS %.3f deg (max %.3f), start offset %.3f deg, fallen %s" % (
                      len(p), t_end - t_start, math.degrees(turned), math.degrees(rms(eh)),
                      math.degrees(max(abs(x) for x in eh)), math.degrees(rms(er)),
                      math.degrees(max(abs(x) for x in er)), math.degrees(rms(ep)),
                      math.degrees(max(abs(x) for x in ep)), math.degrees(offset), self.fallen))
        print(result)
        rospy.loginfo(result)
        print("fallbacks (cumulative since start): %s" % self.driver.fallback_report())
        step = max(1, len(p) // 30)
        print("heading error every %.1f s [deg]: %s" % (step / 300.0, " ".join(
            "%.2f" % math.degrees(x) for x in eh[::step])))
        if self.diag:
            print("attitude diagnostics (t, status, at rest, bias z, gaps): first %s, last %s" % (
                self.diag[0], self.diag[-1]))
        self.assertFalse(self.fallen, "the robot fell")
        self.assertGreater(math.degrees(turned), 300.0, "the trial did not turn")
        self.assertLess(rms(eh), math.radians(2.0))
        self.assertLess(rms(er), math.radians(1.0))
        self.assertLess(rms(ep), math.radians(1.0))
        self.check_expected("heading_rms", math.degrees(rms(eh)), 0.05)
        self.check_expected("roll_rms", math.degrees(rms(er)), 0.02)
        self.check_expected("pitch_rms", math.degrees(rms(ep)), 0.02)

    def fig7(self, correction):
        torques = [float(x) for x in rospy.get_param("~torques", [1.5, 3.0, 3.5])]  # [N m] about world z
        duration = rospy.get_param("~pulse_duration", 0.3)  # [s]
        period = 0.5  # gait period T (gait.yaml)
        spacing = 5.0  # [s] from one pulse to the next: 0.3 s pulse + recovery window
        # Walking starts at the first cycle at or after the start (cycles every 3.3 ms); each pulse starts at a
        # gait cycle start (the feet's grip depends on the phase), 1 ms early so that float rounding cannot move
        # it to another physics step.
        cycle_ns = 3300000
        walk_start = -(-int(round(self.start * 1e9)) // cycle_ns) * cycle_ns * 1e-9
        pulses = [walk_start + 6 * period + i * spacing - 0.001 for i in range(len(torques))]
        t_end = pulses[-1] + spacing
        self.driver.start_trial([(t_end - self.start, 0.1, 0.0, 0.0)], self.start)
        self.fallen = False
        rospy.wait_for_service("sim/apply_wrench", 10.0)
        apply_wrench = rospy.ServiceProxy("sim/apply_wrench", ApplyWrench)
        # The simulator keeps one pending pulse: request each once the previous one is over (seconds ahead).
        for torque, t_pulse in zip(torques, pulses):
            req = ApplyWrenchRequest()
            req.wrench.torque.z = torque
            req.duration = duration
            req.start = rospy.Time.from_sec(t_pulse)
            response = apply_wrench(req)
            self.assertTrue(response.success, response.message)
            self.driver.wait_until(t_pulse + duration + 0.05)
        self.wait_truth(t_end)
        with self.lock:
            n = len([x for x in self.truth if walk_start <= x[0] <= t_end])
        expected = int(round((t_end - walk_start) / 0.0033))
        self.assertGreaterEqual(n, expected, "ground truth incomplete: %d of %d samples" % (n, expected))
        before = self.pairs(walk_start + 1.0, walk_start + 2.0)
        self.assertGreater(len(before), 100, "no /imu/data matched to /sim/ground_truth")
        # Offset of the filter's yaw frame (no magnetometer: zero at its start) to the world's.
        offset = math.atan2(sum(math.sin(e[2] - tr[2]) for _, tr, e in before),
                            sum(math.cos(e[2] - tr[2]) for _, tr, e in before))
        results = []
        for torque, t_pulse in zip(torques, pulses):
            t_win = t_pulse + spacing - 0.01
            with self.lock:
                ref = [s[3] for s in self.truth if t_pulse - 1.0 <= s[0] < t_pulse]
                window = [s for s in self.truth if t_pulse <= s[0] <= t_win]
            self.assertGreater(len(ref), 100, "no ground truth before the pulse")
            # Heading before the pulse (with correction on: theta_ref in world yaw).
            yaw_before = math.atan2(sum(math.sin(y) for y in ref), sum(math.cos(y) for y in ref))
            dev = [(s[0] - t_pulse, wrap(s[3] - yaw_before)) for s in window]
            peak = max(abs(x) for _, x in dev)
            # Time after the end of the pulse from which the heading stays within 3 deg of its value before.
            settle = None
            for i, (t, x) in enumerate(dev):
                if t >= duration and all(abs(y) <= math.radians(3.0) for _, y in dev[i:]):
                    settle = t - duration
                    break
            final = dev[-1][1]
            p = self.pairs(t_pulse, t_win)
            est_err = max(abs(wrap(e[2] - tr[2] - offset)) for _, tr, e in p) if p else float("nan")
            results.append((torque, peak, settle, final, est_err))
            print("RESULT fig7 correction %s: torque %.2f N m for %.2f s at t %.3f s: peak deviation %.2f deg, back "
                  "within 3 deg %s s after the pulse, deviation %.2f s after the pulse %.2f deg, filter yaw error max "
                  "%.2f deg" % ("on" if correction else "off", torque, duration, t_pulse, math.degrees(peak),
                                "%.2f" % settle if settle is not None else "never", dev[-1][0] - duration,
                                math.degrees(final), math.degrees(est_err)))
            step = max(1, len(dev) // 25)
            print("deviation [deg] at t after the pulse start: %s" % " ".join(
                "%.1f:%.1f" % (t, math.degrees(x)) for t, x in dev[::step]))
        print("RESULT fig7 correction %s fallen %s" % ("on" if correction else "off", self.fallen))
        print("fallbacks (cumulative since start): %s" % self.driver.fallback_report())
        self.assertFalse(self.fallen, "the robot fell")
        peaks = [math.degrees(r[1]) for r in results]
        self.assertEqual(peaks, sorted(peaks), "a larger pulse should turn the robot further")
        # The range spans the 20-30 deg disturbance.
        self.assertLess(min(peaks), 20.0)
        self.assertGreater(max(peaks), 30.0)
        for i, (torque, peak, settle, final, est_err) in enumerate(results):
            what = "pulse %.2f N m (peak %.1f deg)" % (torque, math.degrees(peak))
            self.assertLess(est_err, math.radians(2.0), what + ": the filter did not follow the pulse")
            if correction:
                self.assertIsNotNone(settle, what + ": heading never returned within 3 deg")
                self.assertLessEqual(settle, 3.0, what)
            else:
                self.assertGreater(abs(final), 0.5 * peak, what + ": without correction the heading should stay off")
            self.check_expected("peak_%d" % i, math.degrees(peak), 0.3)
            self.check_expected("final_%d" % i, math.degrees(final), 0.3)
            if settle is not None:
                self.check_expected("settle_%d" % i, settle, 0.1)


if __name__ == "__main__":
    rospy.init_node("test_sim_attitude")
    rostest.rosrun("quadruped_attitude", "sim_attitude", SimAttitude)
