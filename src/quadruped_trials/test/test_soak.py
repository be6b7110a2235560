#!/usr/bin/env python3
"""The soak's logic (profile, memory growth, verdict) and a short soak against the simulator (soak_short.test)."""
import unittest

import rospy
import rostest

from quadruped_trials import soak
from quadruped_trials.soak_ros import Soak


class SoakTest(unittest.TestCase):
    def test_profile_is_seeded_and_fills_the_duration(self):
        a, b = soak.make_profile(3, 120.0), soak.make_profile(3, 120.0)
        self.assertEqual(a, b)
        self.assertNotEqual(a, soak.make_profile(4, 120.0))
        self.assertAlmostEqual(sum(s[0] for s in a), 120.0, places=6)
        self.assertEqual({s[4] for s in soak.make_profile(1, 600.0)}, {k for k, _ in soak.KINDS})
        with self.assertRaises(ValueError):
            soak.make_profile(1, 0.0)

    def test_memory_growth_after_warmup(self):
        flat = [(t, 50e6 + (5e6 if t < 10 else 0.0)) for t in range(0, 100, 2)]
        self.assertEqual(soak.memory_growth(flat, 10.0)[2], 0.0)  # the warm-up's allocations do not count
        leak = [(t, 50e6 + 1e5 * t) for t in range(0, 100, 2)]
        self.assertGreater(soak.memory_growth(leak, 10.0)[2], 7e6)
        self.assertIsNone(soak.memory_growth(flat, 1000.0))

    def test_verdict_names_every_problem(self):
        report = {"fallen": True, "fallen_at": 12.0, "restarts": {"/gait_node": "restarted"}, "warmup": 10.0,
                  "memory": {"/a": [(t, 50e6 + 1e5 * t) for t in range(0, 100, 2)],
                             "/b": [(t, 20e6) for t in range(0, 100, 2)]},
                  "fallbacks": {"sim_node: simulator: missed deadlines": (1, 3), "x": (0, 0)}}
        problems = soak.verdict(report, 2e6, 0.05)
        self.assertEqual(len(problems), 4, problems)
        report.update(fallen=False, restarts={}, memory={"/b": report["memory"]["/b"]}, fallbacks={"x": (2, 2)})
        self.assertEqual(soak.verdict(report, 2e6, 0.05), [])

    def test_soak_short(self):
        report = Soak().run()
        print("RESULT soak: %d segments over %.0f s sim in %.1f s wall, nodes %s, problems: %s" % (
            report["segments"], report["duration"], report["wall_time"], len(report["nodes"]),
            "; ".join(report["problems"]) or "none"))
        for name, samples in sorted(report["memory"].items()):
            g = soak.memory_growth(samples, report["warmup"])
            if g:
                print("RESULT soak memory %s: %.2f MB after the warm-up, %.2f MB at the end" % (name, g[0] / 1e6,
                                                                                               g[1] / 1e6))
        self.assertGreater(len(report["nodes"]), 3, "the soak found too few nodes: %s" % report["nodes"])
        self.assertEqual(report["problems"], [])


if __name__ == "__main__":
    rospy.init_node("test_soak")
    rostest.rosrun("quadruped_trials", "soak_short", SoakTest)
