#!/usr/bin/env python3
"""Identical runs: the same trial twice with one seed gives bit-identical /sim/ground_truth.

Run A on a quiet machine; run B beside a CPU hog (one busy loop per core, bounded in time) and a second
simulated robot walking its demo on its own ROS master. Each run restarts the loop (/sim/reset) and sends
its command profile ahead of time (quadruped_gait.trial). Every /sim/ground_truth message of the run is
kept as its serialised bytes without the header's seq (which counts on across runs); the two sequences
must be equal byte for byte and have one message per control cycle. When they differ, the test also says where
the runs parted first on each topic of the loop (joint states and commands, IMU raw and filtered, foot targets,
gait state): the earliest of them is where the difference entered.
"""
import hashlib
import io
import os
import pickle
import signal
import struct
import subprocess
import sys
import threading
import time
import unittest

import rosgraph
import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray
from quadruped_msgs.msg import GaitState
from quadruped_gait.trial import TrialDriver, own_master

# Stand up, forward with a turn, sideways, a stop, backwards: every input path of the gait.
PROFILE = [(1.5, 0.15, 0.0, 0.3), (1.0, 0.0, 0.05, 0.0), (0.5, 0.0, 0.0, 0.0), (1.0, -0.1, 0.0, -0.3)]
START = 2.5  # [s] sim time of the first command (the gait stands up in 1.5 s)
CYCLE_NS = 3300000  # control period of sim.yaml [ns]
# The loop's topics, compared when the ground truth differs (all carry a header stamp after a 4-byte seq).
LOOP_TOPICS = ("joint_states", "joint_commands", "imu/data_raw", "imu/data", "gait/foot_targets", "gait/state")


def kill_group(proc, sig):
    """Signals proc's process group (its own session) unless it is gone already (e.g. `timeout` expired)."""
    try:
        os.killpg(proc.pid, sig)
    except ProcessLookupError:
        pass
    proc.wait()


class Load:
    """A CPU hog per core and a second simulated robot (own master), stopped by stop()."""

    def __init__(self, seconds):
        self.procs = []
        hog = "import time\nend = time.monotonic() + %f\nwhile time.monotonic() < end:\n    pass\n" % seconds
        for _ in range(os.cpu_count() or 1):
            self.procs.append(subprocess.Popen([sys.executable, "-c", hog]))
        env = dict(os.environ)
        # `timeout`: the robot beside and its master end by themselves if this test is killed (a rostest time
        # limit) before stop(); orphaned, they loaded every later test and served their topics.
        self.limit = ["timeout", "%d" % int(seconds)]
        self.master, env["ROS_MASTER_URI"] = own_master(env, self.limit)
        # Its own process group: stop() ends the roslaunch and everything it started.
        self.beside = subprocess.Popen(
            self.limit + ["roslaunch", "--no-summary", "quadruped_bringup", "sim.launch", "demo:=true",
                          "real_time_factor:=0.0"],
            env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)

    def stop(self):
        for p in self.procs:
            p.kill()
        try:
            os.killpg(self.beside.pid, signal.SIGINT)
            self.beside.wait(timeout=30)
        except (ProcessLookupError, subprocess.TimeoutExpired):
            kill_group(self.beside, signal.SIGKILL)
        for p in self.procs:
            p.wait()
        kill_group(self.master, signal.SIGTERM)


