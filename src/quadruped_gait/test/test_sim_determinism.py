#!/usr/bin/env python3
"""Identical runs: the same trial twice with one seed gives bit-identical /sim/ground_truth.

Run A on a quiet machine; run B beside a CPU hog (one busy loop per core, bounded in time) and a second
simulated robot walking its demo on its own ROS master. Each run restarts the loop (/sim/reset) and sends
its command profile ahead of time (quadruped_gait.trial). Every /sim/ground_truth message of the run is
kept as its serialised bytes without the header's seq (which counts on across runs); the two sequences
must be equal byte for byte and have one message per control cycle.
"""
import hashlib
import os
import signal
import socket
import struct
import subprocess
import sys
import threading
import time
import unittest

import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray
from quadruped_gait.trial import TrialDriver

# Stand up, forward with a turn, sideways, a stop, backwards: every input path of the gait.
PROFILE = [(1.5, 0.15, 0.0, 0.3), (1.0, 0.0, 0.05, 0.0), (0.5, 0.0, 0.0, 0.0), (1.0, -0.1, 0.0, -0.3)]
START = 2.5  # [s] sim time of the first command (the gait stands up in 1.5 s)
CYCLE_NS = 3300000  # control period of sim.yaml [ns]


def free_port():
    s = socket.socket()
    s.bind(("127.0.0.1", 0))
    port = s.getsockname()[1]
    s.close()
    return port


class Load:
    """A CPU hog per core and a second simulated robot (own master), stopped by stop()."""

    def __init__(self, seconds):
        self.procs = []
        hog = "import time\nend = time.monotonic() + %f\nwhile time.monotonic() < end:\n    pass\n" % seconds
        for _ in range(os.cpu_count() or 1):
            self.procs.append(subprocess.Popen([sys.executable, "-c", hog]))
        env = dict(os.environ)
        port = free_port()
        env["ROS_MASTER_URI"] = "http://127.0.0.1:%d" % port
        # Its own process group: stop() ends the roslaunch and everything it started.
        self.beside = subprocess.Popen(
            ["roslaunch", "-p", str(port), "--no-summary", "quadruped_bringup", "sim.launch",
             "demo:=true", "real_time_factor:=0.0"], env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
            start_new_session=True)

    def stop(self):
        for p in self.procs:
            p.kill()
        try:
            os.killpg(self.beside.pid, signal.SIGINT)
            self.beside.wait(timeout=30)
        except (ProcessLookupError, subprocess.TimeoutExpired):
            os.killpg(self.beside.pid, signal.SIGKILL)
        for p in self.procs:
            p.wait()


class SimDeterminism(unittest.TestCase):
    def setUp(self):
        self.lock = threading.Lock()
        self.raw = []  # (stamp ns, bytes without seq) of the current timeline
        self.diag = {}
        rospy.Subscriber("sim/ground_truth", rospy.AnyMsg, self.on_truth, queue_size=None, tcp_nodelay=True)
        rospy.Subscriber("diagnostics", DiagnosticArray, self.on_diag, queue_size=100)
        self.driver = TrialDriver()

    def on_truth(self, msg):
        b = bytes(msg._buff)
        secs, nsecs = struct.unpack("<II", b[4:12])
        stamp = secs * 1000000000 + nsecs
        with self.lock:
            if self.raw and stamp < self.raw[-1][0]:
                self.raw = []  # /sim/reset
            self.raw.append((stamp, b[4:]))

    def on_diag(self, msg):
        for s in msg.status:
            v = {x.key: x.value for x in s.values}
            for key in ("missed deadlines", "held cycles run without their /imu/data (wait bound passed)",
                        "held cycles run without their /imu/data (next /joint_states came)",
                        "cmd_vel_stamped late (stamp before the last cycle)", "cycles held for /imu/data"):
                if key in v:
                    self.diag[s.name + ": " + key] = v[key]

    def run_trial(self, label):
        d = self.driver
        end = d.start_trial(PROFILE, START)
        t0 = time.monotonic()
        d.wait_until(end + 0.5)
        wall = time.monotonic() - t0
        end_ns = int(round((end + 0.5) * 1e9))
        # /clock runs ahead of this subscriber's ground truth: wait for the last message too.
        deadline = time.monotonic() + 30.0
        while time.monotonic() < deadline:
            with self.lock:
                if self.raw and self.raw[-1][0] >= end_ns - CYCLE_NS:
                    break
            time.sleep(0.01)
        with self.lock:
            run = [r for r in self.raw if r[0] <= end_ns]
        digest = hashlib.sha256(b"".join(b for _, b in run)).hexdigest()
        print("RESULT %s: %d ground-truth messages to t = %.3f s, sha256 %s, %.1f s wall for the profile" % (
            label, len(run), end + 0.5, digest, wall))
        # One message per cycle from the reset on (none missed by this recorder).
        self.assertEqual([s for s, _ in run], [k * CYCLE_NS for k in range(len(run))], label + ": cycles missing")
        self.assertGreaterEqual(run[-1][0], end_ns - CYCLE_NS, label + ": run incomplete")
        return run, digest

    def test_identical_runs(self):
        self.driver.wait_for_stack()
        a, digest_a = self.run_trial("run A (quiet)")
        diag_a = dict(self.diag)
        load = Load(300.0)
        try:
            time.sleep(5.0)  # the robot beside starts up and walks
            b, digest_b = self.run_trial("run B (CPU hog and a second simulated robot beside)")
        finally:
            load.stop()
        print("diagnostics after A: %s" % diag_a)
        print("diagnostics after B: %s" % self.diag)
        self.assertEqual(len(a), len(b), "runs of different length")
        first = next((i for i, (x, y) in enumerate(zip(a, b)) if x[1] != y[1]), None)
        self.assertIsNone(first, "ground truth differs from t = %.4f s on" % (a[first][0] * 1e-9 if first is not None
                                                                             else 0.0))
        self.assertEqual(digest_a, digest_b)


if __name__ == "__main__":
    rospy.init_node("test_sim_determinism")
    rostest.rosrun("quadruped_gait", "sim_determinism", SimDeterminism)
