#!/usr/bin/env python3
"""A simulated trial recorded by record.launch (quadruped_trials' trial runner: its own master; the trial
driver starts the recorder with the simulator held, before the reset that begins the trial), run twice at once:
0. the same trial twice: identical live measurements, and every message of the two bags' timelines identical
   (/sim/ground_truth, /joint_states, /imu/data, /gait/state; header seq aside), none lost; the same for an assist
   trial (the simulated worker pulls, the force follower drives), with the force chain's topics too;
1. analysed offline: the bag's mean speed agrees with the live /sim/ground_truth measurement within 2 %;
   the parameters, git revision and launch arguments are beside the bag and in it; no /clock in the bag;
2. its /imu/data_raw replayed twice through attitude_node: identical both times, and within 0.1 deg RMS
   of the bag's live /imu/data (the bag holds the filter's input from its first sample)."""
import io
import json
import os
import shutil
import subprocess
import tempfile
import threading
import unittest

import numpy as np
import rosbag
import rostest
import yaml

from quadruped_trials import trial

# Half real time: twice the slack of rosbag record's 100-message topic queues (CI runs two test packages at once).
RTF = 0.5
PROFILE = [[3.0, 0.15, 0.0, 0.0], [2.0, 0.10, 0.0, 0.3]]  # [s, m/s, m/s, rad/s]
COMPARED = ("/sim/ground_truth", "/joint_states", "/imu/data", "/gait/state")
# The walker of specs/follower_tuning.yaml at 0.15 m/s, admittance follower; the driver sends nothing.
ASSIST = {"profile": [[7.0, 0.0, 0.0, 0.0]], "settle": 3.0, "assist": True, "drive": "none", "real_time_factor": RTF,
          "sim_node/human/mode": "walker", "sim_node/human/profile": "constant", "sim_node/human/speed": 0.15,
          "sim_node/human/start_time": 3.0, "sim_node/physics/seed": 1, "force_follower/mode": "admittance"}
ASSIST_COMPARED = COMPARED + ("/loadcell/force", "/assist/cmd_vel_stamped", "/cmd_vel_stamped")


def bag_messages(path, topic):
    """{stamp [ns]: serialized message with header.seq 0} (seq counts messages since the node started)."""
    out = {}
    with rosbag.Bag(path) as b:
        for _, m, _ in b.read_messages(topics=[topic]):
            m.header.seq = 0
            buf = io.BytesIO()
            m.serialize(buf)
            out[m.header.stamp.to_nsec()] = buf.getvalue()
    return out


