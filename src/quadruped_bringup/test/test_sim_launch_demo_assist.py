#!/usr/bin/env python3
"""sim.launch demo:=true assist:=true: the simulated worker (config/demo_walker.yaml: starts at 4 s, ramps to
0.12 m/s in 4 s) pushes the handle, and the robot follows it forward on the force follower's commands; the
/cmd_vel script (demo_walk) is not started. Judged in sim time on /sim/ground_truth and the handle force."""
import threading
import time
import unittest

import rosnode
import rospy
import rostest
from geometry_msgs.msg import WrenchStamped
from nav_msgs.msg import Odometry


class SimLaunchDemoAssistTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_sim_launch_demo_assist")
        cls.lock = threading.Lock()
        cls.last_truth = None
        cls.pushes = 0  # load-cell samples above 2 N
        rospy.Subscriber("/sim/ground_truth", Odometry, cls.on_truth, queue_size=10)
        rospy.Subscriber("/loadcell/force", WrenchStamped, cls.on_force, queue_size=100)

    @classmethod
    def on_truth(cls, msg):
        with cls.lock:
            cls.last_truth = msg

    @classmethod
    def on_force(cls, msg):
        with cls.lock:
            cls.pushes += msg.wrench.force.x > 2.0

    def wait_sim(self, t):
        end = time.monotonic() + 240.0  # bounds a hung launch only
        while time.monotonic() < end:
            with self.lock:
                if self.last_truth is not None and self.last_truth.header.stamp.to_sec() >= t:
                    return self.last_truth
            time.sleep(0.05)
        self.fail("sim did not reach %.1f s" % t)

    def test_worker_pushes_robot_follows(self):
        start = self.wait_sim(3.0)
        self.assertNotIn("/demo_walk", rosnode.get_node_names(), "the /cmd_vel script runs beside the follower")
        end = self.wait_sim(20.0)
        # The worker walks 0.24 m in its ramp (4-8 s) and 0.12 m/s for 12 s more: 1.68 m; the robot follows it
        # (measured 1.677 m).
        moved = end.pose.pose.position.x - start.pose.pose.position.x
        print("RESULT demo with assist: robot moved %.3f m forward from 3 s to 20 s; %d load-cell samples over 2 N" % (
            moved, self.pushes))
        self.assertGreater(self.pushes, 0, "the worker never pushed the handle")
        self.assertGreater(moved, 1.0, "the robot did not follow the worker")
        self.assertGreater(end.pose.pose.position.z, 0.1, "the robot fell")


if __name__ == "__main__":
    rostest.rosrun("quadruped_bringup", "sim_launch_demo_assist", SimLaunchDemoAssistTest)
