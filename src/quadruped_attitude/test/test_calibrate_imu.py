#!/usr/bin/env python3
"""Tests of the calibrate_imu tool: ellipsoid fit, accelerometer fit, and a bag -> YAML round trip."""
import importlib.machinery
import importlib.util
import os
import subprocess
import sys
import tempfile
import unittest

import numpy as np
import rosbag
import rospy
import rostest
import yaml
from sensor_msgs.msg import Imu, MagneticField

SCRIPT = os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'scripts', 'calibrate_imu')
loader = importlib.machinery.SourceFileLoader('calibrate_imu', SCRIPT)
spec = importlib.util.spec_from_loader('calibrate_imu', loader)
cal = importlib.util.module_from_spec(spec)
loader.exec_module(cal)

G = 9.80665


def random_rotations(rng, n):
    q = rng.normal(size=(n, 4))
    q /= np.linalg.norm(q, axis=1)[:, None]
    w, x, y, z = q.T
    return np.stack([
        np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)], -1),
        np.stack([2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)], -1),
        np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], -1)], 1)


def distorted_field(rng, n, hard, soft_distortion, noise=0.3e-6):
    field = 48e-6 * np.array([0.0, np.cos(np.radians(50)), -np.sin(np.radians(50))])
    R = random_rotations(rng, n)
    body = np.einsum('nji,j->ni', R, field)  # R^T field
    return body @ soft_distortion.T + hard + noise * rng.normal(size=(n, 3))


class CalibrateImuTest(unittest.TestCase):
    def test_ellipsoid_fit_recovers_hard_and_soft_iron(self):
        rng = np.random.default_rng(1)
        hard = np.array([12e-6, -7e-6, 20e-6])
        D = np.array([[1.15, 0.08, 0.02], [0.08, 0.9, -0.05], [0.02, -0.05, 1.05]])
        m = distorted_field(rng, 2000, hard, D)
        c, W = cal.fit_ellipsoid(m)
        self.assertLess(np.abs(c - hard).max(), 0.2e-6)
        corrected = (m - c) @ W.T
        norms = np.linalg.norm(corrected, axis=1)
        self.assertLess(norms.std() / norms.mean(), 0.01)  # a sphere after correction
        # W undoes the distortion up to a scale and a rotation: W D is a scaled rotation.
        WD = W @ D
        s = np.linalg.svd(WD, compute_uv=False)
        self.assertLess((s.max() - s.min()) / s.mean(), 0.02)

    def test_ellipsoid_fit_rejects_planar_data(self):
        rng = np.random.default_rng(2)
        a = rng.uniform(0, 2 * np.pi, 500)
        m = np.stack([30e-6 * np.cos(a), 30e-6 * np.sin(a), 1e-9 * rng.normal(size=500)], 1)
        with self.assertRaises(Exception):
            cal.fit_ellipsoid(m)

    def test_accel_fit(self):
        bias = np.array([0.15, -0.1, 0.2])
        scale = np.array([1.02, 0.98, 1.01])
        poses = []
        for axis in range(3):
            for sign in (1, -1):
                up = np.zeros(3)
                up[axis] = sign * G
                poses.append(up / scale + bias)  # raw such that scale * (raw - bias) = up
        poses.append(np.array([G, G, 0]) / np.sqrt(2) / scale + bias)
        b, s = cal.fit_accel(poses)
        np.testing.assert_allclose(b, bias, atol=1e-6)
        np.testing.assert_allclose(s, scale, atol=1e-6)

    def test_bag_round_trip(self):
        rng = np.random.default_rng(3)
        tmp = tempfile.mkdtemp()
        bag_path = os.path.join(tmp, 'cal.bag')
        out = os.path.join(tmp, 'cal.yaml')
        gyro_bias = np.array([0.01, -0.02, 0.005])
        hard = np.array([5e-6, 3e-6, -8e-6])
        D = np.diag([1.1, 0.95, 1.0])
        with rosbag.Bag(bag_path, 'w') as bag:
            t = 1.0
            for _ in range(2000):  # 10 s still, level
                t += 0.005
                msg = Imu()
                msg.header.stamp = rospy.Time.from_sec(t)
                g = gyro_bias + 1e-3 * rng.normal(size=3)
                a = np.array([0, 0, G]) + 0.02 * rng.normal(size=3)
                msg.angular_velocity.x, msg.angular_velocity.y, msg.angular_velocity.z = g
                msg.linear_acceleration.x, msg.linear_acceleration.y, msg.linear_acceleration.z = a
                bag.write('/imu/data_raw', msg, msg.header.stamp)
            for i, v in enumerate(distorted_field(rng, 1500, hard, D)):
                msg = MagneticField()
                msg.header.stamp = rospy.Time.from_sec(20.0 + 0.01 * i)
                msg.magnetic_field.x, msg.magnetic_field.y, msg.magnetic_field.z = v
                bag.write('/imu/mag', msg, msg.header.stamp)
        for mode in ('static', 'mag'):
            r = subprocess.run([sys.executable, SCRIPT, mode, '--bag', bag_path, '-o', out], capture_output=True,
                               text=True)
            self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        with open(out) as f:
            data = yaml.safe_load(f)
        c = data['calibration']
        np.testing.assert_allclose(c['gyro_bias'], gyro_bias, atol=1e-4)
        self.assertNotIn('accel_bias', c)  # one pose only: not calibrated
        np.testing.assert_allclose(c['mag_hard_iron'], hard, atol=0.2e-6)
        self.assertEqual(len(c['mag_soft_iron']), 9)
        # A still recording with motion only fails clearly.
        with rosbag.Bag(bag_path, 'w') as bag:
            for i in range(500):
                msg = Imu()
                msg.header.stamp = rospy.Time.from_sec(1.0 + 0.005 * i)
                msg.angular_velocity.z = np.sin(i * 0.1)
                bag.write('/imu/data_raw', msg, msg.header.stamp)
        r = subprocess.run([sys.executable, SCRIPT, 'static', '--bag', bag_path, '-o', out], capture_output=True,
                           text=True)
        self.assertNotEqual(r.returncode, 0)
        self.assertIn('still', r.stderr)


if __name__ == '__main__':
    rostest.rosrun('quadruped_attitude', 'calibrate_imu_test', CalibrateImuTest)
