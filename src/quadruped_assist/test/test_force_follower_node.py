#!/usr/bin/env python3
"""rostest of force_follower (node or nodelet) in sim time driven by this test: the command follows
the push, stopping the stream zeroes it within 0.25 s of the last sample's stamp (asserted on the
stamps of assist/cmd_vel_stamped, not on wall time), button release stops, f_max latches until
~reset."""
import threading
import time
import unittest

import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import Twist, TwistStamped, WrenchStamped
from quadruped_msgs.msg import GaitState
from rosgraph_msgs.msg import Clock
from std_msgs.msg import Bool
from std_srvs.srv import Trigger

DT = 0.0125  # 80 SPS


class ForceFollowerNodeTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_force_follower_node")
        cls.lock = threading.Lock()
        cls.t = 1000.0  # sim time [s], advanced only by this test
        cls.cmds = []  # TwistStamped
        # The stamped command carries the force stamp + command_delay (force_follower_nodelet.test: 0.02 s).
        cls.delay = rospy.get_param("force_follower/command_delay", 0.0)
        cls.plain = 0
        cls.diag = []
        cls.clock_pub = rospy.Publisher("/clock", Clock, queue_size=10)
        cls.force_pub = rospy.Publisher("loadcell/force", WrenchStamped, queue_size=100)
        cls.button_pub = rospy.Publisher("loadcell/button", Bool, queue_size=1, latch=True)
        cls.gait_pub = rospy.Publisher("gait/state", GaitState, queue_size=1, latch=True)
        rospy.Subscriber("assist/cmd_vel_stamped", TwistStamped, cls.on_cmd)
        rospy.Subscriber("assist/cmd_vel", Twist, cls.on_plain)
        rospy.Subscriber("diagnostics", DiagnosticArray, cls.on_diag)
        cls.set_clock(cls.t)
        deadline = time.time() + 30.0
        while time.time() < deadline and (cls.force_pub.get_num_connections() == 0 or
                                          cls.clock_pub.get_num_connections() == 0):
            time.sleep(0.05)

    @classmethod
    def set_clock(cls, t):
        msg = Clock()
        msg.clock = rospy.Time.from_sec(t)
        cls.clock_pub.publish(msg)

    @classmethod
    def on_cmd(cls, msg):
        with cls.lock:
            cls.cmds.append(msg)

    @classmethod
    def on_plain(cls, _msg):
        with cls.lock:
            cls.plain += 1

    @classmethod
    def on_diag(cls, msg):
        with cls.lock:
            cls.diag.extend(msg.status)

    def advance(self, seconds, step=0.005):
        """Sim time passes without force samples (the follower's timer runs on it)."""
        end = self.t + seconds
        while self.t < end - 1e-9:
            self.__class__.t += step
            self.set_clock(self.t)
            time.sleep(0.003)

    def samples(self, fx, n):
        """n samples of force fx [N], one per DT of sim time, each sent once the follower answered the one before
        (its force queue holds 10: on a loaded machine a faster stream lost samples, and a test phase then began
        from another filter state); returns the stamp of the last one."""
        for _ in range(n):
            self.__class__.t += DT
            self.set_clock(self.t)
            msg = WrenchStamped()
            msg.header.stamp = rospy.Time.from_sec(self.t)
            msg.header.frame_id = "loadcell_link"
            msg.wrench.force.x = fx
            self.force_pub.publish(msg)
            self.wait_reply(self.t)
        return self.t

    def wait_reply(self, stamp, timeout=10.0):
        """Until the command answering the sample stamped `stamp` has arrived (the timeout bounds a hung node)."""
        end = time.time() + timeout
        while time.time() < end:
            with self.lock:
                if any(abs(self.effect_of(m) - stamp) < 1e-6 for m in self.cmds[-20:]):
                    return
            time.sleep(0.001)
        self.fail("no command answering the force sample stamped %.4f within %.0f s" % (stamp, timeout))

    def effect_of(self, m):
        """The time a command was computed for: its stamp less the follower's command_delay."""
        return m.header.stamp.to_sec() - self.delay

    def last_for(self, stamp):
        """The command answering the sample stamped `stamp`."""
        with self.lock:
            for m in reversed(self.cmds):
                if abs(self.effect_of(m) - stamp) < 1e-6:
                    return m
        self.fail("no command stamped %.4f" % stamp)

    def set_button(self, held):
        self.button_pub.publish(Bool(data=held))
        time.sleep(0.3)  # another topic: let it arrive before the next samples

    def test_follower(self):
        gait = GaitState()
        gait.period = 0.5
        self.gait_pub.publish(gait)
        self.set_button(True)

        # Hands off arms it; a 10 N push then drives vx to K_f (10 - 1) = 0.18 m/s.
        self.samples(0.0, 20)
        s = self.samples(10.0, 240)
        vx = self.last_for(s).twist.linear.x
        self.assertAlmostEqual(vx, 0.18, delta=0.18 * 0.03)
        self.assertGreater(self.plain, 200, "assist/cmd_vel (Twist) is published with every sample")

        # The stream stops: every command stamped 0.25 s or more after the last sample is zero, and one
        # comes at most a timer period (20 ms) after that; before it the command only ramps down.
        t_last = s
        self.advance(0.6)
        time.sleep(0.2)
        with self.lock:
            after = [m for m in self.cmds if self.effect_of(m) > t_last + 1e-6]
        self.assertTrue(after, "no command published after the force stopped")
        late = [m for m in after if self.effect_of(m) >= t_last + 0.25 - 1e-6]
        self.assertTrue(late)
        self.assertTrue(all(m.twist.linear.x == 0.0 for m in late), [m.twist.linear.x for m in late][:5])
        self.assertLessEqual(self.effect_of(late[0]), t_last + 0.25 + 0.025)
        ramp = [m.twist.linear.x for m in after]
        self.assertTrue(all(b <= a + 1e-12 for a, b in zip(ramp, ramp[1:])), ramp)
        self.assertLessEqual(ramp[0], vx + 1e-9)

        # Latched: a returning push does nothing until the force is inside the dead-band once.
        s = self.samples(10.0, 40)
        self.assertEqual(self.last_for(s).twist.linear.x, 0.0)
        self.samples(0.0, 20)
        s = self.samples(10.0, 80)
        self.assertGreater(self.last_for(s).twist.linear.x, 0.1)

        # Button release: zero while pushing.
        self.set_button(False)
        s = self.samples(10.0, 20)
        self.assertEqual(self.last_for(s).twist.linear.x, 0.0)
        self.set_button(True)
        s = self.samples(10.0, 80)
        self.assertGreater(self.last_for(s).twist.linear.x, 0.1)

        # Beyond f_max (40 N here): stop, latched through hands-off, until ~reset.
        s = self.samples(45.0, 1)
        self.assertEqual(self.last_for(s).twist.linear.x, 0.0)
        self.samples(0.0, 10)
        s = self.samples(10.0, 40)
        self.assertEqual(self.last_for(s).twist.linear.x, 0.0)
        rospy.wait_for_service("force_follower/reset", 10.0)
        reset = rospy.ServiceProxy("force_follower/reset", Trigger)
        self.samples(0.0, 20)
        res = reset()
        self.assertTrue(res.success, res.message)
        self.samples(0.0, 20)
        s = self.samples(10.0, 80)
        self.assertGreater(self.last_for(s).twist.linear.x, 0.1)

        # A gait period change retunes the sway filter to 2/T (with ~follow_gait_period; the lockstep overrides turn
        # it off, and the filter keeps gait_period's 2/0.5 s); diagnostics report it with the mode and latch.
        gait.period = 0.4
        self.gait_pub.publish(gait)
        time.sleep(0.3)
        with self.lock:
            self.__class__.diag = []
        self.advance(1.2, step=0.01)
        time.sleep(0.3)
        with self.lock:
            ours = [st for st in self.diag if "force follower" in st.name]
        self.assertTrue(ours, set(st.name for st in self.diag))
        keys = {kv.key: kv.value for kv in ours[-1].values}
        self.assertEqual(keys.get("mode"), "admittance")
        self.assertIn("latched", keys)
        self.assertIn("force age [s]", keys)
        follows = rospy.get_param("/force_follower/follow_gait_period")
        self.assertAlmostEqual(float(keys["sway filter frequency [Hz]"]), 5.0 if follows else 4.0, places=6)


if __name__ == "__main__":
    rostest.rosrun("quadruped_assist", "force_follower_node", ForceFollowerNodeTest)
