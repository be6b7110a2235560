"""Soak trial logic without ROS (issue 12 "Soak"): the seeded random command profile, and the verdict over what the
node sampled (falls, node restarts, memory after warm-up, lockstep fallbacks).

The ROS side is scripts/soak (launch/soak.launch); tests: test/test_soak.py (this module) and test/soak_short.test.
"""
import random

# Segment kinds of the profile: (name, function of the random generator -> (vx, vy, wz)).
KINDS = (
    ("walk", lambda r: (r.uniform(0.05, 0.20), 0.0, 0.0)),
    ("back", lambda r: (-r.uniform(0.05, 0.10), 0.0, 0.0)),
    ("side", lambda r: (0.0, r.choice((-1.0, 1.0)) * r.uniform(0.02, 0.05), 0.0)),
    ("turn", lambda r: (0.0, 0.0, r.choice((-1.0, 1.0)) * r.uniform(0.2, 0.5))),
    ("arc", lambda r: (r.uniform(0.05, 0.15), 0.0, r.choice((-1.0, 1.0)) * r.uniform(0.1, 0.3))),
    ("stand", lambda r: (0.0, 0.0, 0.0)),
)


def make_profile(seed, duration, min_segment=2.0, max_segment=6.0):
    """Random segments [(duration [s], vx [m/s], vy [m/s], wz [rad/s], kind)] filling `duration` [s] of sim time;
    the same seed gives the same profile."""
    if not duration > 0.0 or not 0.0 < min_segment <= max_segment:
        raise ValueError("soak profile: need duration > 0 and 0 < min_segment <= max_segment")
    r = random.Random(seed)
    out, t = [], 0.0
    while t < duration - 1e-9:
        d = min(round(r.uniform(min_segment, max_segment), 1), duration - t)
        name, command = KINDS[r.randrange(len(KINDS))]
        vx, vy, wz = command(r)
        out.append((d, vx, vy, wz, name))
        t += d
    return out


def memory_growth(samples, warmup):
    """samples: [(sim time [s], rss [bytes])] of one process. Returns (rss after warm-up, rss at the end, growth)
    in bytes: the first sample at or after `warmup` [s] against the median of the last quarter of the samples
    (a median, so that one allocation burst at the end is not a leak). None without samples after warm-up."""
    after = [s for s in samples if s[0] >= warmup]
    if len(after) < 2:
        return None
    tail = sorted(rss for _, rss in after[-max(1, len(after) // 4):])
    end = tail[len(tail) // 2]
    return after[0][1], end, end - after[0][1]


def verdict(report, max_growth_bytes, max_growth_fraction):
    """The problems found in a soak report (an empty list: passed). report keys: fallen (bool), restarts
    ({node: reason}), memory ({node: [(t, rss)]}), warmup [s], fallbacks ({name: (at start, at end)})."""
    problems = []
    if report["fallen"]:
        problems.append("the robot fell at t = %.2f s" % report.get("fallen_at", float("nan")))
    for node, reason in sorted(report["restarts"].items()):
        problems.append("node %s: %s" % (node, reason))
    for node, samples in sorted(report["memory"].items()):
        g = memory_growth(samples, report["warmup"])
        if g is None:
            problems.append("node %s: no memory samples after the warm-up" % node)
            continue
        start, end, growth = g
        if growth > max(max_growth_bytes, max_growth_fraction * start):
            problems.append("node %s: memory grew from %.1f to %.1f MB after the warm-up" % (node, start / 1e6,
                                                                                           end / 1e6))
    for name, (before, after) in sorted(report["fallbacks"].items()):
        if after != before:
            problems.append("%s: %s during the soak (from %s to %s)" % (name, after - before, before, after))
    return problems