class RecordAnalyzeReplay(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.mkdtemp(prefix="record_analyze_")
        cls.twin_dir = os.path.join(cls.dir, "twin")
        # real_time_factor RTF: the simulator never outruns the recorder by more than half real time (rosbag
        # record's per-topic queues hold 100 messages). The twin runs at the same time, in its own master: the same
        # trial on a machine loaded by another.
        params = {"profile": PROFILE, "settle": 1.0, "real_time_factor": RTF}
        twin = {}
        # (plots: foot_tracking_rms_* is a figure of the foot plot)
        t = threading.Thread(target=lambda: twin.update(trial.run(dict(params), cls.twin_dir, time_limit=400.0,
                                                                  plots=True)))
        t.start()
        cls.row = trial.run(dict(params), cls.dir, time_limit=400.0, plots=True)
        t.join()
        cls.twin = twin
        # The force-following chain in a trial: the simulated worker pulls the handle, the follower drives.
        cls.assist = [{}, {}]
        runs = [threading.Thread(target=lambda i=i: cls.assist[i].update(trial.run(
            dict(ASSIST), os.path.join(cls.dir, "assist%d" % i), time_limit=400.0, plots=True))) for i in (0, 1)]
        for t in runs:
            t.start()
        for t in runs:
            t.join()
        print("trial row: %s" % json.dumps({k: cls.row.get(k) for k in ("status", "error", "wall_time", "live")},
                                           default=str))
        print("twin row: %s" % json.dumps({k: twin.get(k) for k in ("status", "error", "wall_time")}, default=str))

    @classmethod
    def tearDownClass(cls):
        if os.environ.get("KEEP_TRIAL_DIR"):
            print("kept %s" % cls.dir)
        else:
            shutil.rmtree(cls.dir, ignore_errors=True)

    def setUp(self):
        if self.row["status"] != "ok":
            with open(self.row["log"]) as f:
                tail = f.read()[-3000:]
            self.fail("trial %s: %s\n%s" % (self.row["status"], self.row.get("error"), tail))

    def same_trial(self, name, row, twin, topics):
        """The same trial twice: identical live measurements, and identical messages wherever both bags hold one.
        A bag may lose messages (rosbag record's 100-message topic queues, after the recorder was starved on a
        loaded machine): counted, printed, and then the bags' metrics are not compared (they differ for that)."""
        for r in (row, twin):
            self.assertEqual(r.get("status"), "ok", "%s: %s (log %s)" % (name, r.get("error"), r.get("log")))
            # A precondition, named: every cycle ran with its inputs.
            self.assertEqual(r["live"].get("fallbacks"), {}, "%s: cycles ran without their inputs" % name)
        self.assertEqual(row["live"]["live"], twin["live"]["live"], "%s: live measurements differ" % name)
        self.assertFalse(row["live"]["fallen"], name)
        gaps = (row["metrics"]["recorder_gaps"], twin["metrics"]["recorder_gaps"])
        for g in gaps:
            self.assertIsInstance(g, int, "%s: recorder_gaps not measured" % name)
        t1_ns = int(round(row["live"]["t1"] * 1e9))
        for topic in topics:
            a = bag_messages(row["bag"], topic)
            b = bag_messages(twin["bag"], topic)
            # The simulator runs on a little after the window (until the driver holds it for the recorder).
            sa, sb = sorted(k for k in a if k <= t1_ns), sorted(k for k in b if k <= t1_ns)
            common = sorted(set(sa) & set(sb))
            print("RESULT %s twice: %s: %d / %d messages up to t1, %d in both" % (name, topic, len(sa), len(sb),
                                                                                 len(common)))
            force_chain = topic in ASSIST_COMPARED[len(COMPARED):]  # 80 Hz on the 3.3 ms grid, commands + 20 ms
            self.assertLessEqual(min(sa[0], sb[0]), (0.0132 + 0.02 if force_chain else 0.0033) * 1e9,
                                 "%s: the bags do not begin at the trial's t = 0" % topic)
            self.assertGreater(len(common), 0.95 * max(len(sa), len(sb)), "%s: the bags hold other stamps" % topic)
            if not force_chain and gaps == (0, 0):
                self.assertEqual(sa, sb, topic)
                period = np.diff(sa)
                self.assertEqual(int(period.max()), int(period.min()), "%s: messages lost in a bag" % topic)
            differ = [k for k in common if a[k] != b[k]]
            self.assertEqual(differ, [], "%s: %d messages differ, first at %s ns" % (topic, len(differ), differ[:1]))
        if gaps != (0, 0):
            print("RESULT %s twice: the recorder lost messages (recorder_gaps %d and %d): metrics not compared" % (
                (name,) + gaps))
            return
        differ = {k: (v, twin["metrics"].get(k)) for k, v in row["metrics"].items()
                  if json.dumps(twin["metrics"].get(k)) != json.dumps(v)}  # (NaN equals NaN here)
        self.assertEqual(differ, {}, "%s: the bags' metrics differ" % name)

    def test_0_same_trial_twice(self):
        self.same_trial("trial", self.row, self.twin, COMPARED)

    def test_0b_same_assist_trial_twice(self):
        self.same_trial("assist trial", self.assist[0], self.assist[1], ASSIST_COMPARED)
        live = self.assist[0]["live"]["live"]["forward"]
        print("RESULT assist trial: the robot followed the 0.15 m/s walker at %.5f m/s" % live)
        self.assertAlmostEqual(live, 0.15, delta=0.015)

    def test_mean_speed_agrees_with_live(self):
        live = self.row["live"]["live"]["forward"]
        bag = self.row["metrics"]["mean_speed"]
        with open(os.path.join(self.dir, "analysis", "metrics.json")) as f:
            out = json.load(f)
        print("RESULT mean speed: bag %.5f m/s, live %.5f m/s (difference %.3f %%), window %s, "
              "%d ground-truth samples live" % (bag, live, 100.0 * (bag - live) / live, out["window"],
                                                self.row["live"]["samples"]))
        self.assertGreater(live, 0.05, "the robot did not walk")
        self.assertLess(abs(bag - live), 0.02 * abs(live), "bag %.5f live %.5f m/s" % (bag, live))
        self.assertEqual(out["window"]["source"], "/trial/event")
        self.assertEqual(out["metrics"]["falls"], 0)
        self.assertAlmostEqual(out["metrics"]["control_rate"], 1.0 / 0.0033, delta=1.0)
        self.assertIn("foot_fr.png", out["plots"])
        self.assertTrue(os.path.exists(os.path.join(self.dir, "analysis", "report.html")))

    def test_metadata_beside_and_in_the_bag(self):
        prefix = os.path.join(self.dir, "trial")
        with open(prefix + ".params.yaml") as f:
            params = yaml.safe_load(f)
        self.assertIn("<robot", params["robot_description"])
        self.assertIn("gait_node", params)
        with open(prefix + ".info.yaml") as f:
            info = yaml.safe_load(f)
        self.assertEqual(len(info["git"]["revision"]), 40)
        self.assertIn("trial.launch", info["launch_args"])
        self.assertTrue(any("trial.launch" in c for c in info["roslaunch"]), info["roslaunch"])
        with rosbag.Bag(prefix + ".bag") as b:
            topics = b.get_type_and_topic_info().topics
            comp = b.get_compression_info().compression
        self.assertNotIn("/clock", topics)
        for t in ("/trial/info", "/trial/event", "/tf", "/joint_states", "/sim/ground_truth", "/imu/data_raw",
                  "/imu/data", "/gait/state", "/gait/foot_targets", "/diagnostics"):
            self.assertIn(t, topics)
        self.assertEqual(comp, "lz4")

    def replay(self, name):
        out = os.path.join(self.dir, name + ".npz")
        p = subprocess.run(["rosrun", "quadruped_trials", "replay_attitude", self.row["bag"], "--out", out],
                           stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, timeout=400)
        self.assertEqual(p.returncode, 0, p.stderr[-3000:])
        return json.loads(p.stdout.strip().splitlines()[-1]), np.load(out)

    def test_attitude_replay_deterministic_and_agrees(self):
        s1, r1 = self.replay("replay1")
        s2, r2 = self.replay("replay2")
        print("RESULT attitude replay: %s; second run %s" % (json.dumps(s1), json.dumps(s2)))
        msg = "replay 1 %s, replay 2 %s" % (json.dumps(s1), json.dumps(s2))
        # Every sample after the filter's 0.5 s start window (150 samples at 300 Hz) is answered.
        self.assertGreaterEqual(s1["outputs"], s1["inputs"] - 160, msg)
        np.testing.assert_array_equal(r1["stamp_ns"], r2["stamp_ns"])
        np.testing.assert_array_equal(r1["q"], r2["q"])  # bit for bit
        self.assertGreater(s1["pairs"], 0.9 * s1["live_outputs"], msg)
        # The bag holds the trial from its t = 0 state: the replay saw the live filter's input sequence.
        self.assertTrue(s1["start"].startswith("live filter start"), msg)
        self.assertLess(s1["rms_deg"], 0.1, msg)


if __name__ == "__main__":
    import rospy
    rospy.init_node("test_record_analyze_replay", anonymous=True)
    rostest.rosrun("quadruped_trials", "record_analyze_replay", RecordAnalyzeReplay)
