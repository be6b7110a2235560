#!/usr/bin/env python3
"""rostest of dynamixel_node against bus_emulator. ~mode selects the case (see the .test files)."""
import threading
import unittest

import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray
from sensor_msgs.msg import JointState
from std_msgs.msg import Bool
from std_srvs.srv import SetBool, Trigger, TriggerResponse

JOINTS = ['fr_hip_roll', 'fr_hip_pitch', 'fr_knee', 'fl_hip_roll', 'fl_hip_pitch', 'fl_knee',
          'br_hip_roll', 'br_hip_pitch', 'br_knee', 'bl_hip_roll', 'bl_hip_pitch', 'bl_knee']
STARTUP_VELOCITY = 0.5  # rad/s, quadruped_bringup/config/dynamixel.yaml


def pose(hip, knee):
    """Hips at `hip`, knees bent by `knee` (front knees negative, back knees positive as in the URDF)."""
    return [(knee if j.startswith('f') else -knee) if 'knee' in j else hip for j in JOINTS]


class DynamixelNodeTest(unittest.TestCase):
    def setUp(self):
        self.lock = threading.Lock()
        self.states = []
        self.bus = None       # values of the last "Dynamixel bus" status
        self.bus_level = None
        self.bus_msg = ''
        self.servos = {}      # name -> (level, message)
        self.diag_log = []    # (time, torque) of every bus status
        self.sit_calls = []   # torque value reported before each /gait/sit_down call
        rospy.Subscriber('/joint_states', JointState, self.on_states)
        rospy.Subscriber('/diagnostics', DiagnosticArray, self.on_diag)
        self.cmd_pub = rospy.Publisher('/joint_commands', JointState, queue_size=10)
        self.estop_pub = rospy.Publisher('/estop', Bool, queue_size=1, latch=True)
        self.command = None
        rospy.Timer(rospy.Duration(0.02), self.send_command)

    def on_states(self, msg):
        with self.lock:
            self.states.append((msg.header.stamp.to_sec(), list(msg.position), list(msg.velocity), list(msg.name)))

    def on_diag(self, msg):
        with self.lock:
            for s in msg.status:
                if s.name.endswith('Dynamixel bus'):
                    self.bus = {kv.key: kv.value for kv in s.values}
                    self.bus_level = s.level
                    self.bus_msg = s.message
                    self.diag_log.append((rospy.get_time(), self.bus.get('torque')))
                elif ': Servo ' in s.name:
                    self.servos[s.name.split(': Servo ')[1]] = (s.level, s.message)

    def send_command(self, _):
        if self.command is not None:
            m = JointState(name=JOINTS, position=self.command)
            m.header.stamp = rospy.Time.now()
            self.cmd_pub.publish(m)

    def wait(self, cond, timeout, what):
        end = rospy.get_time() + timeout
        while rospy.get_time() < end and not rospy.is_shutdown():
            with self.lock:
                if cond():
                    return
            rospy.sleep(0.05)
        with self.lock:
            self.fail('timed out waiting for %s (bus: %s %s %s)' % (what, self.bus_level, self.bus_msg, self.bus))

    def reached(self, target, tol):
        return self.states and all(abs(p - t) < tol for p, t in zip(self.states[-1][1], target))

    def test_node(self):
        mode = rospy.get_param('~mode')
        getattr(self, 'case_' + mode)()

    def start(self):
        self.wait(lambda: len(self.states) > 10, 30.0, '/joint_states')
        self.assertEqual(self.states[-1][3], JOINTS)

    def case_nominal(self):
        self.start()
        start = pose(0.1, -1.2)
        for p, s in zip(self.states[-1][1], start):
            self.assertAlmostEqual(p, s, delta=0.01)
        target = pose(0.0, -0.8)
        n0 = len(self.states)
        self.command = target
        self.wait(lambda: self.reached(target, 0.04), 30.0, 'the first command')
        with self.lock:
            # The profiled part of the move: once every joint is within startup_tolerance (0.03 rad) the profile is
            # cleared and the last few hundredths of a radian are closed at full speed.
            move = [s for s in self.states[n0:] if max(abs(p - t) for p, t in zip(s[1], target)) > 0.05]
        self.assertGreater(len(move), 20)
        # Smooth start-up: never faster than the profile velocity (reported velocity and position over 0.1 s).
        vmax = max(abs(v) for s in move for v in s[2])
        self.assertLess(vmax, 1.2 * STARTUP_VELOCITY, 'start-up move too fast: %.2f rad/s' % vmax)
        i = 0
        for j in range(len(move)):
            while move[j][0] - move[i][0] > 0.1:
                i += 1
            dt = move[j][0] - move[i][0]
            if dt > 0.05:
                speed = max(abs(a - b) for a, b in zip(move[j][1], move[i][1])) / dt
                self.assertLess(speed, 2.0 * STARTUP_VELOCITY, 'jump at t=%.3f: %.2f rad/s' % (move[j][0], speed))
        stamps = [s[0] for s in move]
        self.assertTrue(all(b > a for a, b in zip(stamps, stamps[1:])), 'stamps not increasing')
        # Walking: the profile is cleared, new commands reach the servos at full speed.
        self.wait(lambda: self.bus and self.bus.get('state') == 'running', 10.0, 'state running')
        self.assertEqual(float(self.bus['achievable rate [Hz]']), 300.0)
        target = pose(0.3, -1.5)
        self.command = target
        self.wait(lambda: self.reached(target, 0.02), 10.0, 'a walking command')
        with self.lock:
            n = len(self.states)
            span = self.states[-1][0] - self.states[0][0]
        rospy.loginfo('joint_states: %d messages over %.1f s (%.0f Hz)', n, span, n / span)
        # /estop: hold, then torque off; release: torque on again.
        self.estop_pub.publish(Bool(data=True))
        self.wait(lambda: self.bus.get('estop') == 'True' and self.bus.get('torque') == 'off', 10.0, 'e-stop torque off')
        self.estop_pub.publish(Bool(data=False))
        self.wait(lambda: self.bus.get('estop') == 'False' and self.bus.get('torque') == 'on', 10.0, 'e-stop release')
        # ~torque_enable
        srv = rospy.ServiceProxy('/dynamixel_node/torque_enable', SetBool)
        srv.wait_for_service(5.0)
        self.assertTrue(srv(False).success)
        self.wait(lambda: self.bus.get('torque') == 'off', 10.0, 'torque off by service')
        res = srv(True)
        self.assertTrue(res.success, res.message)
        self.wait(lambda: self.bus.get('torque') == 'on', 10.0, 'torque on by service')

    def case_basic(self):
        self.start()
        target = pose(0.0, -0.8)
        self.command = target
        self.wait(lambda: self.reached(target, 0.04), 30.0, 'the first command')

    def case_slow_bus(self):
        # 1 Mbps: 3.5 ms of wire time per cycle. The node keeps running below 300 Hz and says so (the estimate, not a
        # measured figure, is asserted).
        self.start()
        target = pose(0.0, -0.8)
        self.command = target
        self.wait(lambda: self.bus and 'bus too slow' in self.bus_msg, 30.0, 'the bus-too-slow warning')
        self.assertEqual(self.bus_level, 1)
        self.assertLess(float(self.bus['achievable rate [Hz]']), 300.0)
        self.wait(lambda: self.reached(target, 0.04), 30.0, 'the first command')

    def case_corrupt(self):
        self.start()
        self.command = pose(0.0, -0.8)
        self.wait(lambda: self.bus and int(self.bus.get('corrupted packets', 0)) > 20, 30.0, 'corrupted packets')
        with self.lock:
            n0 = len(self.states)
        rospy.sleep(2.0)
        with self.lock:
            n1 = len(self.states)
            self.assertEqual(self.bus.get('fault'), '', self.bus)
            self.assertGreater(int(self.bus['retries']), 0)
        self.assertGreater(n1 - n0, 100, 'the loop stalled under corruption')

    def case_silent(self):
        self.start()
        self.command = pose(0.0, -1.0)
        self.wait(lambda: self.bus_level == 2 and 'fl_hip_roll (ID 4)' in self.bus_msg, 30.0, 'the lost-servo error')
        self.assertEqual(self.bus['state'], 'stopped, holding')
        self.assertEqual(self.bus['torque'], 'on')  # lost_servo_stop: hold
        self.wait(lambda: self.servos.get('fl_hip_roll (ID 4)', (0,))[0] == 2, 5.0, 'the servo status error')

    def case_missing(self):
        self.wait(lambda: self.bus_level == 2 and 'br_hip_roll (ID 7)' in self.bus_msg, 30.0, 'the missing-ID error')
        self.assertIn('not started', self.bus_msg)
        self.assertEqual(len(self.states), 0)

    def case_low_voltage(self):
        def sit(_):
            with self.lock:
                self.sit_calls.append(self.diag_log[-1][1] if self.diag_log else None)
            return TriggerResponse(success=True, message='sitting')
        rospy.Service('/gait/sit_down', Trigger, sit)
        self.start()
        self.command = pose(0.0, -1.0)
        self.wait(lambda: len(self.sit_calls) > 0, 30.0, 'the sit-down request')
        self.assertEqual(self.sit_calls[0], 'on', 'torque went off before the sit-down request')
        self.wait(lambda: self.bus.get('torque') == 'off', 10.0, 'torque off after sitting down')
        self.assertIn('V below', self.bus['fault'])
        self.assertEqual(len(self.sit_calls), 1)


if __name__ == '__main__':
    rospy.init_node('test_dynamixel_node')
    rostest.rosrun('quadruped_dynamixel', 'dynamixel_node', DynamixelNodeTest)
