#!/usr/bin/env python3
"""rostest of gait_node's lockstep hold on the stamped command stream (~lockstep_cmd_gap 0.1 s, wall bound
~lockstep_imu_wait 0.5 s): a cycle whose live stream (newest cmd_vel_stamped at most 0.1 s before it) has not
reached it is held until a command stamped at or after it arrives, or the bound passes (counted); a cycle
without a live stream is not held; a command over 1 s ahead of the last cycle is dropped (counted). This test
is the joint source: it sends each /joint_states and waits for the /gait/foot_targets answering it. The
gait/schedule_commands service (the same schedule, with a reply) says which commands came late."""
import threading
import time
import unittest

import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import TwistStamped
from quadruped_msgs.msg import FootTargets
from quadruped_msgs.srv import ScheduleCommands
from sensor_msgs.msg import JointState

DT = 0.0033  # [s] control period
T0 = 100.0  # [s] stamp of the first cycle


class GaitCmdHoldTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_gait_cmd_hold")
        stance = rospy.get_param("~nominal_stance")
        cls.names = sorted(stance.keys())
        cls.positions = [stance[n] for n in cls.names]
        cls.lock = threading.Lock()
        cls.answered = {}  # stamp [ns] -> wall time of the answer
        cls.values = {}
        rospy.Subscriber("gait/foot_targets", FootTargets, cls.on_targets, tcp_nodelay=True)
        rospy.Subscriber("diagnostics", DiagnosticArray, cls.on_diag)
        cls.js_pub = rospy.Publisher("joint_states", JointState, queue_size=10, tcp_nodelay=True)
        cls.cmd_pub = rospy.Publisher("cmd_vel_stamped", TwistStamped, queue_size=10, tcp_nodelay=True)
        cls.k = 0
        end = time.monotonic() + 30.0
        while time.monotonic() < end and (cls.js_pub.get_num_connections() == 0 or
                                          cls.cmd_pub.get_num_connections() == 0):
            time.sleep(0.05)

    @classmethod
    def on_targets(cls, msg):
        with cls.lock:
            cls.answered[msg.header.stamp.to_nsec()] = time.monotonic()

    @classmethod
    def on_diag(cls, msg):
        with cls.lock:
            for s in msg.status:
                if s.name.endswith(": gait"):
                    cls.values = {kv.key: kv.value for kv in s.values}

    def stamp(self, k):
        return rospy.Time.from_sec(T0 + k * DT)

    def send_state(self):
        """Sends the next cycle's /joint_states; returns its stamp."""
        self.__class__.k += 1
        msg = JointState()
        msg.header.stamp = self.stamp(self.k)
        msg.name = self.names
        msg.position = self.positions
        self.js_pub.publish(msg)
        return msg.header.stamp

    def send_cmd(self, stamp):
        m = TwistStamped()
        m.header.stamp = stamp
        self.cmd_pub.publish(m)

    def answer(self, stamp, timeout):
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            with self.lock:
                if stamp.to_nsec() in self.answered:
                    return self.answered[stamp.to_nsec()]
            time.sleep(0.002)
        return None

    def counter(self, key):
        with self.lock:
            return int(self.values.get(key, -1))

    def wait_counter(self, key, value):
        end = time.monotonic() + 10.0
        while time.monotonic() < end and self.counter(key) != value:
            self.send_state()  # diagnostics go out from the cycles (once a second of ROS time)
            time.sleep(0.05)
        return self.counter(key)

    def test_hold(self):
        # No stream yet: every cycle is answered (nothing to wait for).
        for _ in range(20):
            self.assertIsNotNone(self.answer(self.send_state(), 5.0), "cycle without a stream not answered")
        # A stream ahead of the cycles: answered.
        self.send_cmd(self.stamp(self.k + 5))
        for _ in range(5):
            self.assertIsNotNone(self.answer(self.send_state(), 5.0))
        # The stream (newest stamp k + 5) is behind the cycle k + 6: held until a command stamped >= it comes.
        held = self.send_state()
        self.assertIsNone(self.answer(held, 0.2), "a cycle the live stream has not reached ran without waiting")
        sent = time.monotonic()
        self.send_cmd(held)
        answered = self.answer(held, 5.0)
        self.assertIsNotNone(answered, "the held cycle did not run once the stream reached it")
        self.assertGreater(answered, sent)
        # Nobody answers: the cycle runs when the bound passes, counted.
        self.send_cmd(self.stamp(self.k + 3))
        for _ in range(3):
            self.assertIsNotNone(self.answer(self.send_state(), 5.0))
        self.assertIsNotNone(self.answer(self.send_state(), 5.0), "the wall bound did not release the held cycle")
        # The stream stopped over 0.1 s ago (30 cycles): cycles run without waiting.
        self.__class__.k += 40
        key = "held cycles run without their cmd_vel_stamped (wait bound passed)"
        self.assertEqual(self.wait_counter(key, 1), 1)
        for _ in range(5):
            self.assertIsNotNone(self.answer(self.send_state(), 0.3), "held although the stream stopped")
        # A command over 1 s ahead of the last cycle (the old timeline's, after a reset) is dropped.
        self.send_cmd(self.stamp(self.k + 400))
        self.assertEqual(self.wait_counter("cmd_vel_stamped dropped (over 1 s ahead of the stream)", 1), 1)
        self.assertIsNotNone(self.answer(self.send_state(), 0.3), "a dropped command must not hold or release")
        self.assertGreaterEqual(self.counter("cycles held for cmd_vel_stamped"), 2)

    def test_schedule_service(self):
        rospy.wait_for_service("gait/schedule_commands", timeout=30.0)
        schedule = rospy.ServiceProxy("gait/schedule_commands", ScheduleCommands)

        def cmd(stamp, vx=0.0):
            m = TwistStamped()
            m.header.stamp = stamp
            m.twist.linear.x = vx
            return m

        # Past the previous test's stream (over lockstep_cmd_gap ago): no cycle is held.
        self.__class__.k += 40
        received = self.wait_counter("cmd_vel_stamped received", self.counter("cmd_vel_stamped received"))
        last = self.send_state()
        self.assertIsNotNone(self.answer(last, 5.0))
        # Two ahead of the last cycle, one at it (late: applies at the next cycle), one NaN (refused).
        reply = schedule(commands=[cmd(self.stamp(self.k + 2)), cmd(self.stamp(self.k + 4)), cmd(last),
                                   cmd(self.stamp(self.k + 3), float("nan"))])
        self.assertEqual((reply.scheduled, reply.late, reply.rejected, reply.dropped), (3, 1, 1, 0))
        self.assertAlmostEqual(reply.last_cycle, last.to_sec(), delta=1e-6)
        # The cycles through k + 4 take the scheduled commands (none held: the stream is ahead of them).
        for _ in range(4):
            self.assertIsNotNone(self.answer(self.send_state(), 0.3), "a scheduled command held a cycle")
        self.__class__.k += 40  # past the stream's end (a cycle just behind it would be held)
        self.assertEqual(self.wait_counter("cmd_vel_stamped received", received + 3), received + 3)
        self.assertEqual(self.wait_counter("cmd_vel_stamped pending", 0), 0)
        # Over 1 s ahead with the stream hold on (the old timeline's, after a reset): dropped, said so.
        reply = schedule(commands=[cmd(self.stamp(self.k + 400))])
        self.assertEqual((reply.scheduled, reply.dropped), (0, 1))
        self.__class__.k += 40  # past this stream too


if __name__ == "__main__":
    rostest.rosrun("quadruped_bringup", "gait_cmd_hold", GaitCmdHoldTest)
