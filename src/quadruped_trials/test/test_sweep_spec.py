#!/usr/bin/env python3
"""The sweep spec format without running trials: grid, random draws, repeat, ${variables}, errors, the
overrides YAML of a trial, the resume key, the table and the summaries on synthetic rows."""
import csv
import os
import shutil
import tempfile
import unittest

import rostest

from quadruped_trials import sweep, trial


class SweepSpec(unittest.TestCase):
    def test_grid_and_variables(self):
        spec = {"base": {"d": 5.0, "profile": [["${d}", "${v}", 0.0, 0.0]], "sim_node/physics/seed": 1},
                "grid": {"v": [0.1, 0.2], "gait_node/period": [0.4, 0.5, 0.6]}}
        trials = sweep.expand(spec)
        self.assertEqual(len(trials), 6)
        self.assertEqual(trials[0]["profile"], [[5.0, 0.1, 0.0, 0.0]])
        self.assertEqual(trials[-1]["gait_node/period"], 0.6)
        tp = sweep.trial_params(trials[0])
        self.assertNotIn("v", tp)   # a variable only
        self.assertNotIn("d", tp)
        self.assertEqual(tp["sim_node/physics/seed"], 1)
        self.assertEqual(tp["profile"], [[5.0, 0.1, 0.0, 0.0]])

    def test_random_and_repeat(self):
        spec = {"random": {"n": 5, "seed": 3, "params": {"force_follower/virtual_mass": {"uniform": [1.0, 2.0]},
                                                         "force_follower/damping": {"log_uniform": [10.0, 100.0]},
                                                         "force_follower/mode": {"choice": ["a", "b"]},
                                                         "sim_node/physics/seed": {"integer": [1, 3]}}},
                "repeat": 2}
        a, b = sweep.expand(spec), sweep.expand(spec)
        self.assertEqual(a, b)  # seeded
        self.assertEqual(len(a), 10)
        for p in a:
            self.assertTrue(1.0 <= p["force_follower/virtual_mass"] <= 2.0)
            self.assertTrue(10.0 <= p["force_follower/damping"] <= 100.0)
            self.assertIn(p["force_follower/mode"], ("a", "b"))
            self.assertIn(p["sim_node/physics/seed"], (1, 2, 3))
        self.assertEqual(sorted({p["repeat"] for p in a}), [0, 1])

    def test_errors(self):
        with self.assertRaises(sweep.SpecError):
            sweep.expand({"grid": {"x": 1}})
        with self.assertRaises(sweep.SpecError):
            sweep.expand({"grid": {"x": [1]}, "base": {"profile": [["${nope}", 0, 0, 0]]}})
        with self.assertRaises(sweep.SpecError):
            sweep.expand({"random": {"n": 1, "params": {"a/b": {"gauss": [0, 1]}}}})
        d = tempfile.mkdtemp()
        try:
            path = os.path.join(d, "s.yaml")
            with open(path, "w") as f:
                f.write("grid: {x: [1]}\ntypo: 1\n")
            with self.assertRaises(sweep.SpecError):
                sweep.load_spec(path)
        finally:
            shutil.rmtree(d)

    def test_overrides_and_key(self):
        self.assertEqual(trial.nest({"gait_node/period": 0.4, "/gait_node/gaits/trot/duty_factor": 0.7,
                                     "sim_node/physics/seed": 2}),
                         {"gait_node": {"period": 0.4, "gaits": {"trot": {"duty_factor": 0.7}}},
                          "sim_node": {"physics": {"seed": 2}}})
        p = {"gait_node/period": 0.4, "profile": [[1, 0.1, 0, 0]]}
        k = trial.trial_key(p, "abc")
        self.assertEqual(k, trial.trial_key(dict(reversed(list(p.items()))), "abc"))  # order does not matter
        self.assertNotEqual(k, trial.trial_key(p, "abd"))  # another revision is another trial
        self.assertNotEqual(k, trial.trial_key(dict(p, **{"gait_node/period": 0.5}), "abc"))

    def test_table_and_summaries(self):
        rows = []
        for period in (0.4, 0.5):
            for v in (0.1, 0.2, 0.3):
                err = 0.05 if v <= (0.2 if period == 0.4 else 0.1) else 0.3
                rows.append({"key": "%s_%s" % (period, v), "status": "ok", "params": {"cmd_vx": v,
                             "gait_node/period": period}, "metrics": {"speed_error_rel": -err, "mean_speed": v}})
        rows.append({"key": "f", "status": "failed", "error": "boom", "params": {"cmd_vx": 0.3,
                     "gait_node/period": 0.5}, "metrics": None})
        d = tempfile.mkdtemp()
        try:
            sweep.write_table(rows, os.path.join(d, "results.csv"))
            with open(os.path.join(d, "results.csv")) as f:
                table = list(csv.DictReader(f))
            self.assertEqual(len(table), 7)
            self.assertEqual(table[-1]["error"], "boom")
            spec = {"summary": [{"name": "best", "type": "best", "by": ["gait_node/period"], "over": "cmd_vx",
                                 "metric": "speed_error_rel", "tol": 0.1},
                                {"name": "p", "type": "plot", "x": "cmd_vx", "metric": "mean_speed",
                                 "group": "gait_node/period"}]}
            sweep.summarise(spec, rows, d)
            with open(os.path.join(d, "best.csv")) as f:
                best = list(csv.reader(f))
            self.assertEqual(best[1:], [["0.4", "0.2"], ["0.5", "0.1"]])
            self.assertTrue(os.path.exists(os.path.join(d, "p.png")))
        finally:
            shutil.rmtree(d)


if __name__ == "__main__":
    rostest.rosrun("quadruped_trials", "sweep_spec", SweepSpec)
