#!/usr/bin/env python3
"""sim_node's real_time_factor is a cap: over any stretch of the run, sim time advances at most
real_time_factor times the wall clock (25 % allowed for the test's own receive delays over stretches of 2 s).
One-sided on purpose: a loaded machine may
make the simulator slower, never faster, so the test cannot fail for lack of CPU; unpaced, the simulator runs
at 10-20x real time here and the test fails."""
import threading
import time
import unittest

import rospy
import rostest
from rosgraph_msgs.msg import Clock

PERIOD = 0.0033  # [s] one control period (sim.yaml physics/control_period)


class SimPacing(unittest.TestCase):
    def setUp(self):
        self.lock = threading.Lock()
        self.samples = []  # (wall [s], sim [s]) per /clock
        rospy.Subscriber("/clock", Clock, self.on_clock, queue_size=10000, tcp_nodelay=True)

    def on_clock(self, msg):
        with self.lock:
            self.samples.append((time.monotonic(), msg.clock.to_sec()))

    def test_sim_time_never_outruns_the_cap(self):
        rtf = rospy.get_param("~real_time_factor")
        end = time.monotonic() + 60.0
        while time.monotonic() < end and len(self.samples) < 2:
            time.sleep(0.05)
        self.assertGreaterEqual(len(self.samples), 2, "no /clock from sim_node")
        time.sleep(5.0)
        with self.lock:
            s = list(self.samples)
        self.assertGreater(s[-1][1], s[0][1], "sim time does not advance")
        # Every pair of samples at least 2 s apart (wall), so that the receive delays are small against it.
        worst = 0.0
        for i in range(0, len(s), 20):
            for j in range(i + 1, len(s), 20):
                wall = s[j][0] - s[i][0]
                if wall < 2.0:
                    continue
                sim = s[j][1] - s[i][1]
                worst = max(worst, (sim - PERIOD) / wall)
        print("RESULT pacing: real_time_factor %.2f, largest sim/wall over >= 2 s stretches %.3f (%d samples)" % (
            rtf, worst, len(s)))
        self.assertLessEqual(worst, rtf * 1.25, "sim time ran ahead of real_time_factor x wall clock")
        self.assertGreater(worst, 0.0)


if __name__ == "__main__":
    rospy.init_node("test_sim_pacing")
    rostest.rosrun("quadruped_sim", "sim_pacing", SimPacing)
