#!/usr/bin/env python3
"""A sweep of 4 short simulated trials on a LocalCluster of 2 workers; every trial's metrics are those of the
same trial run alone, exactly (the trial driver holds the simulator across the reset and the schedule:
package README). A resumed sweep runs nothing again. A failing trial and a hung one are rows with their logs,
and the sweep goes on."""
import io
import json
import os
import shutil
import tempfile
import unittest

import rostest

from quadruped_trials import sweep, trial
from quadruped_trials.reference_trials import SPEC, METRICS


class SweepLocal(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.mkdtemp(prefix="sweep_local_")

    @classmethod
    def tearDownClass(cls):
        if not os.environ.get("KEEP_TRIAL_DIR"):
            shutil.rmtree(cls.dir, ignore_errors=True)

    def test_sweep_against_alone(self):
        out = os.path.join(self.dir, "sweep")
        progress = io.StringIO()
        rows = sweep.run_sweep(SPEC, out, workers=2, stream=progress)
        print(progress.getvalue())
        self.assertEqual(len(rows), 4)
        self.assertIn("4/4 trials done, 0 failed", progress.getvalue())
        for r in rows:
            self.assertEqual(r["status"], "ok", "%s: %s (log %s)" % (r.get("key"), r.get("error"), r.get("log")))
        with open(os.path.join(out, "results.csv")) as f:
            lines = f.read().splitlines()
        self.assertEqual(len(lines), 5)
        self.assertIn("mean_speed", lines[0])
        self.assertTrue(os.path.exists(os.path.join(out, "speed.png")))
        self.assertTrue(os.path.exists(os.path.join(out, "best.csv")))
        for r in rows:
            self.assertIsNotNone(r["metrics"], r)
            missing = [n for n in METRICS if r["metrics"].get(n) is None]
            self.assertEqual(missing, [], "sweep row %s lacks %s: %s" % (r["key"], missing, r.get("unavailable")))
            alone = trial.run(sweep.trial_params(r["params"]), os.path.join(self.dir, "alone", r["key"]),
                              time_limit=300.0)
            self.assertEqual(alone["status"], "ok", alone.get("error"))
            missing = [n for n in METRICS if alone["metrics"].get(n) is None]
            self.assertEqual(missing, [], "alone run lacks %s: %s" % (missing, alone.get("unavailable")))
            # The same trial: the live measurement (the driver's own, complete) to the last bit ...
            self.assertEqual(r["live"]["live"], alone["live"]["live"], "live measurement of %s" % r["params"])
            self.assertEqual(r["live"].get("fallbacks"), {}, "cycles ran without their inputs: %s" % r["params"])
            # ... and every metric of the bags, unless a bag lost messages (rosbag record's 100-message queues after
            # the recorder was starved on a loaded machine: other figures from the same trial).
            gaps = (r["metrics"].get("recorder_gaps"), alone["metrics"].get("recorder_gaps"))
            for g in gaps:
                self.assertIsInstance(g, int, "recorder_gaps not measured: %s" % r["params"])
            for name in sorted(set(r["metrics"]) | set(alone["metrics"])):
                a, b = r["metrics"].get(name), alone["metrics"].get(name)
                if name in METRICS:
                    print("RESULT %s %s: sweep %r alone %r" % (json.dumps(r["params"]), name, a, b))
                if gaps == (0, 0):
                    self.assertEqual(json.dumps(a), json.dumps(b), "%s of %s: sweep %r, alone %r" % (
                        name, r["params"], a, b))
            if gaps != (0, 0):
                print("RESULT %s: the recorder lost messages (recorder_gaps %s and %s): bag metrics not compared" % (
                    json.dumps(r["params"]), gaps[0], gaps[1]))
        # Resume: everything is done, nothing runs again.
        progress = io.StringIO()
        again = sweep.run_sweep(SPEC, out, workers=2, stream=progress)
        self.assertIn("4 done before, 0 to run", progress.getvalue())
        self.assertEqual([r["key"] for r in again], [r["key"] for r in rows])

    def test_failed_and_hung_trials_are_rows(self):
        spec = {"time_limit": 300, "base": {"settle": 0.5, "stand_time": 0.5, "profile": [[1.0, 0.1, 0.0, 0.0]]},
                "grid": {"case": ["bad", "hung"]}}
        trials = sweep.expand(spec)
        # A simulator that refuses its parameters (the launch ends at once) and one that cannot finish in 3 s.
        trials[0]["sim_node/physics/control_period"] = -1.0
        trials[1]["time_limit"] = 3.0
        trials[1]["profile"] = [[600.0, 0.1, 0.0, 0.0]]
        out = os.path.join(self.dir, "bad")
        progress = io.StringIO()
        rows = sweep.run_trials(trials, out, workers=2, time_limit=300, stream=progress)
        print(progress.getvalue())
        self.assertEqual(len(rows), 2)
        bad, hung = rows
        self.assertEqual(bad["status"], "failed", bad)
        self.assertTrue(os.path.exists(bad["log"]))
        self.assertEqual(hung["status"], "timeout", hung)
        self.assertIn("process group killed", hung["error"])
        self.assertIn("2/2 trials done, 2 failed", progress.getvalue())


if __name__ == "__main__":
    import rospy
    rospy.init_node("test_sweep_local", anonymous=True)
    rostest.rosrun("quadruped_trials", "sweep_local", SweepLocal)
