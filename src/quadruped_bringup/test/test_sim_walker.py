#!/usr/bin/env python3
"""Simulator trial of force following: the walker human model walks its own path (straight or an arc)
with a speed profile and holds the handle through a spring-damper and a rotational grip; the robot
(force_follower -> command_mux -> gait) must follow it. Measured on /sim/ground_truth, /loadcell/force and
cmd_vel_stamped (the mux's output in stamped mode) in sim time; prints the figures (speed, handle force
peak/mean/RMS deviation, command ripple, body-speed ripple, settling times, path deviation, stop time).

Reproducible (README of quadruped_gait, "Identical runs"): the trial waits for the stack, then /sim/reset
starts sim, attitude filter, gait, force_follower and command_mux over at t = 0 together (the follower and
the mux count a clock reset); the whole force chain is in lockstep (the follower stamps its command at the
force's stamp + command_delay, the mux forwards that stamp on cmd_vel_stamped, the gait applies it at that
cycle), so the run runs uncapped (real_time_factor 0) and gives the same ground truth bit for bit. The
test fails if the gait ran any cycle without its inputs (missed deadlines, cycles run without /imu/data,
cmd_vel_stamped late: TrialDriver's fallback counters, counted from 0.5 s after the reset) and prints a RESULT line with
the figures and a sha256 digest of every ground-truth message from the reset to the end.

Parameters (private):
  walker_speed  [m/s] the walker's speed in the measured window (as given to sim_node)
  start_time    [s] sim time the walker starts
  settle        [s] after the start, before measuring (default 6)
  duration      [s] measured window (default 8)
  speed_tol     relative tolerance of the robot's mean speed (default 0.1)
  steps         [[t, v], ...] the walker's speed steps: settling time of each (band settle_band)
  settle_band   [m/s] settled: the one-gait-period mean speed stays within this of the new speed (0.015)
  max_settling  [s] every step settles within this (default 3)
  arc           [turn_distance, radius, angle] the walker's arc: the handle must stay within path_tol
  path_tol      [m] (default 0.15)
  handle_offset [x, y] loadcell_link in base_link (URDF loadcell_joint)
  release_time  [s] the worker releases the button: the command must be zero within max_stop
  max_stop      [s] (default 0.5)
  max_cmd_ripple, min_cmd_ripple [m/s] bounds of the std of /cmd_vel linear.x in the window (optional)
  max_force_dev, min_force_dev [N] bounds of the RMS deviation of force.x in the window (optional)
  expect_speed  [m/s] recorded robot speed (optional): |speed - expect_speed| <= margin_speed (0.003)
  dump          file to write the run's commands and ground-truth messages to (optional, by hand)
"""
import bisect
import hashlib
import math
import threading
import time
import unittest

import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import TwistStamped, WrenchStamped
from nav_msgs.msg import Odometry
from quadruped_gait.trial import TrialDriver
from quadruped_msgs.msg import GaitState
from std_msgs.msg import Bool, String

GAIT_PERIOD = 0.5  # [s] Table 1's T: speeds are averaged over one period to remove the trot sway
CYCLE_NS = 3300000  # control period of sim.yaml [ns]: one ground-truth message per cycle
# Diagnostics counters that say a cycle ran without one of its inputs (then the run is not reproducible);
# TrialDriver.FALLBACKS plus the other ways a held cycle can run without its inputs.
FALLBACKS = ("missed deadlines", "held cycles run without their /imu/data (wait bound passed)",
             "held cycles run without their /imu/data (next /joint_states came)",
             "cmd_vel_stamped late (stamp before the last cycle)",
             "held cycles run without their cmd_vel_stamped (wait bound passed)")
# [s] sim time after /sim/reset of the fallback baseline (restart()).
BASELINE_AFTER_RESET = 0.5
# Reported with the figures: the follower and the mux must have seen the reset.
RESETS = ("clock resets", "restarts (stamp jumped back)", "rejected commands", "cycles held for cmd_vel_stamped",
          "cmd_vel_stamped dropped (over 1 s ahead of the stream)")


def mean_std(values):
    if not values:
        return 0.0, 0.0
    m = sum(values) / len(values)
    return m, math.sqrt(sum((v - m) ** 2 for v in values) / len(values))


def yaw_of(q):
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


