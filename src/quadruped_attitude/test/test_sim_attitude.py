#!/usr/bin/env python3
"""Simulator trials with attitude_node in the loop (sim time, lockstep).

mode accuracy: 60 s of trot with turns; /imu/data against /sim/ground_truth: heading RMS <= 2 deg
               (yaw relative to the start: no magnetometer), roll/pitch RMS <= 1 deg.
mode fig7:     the paper's Fig. 7. Walking straight, a yaw torque pulse from the simulator turns the
               robot by 20-30 deg. With heading correction the heading is back within 3 deg of
               theta_ref within 3 s; without it, it stays off.
Prints the measured figures (they end up in the test log) and asserts on them.
"""
import bisect
import math
import threading
import time
import unittest

import rospy
import rostest
from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry
from diagnostic_msgs.msg import DiagnosticArray
from quadruped_msgs.msg import GaitState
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
        self.truth = []  # (t, roll, pitch, yaw)
        self.est = {}    # stamp (ns) -> (roll, pitch, yaw)
        self.state = None
        self.fallen = False
        rospy.Subscriber("sim/ground_truth", Odometry, self.on_truth, queue_size=1000)
        rospy.Subscriber("imu/data", Imu, self.on_imu, queue_size=1000)
        rospy.Subscriber("gait/state", GaitState, self.on_state, queue_size=10)
        rospy.Subscriber("sim/fallen", Bool, self.on_fallen)
        rospy.Subscriber("diagnostics", DiagnosticArray, self.on_diag)
        self.diag = []
        self.pub = rospy.Publisher("cmd_vel", Twist, queue_size=1)

    def on_truth(self, msg):
        with self.lock:
            self.truth.append((msg.header.stamp.to_sec(),) + rpy(msg.pose.pose.orientation))

    def on_imu(self, msg):
        with self.lock:
            self.est[msg.header.stamp.to_nsec()] = rpy(msg.orientation)

    def on_state(self, msg):
        self.state = msg

    def on_diag(self, msg):
        for s in msg.status:
            if s.name.endswith("attitude"):
                v = {x.key: x.value for x in s.values}
                self.diag.append((rospy.Time.now().to_sec(), s.message, v.get("at rest (bias learning)"),
                                  v.get("gyro bias z [rad/s]"), v.get("gaps")))

    def on_fallen(self, msg):
        self.fallen = self.fallen or msg.data

    def sleep_sim(self, duration, vx=0.0, wz=0.0):
        cmd = Twist()
        cmd.linear.x, cmd.angular.z = vx, wz
        end = rospy.Time.now() + rospy.Duration(duration)
        rate = rospy.Rate(20.0)
        while not rospy.is_shutdown() and rospy.Time.now() < end:
            self.pub.publish(cmd)
            rate.sleep()

    def wait_standing(self):
        wall_end = time.monotonic() + 120.0
        while not rospy.is_shutdown() and (self.state is None or self.state.mode != "standing"):
            self.assertLess(time.monotonic(), wall_end, "gait never reached 'standing'")
            time.sleep(0.05)
        # Stand still long enough for the filter to see rest and learn the gyro bias.
        self.sleep_sim(4.0)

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
        self.wait_standing()
        if mode == "accuracy":
            self.accuracy()
        else:
            self.fig7(rospy.get_param("~heading_correction"))

    def accuracy(self):
        t_start = rospy.Time.now().to_sec()
        profile = [(10.0, 0.1, 0.0), (10.0, 0.1, 0.3), (10.0, 0.1, 0.0), (10.0, 0.05, -0.4), (10.0, 0.15, 0.0),
                   (10.0, 0.0, 0.3)]
        for duration, vx, wz in profile:
            self.sleep_sim(duration, vx, wz)
        t_end = rospy.Time.now().to_sec()
        self.sleep_sim(0.5)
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

    def fig7(self, correction):
        self.sleep_sim(3.0, 0.1, 0.0)
        now = rospy.Time.now().to_sec()
        before = self.pairs(now - 1.0, now)
        self.assertGreater(len(before), 100, "no /imu/data matched to /sim/ground_truth")
        # Offset of the filter's yaw frame (no magnetometer: zero at its start) to the world's.
        offset = math.atan2(sum(math.sin(e[2] - tr[2]) for _, tr, e in before),
                            sum(math.cos(e[2] - tr[2]) for _, tr, e in before))
        theta_ref = self.state.heading_ref
        yaw_before = wrap(theta_ref - offset)  # theta_ref in world yaw
        rospy.wait_for_service("sim/apply_wrench", 10.0)
        apply_wrench = rospy.ServiceProxy("sim/apply_wrench", ApplyWrench)
        req = ApplyWrenchRequest()
        req.wrench.torque.z = rospy.get_param("~torque", 3.2)  # [N m] about world z
        req.duration = rospy.get_param("~pulse_duration", 0.3)  # [s]
        # Apply it at the same point of the gait cycle every run (the feet's grip depends on the phase):
        # at a start of the cycle, scheduled in sim time two cycles ahead so that the request arrives first
        # (the simulator refuses a start already past). 1 ms early, so that float rounding cannot move it to
        # another physics step.
        st = self.state
        boundary = st.header.stamp.to_sec() + (1.0 - st.phase) * st.period
        while boundary < rospy.Time.now().to_sec() + 2.0 * st.period:
            boundary += st.period
        t_pulse = boundary - 0.001
        req.start = rospy.Time.from_sec(t_pulse)
        response = apply_wrench(req)
        self.assertTrue(response.success, response.message)
        self.sleep_sim(t_pulse - rospy.Time.now().to_sec(), 0.1, 0.0)
        self.sleep_sim(req.duration + 4.0, 0.1, 0.0)
        t_end = rospy.Time.now().to_sec()
        with self.lock:
            window = [s for s in self.truth if t_pulse <= s[0] <= t_end]
        dev = [(s[0] - t_pulse, wrap(s[3] - yaw_before)) for s in window]
        peak = max(abs(d) for _, d in dev)
        t_release = req.duration
        # Time after the end of the pulse from which the heading stays within 3 deg of theta_ref.
        settle = None
        for i, (t, d) in enumerate(dev):
            if t >= t_release and all(abs(x) <= math.radians(3.0) for _, x in dev[i:]):
                settle = t - t_release
                break
        final = dev[-1][1]
        p = self.pairs(t_pulse, t_end)
        est_err = max(abs(wrap(e[2] - tr[2] - offset)) for _, tr, e in p) if p else float("nan")
        result = ("RESULT fig7 correction %s: peak deviation %.1f deg, back within 3 deg %s s after the pulse, "
                  "deviation %.1f s after the pulse %.2f deg, filter yaw error max %.2f deg, fallen %s" % (
                      "on" if correction else "off", math.degrees(peak),
                      "%.2f" % settle if settle is not None else "never", dev[-1][0] - t_release,
                      math.degrees(final), math.degrees(est_err), self.fallen))
        print(result)
        rospy.loginfo(result)
        step = max(1, len(dev) // 25)
        print("deviation from theta_ref [deg] at t after the pulse start: %s" % " ".join(
            "%.1f:%.1f" % (t, math.degrees(d)) for t, d in dev[::step]))
        st = self.state
        print("gait state at the end: heading %.4f heading_ref %.4f active %s yaw_rate_demand %.3f (theta_ref before %.4f)"
              % (st.heading, st.heading_ref, st.heading_correction_active, st.yaw_rate_demand, theta_ref))
        self.assertFalse(self.fallen, "the robot fell")
        # The disturbance turns the robot by 20-30 deg (the pulse starts at the same sim time and
        # phase every run; 23-26 deg seen with 3.2 N m for 0.3 s, with correction on and off).
        self.assertGreater(peak, math.radians(20.0), "the pulse turned the robot less than 20 deg")
        self.assertLess(peak, math.radians(30.0), "the pulse turned the robot more than 30 deg")
        self.assertLess(est_err, math.radians(2.0), "the filter did not follow the pulse")
        if correction:
            self.assertIsNotNone(settle, "heading never returned within 3 deg")
            self.assertLessEqual(settle, 3.0)
        else:
            # Stays far outside the 3 deg band the correction returns to (17-18 deg seen after 4 s).
            self.assertGreater(abs(final), math.radians(10.0), "without correction the heading should stay off")


if __name__ == "__main__":
    rospy.init_node("test_sim_attitude")
    rostest.rosrun("quadruped_attitude", "sim_attitude", SimAttitude)
