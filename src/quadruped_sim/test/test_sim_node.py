#!/usr/bin/env python3
"""sim_node in lockstep: waits for the controller (each timed-out step counted as a missed deadline), same
commands give identical /joint_states after every /sim/reset (also with a sim/pause in the run), bad commands are counted and dropped or
partly applied as the README says, torque_enable and apply_wrench act on the robot. Everything is judged
in sim time and from the node's own counters, never on wall-clock time."""
import math
import threading
import time
import unittest

import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray
from nav_msgs.msg import Odometry
from quadruped_msgs.srv import ApplyWrench, ApplyWrenchRequest
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState
from std_srvs.srv import Empty, SetBool

PERIOD = 0.0033
PERIOD_NS = 3300000


def wait(cond, timeout):
    """Poll cond until true; the timeout only bounds a hung test (nothing is asserted on its duration)."""
    end = time.time() + timeout
    while time.time() < end:
        if cond():
            return True
        time.sleep(0.005)
    return cond()


def yaw(q):
    return math.atan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y * q.y + q.z * q.z))


class SimNodeTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_sim_node")
        cls.stance = rospy.get_param("/sim_node/initial/joints")
        cls.lock = threading.Lock()
        cls.mode = "sine"  # how on_state answers: sine, silent, stance, mismatch, unknown_name
        cls.nan_once = False
        cls.recording = None
        cls.last_clock = None
        cls.truth = None
        cls.diag = None
        cls.diag_seq = 0
        cls.pub = rospy.Publisher("/joint_commands", JointState, queue_size=10, tcp_nodelay=True)
        cls.sub = rospy.Subscriber("/joint_states", JointState, cls.on_state, queue_size=10, tcp_nodelay=True)
        cls.clock_sub = rospy.Subscriber("/clock", Clock, cls.on_clock, queue_size=10)
        cls.truth_sub = rospy.Subscriber("/sim/ground_truth", Odometry, cls.on_truth, queue_size=10)
        cls.diag_sub = rospy.Subscriber("/diagnostics", DiagnosticArray, cls.on_diag, queue_size=10)
        rospy.wait_for_service("/sim/reset", 120.0)

    @classmethod
    def on_clock(cls, msg):
        cls.last_clock = msg.clock.to_sec()

    @classmethod
    def on_truth(cls, msg):
        cls.truth = msg

    @classmethod
    def on_diag(cls, msg):
        for s in msg.status:
            if "simulator" in s.name:
                cls.diag = {kv.key: kv.value for kv in s.values}
                cls.diag_seq += 1

    @classmethod
    def on_state(cls, msg):
        with cls.lock:
            if cls.recording is not None:
                if msg.header.stamp.to_nsec() == 0:
                    cls.recording = []  # first state after a reset
                cls.recording.append((msg.header.stamp.to_nsec(), tuple(msg.position)))
        mode = cls.mode
        if mode == "silent":
            return
        t = msg.header.stamp.to_sec()
        cmd = JointState()
        cmd.header.stamp = msg.header.stamp
        cmd.name = list(msg.name)
        if mode == "stance":
            cmd.position = [cls.stance[n] for n in msg.name]
        else:
            cmd.position = [cls.stance[n] + 0.1 * math.sin(2 * math.pi * 2.0 * t + i) for i, n in enumerate(msg.name)]
        if cls.nan_once:
            cmd.position[0] = float("nan")
            cls.nan_once = False
        if mode == "mismatch":
            cmd.position = cmd.position[:-1]  # 12 names, 11 positions: the whole message must be dropped
        elif mode == "unknown_name":
            cmd.name.append("no_such_joint")  # ignored; the 12 known joints still apply
            cmd.position.append(0.0)
        cls.pub.publish(cmd)

    def diag_after(self, sim_time, timeout=120.0):
        """The simulator's diagnostics from a report sent after this call, at or after sim_time [s] (reports are 1 s
        apart in sim time; an older report may predate a reset)."""
        seq = self.diag_seq
        ok = wait(lambda: self.diag_seq > seq and float(self.diag["sim time [s]"]) >= sim_time, timeout)
        self.assertTrue(ok, "no diagnostics after sim time %.3f: %s" % (sim_time, self.diag))
        return dict(self.diag)

    def record_after_reset(self, n):
        cls = SimNodeTest  # state shared with the class-level callbacks
        with cls.lock:
            cls.recording = []
        rospy.ServiceProxy("/sim/reset", Empty)()
        ok = wait(lambda: len(cls.recording) >= n and cls.recording[0][0] == 0, 120.0)
        with cls.lock:
            run, cls.recording = list(cls.recording[:n]), None
        self.assertTrue(ok, "fewer than %d states after reset" % n)
        return run

    def test_1_lockstep_deterministic_after_reset(self):
        self.assertTrue(wait(lambda: self.pub.get_num_connections() > 0, 20.0))
        missed_before = int(self.diag_after(0.0)["missed deadlines"])
        a = self.record_after_reset(300)
        b = self.record_after_reset(300)
        # Stamps exactly one control period apart, none skipped ...
        stamps = [s for s, _ in a]
        self.assertEqual(stamps, [k * PERIOD_NS for k in range(300)])
        self.assertEqual(a, b, "two runs after /sim/reset with the same commands differ")
        # ... and every step answered in time: a timed-out step also advances, only the counter tells.
        missed_after = int(self.diag_after(300 * PERIOD)["missed deadlines"])
        self.assertEqual(missed_after, missed_before, "steps timed out although the controller answered each one")
        # And the commands were applied: the first joint follows the sine.
        first = [p[0] for _, p in a]
        self.assertGreater(max(first) - min(first), 0.05)

    def held_time(self, pause):
        """Asks sim/pause to hold (again) and returns the sim time [s] of the report that request forces: the
        state held after (the regular reports follow sim time, which stands while held)."""
        cls = SimNodeTest
        seq = cls.diag_seq
        self.assertTrue(pause(True).success)
        self.assertTrue(wait(lambda: cls.diag_seq > seq and cls.diag.get("paused") == "True", 20.0),
                        "no diagnostics reporting the hold: %s" % cls.diag)
        return float(cls.diag["sim time [s]"])

    def test_1b_pause_holds_and_changes_nothing(self):
        """sim/pause holds the simulation after the answer of a state (no step while held, judged by the sim time
        the node reports; a reset while held publishes only its t = 0 state), and a run held twice is the run without
        a hold, state for state."""
        cls = SimNodeTest
        pause = rospy.ServiceProxy("/sim/pause", SetBool)

        def last_stamp():
            with cls.lock:
                return cls.recording[-1][0] * 1e-9 if cls.recording else None

        reference = self.record_after_reset(300)
        with cls.lock:
            cls.recording = []
        self.held_time(pause)
        rospy.ServiceProxy("/sim/reset", Empty)()
        self.assertTrue(wait(lambda: last_stamp() == 0.0, 20.0), "no t = 0 state after a reset while held")
        self.assertEqual(self.held_time(pause), 0.0, "the simulation stepped while held after the reset")
        with cls.lock:
            self.assertEqual([s for s, _ in cls.recording], [0], "held after a reset: only its t = 0 state")
        self.assertTrue(pause(False).success)
        self.assertTrue(wait(lambda: len(cls.recording) >= 100, 120.0), "no states after resuming")
        held = self.held_time(pause)
        self.assertTrue(wait(lambda: abs(last_stamp() - held) < 5e-5, 20.0),
                        "the last state received (%s s) is not the one held after (%s s)" % (last_stamp(), held))
        self.assertEqual(self.held_time(pause), held, "the simulation stepped while held")
        n_held = len(cls.recording)
        self.assertTrue(pause(False).success)
        self.assertTrue(wait(lambda: len(cls.recording) >= 300, 120.0), "no states after resuming")
        with cls.lock:
            run, cls.recording = list(cls.recording[:300]), None
        self.assertEqual(run, reference, "a run held at t = 0 and after state %d differs from the run without a "
                         "hold" % n_held)

    def test_2_waits_for_a_silent_controller(self):
        self.assertTrue(wait(lambda: self.last_clock is not None, 10.0))
        missed_before = int(self.diag_after(0.0)["missed deadlines"])
        SimNodeTest.mode = "silent"
        time.sleep(0.1)
        t0 = self.last_clock
        time.sleep(1.5)
        t1 = self.last_clock
        SimNodeTest.mode = "sine"
        self.assertTrue(wait(lambda: self.last_clock - t1 > 0.5, 120.0), "did not resume after the controller answered")
        missed = int(self.diag_after(self.last_clock)["missed deadlines"]) - missed_before
        # Each unanswered step waited for the timeout, was counted, then advanced by one period.
        silent_steps = int(round((t1 - t0) / PERIOD))
        self.assertGreaterEqual(silent_steps, 1, "no step while the controller was silent")
        self.assertGreaterEqual(missed, silent_steps)
        self.assertLessEqual(missed, silent_steps + 2)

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
        rospy.ServiceProxy("/sim/reset", Empty)()  # drop the pulse scheduled 10 s ahead

    def test_4_nan_command_is_counted(self):
        def counted():
            # Armed again until counted: the armed answer may go to a state from before test_3's reset still in
            # flight, which sim_node drops (stamped after its last state), so it never reaches the counter.
            SimNodeTest.nan_once = True
            return self.diag is not None and int(self.diag.get("non-finite command values", "0")) > 0

        ok = wait(counted, 120.0)
        SimNodeTest.nan_once = False
        self.assertTrue(ok, self.diag)
        t1 = self.last_clock
        self.assertTrue(wait(lambda: self.last_clock - t1 > 0.5, 120.0), "sim stopped after a NaN command")

    def test_4b_command_stamped_ahead_is_dropped(self):
        # A command stamped after every state published (an answer to a state of the timeline before a reset)
        # is dropped and counted, not applied.
        before = int(self.diag_after(self.last_clock).get("commands from before a reset dropped", "0"))
        cmd = JointState()
        cmd.header.stamp = rospy.Time.from_sec(self.last_clock + 100.0)
        cmd.name = sorted(self.stance)
        cmd.position = [self.stance[n] + 0.3 for n in cmd.name]
        self.pub.publish(cmd)
        after = int(self.diag_after(self.last_clock + 0.1).get("commands from before a reset dropped", "0"))
        self.assertEqual(after, before + 1)

    def test_5_reports_its_physics(self):
        # physics/solver and physics/substeps reach the simulator (the launch file overrides sim.yaml's).
        ok = wait(lambda: self.diag is not None and "physics" in self.diag, 120.0)
        self.assertTrue(ok, self.diag)
        self.assertEqual(self.diag["physics"], rospy.get_param("~expected_physics"))

    def test_6_length_mismatch_is_dropped(self):
        before = self.diag_after(0.0)
        SimNodeTest.mode = "mismatch"
        time.sleep(1.2)
        SimNodeTest.mode = "sine"
        t1 = self.last_clock
        self.assertTrue(wait(lambda: self.last_clock - t1 > 0.5, 120.0), "sim stopped after malformed commands")
        after = self.diag_after(self.last_clock)
        self.assertGreater(int(after["malformed commands"]), int(before["malformed commands"]))
        # Dropped, not applied: it did not answer the step either, so the step timed out.
        self.assertGreater(int(after["missed deadlines"]), int(before["missed deadlines"]))

    def test_7_unknown_names_are_ignored(self):
        before = self.diag_after(0.0)
        t0 = self.last_clock
        SimNodeTest.mode = "unknown_name"
        self.assertTrue(wait(lambda: self.last_clock - t0 > 1.2, 120.0))
        SimNodeTest.mode = "sine"
        after = self.diag_after(self.last_clock)
        self.assertGreater(int(after["malformed commands"]), int(before["malformed commands"]))
        # The known joints were applied and answered their steps: no timeouts, commands counted.
        self.assertEqual(int(after["missed deadlines"]), int(before["missed deadlines"]))
        self.assertGreater(int(after["commands"]), int(before["commands"]))

    def stand_after_reset(self, settle=1.0):
        SimNodeTest.mode = "stance"
        rospy.ServiceProxy("/sim/reset", Empty)()
        self.assertTrue(wait(lambda: self.truth is not None and settle < self.truth.header.stamp.to_sec() < 5.0, 120.0))
        return self.truth

    def wait_sim(self, t, timeout=120.0):
        self.assertTrue(wait(lambda: self.truth.header.stamp.to_sec() >= t, timeout), "sim did not reach %.2f s" % t)
        return self.truth

    def test_8_torque_enable(self):
        torque = rospy.ServiceProxy("/sim/torque_enable", SetBool)
        standing = self.stand_after_reset()
        z0 = standing.pose.pose.position.z
        self.assertTrue(torque(False).success)
        # Timed from /clock (shallow queue, current), not from the ground truth: /sim/ground_truth has a deep
        # queue, so a subscriber that falls behind a fast loop may still be reading samples from before the call.
        t_off = max(self.last_clock, standing.header.stamp.to_sec())
        limp = self.wait_sim(t_off + 1.0)
        # Limp servos: the trunk sinks onto the folded legs.
        self.assertLess(limp.pose.pose.position.z, z0 - 0.03, (z0, limp.pose.pose.position.z))
        self.assertTrue(torque(True).success)
        # Torque on again: the servos follow the (stance) commands and the robot stands back up.
        t_on = max(self.last_clock, limp.header.stamp.to_sec())
        up = self.wait_sim(t_on + 1.5)
        self.assertGreater(up.pose.pose.position.z, z0 - 0.01, (z0, up.pose.pose.position.z))
        SimNodeTest.mode = "sine"
        rospy.ServiceProxy("/sim/reset", Empty)()

    def schedule_wrench(self, req, earliest):
        """Schedules req at sim time >= earliest; the sim runs as fast as this test answers it, so a start that
        passed before the service call arrived (a loaded machine) is moved later. Returns the start [s]."""
        wrench = rospy.ServiceProxy("/sim/apply_wrench", ApplyWrench)
        t = max(earliest, self.last_clock + 0.3)
        for _ in range(5):
            req.start = rospy.Time.from_sec(t)
            r = wrench(req)
            if r.success:
                return t
            self.assertIn("before the sim time", r.message)
            t = self.last_clock + 0.5
        self.fail("apply_wrench refused five starts: %s" % r.message)

    def test_9_apply_wrench_force_and_torque(self):
        standing = self.stand_after_reset()
        # Torque about z beyond what foot friction holds (about 4.5 N m), scheduled in sim time: the robot turns
        # counter-clockwise (REP-103).
        req = ApplyWrenchRequest()
        req.wrench.torque.z = 10.0
        req.duration = 0.3
        t = self.schedule_wrench(req, standing.header.stamp.to_sec() + 0.2)
        before = self.wait_sim(t - 0.01)
        after = self.wait_sim(t + 1.0)
        turned = math.degrees(yaw(after.pose.pose.orientation) - yaw(before.pose.pose.orientation))
        self.assertGreater(turned, 5.0)
        # Force along world +x, beyond what friction holds (mu 1, 30 N weight): the robot slides forward.
        req = ApplyWrenchRequest()
        req.wrench.force.x = 60.0
        req.duration = 0.2
        t = self.schedule_wrench(req, t + 1.1)
        before = self.wait_sim(t - 0.01)
        after = self.wait_sim(t + 0.5)
        self.assertGreater(after.pose.pose.position.x - before.pose.pose.position.x, 0.01)
        SimNodeTest.mode = "sine"
        rospy.ServiceProxy("/sim/reset", Empty)()


if __name__ == "__main__":
    rostest.rosrun("quadruped_sim", "sim_node_lockstep", SimNodeTest)
