#!/usr/bin/env python3
"""robot.launch emulate:=true: the real drivers against the simulator. The servo driver starts on the
emulated bus, the gait stands the robot up, then a teleop command of `vx` m/s (through command_mux to
/cmd_vel) walks it; /sim/ground_truth must show a mean forward speed within `speed_tol` of the command.
Durations are in wall-clock seconds (the whole launch runs on the wall clock); nothing asserts on rates.

Parameters (private): vx [m/s] (0.1), settle [s] (3), duration [s] (5), speed_tol (0.15),
stand_timeout [s] (30).
"""
import math
import threading
import time
import unittest

import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry
from quadruped_msgs.msg import GaitState
from sensor_msgs.msg import JointState
from std_msgs.msg import Bool


class RobotEmulate(unittest.TestCase):
    def setUp(self):
        self.lock = threading.Lock()
        self.truth = []  # (wall t, x, y, z)
        self.mode = None
        self.fallen = False
        self.cmd = None  # latest /joint_commands positions by name
        self.track = []  # |measured - commanded| [rad], mean over the joints, while walking
        self.states = 0
        self.rtf = []  # (wall t, real-time factor sim_node reports in its diagnostics)
        rospy.Subscriber("diagnostics", DiagnosticArray, self.on_diag, queue_size=50)
        rospy.Subscriber("sim/ground_truth", Odometry, self.on_truth, queue_size=200)
        rospy.Subscriber("sim/fallen", Bool, self.on_fallen)
        rospy.Subscriber("gait/state", GaitState, self.on_gait, queue_size=10)
        rospy.Subscriber("joint_commands", JointState, self.on_cmd, queue_size=10)
        rospy.Subscriber("joint_states", JointState, self.on_state, queue_size=10)
        self.teleop = rospy.Publisher("teleop/cmd_vel", Twist, queue_size=1)

    def on_truth(self, m):
        p = m.pose.pose.position
        with self.lock:
            self.truth.append((time.monotonic(), p.x, p.y, p.z))

    def on_diag(self, m):
        for st in m.status:
            if "simulator" in st.name:
                for kv in st.values:
                    if kv.key == "real-time factor":
                        with self.lock:
                            self.rtf.append((time.monotonic(), float(kv.value)))

    def on_fallen(self, m):
        self.fallen = self.fallen or m.data

    def on_gait(self, m):
        self.mode = m.mode

    def on_cmd(self, m):
        with self.lock:
            self.cmd = dict(zip(m.name, m.position))

    def on_state(self, m):
        with self.lock:
            self.states += 1
            if self.cmd is not None and self.mode == "walking":
                err = [abs(p - self.cmd[n]) for n, p in zip(m.name, m.position) if n in self.cmd]
                if err:
                    self.track.append(sum(err) / len(err))

    def wait(self, cond, timeout, what):
        end = time.monotonic() + timeout
        while not rospy.is_shutdown() and time.monotonic() < end:
            if cond():
                return
            time.sleep(0.05)
        self.fail("timed out (%.0f s) waiting for %s" % (timeout, what))

    def drive(self, vx, seconds):
        msg = Twist()
        msg.linear.x = vx
        end = time.monotonic() + seconds
        while not rospy.is_shutdown() and time.monotonic() < end:
            self.teleop.publish(msg)
            time.sleep(0.05)

    def test_stands_and_walks(self):
        vx = rospy.get_param("~vx", 0.1)
        settle = rospy.get_param("~settle", 3.0)
        duration = rospy.get_param("~duration", 5.0)
        tol = rospy.get_param("~speed_tol", 0.15)
        # The driver's /joint_states come from the emulated servos; the gait stands up on them.
        self.wait(lambda: self.states > 0, rospy.get_param("~stand_timeout", 30.0), "/joint_states from dynamixel_node")
        self.wait(lambda: self.mode == "standing", rospy.get_param("~stand_timeout", 30.0), "gait mode standing")
        self.assertFalse(self.fallen, "the robot fell while standing up")
        with self.lock:
            z_stand = self.truth[-1][3]
        self.drive(vx, settle)
        with self.lock:
            t0, x0, y0, _ = self.truth[-1]
        self.drive(vx, duration)
        with self.lock:
            t1, x1, y1, z1 = self.truth[-1]
            track = list(self.track)
        self.drive(0.0, 1.5)
        with self.lock:
            # Diagnostics cover the preceding second: those published from 1 s into the window to 1 s after it.
            rtf = [r for t, r in self.rtf if t0 + 1.0 <= t <= t1 + 1.0]
        speed = math.hypot(x1 - x0, y1 - y0) / (t1 - t0)
        track.sort()
        median_track = track[len(track) // 2] if track else float("nan")
        print("robot_emulate: standing height %.3f m, walking height %.3f m, speed %.4f m/s for %.3f m/s "
              "(%.1f %%), median mean joint tracking error %.4f rad over %d states"
              % (z_stand, z1, speed, vx, 100.0 * (speed - vx) / vx, median_track, len(track)))
        print("robot_emulate: sim real-time factor during the window: %s" % ", ".join("%.2f" % r for r in rtf))
        self.assertFalse(self.fallen, "the robot fell while walking")
        self.assertGreater(len(track), 0, "no /joint_states while walking")
        # Commands reach the servos: the driver's measured joints follow ik's commands (the measurement lags the
        # newest command by the bus cycle and the servo response, hence a mean error of a few hundredths).
        self.assertLess(median_track, 0.1, "emulated servos do not follow /joint_commands")
        self.assertGreater(x1 - x0, 0.0, "the robot did not move forward")
        # The emulation is physical only at real time: the gait runs on the wall clock, the servos on sim time.
        # A machine too loaded to hold it cannot judge the speed; that is reported as a skip, with the figure.
        if rtf and min(rtf) < 0.9:
            self.skipTest("sim_node fell behind real time (real-time factor %.2f < 0.9): speed %.4f m/s not judged"
                          % (min(rtf), speed))
        self.assertLess(abs(speed - vx), tol * vx, "ground-truth speed %.4f m/s not within %.0f %% of %.3f m/s"
                        % (speed, 100 * tol, vx))


if __name__ == "__main__":
    rospy.init_node("test_robot_emulate")
    rostest.rosrun("quadruped_bringup", "robot_emulate", RobotEmulate)
