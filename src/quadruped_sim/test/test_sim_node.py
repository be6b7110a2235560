#!/usr/bin/env python3
"""sim_node in lockstep: waits for the controller, same commands give identical /joint_states after
every /sim/reset, services answer, bad commands are counted and do not crash it."""
import math
import threading
import time
import unittest

import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray
from quadruped_msgs.srv import ApplyWrench, ApplyWrenchRequest
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState
from std_srvs.srv import Empty, SetBool

PERIOD = 0.0033


def wait(cond, timeout):
    end = time.time() + timeout
    while time.time() < end:
        if cond():
            return True
        time.sleep(0.005)
    return cond()


class SimNodeTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_sim_node")
        cls.stance = rospy.get_param("/sim_node/initial/joints")
        cls.lock = threading.Lock()
        cls.answer = True
        cls.nan_once = False
        cls.recording = None
        cls.last_clock = None
        cls.diag = None
        cls.pub = rospy.Publisher("/joint_commands", JointState, queue_size=10, tcp_nodelay=True)
        cls.sub = rospy.Subscriber("/joint_states", JointState, cls.on_state, queue_size=10, tcp_nodelay=True)
        cls.clock_sub = rospy.Subscriber("/clock", Clock, cls.on_clock, queue_size=10)
        cls.diag_sub = rospy.Subscriber("/diagnostics", DiagnosticArray, cls.on_diag, queue_size=10)
        rospy.wait_for_service("/sim/reset", 30.0)

    @classmethod
    def on_clock(cls, msg):
        cls.last_clock = msg.clock.to_sec()

    @classmethod
    def on_diag(cls, msg):
        for s in msg.status:
            if "simulator" in s.name:
                cls.diag = {kv.key: kv.value for kv in s.values}

    @classmethod
    def on_state(cls, msg):
        with cls.lock:
            if cls.recording is not None:
                if msg.header.stamp.to_nsec() == 0:
                    cls.recording = []  # first state after a reset
                cls.recording.append((msg.header.stamp.to_nsec(), tuple(msg.position)))
        if not cls.answer:
            return
        t = msg.header.stamp.to_sec()
        cmd = JointState()
        cmd.header.stamp = msg.header.stamp
        cmd.name = list(msg.name)
        cmd.position = [cls.stance[n] + 0.1 * math.sin(2 * math.pi * 2.0 * t + i) for i, n in enumerate(msg.name)]
        if cls.nan_once:
            cmd.position[0] = float("nan")
            cls.nan_once = False
        cls.pub.publish(cmd)

    def record_after_reset(self, n):
        cls = SimNodeTest  # state shared with the class-level callbacks
        with cls.lock:
            cls.recording = []
        rospy.ServiceProxy("/sim/reset", Empty)()
        ok = wait(lambda: len(cls.recording) >= n and cls.recording[0][0] == 0, 60.0)
        with cls.lock:
            run, cls.recording = list(cls.recording[:n]), None
        self.assertTrue(ok, "fewer than %d states after reset" % n)
        return run

    def test_1_lockstep_deterministic_after_reset(self):
        self.assertTrue(wait(lambda: self.pub.get_num_connections() > 0, 20.0))
        a = self.record_after_reset(300)
        b = self.record_after_reset(300)
        # Every step answered in time: stamps exactly one control period apart, none skipped.
        stamps = [s for s, _ in a]
        self.assertEqual(stamps[0], 0)
        self.assertEqual(stamps, [k * 3300000 for k in range(300)])
        self.assertEqual(a, b, "two runs after /sim/reset with the same commands differ")
        # And the commands were applied: the first joint follows the sine.
        first = [p[0] for _, p in a]
        self.assertGreater(max(first) - min(first), 0.05)

    def test_2_waits_for_a_silent_controller(self):
        self.assertTrue(wait(lambda: self.last_clock is not None, 10.0))
        SimNodeTest.answer = False
        time.sleep(0.2)
        t0 = self.last_clock
        time.sleep(1.5)
        advanced = self.last_clock - t0
        SimNodeTest.answer = True
        # With a 0.5 s timeout at most ~4 steps pass in 1.5 s (free-running would be hundreds).
        self.assertLessEqual(advanced, 5 * PERIOD + 1e-9, advanced)
        t1 = self.last_clock
        self.assertTrue(wait(lambda: self.last_clock - t1 > 0.5, 30.0), "did not resume after the controller answered")

    def test_3_services(self):
        torque = rospy.ServiceProxy("/sim/torque_enable", SetBool)
        self.assertTrue(torque(False).success)
        self.assertTrue(torque(True).success)
        wrench = rospy.ServiceProxy("/sim/apply_wrench", ApplyWrench)
        req = ApplyWrenchRequest()
        req.wrench.torque.z = 1.0
        req.duration = 0.1
        self.assertTrue(wrench(req).success)
        req.duration = float("nan")
        self.assertFalse(wrench(req).success)
        # Scheduled in sim time: ahead is accepted, a start already past is refused with the reason.
        req.duration = 0.1
        req.start = rospy.Time.from_sec(self.last_clock + 10.0)
        self.assertTrue(wrench(req).success)
        req.start = rospy.Time.from_sec(max(self.last_clock - 0.5, 0.001))
        r = wrench(req)
        self.assertFalse(r.success)
        self.assertIn("before the sim time", r.message)

    def test_4_nan_command_is_counted(self):
        SimNodeTest.nan_once = True
        ok = wait(lambda: self.diag is not None and int(self.diag.get("non-finite command values", "0")) > 0, 30.0)
        self.assertTrue(ok, self.diag)
        t1 = self.last_clock
        self.assertTrue(wait(lambda: self.last_clock - t1 > 0.5, 30.0), "sim stopped after a NaN command")

    def test_5_reports_its_physics(self):
        # physics/solver and physics/substeps reach the simulator (the launch file overrides sim.yaml's).
        ok = wait(lambda: self.diag is not None and "physics" in self.diag, 30.0)
        self.assertTrue(ok, self.diag)
        self.assertEqual(self.diag["physics"], rospy.get_param("~expected_physics"))


if __name__ == "__main__":
    rostest.rosrun("quadruped_sim", "sim_node_lockstep", SimNodeTest)
