#!/usr/bin/env python3
"""display.launch publishes /robot_description, /joint_states and tf for every frame of the robot."""
import unittest

import rospy
import rostest
import tf2_ros
from sensor_msgs.msg import JointState

LEGS = ("fr", "fl", "br", "bl")


class DisplayTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_display")
        cls.buffer = tf2_ros.Buffer()
        cls.listener = tf2_ros.TransformListener(cls.buffer)

    def test_joint_states_have_twelve_joints(self):
        msg = rospy.wait_for_message("/joint_states", JointState, timeout=20.0)
        names = {f"{leg}_{j}" for leg in LEGS for j in ("hip_roll", "hip_pitch", "knee")}
        self.assertTrue(names.issubset(set(msg.name)), msg.name)

    def test_every_frame_in_tf_at_nominal_stance(self):
        frames = [f"{leg}_foot" for leg in LEGS] + ["imu_link", "loadcell_link"]
        for frame in frames:
            t = self.buffer.lookup_transform("base_link", frame, rospy.Time(0), rospy.Duration(20.0))
            if frame.endswith("_foot"):
                # Nominal stance: foot-sphere centres 0.14 m below base_link (body 0.15 m up).
                self.assertAlmostEqual(t.transform.translation.z, -0.14, delta=1e-3, msg=frame)
                self.assertAlmostEqual(abs(t.transform.translation.x), 0.09, delta=1e-3, msg=frame)
                self.assertAlmostEqual(abs(t.transform.translation.y), 0.09, delta=1e-3, msg=frame)


if __name__ == "__main__":
    rostest.rosrun("quadruped_description", "display_publishes_tf", DisplayTest)