def path_points(origin, heading, arc, length, ds=0.002):
    """The walker's path (as HumanModel::pathPoint), sampled every ds up to length."""
    d, r, a = arc
    sign = 1.0 if a >= 0.0 else -1.0
    ux, uy = math.cos(heading), math.sin(heading)
    cx, cy = origin[0] + d * ux - sign * r * uy, origin[1] + d * uy + sign * r * ux
    pts = []
    s = 0.0
    while s <= length:
        if s <= d:
            pts.append((origin[0] + s * ux, origin[1] + s * uy))
        else:
            phi = sign * min(s - d, r * abs(a)) / r
            h = heading + phi
            # centre to the point: the start offset (sign r (sin h0, -cos h0)) rotated by phi
            px, py = cx + sign * r * math.sin(h), cy - sign * r * math.cos(h)
            after = s - d - r * abs(a)
            if after > 0.0:
                px, py = px + after * math.cos(h), py + after * math.sin(h)
            pts.append((px, py))
        s += ds
    return pts


class SimFollow(unittest.TestCase):
    def setUp(self):
        self.lock = threading.Lock()
        self.truth = []  # (t, x, y, yaw, body vx) of the current timeline
        self.raw = []  # ground-truth messages as sent (without seq) of the current timeline
        self.forces = []  # (t, fx, fy, tz)
        self.cmds = []  # (stamp, vx) of cmd_vel_stamped: the time each command takes effect
        self.cmd_digest = hashlib.sha256()
        self.active = set()
        self.fallen = False
        self.diag = {}  # "<status>: <key>" -> (value, stamp [s])
        self.start = rospy.get_param("~start_time")
        self.mode_at_start = None
        rospy.Subscriber("sim/ground_truth", rospy.AnyMsg, self.on_truth, queue_size=None, tcp_nodelay=True)
        rospy.Subscriber("loadcell/force", WrenchStamped, self.on_force, queue_size=None)
        rospy.Subscriber("cmd_vel_stamped", TwistStamped, self.on_cmd, queue_size=None)
        rospy.Subscriber("mux/active", String, self.on_active)
        rospy.Subscriber("sim/fallen", Bool, self.on_fallen)
        rospy.Subscriber("gait/state", GaitState, self.on_gait)
        rospy.Subscriber("diagnostics", DiagnosticArray, self.on_diag, queue_size=100)
        self.driver = TrialDriver()
        self.wall_start = time.monotonic()

    def on_truth(self, raw):
        b = bytes(raw._buff)
        msg = Odometry()
        msg.deserialize(b)
        p = msg.pose.pose.position
        t = msg.header.stamp.to_sec()
        with self.lock:
            if self.truth and t < self.truth[-1][0]:
                self.truth, self.raw = [], []  # /sim/reset: a new timeline
            self.truth.append((t, p.x, p.y, yaw_of(msg.pose.pose.orientation), msg.twist.twist.linear.x))
            self.raw.append((msg.header.stamp.to_nsec(), b[4:]))

    def on_force(self, msg):
        w = msg.wrench
        with self.lock:
            if self.forces and msg.header.stamp.to_sec() < self.forces[-1][0]:
                self.forces = []
            self.forces.append((msg.header.stamp.to_sec(), w.force.x, w.force.y, w.torque.z))

    def on_cmd(self, msg):
        t = msg.header.stamp.to_sec()
        with self.lock:
            if self.cmds and t < self.cmds[-1][0] - 1.0:
                self.cmds = []  # /sim/reset (stamps of one timeline differ in order by at most the mux's max_lead)
            self.cmds.append((t, msg.twist.linear.x))

    def on_active(self, msg):
        self.active.add(msg.data)

    def on_gait(self, msg):
        if self.mode_at_start is None and msg.header.stamp.to_sec() >= self.start:
            self.mode_at_start = msg.mode

    def on_fallen(self, msg):
        self.fallen = self.fallen or msg.data

    def on_diag(self, msg):
        t = msg.header.stamp.to_sec()
        now = self.driver.now()
        if now is not None and t > now + 1.0:
            return  # sent before /sim/reset, arriving after it
        with self.lock:
            for status in msg.status:
                for kv in status.values:
                    if kv.key in FALLBACKS or kv.key in RESETS:
                        k = status.name + ": " + kv.key
                        if kv.key in FALLBACKS and k in self.diag and self.diag[k][0] != kv.value:
                            print("fallback counter %s: %s -> %s at t = %.3f s" % (k, self.diag[k][0], kv.value, t))
                        self.diag[k] = (kv.value, t, kv.key)

    def counters(self, keys):
        with self.lock:
            return {k: int(v) for k, (v, _, key) in self.diag.items() if key in keys}

    def restart(self):
        """Waits for the stack, then /sim/reset: sim, filter, gait, follower and mux start over at t = 0. A command
        of the old timeline still on its way when the gait restarts is dropped by the gait (over 1 s ahead of the
        stream), so the old timeline must have passed 2 s."""
        d = self.driver
        # The stack is up (all its nodes start over together at the reset): /clock runs, the gait is there, the
        # attitude filter publishes an orientation, and the gait reports a mode (any: before the reset the walker
        # may already be pulling it).
        d.wait_for_stack(mode=None)
        # ... and the follower and the mux: the mux forwards the follower's commands.
        d.wait_for(lambda: "follower" in self.active and self.cmds, "command_mux forwarding force_follower")
        d.wait_until(2.0)
        nodes = (("gait_node", FALLBACKS), ("sim_node", FALLBACKS))
        t_reset = d.now()
        d.restart()
        with self.lock:
            self.diag = {}  # from now on: the counters as of the new timeline
        self.t_reset = (t_reset, time.monotonic() - self.wall_start)
        self.fallen = False  # (the latched /sim/fallen of the reset has arrived: it precedes t = 0.1 s)
        self.mode_at_start = None
        # The baseline is the first report of the new timeline at or after BASELINE_AFTER_RESET: between the last
        # report before the reset and the reset the old timeline runs on (up to 1 s of sim time; on a loaded
        # machine its walker may start and its start-up churn count holds), which is not this trial. The first
        # BASELINE_AFTER_RESET s after the reset (the gait standing up on a zero command) are left out of the
        # check; the ground-truth digest of the RESULT line covers them.
        d.wait_for(lambda: self.diag_after(BASELINE_AFTER_RESET, nodes),
                   "diagnostics after t = %.2f s of the new timeline" % BASELINE_AFTER_RESET)
        self.baseline_t = BASELINE_AFTER_RESET
        before = self.counters(FALLBACKS)
        return before

    def period_speed(self, truth, times, t):
        """Mean horizontal speed [m/s] over the gait period centred on t (path length of 0.05 s chords)."""
        i0 = bisect.bisect_left(times, t - 0.5 * GAIT_PERIOD)
        i1 = bisect.bisect_right(times, t + 0.5 * GAIT_PERIOD) - 1
        if i1 <= i0:
            return float("nan")
        idx = list(range(i0, i1, 15)) + [i1]  # every ~50 ms (3.3 ms samples)
        length = sum(math.hypot(truth[b][1] - truth[a][1], truth[b][2] - truth[a][2]) for a, b in zip(idx, idx[1:]))
        return length / (truth[i1][0] - truth[i0][0])

    def test_follow(self):
        name = rospy.get_param("~name", "sim_walker")
        v_walk = rospy.get_param("~walker_speed")
        start = self.start
        settle = rospy.get_param("~settle", 6.0)
        duration = rospy.get_param("~duration", 8.0)
        tol = rospy.get_param("~speed_tol", 0.1)
        steps = rospy.get_param("~steps", [])
        arc = rospy.get_param("~arc", [])
        release = rospy.get_param("~release_time", -1.0)
        t0, t1 = start + settle, start + settle + duration
        t_end = t1 + (1.5 if release >= 0.0 else 0.0)
        d = self.driver
        fallbacks_before = self.restart()
        wall0 = time.monotonic()
        d.wait_until(t_end + 0.01)
        wall = time.monotonic() - wall0
        end_ns = int(round(t_end * 1e9))
        d.wait_for(lambda: self.last_stamp() >= end_ns - CYCLE_NS, "ground truth up to t = %.3f s" % t_end)
        # The counters as of after the end: a diagnostics message of the gait stamped after it.
        d.wait_for(lambda: self.diag_after(t_end + 0.01), "diagnostics after t = %.3f s" % t_end)
        with self.lock:
            truth = [s for s in self.truth if s[0] <= t_end]
            raw = [r for r in self.raw if r[0] <= end_ns]
            forces = list(self.forces)
            cmds = list(self.cmds)
        digest = hashlib.sha256(b"".join(b for _, b in raw)).hexdigest()
        cmd_digest = hashlib.sha256("".join("%d %r;" % (int(round(t * 1e9)), c) for t, c in cmds
                                            if t <= t_end).encode()).hexdigest()
        fallbacks = self.counters(FALLBACKS)
        new_fallbacks = {k: v - fallbacks_before.get(k, 0) for k, v in fallbacks.items()
                         if v != fallbacks_before.get(k, 0)}
        resets = self.counters(RESETS)
        dump = rospy.get_param("~dump", "")
        if dump:  # by hand: the run's commands and ground truth, to find where two runs part
            with open(dump, "w") as f:
                f.writelines("cmd %d %r\n" % (int(round(t * 1e9)), c) for t, c in cmds)
                f.writelines("truth %d %s\n" % (ns, b.hex()) for ns, b in raw)
        # One ground-truth message per cycle from the reset on (none missed by this recorder).
        self.assertEqual([r[0] for r in raw], [k * CYCLE_NS for k in range(len(raw))], "ground-truth cycles missing")
        times = [s[0] for s in truth]
        window = [s for s in truth if t0 <= s[0] <= t1]
        self.assertGreater(len(window), 100, "too few ground-truth samples in the window")
        # Mean speed along the robot's own path (chords every gait period: the trot sway cancels).
        marks = [t0 + k * GAIT_PERIOD for k in range(int(duration / GAIT_PERIOD) + 1)]
        pts = [truth[min(bisect.bisect_left(times, m), len(truth) - 1)] for m in marks]
        v = sum(math.hypot(b[1] - a[1], b[2] - a[2]) for a, b in zip(pts, pts[1:])) / (pts[-1][0] - pts[0][0])
        fx = [f[1] for f in forces if t0 <= f[0] <= t1]
        f_mean, f_dev = mean_std(fx)
        f_peak = max(math.hypot(f[1], f[2]) for f in forces if start <= f[0] <= t1)
        c_mean, c_ripple = mean_std([c for t, c in cmds if t0 <= t <= t1])
        b_mean, b_ripple = mean_std([s[4] for s in window])
        print("RESULT %s: robot %.4f m/s (walker %.3f), force.x mean %.3f N dev %.3f N peak %.3f N, cmd vx %.5f "
              "ripple %.5f m/s, body ripple %.5f m/s; %d ground-truth messages to t = %.2f s sha256 %s; %d commands "
              "sha256 %s; %.1f s wall (sim %.1f s; reset at sim %.2f s, %.1f s wall after the test started); fallbacks "
              "in the trial (from t = %.2f s after the reset) %s (all since start: %s); %s" % (
                  name, v, v_walk, f_mean, f_dev, f_peak, c_mean, c_ripple, b_ripple, len(raw), t_end, digest[:16],
                  len([c for c in cmds if c[0] <= t_end]), cmd_digest[:16], wall, t_end, self.t_reset[0],
                  self.t_reset[1], self.baseline_t, new_fallbacks or "none",
                  d.fallback_report() or "none", ", ".join("%s %d" % kv for kv in sorted(resets.items()))))
        print("%s: walker %.3f m/s, robot %.3f m/s (%+.1f %%); handle force.x mean %.2f N, RMS deviation %.2f N, "
              "peak |f| %.2f N; cmd_vel_stamped vx %.4f m/s, ripple (std) %.4f m/s; body vx %.4f m/s, ripple (std) "
              "%.4f m/s; mux inputs %s" % (name, v_walk, v, 100.0 * (v / v_walk - 1.0), f_mean, f_dev, f_peak,
                                           c_mean, c_ripple, b_mean, b_ripple, sorted(self.active)))
        self.assertIn(self.mode_at_start, ("standing", "walking"),
                      "the gait was not standing when the walker started (nodes up too late?)")
        self.assertFalse(self.fallen, "the robot fell")
        self.assertEqual(new_fallbacks, {}, "lockstep fallbacks in the trial (not reproducible): %s" % new_fallbacks)
        for node in ("force_follower", "command_mux"):
            self.assertTrue(any(k.startswith(node) and k.endswith("clock resets") and n >= 1 for k, n in resets.items()),
                            "%s did not count the clock reset of /sim/reset: %s" % (node, resets))
        self.assertIn("follower", self.active)
        self.assertAlmostEqual(v, v_walk, delta=tol * v_walk)
        expect = rospy.get_param("~expect_speed", None)
        if expect is not None:
            margin = rospy.get_param("~margin_speed", 0.003)
            self.assertLessEqual(abs(v - expect), margin, "speed %.4f m/s, recorded %.4f +- %.4f" % (v, expect, margin))
        self.assertGreater(f_mean, 1.0)
        self.assertLess(f_mean, 50.0)
        self.check_bounds(c_ripple, "cmd_ripple", "m/s")
        self.check_bounds(f_dev, "force_dev", "N")
        if steps:
            self.check_steps(name, truth, times, steps, t1)
        if arc:
            self.check_arc(name, truth, arc, t1)
        if release >= 0.0:
            self.check_release(name, truth, times, forces, cmds, release)

    def last_stamp(self):
        with self.lock:
            return self.raw[-1][0] if self.raw else -1

    def diag_after(self, t, nodes=(("gait_node", FALLBACKS), ("sim_node", FALLBACKS), ("force_follower", RESETS),
                                   ("command_mux", RESETS))):
        """Diagnostics of the given nodes (the keys they must carry) stamped at or after t have arrived."""
        with self.lock:
            items = list(self.diag.items())
        return all(any(k.startswith(node) and st >= t for k, (_, st, key) in items if key in keys)
                   for node, keys in nodes)

    def check_bounds(self, value, key, unit):
        hi = rospy.get_param("~max_" + key, None)
        lo = rospy.get_param("~min_" + key, None)
        if hi is not None:
            self.assertLess(value, hi, "%s %.4f %s not below %.4f" % (key, value, unit, hi))
        if lo is not None:
            self.assertGreater(value, lo, "%s %.4f %s not above %.4f" % (key, value, unit, lo))

    def check_steps(self, name, truth, times, steps, t_end):
        band = rospy.get_param("~settle_band", 0.015)
        max_settling = rospy.get_param("~max_settling", 3.0)
        for k, (ts, vs) in enumerate(steps):
            te = steps[k + 1][0] if k + 1 < len(steps) else t_end
            grid = [ts + 0.05 * i for i in range(int((te - ts - 0.5 * GAIT_PERIOD) / 0.05) + 1)]
            speeds = [self.period_speed(truth, times, t) for t in grid]
            settled = None
            for i in range(len(grid)):
                if all(abs(s - vs) <= band for s in speeds[i:]):
                    settled = grid[i] - ts
                    break
            print("%s: step to %.2f m/s at %.1f s: settling time %s (band +-%.3f m/s, one-period mean speed)" %
                  (name, vs, ts, "%.2f s" % settled if settled is not None else "none", band))
            if k == 0:
                continue  # the first step starts from standing: speed-up is not a step response of walking
            self.assertIsNotNone(settled, "step %d never settled" % k)
            self.assertLess(settled, max_settling)

    def check_arc(self, name, truth, arc, t_end):
        ox, oy = rospy.get_param("~handle_offset")
        # The path starts where the handle was at t = 0 (HumanModel::reset), heading along it.
        x0, y0, yaw0 = truth[0][1], truth[0][2], truth[0][3]
        origin = (x0 + math.cos(yaw0) * ox - math.sin(yaw0) * oy, y0 + math.sin(yaw0) * ox + math.cos(yaw0) * oy)
        pts = path_points(origin, yaw0, arc, arc[0] + arc[1] * abs(arc[2]) + 1.0)
        worst = 0.0
        for s in truth[::10]:
            if s[0] < self.start or s[0] > t_end:
                continue
            hx = s[1] + math.cos(s[3]) * ox - math.sin(s[3]) * oy
            hy = s[2] + math.sin(s[3]) * ox + math.cos(s[3]) * oy
            worst = max(worst, min(math.hypot(hx - px, hy - py) for px, py in pts))
        turned = math.degrees(truth[-1][3] - yaw0)
        print("%s: handle within %.3f m of the hand's path (arc radius %.2f m, %.0f deg); robot turned %.1f deg" %
              (name, worst, arc[1], math.degrees(arc[2]), turned))
        self.assertLess(worst, rospy.get_param("~path_tol", 0.15))
        self.assertAlmostEqual(turned, math.degrees(arc[2]), delta=20.0)

    def check_release(self, name, truth, times, forces, cmds, release):
        max_stop = rospy.get_param("~max_stop", 0.5)
        zero = [t for t, c in cmds if t >= release and abs(c) < 1e-6]
        t_zero = zero[0] - release if zero else float("inf")
        moving_after = [c for t, c in cmds if t >= release + max_stop and abs(c) >= 1e-6]
        # Still pushing when released: the stop is the button's doing, not the dead-band's.
        f_after, _ = mean_std([f[1] for f in forces if release <= f[0] <= release + max_stop])
        v_before = self.period_speed(truth, times, release - 0.5 * GAIT_PERIOD)
        v_after = self.period_speed(truth, times, release + max_stop + 0.5 * GAIT_PERIOD)
        print("%s: button released at %.1f s: command (cmd_vel_stamped) zero after %.3f s, push %.2f N meanwhile; "
              "body speed %.3f "
              "m/s before, %.3f m/s over the gait period from release + %.1f s" %
              (name, release, t_zero, f_after, v_before, v_after, max_stop))
        self.assertLess(t_zero, max_stop)
        self.assertEqual(moving_after, [], "non-zero commands after the stop")
        self.assertGreater(f_after, 1.5)
        self.assertLess(v_after, rospy.get_param("~max_speed_after_stop", 0.03))


if __name__ == "__main__":
    rospy.init_node("test_sim_walker")
    rostest.rosrun("quadruped_bringup", "sim_walker", SimFollow)
