#!/usr/bin/env python3
"""sim.launch headless: every topic of docs/architecture.md, Nodes and topics that the simulator provides arrives with
the right type and frame, tf has the robot, and the robot stands at the nominal height."""
import threading
import time
import unittest

import rospy
import rostest
import tf2_ros
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import WrenchStamped
from nav_msgs.msg import Odometry
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import Imu, JointState, MagneticField
from std_msgs.msg import Bool

TOPICS = {
    "/joint_states": JointState,
    "/imu/data_raw": Imu,
    "/imu/mag": MagneticField,
    "/loadcell/force": WrenchStamped,
    "/sim/ground_truth": Odometry,
    "/clock": Clock,
    "/diagnostics": DiagnosticArray,
    "/sim/fallen": Bool,
}
LEGS = ("fr", "fl", "br", "bl")


class SimLaunchTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_sim_launch")
        cls.msgs = {}
        cls.lock = threading.Lock()
        cls.subs = [rospy.Subscriber(t, c, cls.store, callback_args=t, queue_size=1) for t, c in TOPICS.items()]
        end = time.time() + 40.0
        while time.time() < end and len(cls.msgs) < len(TOPICS):
            time.sleep(0.05)

    @classmethod
    def store(cls, msg, topic):
        with cls.lock:
            cls.msgs[topic] = msg

    def test_every_topic_arrives(self):
        self.assertEqual(sorted(self.msgs), sorted(TOPICS))

    def test_frames(self):
        self.assertEqual(self.msgs["/imu/data_raw"].header.frame_id, "imu_link")
        self.assertEqual(self.msgs["/imu/data_raw"].orientation_covariance[0], -1.0)  # REP-145 data_raw
        self.assertEqual(self.msgs["/imu/mag"].header.frame_id, "imu_link")
        self.assertEqual(self.msgs["/loadcell/force"].header.frame_id, "loadcell_link")
        self.assertEqual(self.msgs["/sim/ground_truth"].header.frame_id, "world")
        self.assertEqual(self.msgs["/sim/ground_truth"].child_frame_id, "base_link")

    def test_joint_states_complete(self):
        js = self.msgs["/joint_states"]
        names = ["%s_%s" % (leg, j) for leg in LEGS for j in ("hip_roll", "hip_pitch", "knee")]
        self.assertEqual(list(js.name), names)
        self.assertEqual(len(js.position), 12)
        self.assertEqual(len(js.velocity), 12)
        self.assertEqual(len(js.effort), 12)

    def test_stands_and_sim_time_runs(self):
        self.assertTrue(rospy.get_param("/use_sim_time"))
        end = time.time() + 30.0
        while time.time() < end and self.msgs["/clock"].clock.to_sec() < 2.0:
            time.sleep(0.05)
        self.assertGreaterEqual(self.msgs["/clock"].clock.to_sec(), 2.0)
        z = self.msgs["/sim/ground_truth"].pose.pose.position.z
        self.assertAlmostEqual(z, 0.15, delta=0.01)
        self.assertGreater(self.msgs["/imu/data_raw"].linear_acceleration.z, 9.0)
        self.assertFalse(self.msgs["/sim/fallen"].data)

    def test_sensor_rates(self):
        # Each sensor at its own rate in sim time, as its driver publishes: joint states and IMU at the
        # 3.3 ms control period, the AK8963 magnetometer at 100 Hz, the HX711 load cell at 80 Hz.
        stamps = {t: [] for t in ("/joint_states", "/imu/data_raw", "/imu/mag", "/loadcell/force")}
        lock = threading.Lock()

        def record(msg, topic):
            with lock:
                stamps[topic].append(msg.header.stamp.to_sec())

        subs = [rospy.Subscriber(t, TOPICS[t], record, callback_args=t, queue_size=1000) for t in stamps]
        end = time.time() + 60.0
        while time.time() < end and min(len(v) for v in stamps.values()) < 2:
            time.sleep(0.05)
        with lock:
            t0 = max(v[0] for v in stamps.values() if v) + 0.1
        window = 2.0  # [s] of sim time
        while time.time() < end and self.msgs["/clock"].clock.to_sec() < t0 + window + 0.1:
            time.sleep(0.05)
        for sub in subs:
            sub.unregister()
        expected = {"/joint_states": 1.0 / 0.0033, "/imu/data_raw": 1.0 / 0.0033, "/imu/mag": 100.0,
                    "/loadcell/force": 80.0}
        with lock:
            for topic, rate in expected.items():
                n = sum(1 for t in stamps[topic] if t0 <= t < t0 + window)
                self.assertAlmostEqual(n / window, rate, delta=0.03 * rate, msg=topic)

    def test_tf_has_the_robot(self):
        buf = tf2_ros.Buffer()
        tf2_ros.TransformListener(buf)
        for frame in ["%s_foot" % leg for leg in LEGS] + ["imu_link", "loadcell_link"]:
            t = buf.lookup_transform("base_link", frame, rospy.Time(0), rospy.Duration(20.0))
            if frame.endswith("_foot"):
                self.assertAlmostEqual(t.transform.translation.z, -0.14, delta=0.01)


if __name__ == "__main__":
    rostest.rosrun("quadruped_sim", "sim_launch_topics", SimLaunchTest)
