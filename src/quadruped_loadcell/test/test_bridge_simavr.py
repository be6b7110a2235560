#!/usr/bin/env python3
"""rostest: the firmware in simavr, its HX711 serving a scripted force profile, read by loadcell_bridge.

simavr is paced near real time but not exactly: the test asserts values and order, never rates.
Every scripted force after the boot settling is published, none lost, each within one count of scale.
The test starts loadcell_simavr itself once it is subscribed (the firmware boots when the bridge opens
the pty, like the Nano's auto-reset, and its first samples must not go out before anyone listens).
"""
import subprocess
import threading
import time
import unittest

import roslib.packages
import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import WrenchStamped
from std_msgs.msg import Bool

SETTLING = 4  # conversions flagged settling after boot (firmware SETTLE_SAMPLES)
RAW_MAX, RAW_MIN = 0x7FFFFF, -0x800000
WAIT = 60.0  # [s] upper bound of the wait for the whole profile (simavr on a loaded machine)


class BridgeSimavrTest(unittest.TestCase):
    def test_profile(self):
        rospy.init_node('test_bridge_simavr')
        scale = rospy.get_param('~calibration/scale')
        offset = rospy.get_param('~calibration/offset')
        sign = rospy.get_param('~calibration/sign')
        profile = []
        with open(rospy.get_param('~profile')) as f:
            for line in f:
                line = line.split('#')[0].split()
                if line:
                    profile.append((float(line[0]), int(line[1]) if len(line) > 1 else 0))
        lock = threading.Lock()
        forces, buttons, saturated, diag = [], [], [], []

        def append(target, fn):
            def cb(msg):
                with lock:
                    target.append(fn(msg))
            return cb
        subs = [rospy.Subscriber('/loadcell/force', WrenchStamped, append(forces, lambda m: m), queue_size=1000),
                rospy.Subscriber('/loadcell/button', Bool, append(buttons, lambda m: m.data), queue_size=1000),
                rospy.Subscriber('/loadcell/saturated', Bool, append(saturated, lambda m: m.data), queue_size=1000)]
        rospy.Subscriber('/diagnostics', DiagnosticArray,
                         append(diag, lambda m: {kv.key: kv.value for s in m.status if 'Load cell' in s.name
                                                 for kv in s.values}), queue_size=100)
        end = time.time() + WAIT
        while any(sub.get_num_connections() == 0 for sub in subs) and time.time() < end:
            time.sleep(0.05)
        runner = roslib.packages.find_node('quadruped_loadcell', 'loadcell_simavr')[0]
        sim = subprocess.Popen([runner, '--pty', rospy.get_param('~port'), '--profile', rospy.get_param('~profile'),
                                '--scale', str(scale), '--offset', str(offset), '--sign', str(sign), '--speed', '1'],
                               stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        try:
            self.run_profile(profile, scale, offset, sign, lock, forces, buttons, saturated, diag, end)
        finally:
            sim.terminate()
            out = sim.communicate(timeout=WAIT)[0]
        # The emulated HX711's own account: every conversion read before the next one (the loop never
        # blocks for a period), SCK never high for more than 60 us (no power-down).
        done = [line for line in out.splitlines() if 'profile done' in line]
        self.assertEqual(1, len(done), out)
        self.assertIn('%d served, 0 overwritten, 0 power-downs' % len(profile), done[0])

    def run_profile(self, profile, scale, offset, sign, lock, forces, buttons, saturated, diag, end):
        expected = profile[SETTLING:]
        while len(forces) < len(expected) and time.time() < end and not rospy.is_shutdown():
            time.sleep(0.05)
        # After the script the HX711 stays silent: the firmware must report "not ready".
        while time.time() < end and not rospy.is_shutdown():
            with lock:
                if diag and int(diag[-1].get('not-ready samples', 0)) > 0:
                    break
            time.sleep(0.05)
        with lock:
            got = list(forces)
            btn = list(buttons)
            sat = list(saturated)
            last = dict(diag[-1]) if diag else {}
        self.assertEqual(len(expected), len(got), 'one force per scripted conversion after settling')
        for i, ((f, _), m) in enumerate(zip(expected, got)):
            counts = round(offset + f / (sign * scale))
            clamped = min(max(counts, RAW_MIN), RAW_MAX)
            want = sign * scale * (clamped - offset)  # the overload reads as the HX711 limit
            self.assertLessEqual(abs(m.wrench.force.x - want), scale, 'sample %d: %f vs %f' % (i, m.wrench.force.x, want))
            if clamped == counts:
                self.assertLessEqual(abs(m.wrench.force.x - f), scale, 'sample %d off the scripted force' % i)
            self.assertEqual('loadcell_link', m.header.frame_id)
        stamps = [m.header.stamp.to_sec() for m in got]
        self.assertEqual(sorted(stamps), stamps)
        self.assertEqual(1, sum(sat), 'exactly the overload sample is flagged saturated')
        # Button (debounced 20 ms in firmware: it lags the script by a conversion or two): held, then released.
        self.assertTrue(any(btn), 'button never seen held')
        self.assertFalse(btn[0])
        held = [i for i, b in enumerate(btn) if b]
        scripted = [i for i, (_, b) in enumerate(profile) if b]
        self.assertAlmostEqual(len(scripted), len(held), delta=1)
        self.assertEqual(len(held), held[-1] - held[0] + 1, 'one press, one release')
        # The firmware sees the press after the conversion that carries it, then 20 ms of debounce.
        self.assertTrue(scripted[0] <= held[0] <= scripted[0] + 3, (scripted[0], held[0]))
        self.assertEqual(0, int(last.get('lost samples (gaps)', -1)))
        self.assertEqual(0, int(last.get('crc errors', -1)))
        self.assertEqual(SETTLING, int(last.get('settling samples', -1)))
        self.assertGreater(int(last.get('not-ready samples', 0)), 0)


if __name__ == '__main__':
    rostest.rosrun('quadruped_loadcell', 'bridge_simavr', BridgeSimavrTest)
