#!/usr/bin/env python3
"""rostest of command_mux in stamped mode (assist.yaml + assist_lockstep.yaml), sim time driven by this test:
the follower input is TwistStamped and forwarded with its own stamp (every one answered at its stamp, with
teleop's command or the e-stop zero when those win); teleop (a plain Twist) is timed at now + twist_delay; idle
zeros at now + twist_delay, the e-stop zero at now; nothing on /cmd_vel; a clock reset drops the old
timeline's commands and is counted."""
import threading
import time
import unittest

import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import Twist, TwistStamped
from rosgraph_msgs.msg import Clock
from std_msgs.msg import Bool, String

STEP = 0.02  # [s] sim time per step of this test


class CommandMuxStampedNodeTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_command_mux_stamped_node")
        cls.lock = threading.Lock()
        cls.delay = rospy.get_param("command_mux/twist_delay")
        cls.t = 500.0
        cls.clocks = set()  # every /clock value published [ns]
        cls.out = []  # TwistStamped on cmd_vel_stamped
        cls.plain = 0  # messages on /cmd_vel (must stay 0)
        cls.active = None
        cls.resets = None
        cls.clock_pub = rospy.Publisher("/clock", Clock, queue_size=10)
        cls.teleop_pub = rospy.Publisher("teleop/cmd_vel", Twist, queue_size=10)
        cls.follower_pub = rospy.Publisher("assist/cmd_vel_stamped", TwistStamped, queue_size=10)
        cls.estop_pub = rospy.Publisher("estop", Bool, queue_size=1, latch=True)
        rospy.Subscriber("cmd_vel_stamped", TwistStamped, cls.on_out)
        rospy.Subscriber("cmd_vel", Twist, cls.on_plain)
        rospy.Subscriber("mux/active", String, cls.on_active)
        rospy.Subscriber("diagnostics", DiagnosticArray, cls.on_diag)
        cls.tick(0.0)
        deadline = time.time() + 30.0
        while time.time() < deadline and (cls.teleop_pub.get_num_connections() == 0 or
                                          cls.follower_pub.get_num_connections() == 0 or cls.active is None):
            cls.tick(0.0)
            time.sleep(0.05)

    @classmethod
    def tick(cls, dt):
        cls.t += dt
        msg = Clock()
        msg.clock = rospy.Time.from_sec(cls.t)
        with cls.lock:
            cls.clocks.add(msg.clock.to_nsec())
        cls.clock_pub.publish(msg)

    @classmethod
    def on_out(cls, msg):
        with cls.lock:
            cls.out.append(msg)

    @classmethod
    def on_plain(cls, _msg):
        with cls.lock:
            cls.plain += 1

    @classmethod
    def on_active(cls, msg):
        cls.active = msg.data

    @classmethod
    def on_diag(cls, msg):
        for s in msg.status:
            for kv in s.values:
                if kv.key == "clock resets":
                    cls.resets = int(kv.value)

    def run_for(self, seconds, follower=None, teleop=None):
        """Advances sim time in STEP steps; the follower sends vx stamped now + its delay, teleop a Twist."""
        sent = []
        for _ in range(int(round(seconds / STEP))):
            self.tick(STEP)
            if follower is not None:
                m = TwistStamped()
                m.header.stamp = rospy.Time.from_sec(self.t) + rospy.Duration(0.02)
                m.twist.linear.x = follower
                self.follower_pub.publish(m)
                sent.append(m.header.stamp.to_nsec())
            if teleop is not None:
                t = Twist()
                t.linear.x = teleop
                self.teleop_pub.publish(t)
            time.sleep(0.01)
        time.sleep(0.3)
        return sent

    def since(self, n):
        with self.lock:
            return list(self.out[n:])

    def now_plus(self, msgs, offset):
        """True if every message's stamp is a published /clock value + offset [s] (to the ns)."""
        off = int(round(offset * 1e9))
        with self.lock:
            clocks = set(self.clocks)
        return all(any(abs(m.header.stamp.to_nsec() - off - c) <= 1 for c in clocks) for m in msgs)

    def test_stamped(self):
        self.assertEqual(self.active, "none")
        # Idle: zeros timed now + twist_delay.
        n = len(self.since(0))
        self.run_for(0.5)
        idle = self.since(n)
        self.assertGreaterEqual(len(idle), 2, "no idle zeros on cmd_vel_stamped")
        self.assertTrue(all(m.twist.linear.x == 0.0 for m in idle))
        self.assertTrue(self.now_plus(idle, self.delay), [m.header.stamp.to_sec() for m in idle])
        # The follower's stamped commands go out with their own stamps, each once.
        n = len(self.since(0))
        sent = self.run_for(0.4, follower=0.15)
        self.assertEqual(self.active, "follower")
        fwd = [m for m in self.since(n) if m.twist.linear.x == 0.15]
        self.assertEqual([m.header.stamp.to_nsec() for m in fwd], sent)
        # Teleop (plain Twist) overrides it, timed now + twist_delay.
        n = len(self.since(0))
        sent = self.run_for(0.3, follower=0.15, teleop=-0.1)
        self.assertEqual(self.active, "teleop")
        tele = [m for m in self.since(n) if m.twist.linear.x == -0.1]
        self.assertGreater(len(tele), 5)
        self.assertTrue(self.now_plus(tele, self.delay))
        # Every follower command is still answered at its stamp, with the selection there (teleop's command
        # once teleop is in): the output stream stays as dense as the follower's (gait_node's lockstep hold).
        at = {m.header.stamp.to_nsec(): m.twist.linear.x for m in self.since(n)}
        self.assertTrue(all(s in at for s in sent), "a follower command was not answered at its stamp")
        self.assertEqual(at[sent[-1]], -0.1)
        # E-stop: zero at now (as soon as possible) while both publish.
        n = len(self.since(0))
        self.estop_pub.publish(Bool(data=True))
        time.sleep(0.3)
        sent = self.run_for(0.3, follower=0.15, teleop=-0.1)
        self.assertEqual(self.active, "estop")
        stop = self.since(n)
        self.assertTrue(stop and all(m.twist.linear.x == 0.0 for m in stop))
        self.assertTrue(set(sent) <= {m.header.stamp.to_nsec() for m in stop}, "e-stop zeros at the follower stamps")
        self.assertTrue(self.now_plus(stop[:1], 0.0), stop[0].header.stamp.to_sec())
        self.estop_pub.publish(Bool(data=False))
        time.sleep(0.3)
        self.run_for(0.6, follower=0.15)  # teleop times out (0.5 s after its last command)
        self.assertEqual(self.active, "follower")
        # Clock reset (/sim/reset): back to t = 10 s. The old timeline's commands are dropped (none, zeros),
        # counted; the follower's commands of the new timeline are selected again.
        resets = self.resets
        self.__class__.t = 10.0
        n = len(self.since(0))
        self.run_for(0.4)
        self.assertEqual(self.active, "none")
        after = self.since(n)
        self.assertTrue(after and all(m.twist.linear.x == 0.0 and m.header.stamp.to_sec() < 20.0 for m in after))
        sent = self.run_for(0.4, follower=0.12)
        self.assertEqual(self.active, "follower")
        self.assertEqual([m.header.stamp.to_nsec() for m in self.since(n) if m.twist.linear.x == 0.12], sent)
        time.sleep(1.0)
        self.run_for(1.0)  # diagnostics run on sim time
        self.assertIsNotNone(self.resets)
        self.assertGreater(self.resets, resets or 0)
        self.assertEqual(self.plain, 0, "stamped mode must not publish /cmd_vel")


if __name__ == "__main__":
    rostest.rosrun("quadruped_assist", "command_mux_stamped_node", CommandMuxStampedNodeTest)
