#!/usr/bin/env python3
"""rostest: rate and gain commands end to end (bridge -> firmware in simavr -> emulated HX711).

The firmware boots at 80 SPS, gain 128; after its grace period the bridge asks for 10 SPS and gain 64.
Asserted on values and the firmware clock (the stamps), never on wall-clock rates.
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

WAIT = 60.0  # [s] upper bound of the wait


class BridgeSimavrRateTest(unittest.TestCase):
    def test_rate_and_gain_commands(self):
        rospy.init_node('test_bridge_simavr_rate')
        scale = rospy.get_param('~calibration/scale')
        offset = rospy.get_param('~calibration/offset')
        sign = rospy.get_param('~calibration/sign')
        profile = []
        with open(rospy.get_param('~profile')) as f:
            for line in f:
                line = line.split('#')[0].split()
                if line:
                    profile.append(float(line[0]))
        lock = threading.Lock()
        forces, diag = [], []

        def on_force(m):
            with lock:
                forces.append(m)

        def on_diag(m):
            with lock:
                diag.extend({kv.key: kv.value for kv in s.values} for s in m.status if 'Load cell' in s.name)
        subs = [rospy.Subscriber('/loadcell/force', WrenchStamped, on_force, queue_size=1000),
                rospy.Subscriber('/diagnostics', DiagnosticArray, on_diag, queue_size=100)]
        end = time.time() + WAIT
        while any(s.get_num_connections() == 0 for s in subs) and time.time() < end:
            time.sleep(0.05)
        runner = roslib.packages.find_node('quadruped_loadcell', 'loadcell_simavr')[0]
        sim = subprocess.Popen([runner, '--pty', rospy.get_param('~port'), '--profile', rospy.get_param('~profile'),
                                '--scale', str(scale), '--offset', str(offset), '--sign', str(sign), '--speed', '1'])
        try:
            # 4 settling conversions at boot and 4 after the change carry no force.
            while time.time() < end and not rospy.is_shutdown():
                with lock:
                    if len(forces) >= len(profile) - 8 and diag and int(diag[-1].get('not-ready samples', 0)) > 0:
                        break
                time.sleep(0.05)
        finally:
            sim.terminate()
            sim.wait()
        with lock:
            got = list(forces)
            last = dict(diag[-1]) if diag else {}
        self.assertEqual(8, int(last.get('settling samples', -1)))
        self.assertEqual(0, int(last.get('lost samples (gaps)', -1)))
        self.assertEqual(len(profile) - 8, len(got))
        # In order, each a scripted force: within one count before the change; at gain 64 the HX711
        # drops the lowest bit and the bridge doubles the counts: within two counts after.
        it = iter(profile)
        for m in got:
            v = m.wrench.force.x
            self.assertTrue(any(abs(v - f) <= 2 * scale for f in it), 'force %f not in the script (in order)' % v)
        # Firmware clock: 100 ms between the last conversions (RATE pin low). How many 80 SPS forces
        # come before the switch depends on how fast simavr runs during the grace period (a loaded
        # machine: none), so only the spacings that are there are checked: 12.5 ms or 100 ms.
        stamps = [m.header.stamp.to_sec() for m in got]
        final = sorted(b - a for a, b in zip(stamps[-6:], stamps[-5:]))
        self.assertAlmostEqual(0.100, final[len(final) // 2], delta=0.01)
        fast = [b - a for a, b in zip(stamps, stamps[1:]) if b - a < 0.05]
        if fast:
            self.assertAlmostEqual(0.0125, sorted(fast)[len(fast) // 2], delta=0.002)


if __name__ == '__main__':
    rostest.rosrun('quadruped_loadcell', 'bridge_simavr_rate', BridgeSimavrRateTest)
