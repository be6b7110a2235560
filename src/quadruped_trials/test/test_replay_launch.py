#!/usr/bin/env python3
"""replay.launch (rviz off) on a small synthetic bag: /clock comes from the bag, its topics are played,
robot_description is set, and trial_paths publishes the ground-truth path for rviz."""
import time
import unittest

import rospy
import rostest
from nav_msgs.msg import Path
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState


class ReplayLaunch(unittest.TestCase):
    def test_replay(self):
        got = {"clock": [], "joints": 0, "path": None}
        rospy.Subscriber("/clock", Clock, lambda m: got["clock"].append(m.clock.to_sec()))
        rospy.Subscriber("/joint_states", JointState, lambda m: got.__setitem__("joints", got["joints"] + 1))
        rospy.Subscriber("/trial/truth_path", Path, lambda m: got.__setitem__("path", m))
        end = time.monotonic() + 60.0
        while time.monotonic() < end and not (len(got["clock"]) > 10 and got["joints"] > 10 and got["path"] is not None
                                               and len(got["path"].poses) > 5):
            time.sleep(0.05)
        self.assertGreater(len(got["clock"]), 10, "no /clock from rosbag play")
        # The synthetic bag's time starts at 100 s.
        self.assertGreaterEqual(max(got["clock"]), 100.0)
        self.assertGreater(got["joints"], 10)
        self.assertIsNotNone(got["path"], "no /trial/truth_path")
        self.assertEqual(got["path"].header.frame_id, "odom")
        self.assertGreater(len(got["path"].poses), 5)
        self.assertIn("<robot", rospy.get_param("/robot_description"))


if __name__ == "__main__":
    rospy.init_node("test_replay_launch")
    rostest.rosrun("quadruped_trials", "replay_launch", ReplayLaunch)
