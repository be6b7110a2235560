#!/usr/bin/env python3
"""Interface test of leg_odometry_node (or its nodelet) on synthetic topics: the robot standing level in the
nominal stance. Checks /odom (frames, height, velocity, covariances), tf odom -> base_link, and that bad input
(NaN joint velocities, missing joints, IMU without orientation, stale gait state) is survived and counted."""
import math
import threading
import time
import unittest

import rospy
import rostest
import tf2_ros
from diagnostic_msgs.msg import DiagnosticArray
from nav_msgs.msg import Odometry
from quadruped_msgs.msg import GaitState
from sensor_msgs.msg import Imu, JointState

LEGS = ["fr", "fl", "br", "bl"]
NOMINAL = {"fr": (0.0, 0.795399, -1.590798), "fl": (0.0, 0.795399, -1.590798),
           "br": (0.0, -0.795399, 1.590798), "bl": (0.0, -0.795399, 1.590798)}
# Joint torques holding a quarter of the 3.1 kg robot on each foot in the nominal stance: tau = J^T (0, 0, -F)
# with F = 7.6 N (the node's load check needs at least contact_force_min).
EFFORT = {"fr": (0.228, 0.0, 0.543), "fl": (-0.228, 0.0, 0.543), "br": (0.228, 0.0, -0.543),
          "bl": (-0.228, 0.0, -0.543)}


class LegOdometryNodeTest(unittest.TestCase):
    def setUp(self):
        self.lock = threading.Lock()
        self.odom = []
        self.diag = {}
        rospy.Subscriber("odom", Odometry, self.on_odom, queue_size=100)
        rospy.Subscriber("diagnostics", DiagnosticArray, self.on_diag, queue_size=10)
        self.joints = rospy.Publisher("joint_states", JointState, queue_size=10, tcp_nodelay=True)
        self.imu = rospy.Publisher("imu/data", Imu, queue_size=10, tcp_nodelay=True)
        self.gait = rospy.Publisher("gait/state", GaitState, queue_size=10, tcp_nodelay=True)
        self.tf_buffer = tf2_ros.Buffer()
        self.tf_listener = tf2_ros.TransformListener(self.tf_buffer)
        wall_end = time.monotonic() + 20.0
        while time.monotonic() < wall_end and (self.joints.get_num_connections() == 0 or
                                               self.imu.get_num_connections() == 0 or
                                               self.gait.get_num_connections() == 0):
            time.sleep(0.05)

    def on_odom(self, msg):
        with self.lock:
            self.odom.append(msg)

    def on_diag(self, msg):
        for s in msg.status:
            if s.name.endswith("leg odometry"):
                with self.lock:
                    self.diag = {kv.key: kv.value for kv in s.values}
                    self.diag["_message"] = s.message

    def publish(self, stamp, nan_leg=None, drop_leg=None, imu_orientation=True, gait=True):
        js = JointState()
        js.header.stamp = stamp
        for leg in LEGS:
            if leg == drop_leg:
                continue
            for j, name in enumerate(("hip_roll", "hip_pitch", "knee")):
                js.name.append("%s_%s" % (leg, name))
                js.position.append(NOMINAL[leg][j])
                js.velocity.append(float("nan") if leg == nan_leg else 0.0)
                js.effort.append(EFFORT[leg][j])
        imu = Imu()
        imu.header.stamp = stamp
        imu.header.frame_id = "imu_link"
        imu.orientation.w = 1.0
        imu.orientation_covariance = [1e-4, 0, 0, 0, 1e-4, 0, 0, 0, 1e-4]
        if not imu_orientation:
            imu.orientation_covariance[0] = -1.0
        imu.linear_acceleration.z = 9.80665
        g = GaitState()
        g.header.stamp = stamp
        g.mode = "standing"
        g.duty_factor = 0.6
        g.leg_name = list(LEGS)
        g.in_stance = [True] * 4
        g.leg_phase = [0.0] * 4
        self.imu.publish(imu)
        if gait:
            self.gait.publish(g)
        self.joints.publish(js)

    def run_for(self, seconds, **kw):
        end = time.monotonic() + seconds
        while time.monotonic() < end and not rospy.is_shutdown():
            self.publish(rospy.Time.now(), **kw)
            time.sleep(0.005)

    def test_odometry(self):
        self.run_for(2.0)
        with self.lock:
            self.assertGreater(len(self.odom), 50, "no /odom")
            msg = self.odom[-1]
        self.assertEqual(msg.header.frame_id, "odom")
        self.assertEqual(msg.child_frame_id, "base_link")
        p = msg.pose.pose.position
        # Standing still in the nominal stance: base_link 0.14 m above the foot centres + 0.01 m radius.
        self.assertAlmostEqual(p.z, 0.15, delta=0.005)
        self.assertLess(math.hypot(p.x, p.y), 0.01)
        v = msg.twist.twist.linear
        self.assertLess(math.sqrt(v.x ** 2 + v.y ** 2 + v.z ** 2), 0.01)
        for i in (0, 7, 14, 21, 28, 35):
            self.assertGreater(msg.pose.covariance[i], 0.0)
            self.assertGreater(msg.twist.covariance[i], 0.0)
        tf = self.tf_buffer.lookup_transform("odom", "base_link", rospy.Time(0), rospy.Duration(5.0))
        self.assertAlmostEqual(tf.transform.translation.z, 0.15, delta=0.005)

        # Bad input: NaN velocities of one leg, a missing leg, IMU without orientation, no gait state.
        self.run_for(0.5, nan_leg="fr")
        self.run_for(0.5, drop_leg="bl")
        self.run_for(0.5, imu_orientation=False)
        self.run_for(0.5, gait=False)
        self.run_for(1.5)
        with self.lock:
            msg = self.odom[-1]
        values = [msg.pose.pose.position.x, msg.pose.pose.position.y, msg.pose.pose.position.z,
                  msg.twist.twist.linear.x] + list(msg.pose.covariance)
        self.assertTrue(all(math.isfinite(x) for x in values), "non-finite /odom after bad input")
        self.assertAlmostEqual(msg.pose.pose.position.z, 0.15, delta=0.01)
        wall_end = time.monotonic() + 5.0
        while time.monotonic() < wall_end:
            with self.lock:
                d = dict(self.diag)
            if d and int(d.get("cycles without fresh gait/state", "0")) > 0 and \
                    int(d.get("joint_states incomplete", "0")) > 0 and \
                    int(d.get("imu without orientation (filter starting)", "0")) > 0:
                break
            self.publish(rospy.Time.now())
            time.sleep(0.01)
        self.assertTrue(d, "no diagnostics")
        self.assertGreater(int(d["joint_states incomplete"]), 0)
        self.assertGreater(int(d["cycles without fresh gait/state"]), 0)
        # The 0.5 s without orientation (a sample every 5 ms) answered their joint samples and were counted.
        self.assertGreaterEqual(int(d["imu without orientation (filter starting)"]), 20)
        self.assertGreater(int(d["foot updates"]), 0)


if __name__ == "__main__":
    rospy.init_node("test_leg_odometry_node")
    rostest.rosrun("quadruped_estimation", "leg_odometry_node", LegOdometryNodeTest)
