#!/usr/bin/env python3
"""rostest of mpu9250_node: simulated register map (topics, units, frames, calibration, mounting,
chain into attitude_node) or a missing I2C device (clear diagnostics, node stays up)."""
import math
import sys
import threading
import unittest

import rosnode
import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from sensor_msgs.msg import Imu, MagneticField

G = 9.80665


class Collector:
    def __init__(self, topic, msg_type):
        self.lock = threading.Lock()
        self.msgs = []
        rospy.Subscriber(topic, msg_type, self.cb, queue_size=1000)

    def cb(self, msg):
        with self.lock:
            self.msgs.append(msg)

    def wait(self, n, timeout):
        end = rospy.get_time() + timeout
        while rospy.get_time() < end and not rospy.is_shutdown():
            with self.lock:
                if len(self.msgs) >= n:
                    return list(self.msgs)
            rospy.sleep(0.05)
        with self.lock:
            return list(self.msgs)


def mpu_status(diag_msgs, node_name):
    out = []
    for m in diag_msgs:
        for s in m.status:
            if s.name.startswith(node_name + ':') and s.name.endswith('mpu9250'):
                out.append(s)
    return out


class SimDeviceTest(unittest.TestCase):
    def test_sim_device(self):
        raw = Collector('/imu/data_raw', Imu)
        mag = Collector('/imu/mag', MagneticField)
        out = Collector('/imu/data', Imu)
        mounted = Collector('/mounted/imu/data_raw', Imu)
        diag = Collector('/diagnostics', DiagnosticArray)

        msgs = raw.wait(200, 20.0)
        self.assertGreaterEqual(len(msgs), 200, 'too few /imu/data_raw messages')
        m = msgs[-1]
        self.assertEqual(m.header.frame_id, 'imu_link')
        self.assertEqual(m.orientation_covariance[0], -1.0)
        # Covariances from the noise densities: white noise of density n through the DLPF of bandwidth
        # B has variance n^2 (pi/2) B, on the diagonal; zero off it.
        p = rospy.get_param('/mpu9250_node')
        bandwidth = math.pi / 2.0 * p['dlpf_hz']
        gyro_var = p['gyro_noise_density'] ** 2 * bandwidth
        accel_var = p['accel_noise_density'] ** 2 * bandwidth
        for i in range(9):
            diagonal = i in (0, 4, 8)
            self.assertAlmostEqual(m.angular_velocity_covariance[i], gyro_var if diagonal else 0.0,
                                   delta=1e-6 * gyro_var)
            self.assertAlmostEqual(m.linear_acceleration_covariance[i], accel_var if diagonal else 0.0,
                                   delta=1e-6 * accel_var)
        # Quantisation at +-4 g: 1.2e-3 m/s^2; at +-500 deg/s: 2.7e-4 rad/s.
        self.assertAlmostEqual(m.linear_acceleration.x, 0.0, delta=2e-3)
        self.assertAlmostEqual(m.linear_acceleration.y, 1.94828, delta=2e-3)
        self.assertAlmostEqual(m.linear_acceleration.z, 9.61117, delta=2e-3)
        for v in (m.angular_velocity.x, m.angular_velocity.y, m.angular_velocity.z):
            self.assertAlmostEqual(v, 0.0, delta=5e-4)  # calibration removed the simulated bias
        stamps = [x.header.stamp.to_sec() for x in msgs]
        self.assertTrue(all(b > a for a, b in zip(stamps, stamps[1:])), 'stamps not increasing')
        # Stamps are sample times: not in the future.
        self.assertLessEqual(stamps[-1], rospy.Time.now().to_sec())

        mags = mag.wait(20, 10.0)
        self.assertGreaterEqual(len(mags), 20, 'too few /imu/mag messages')
        b = mags[-1]
        self.assertEqual(b.header.frame_id, 'imu_link')
        self.assertAlmostEqual(b.magnetic_field.x, 0.0, delta=0.3e-6)
        self.assertAlmostEqual(b.magnetic_field.y, 30e-6, delta=0.3e-6)
        self.assertAlmostEqual(b.magnetic_field.z, -36e-6, delta=0.3e-6)
        mag_var = p['mag_noise'] ** 2
        for i in range(9):
            self.assertAlmostEqual(b.magnetic_field_covariance[i], mag_var if i in (0, 4, 8) else 0.0,
                                   delta=1e-6 * mag_var)

        # Mounting rotated +90 deg about z: chip x -> imu_link y.
        mm = mounted.wait(50, 10.0)
        self.assertTrue(mm)
        self.assertAlmostEqual(mm[-1].linear_acceleration.x, 0.0, delta=2e-3)
        self.assertAlmostEqual(mm[-1].linear_acceleration.y, 1.0, delta=2e-3)
        self.assertAlmostEqual(mm[-1].linear_acceleration.z, 9.75, delta=2e-3)

        # The chain: attitude_node's roll is the simulated +0.2 rad, yaw from the field (north = +y
        # along body y: facing east, yaw 0).
        o = out.wait(100, 10.0)
        self.assertTrue(o, 'no /imu/data from attitude_node')
        q = o[-1].orientation
        roll = math.atan2(2 * (q.w * q.x + q.y * q.z), 1 - 2 * (q.x * q.x + q.y * q.y))
        yaw = math.atan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y * q.y + q.z * q.z))
        self.assertAlmostEqual(roll, 0.2, delta=0.005)
        self.assertAlmostEqual(yaw, 0.0, delta=0.01)

        d = mpu_status(diag.wait(3, 10.0), 'mpu9250_node')
        self.assertTrue(d, 'no mpu9250 diagnostics')
        self.assertEqual(d[-1].level, DiagnosticStatus.OK, d[-1].message)


class MissingDeviceTest(unittest.TestCase):
    def test_missing_device(self):
        diag = Collector('/diagnostics', DiagnosticArray)
        raw = Collector('/imu/data_raw', Imu)
        end = rospy.get_time() + 20.0
        status = []
        while rospy.get_time() < end and len(status) < 3:
            status = mpu_status(diag.wait(0, 0.1), 'mpu9250_node')
            rospy.sleep(0.2)
        self.assertGreaterEqual(len(status), 3, 'no repeated mpu9250 diagnostics')
        s = status[-1]
        self.assertEqual(s.level, DiagnosticStatus.ERROR)
        self.assertIn('/dev/i2c-99', s.message)
        self.assertIn('No such file', s.message)
        # Still alive, and nothing published.
        self.assertIn('/mpu9250_node', rosnode.get_node_names())
        self.assertEqual(len(raw.msgs), 0)
        # Wrong WHO_AM_I: the reason and the value are in the diagnostics.
        wrong = mpu_status(diag.wait(0, 0.1), 'wrong/mpu9250_node')
        self.assertTrue(wrong, 'no diagnostics of the wrong-device node')
        self.assertEqual(wrong[-1].level, DiagnosticStatus.ERROR)
        self.assertIn('WHO_AM_I', wrong[-1].message)
        self.assertIn('0x70', wrong[-1].message)
        self.assertIn('/wrong/mpu9250_node', rosnode.get_node_names())


if __name__ == '__main__':
    rospy.init_node('test_mpu9250_node')
    if '--missing-device' in sys.argv:
        rostest.rosrun('quadruped_attitude', 'mpu9250_node_missing_device_test', MissingDeviceTest)
    else:
        rostest.rosrun('quadruped_attitude', 'mpu9250_node_sim_test', SimDeviceTest)