class SimDeterminism(unittest.TestCase):
    def setUp(self):
        self.lock = threading.Lock()
        self.raw = []  # (stamp ns, bytes without seq) of the current timeline
        self.loop = {t: [] for t in LOOP_TOPICS}  # the same for the loop's topics
        self.diag = {}
        # DETERMINISM_DUMP: every message in arrival order too, across resets (for a closer look by hand).
        self.arrivals = [] if os.environ.get("DETERMINISM_DUMP") else None
        # First: rospy keeps one subscription per topic and process; a later subscriber's queue_size=None does not
        # change the queue (gait/state keeps TrialDriver's size, so that topic's report may miss messages).
        self.driver = TrialDriver()
        rospy.Subscriber("sim/ground_truth", rospy.AnyMsg, self.on_truth, queue_size=None, tcp_nodelay=True)
        for topic in LOOP_TOPICS:
            # gait/state: TrialDriver's subscription, so its type.
            rospy.Subscriber(topic, GaitState if topic == "gait/state" else rospy.AnyMsg, self.on_loop,
                             callback_args=topic, queue_size=None, tcp_nodelay=True)
        rospy.Subscriber("diagnostics", DiagnosticArray, self.on_diag, queue_size=100)

    @staticmethod
    def _append(timeline, msg):
        if isinstance(msg, rospy.AnyMsg):
            b = bytes(msg._buff)
        else:
            buf = io.BytesIO()
            msg.serialize(buf)
            b = buf.getvalue()
        secs, nsecs = struct.unpack("<II", b[4:12])
        stamp = secs * 1000000000 + nsecs
        if timeline and stamp < timeline[-1][0]:
            del timeline[:]  # /sim/reset
        timeline.append((stamp, b[4:]))

    def on_truth(self, msg):
        with self.lock:
            self._append(self.raw, msg)
            if self.arrivals is not None:
                self.arrivals.append(("sim/ground_truth", self.raw[-1]))

    def on_loop(self, msg, topic):
        with self.lock:
            self._append(self.loop[topic], msg)
            if self.arrivals is not None:
                self.arrivals.append((topic, self.loop[topic][-1]))

    def on_diag(self, msg):
        for s in msg.status:
            v = {x.key: x.value for x in s.values}
            for key in ("missed deadlines", "held cycles run without their /imu/data (wait bound passed)",
                        "held cycles run without their /imu/data (next /joint_states came)",
                        "cmd_vel_stamped late (stamp before the last cycle)", "cycles held for /imu/data",
                        "cmd_vel_stamped received", "cmd_vel_stamped pending", "restarts (stamp jumped back)",
                        "commands from before a reset dropped"):
                if key in v:
                    self.diag[s.name + ": " + key] = v[key]

    def run_trial(self, label):
        d = self.driver
        if self.arrivals is not None:
            self.arrivals.append(("trial", label))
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
            loop = {t: [r for r in v if r[0] <= end_ns] for t, v in self.loop.items()}
        # One publisher: a second simulator on this master (e.g. another test's, through a port taken twice)
        # would mix its ground truth into the run.
        pubs = [n for topic, nodes in rosgraph.Master(rospy.get_name()).getSystemState()[0]
                if topic == rospy.resolve_name("sim/ground_truth") for n in nodes]
        self.assertEqual(len(pubs), 1, label + ": publishers of sim/ground_truth: %s" % pubs)
        digest = hashlib.sha256(b"".join(b for _, b in run)).hexdigest()
        print("RESULT %s: %d ground-truth messages to t = %.3f s, sha256 %s, %.1f s wall for the profile" % (
            label, len(run), end + 0.5, digest, wall))
        # One message per cycle from the reset on (none missed by this recorder).
        self.assertEqual([s for s, _ in run], [k * CYCLE_NS for k in range(len(run))], label + ": cycles missing")
        self.assertGreaterEqual(run[-1][0], end_ns - CYCLE_NS, label + ": run incomplete")
        return run, digest, loop

    @staticmethod
    def first_difference(a, b):
        """Stamp [s] of the first message that differs between two runs of one topic, None if none does (over the
        messages both runs have: the last ones may still be on their way)."""
        # By stamp: a message of the old timeline delivered after the reset may sit in one run's list.
        ka, kb = dict(a), dict(b)
        for stamp in sorted(set(ka) & set(kb)):
            if ka[stamp] != kb[stamp]:
                return stamp * 1e-9
        return None

    def test_identical_runs(self):
        self.driver.wait_for_stack()
        a, digest_a, loop_a = self.run_trial("run A (quiet)")
        diag_a = dict(self.diag)
        load = Load(300.0)
        try:
            time.sleep(5.0)  # the robot beside starts up and walks
            b, digest_b, loop_b = self.run_trial("run B (CPU hog and a second simulated robot beside)")
        finally:
            load.stop()
        print("diagnostics after A: %s" % diag_a)
        print("diagnostics after B: %s" % self.diag)
        parted = {t: self.first_difference(loop_a[t], loop_b[t]) for t in LOOP_TOPICS}
        if os.environ.get("DETERMINISM_DUMP"):  # for a closer look by hand (pickle of both runs' messages)
            with open(os.environ["DETERMINISM_DUMP"], "wb") as f:
                pickle.dump({"a": a, "b": b, "loop_a": loop_a, "loop_b": loop_b, "arrivals": self.arrivals}, f)
        print("loop topics: first difference between the runs (s; None: identical): %s" % parted)
        self.assertEqual(len(a), len(b), "runs of different length")
        first = next((i for i, (x, y) in enumerate(zip(a, b)) if x[1] != y[1]), None)
        self.assertIsNone(first, "ground truth differs from t = %.4f s on; loop topics first differ at %s" % (
            a[first][0] * 1e-9 if first is not None else 0.0, parted))
        self.assertEqual(digest_a, digest_b)


if __name__ == "__main__":
    rospy.init_node("test_sim_determinism")
    rostest.rosrun("quadruped_gait", "sim_determinism", SimDeterminism)
