#!/usr/bin/env python3
"""rostest of attitude_node / the nodelet: feed /imu/data_raw, check /imu/data and diagnostics."""
import math
import threading
import unittest

import rospy
import rostest
from dynamic_reconfigure.client import Client
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from sensor_msgs.msg import Imu

G = 9.80665
DT = 0.005


def rpy(q):
    w, x, y, z = q.w, q.x, q.y, q.z
    roll = math.atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y))
    pitch = math.asin(max(-1.0, min(1.0, 2 * (w * y - z * x))))
    yaw = math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))  # paper eq. (10)
    return roll, pitch, yaw


class AttitudeNodeTest(unittest.TestCase):
    def setUp(self):
        self.lock = threading.Lock()
        self.out = []
        self.fed = []  # stamps [ns] of the samples sent
        self.diag = []
        self.pub = rospy.Publisher('/imu/data_raw', Imu, queue_size=100)
        rospy.Subscriber('/imu/data', Imu, self.on_imu, queue_size=1000)
        rospy.Subscriber('/diagnostics', DiagnosticArray, self.on_diag, queue_size=100)
        self.t = rospy.Time.now().to_sec()

    def on_imu(self, msg):
        with self.lock:
            self.out.append(msg)

    def on_diag(self, msg):
        with self.lock:
            for s in msg.status:
                if s.name.endswith('attitude'):
                    self.diag.append(s)

    def feed(self, seconds, accel, gyro=(0.0, 0.0, 0.0), start=None):
        if start is not None:
            self.t = start
        rate = rospy.Rate(1.0 / DT)
        for _ in range(int(round(seconds / DT))):
            self.t += DT
            m = Imu()
            m.header.stamp = rospy.Time.from_sec(self.t)
            self.fed.append(m.header.stamp.to_nsec())
            m.header.frame_id = 'imu_link'
            m.orientation_covariance[0] = -1.0
            m.angular_velocity.x, m.angular_velocity.y, m.angular_velocity.z = gyro
            m.linear_acceleration.x, m.linear_acceleration.y, m.linear_acceleration.z = accel
            self.pub.publish(m)
            rate.sleep()

    def wait_for(self, pred, timeout):
        end = rospy.get_time() + timeout
        while rospy.get_time() < end and not rospy.is_shutdown():
            with self.lock:
                if pred():
                    return True
            rospy.sleep(0.05)
        return False

    def test_node(self):
        # 1. Before any data: diagnostics say it is waiting.
        self.assertTrue(self.wait_for(lambda: any('waiting for data' in s.message for s in self.diag), 15.0),
                        'no "still waiting for data" diagnostics')
        with self.lock:
            waiting = [s for s in self.diag if 'waiting for data' in s.message]
        self.assertEqual(waiting[0].level, DiagnosticStatus.ERROR)
        unknown = [v.value for v in waiting[0].values if v.key.startswith('unknown parameters')]
        self.assertEqual(unknown, ['typo_check_parameter'])
        end = rospy.get_time() + 10.0
        while self.pub.get_num_connections() == 0 and rospy.get_time() < end:
            rospy.sleep(0.05)

        # 2. Static and level: identity orientation, frame and covariance filled.
        level = (0.0, 0.0, G)
        self.feed(2.0, level)
        self.assertTrue(self.wait_for(lambda: len(self.out) > 100, 5.0), 'no /imu/data')
        with self.lock:
            last = self.out[-1]
        r, p, y = rpy(last.orientation)
        self.assertEqual(last.header.frame_id, 'imu_link')
        self.assertAlmostEqual(r, 0.0, delta=0.01)
        self.assertAlmostEqual(p, 0.0, delta=0.01)
        self.assertAlmostEqual(y, 0.0, delta=0.01)
        self.assertGreater(last.orientation_covariance[0], 0.0)
        self.assertGreater(last.orientation_covariance[8], 0.0)
        self.assertTrue(all(math.isfinite(c) for c in last.orientation_covariance))
        # The start window (init_duration 0.5 s) is answered too, sample for sample, with the orientation
        # marked unknown (REP-145): consumers waiting for the answer of each sample are never left waiting.
        with self.lock:
            fixed = [i for i, m in enumerate(self.out) if m.orientation_covariance[0] >= 0.0]
            starting = self.out[:fixed[0]]
            answered = [m.header.stamp.to_nsec() for m in self.out]
        self.assertGreaterEqual(len(starting), int(0.5 / DT) - 1)
        self.assertTrue(all(m.orientation_covariance[0] == -1.0 for m in starting))
        self.assertEqual(answered, self.fed[:len(answered)], 'a sample of the start window was not answered')

        # 3. Yaw rate +0.5 rad/s about z for 1 s: counter-clockwise, yaw grows by 0.5 (REP-103).
        with self.lock:
            yaw0 = rpy(self.out[-1].orientation)[2]
        self.feed(1.0, level, gyro=(0.0, 0.0, 0.5))
        self.feed(0.2, level)
        rospy.sleep(0.3)
        with self.lock:
            yaw1 = rpy(self.out[-1].orientation)[2]
            self.assertAlmostEqual(self.out[-1].angular_velocity.z, 0.0, delta=1e-3)
        self.assertAlmostEqual(yaw1 - yaw0, 0.5, delta=0.01)

        # 4. NaN samples are dropped: no NaN ever comes out.
        self.feed(0.05, (float('nan'), 0.0, G))
        self.feed(0.2, level)
        rospy.sleep(0.3)
        with self.lock:
            self.assertTrue(all(math.isfinite(m.orientation.w) and math.isfinite(m.orientation.z)
                                for m in self.out))
            stamp_before = self.out[-1].header.stamp.to_sec()
            n_before = len(self.out)

        # 5. Time jumps back 100 s (bag loop / sim reset): the filter restarts from the accelerometer.
        #    Rolled by +0.2 rad (left side up: the gravity reaction has a +y component); yaw back to 0.
        roll = 0.2
        self.feed(1.5, (0.0, G * math.sin(roll), G * math.cos(roll)), start=self.t - 100.0)
        rospy.sleep(0.3)
        with self.lock:
            after = self.out[n_before:]
        self.assertTrue(after, 'no output after the time jump')
        self.assertEqual(after[0].orientation_covariance[0], -1.0, 'the restart window must not claim an orientation')
        after = [m for m in after if m.orientation_covariance[0] >= 0.0]
        self.assertTrue(after, 'no orientation after the time jump')
        self.assertLess(after[-1].header.stamp.to_sec(), stamp_before - 90.0)
        r, p, y = rpy(after[-1].orientation)
        self.assertAlmostEqual(r, roll, delta=0.01)
        self.assertAlmostEqual(p, 0.0, delta=0.01)
        self.assertAlmostEqual(y, 0.0, delta=0.01)
        self.assertTrue(self.wait_for(
            lambda: any(v.key.startswith('resets') and v.value == '1' for s in self.diag[-3:] for v in s.values),
            5.0), 'diagnostics do not count the reset')

        # 6. dynamic_reconfigure: seeded with the loaded value, and a live update takes effect. Level
        #    specific force of 1.05 g (| |a| - g | = 0.49 m/s^2): used by the gravity update with the
        #    default accel_reject_threshold (3 m/s^2), rejected once the threshold is 0.1 m/s^2.
        client = Client('/attitude_node', timeout=10.0)
        self.assertAlmostEqual(client.get_configuration(timeout=10.0)['accel_noise_sigma'], 0.4)
        r = client.update_configuration({'accel_noise_sigma': 1.0})
        self.assertAlmostEqual(r['accel_noise_sigma'], 1.0)
        self.feed(0.5, (0.0, G * math.sin(roll), G * math.cos(roll)))
        rospy.sleep(0.3)
        with self.lock:
            self.assertAlmostEqual(rpy(self.out[-1].orientation)[0], roll, delta=0.01)  # state kept
        heavy = (0.0, 0.0, 1.05 * G)
        self.assertTrue(self.feed_until_diag(heavy, 'accelerometer update used', 'True'),
                        'the gravity update should use 1.05 g with the default threshold')
        r = client.update_configuration({'accel_reject_threshold': 0.1})
        self.assertAlmostEqual(r['accel_reject_threshold'], 0.1)
        self.assertTrue(self.feed_until_diag(heavy, 'accelerometer update used', 'False'),
                        'accel_reject_threshold 0.1 had no effect: 1.05 g still used')
        client.update_configuration({'accel_reject_threshold': 3.0})
        self.assertTrue(self.feed_until_diag(heavy, 'accelerometer update used', 'True'))

        # 7. The data stop: after stale_timeout the diagnostics say the data are stale (ERROR), and
        #    recover when data come back.
        self.assertTrue(self.wait_for(lambda: any(s.message == 'IMU data stale' for s in self.diag[-2:]), 10.0),
                        'no "IMU data stale" diagnostics after the data stopped')
        with self.lock:
            stale = [s for s in self.diag if s.message == 'IMU data stale'][-1]
        self.assertEqual(stale.level, DiagnosticStatus.ERROR)
        # 20 s: one full CI run saw no recovered status within 10 s (not reproduced in 7 runs since).
        recovered = self.feed_until_diag(level, None, None, timeout=20.0)
        with self.lock:
            last = [(s.level, s.message) for s in self.diag[-3:]]
        self.assertTrue(recovered, 'diagnostics did not recover from stale data; last statuses %s' % last)

    def feed_until_diag(self, accel, key, value, timeout=10.0):
        """Feed `accel` until an attitude status has values[key] == value (key None: any non-stale status)."""
        with self.lock:
            since = len(self.diag)
        end = rospy.get_time() + timeout
        while rospy.get_time() < end and not rospy.is_shutdown():
            self.feed(0.2, accel)
            with self.lock:
                for s in self.diag[since:]:
                    if key is None and s.message != 'IMU data stale':
                        return True
                    if key is not None and any(v.key == key and v.value == value for v in s.values):
                        return True
        return False


if __name__ == '__main__':
    rospy.init_node('test_attitude_node')
    rostest.rosrun('quadruped_attitude', 'attitude_node_test', AttitudeNodeTest)
