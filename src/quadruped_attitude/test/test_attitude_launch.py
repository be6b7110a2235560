#!/usr/bin/env python3
"""rostest of launch/attitude.launch: both nodes start with the bringup YAML
(parameters valid), /imu/data flows with the orientation filled, diagnostics OK."""
import threading
import unittest

import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from sensor_msgs.msg import Imu


class AttitudeLaunchTest(unittest.TestCase):
    def test_chain(self):
        lock = threading.Lock()
        out, diag = [], {}

        def on_imu(m):
            with lock:
                out.append(m)

        def on_diag(m):
            with lock:
                for s in m.status:
                    diag[s.name] = s

        rospy.Subscriber('/imu/data', Imu, on_imu)
        rospy.Subscriber('/diagnostics', DiagnosticArray, on_diag)
        end = rospy.get_time() + 30.0
        while rospy.get_time() < end:
            with lock:
                names = list(diag)
                ok = len(out) > 100 and any(n.endswith('attitude') and diag[n].level == DiagnosticStatus.OK
                                            for n in names) and any(
                    n.endswith('mpu9250') and diag[n].level == DiagnosticStatus.OK for n in names)
            if ok:
                break
            rospy.sleep(0.2)
        with lock:
            self.assertGreater(len(out), 100, 'no /imu/data')
            q = out[-1].orientation
            # An orientation (not the start window's "none", which also carries the identity quaternion).
            self.assertGreaterEqual(out[-1].orientation_covariance[0], 0.0)
            self.assertAlmostEqual(q.w, 1.0, delta=1e-3)  # simulated chip level, field along +y
            self.assertEqual(out[-1].header.frame_id, 'imu_link')
            levels = {n: (s.level, s.message) for n, s in diag.items() if n.endswith(('attitude', 'mpu9250'))}
        self.assertTrue(levels, 'no diagnostics')
        for n, (level, msg) in levels.items():
            self.assertEqual(level, DiagnosticStatus.OK, '%s: %s' % (n, msg))


if __name__ == '__main__':
    rospy.init_node('test_attitude_launch')
    rostest.rosrun('quadruped_attitude', 'attitude_launch_test', AttitudeLaunchTest)
