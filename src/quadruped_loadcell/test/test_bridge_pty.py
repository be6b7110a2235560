#!/usr/bin/env python3
"""rostest: loadcell_bridge fed through a pseudo-terminal created here.

Every valid frame gives exactly one /loadcell/force with its value; garbage, bit flips and truncated
frames give no crash, no wrong value and counted errors; tare; the port vanishing and coming back;
the calibrate tool.
"""
import math
import os
import random
import select
import subprocess
import sys
import threading
import time
import tty
import unittest

import roslib.packages
import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from geometry_msgs.msg import WrenchStamped
from std_msgs.msg import Bool
from std_srvs.srv import Trigger

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import lc_protocol as lc  # noqa: E402

WAIT = 20.0  # [s] upper bound of a wait (a limit, not an assertion on speed)


class Pty(object):
    """A pty whose slave is symlinked at `link`; the bridge opens the link."""

    def __init__(self, link):
        self.link = link
        self.master, slave = os.openpty()
        tty.setraw(slave)
        name = os.ttyname(slave)
        os.close(slave)  # a hang-up on the master now means: the bridge does not have it open
        if os.path.lexists(link):
            os.unlink(link)
        os.symlink(name, link)

    def opened(self):
        p = select.poll()
        p.register(self.master, select.POLLIN)
        return not any(ev & select.POLLHUP for _, ev in p.poll(0))

    def write(self, data):
        os.write(self.master, data)

    def close(self):
        os.unlink(self.link)
        os.close(self.master)


class BridgePtyTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node('test_bridge_pty')
        cls.port = rospy.get_param('~port')
        cls.scale = rospy.get_param('~calibration/scale')
        cls.offset = rospy.get_param('~calibration/offset')
        cls.sign = rospy.get_param('~calibration/sign')
        cls.lock = threading.Lock()
        cls.forces, cls.buttons, cls.saturated, cls.diag = [], [], [], []
        subs = [rospy.Subscriber('/loadcell/force', WrenchStamped, cls._append(cls.forces), queue_size=1000),
                rospy.Subscriber('/loadcell/button', Bool, cls._append(cls.buttons), queue_size=1000),
                rospy.Subscriber('/loadcell/saturated', Bool, cls._append(cls.saturated), queue_size=1000),
                rospy.Subscriber('/diagnostics', DiagnosticArray, cls._on_diag, queue_size=100)]
        # Messages published before a subscriber is connected are not delivered: connect first.
        cls.wait_until(lambda: all(s.get_num_connections() > 0 for s in subs), 'subscribed to the bridge')
        cls.pty = Pty(cls.port)
        cls.seq = 0
        cls.t_us = 0
        cls.wait_until(cls.pty.opened, 'the bridge opens the pty')
        cls.wait_until(lambda: cls.diag_value('open') == 'True', 'diagnostics report the port open')
        time.sleep(0.5)  # past the open grace period (0.3 s)

    @classmethod
    def _append(cls, target):
        def cb(msg):
            with cls.lock:
                target.append(msg)
        return cb

    @classmethod
    def _on_diag(cls, msg):
        for s in msg.status:
            if 'Load cell' in s.name:
                with cls.lock:
                    cls.diag.append(s)

    @classmethod
    def wait_until(cls, cond, what, timeout=WAIT):
        end = time.time() + timeout
        while not cond():
            if time.time() > end or rospy.is_shutdown():
                raise AssertionError('timed out waiting until ' + what)
            time.sleep(0.01)

    @classmethod
    def diag_value(cls, key):
        with cls.lock:
            if not cls.diag:
                return None
            for kv in cls.diag[-1].values:
                if kv.key == key:
                    return kv.value
        return None

    @classmethod
    def fresh_diag(cls):
        """The next diagnostics status published after now."""
        with cls.lock:
            n = len(cls.diag)
        cls.wait_until(lambda: len(cls.diag) > n, 'a new diagnostics status')
        with cls.lock:
            return cls.diag[-1]

    def next_frame(self, raw, flags=lc.FLAG_RATE_80):
        f = lc.sample(self.seq, self.t_us, raw, flags)
        type(self).seq += 1
        type(self).t_us += 12500
        return f

    def expect(self, raw):
        return lc.force(raw, self.scale, self.offset, self.sign)

    def count(self, lst):
        with self.lock:
            return len(lst)

    def send_paced(self, frames):
        for f in frames:
            self.pty.write(f)
            time.sleep(0.002)

    def test_1_every_valid_frame_gives_one_message(self):
        start = self.count(self.forces)
        raws = [1000 + 37 * i * (-1) ** i for i in range(300)] + [-8000000, 8000000, 0]
        self.send_paced([self.next_frame(r) for r in raws])
        self.wait_until(lambda: self.count(self.forces) >= start + len(raws), 'all forces arrive')
        time.sleep(0.3)
        with self.lock:
            got = self.forces[start:]
        self.assertEqual(len(raws), len(got))
        last = 0.0
        for r, m in zip(raws, got):
            self.assertAlmostEqual(self.expect(r), m.wrench.force.x, places=9)
            self.assertEqual('loadcell_link', m.header.frame_id)
            self.assertEqual(0.0, m.wrench.force.y)
            t = m.header.stamp.to_sec()
            self.assertGreaterEqual(t, last)
            last = t

    def test_2_garbage_bit_flips_truncation(self):
        rng = random.Random(1234)
        start = self.count(self.forces)
        crc_before = int(self.diag_value('crc errors') or 0)
        expected = []
        chunks = []
        for i in range(400):
            kind = rng.randrange(4)
            raw = rng.randrange(-2000000, 2000000)
            if kind == 0:
                chunks.append(bytes(rng.randrange(256) for _ in range(rng.randrange(1, 40))))
            elif kind == 1:
                f = bytearray(self.next_frame(raw))
                bit = rng.randrange(4 * 8, len(f) * 8)  # payload or CRC: a frame that must be rejected
                f[bit // 8] ^= 1 << (bit % 8)
                chunks.append(bytes(f))
            elif kind == 2:
                f = self.next_frame(raw)
                chunks.append(f[:rng.randrange(1, len(f))])
            else:
                chunks.append(self.next_frame(raw))
                expected.append(raw)
        self.send_paced(chunks)
        # Trailing good frames flush whatever a torn frame left in the decoder.
        tail = [rng.randrange(-100000, 100000) for _ in range(5)]
        self.send_paced([self.next_frame(r) for r in tail])
        self.wait_until(lambda: self.count(self.forces) >= start + len(tail), 'forces after the garbage')
        time.sleep(0.5)
        with self.lock:
            got = [m.wrench.force.x for m in self.forces[start:]]
        allowed = [self.expect(r) for r in expected + tail]
        # No wrong value: every published force is one that was sent whole, in order, each once.
        it = iter(allowed)
        for g in got:
            self.assertTrue(math.isfinite(g))
            self.assertTrue(any(abs(g - a) < 1e-9 for a in it), 'force %f was not sent (or out of order)' % g)
        # The decoder rescans a failed candidate, so a whole frame is lost only if garbage forges a CRC.
        self.assertGreaterEqual(len(got), len(allowed) - 2)
        self.assertEqual([self.expect(r) for r in tail], got[-len(tail):])
        d = self.fresh_diag()
        crc_after = int([kv.value for kv in d.values if kv.key == 'crc errors'][0])
        skipped = int([kv.value for kv in d.values if kv.key == 'skipped bytes'][0])
        self.assertGreater(crc_after, crc_before)
        self.assertGreater(skipped, 0)

    def test_3_button_and_saturation(self):
        b0, s0, d0 = self.count(self.buttons), self.count(self.saturated), self.count(self.diag)
        frames = [self.next_frame(5000, lc.FLAG_RATE_80 | lc.FLAG_BUTTON) for _ in range(3)]
        frames.append(self.next_frame(lc_raw_max(), lc.FLAG_RATE_80 | lc.FLAG_SATURATED))
        frames.append(self.next_frame(5000, lc.FLAG_RATE_80))
        f0 = self.count(self.forces)
        self.send_paced(frames)
        self.wait_until(lambda: self.count(self.saturated) >= s0 + 5, 'button and saturation messages')
        with self.lock:
            buttons = [m.data for m in self.buttons[b0:b0 + 5]]
            sat = [m.data for m in self.saturated[s0:s0 + 5]]
            forces = [m.wrench.force.x for m in self.forces[f0:f0 + 5]]
        self.assertEqual([True, True, True, False, False], buttons)
        self.assertEqual([False, False, False, True, False], sat)
        self.assertAlmostEqual(self.expect(lc_raw_max()), forces[3], places=6)  # saturated: sane, flagged
        def flagged():
            with self.lock:
                return any(d.level == DiagnosticStatus.ERROR and 'saturated' in d.message for d in self.diag[d0:])
        try:
            self.wait_until(flagged, 'diagnostics report the saturation as an error', timeout=5.0)
        except AssertionError:
            with self.lock:
                raise AssertionError('no saturation error in %s' % [(d.level, d.message) for d in self.diag[d0:]])

    def _stream(self, raw_fn, stop):
        while not stop.is_set():
            self.pty.write(self.next_frame(raw_fn()))
            time.sleep(0.0125)

    def test_4_tare(self):
        rospy.wait_for_service('/loadcell/tare', timeout=WAIT)
        tare = rospy.ServiceProxy('/loadcell/tare', Trigger)
        rng = random.Random(5)
        still = 60000  # counts; +-200 counts noise = 0.2 N spread at 0.5 mN/count
        stop = threading.Event()
        th = threading.Thread(target=self._stream, args=(lambda: still + rng.randrange(-200, 200), stop))
        th.start()
        try:
            res = tare()
        finally:
            stop.set()
            th.join()
        self.assertTrue(res.success, res.message)
        self.assertAlmostEqual(still, rospy.get_param('/loadcell_bridge/calibration/offset'), delta=50)
        type(self).offset = rospy.get_param('/loadcell_bridge/calibration/offset')  # what the bridge uses now
        f0 = self.count(self.forces)
        self.send_paced([self.next_frame(still)])
        self.wait_until(lambda: self.count(self.forces) > f0, 'a force after the tare')
        with self.lock:
            self.assertAlmostEqual(0.0, self.forces[f0].wrench.force.x, delta=0.05)
        # Moving handle: 4000 counts = 2 N spread, refused; the offset stays.
        stop.clear()
        th = threading.Thread(target=self._stream, args=(lambda: still + rng.choice([-2000, 2000]), stop))
        th.start()
        try:
            res = tare()
        finally:
            stop.set()
            th.join()
        self.assertFalse(res.success)
        self.assertIn('spread', res.message)
        self.assertAlmostEqual(still, rospy.get_param('/loadcell_bridge/calibration/offset'), delta=50)
        # No data at all: refused, not hanging.
        res = tare()
        self.assertFalse(res.success)

    def test_5_port_vanishes_and_comes_back(self):
        type(self).pty.close()  # the USB adapter unplugged: device node gone
        self.wait_until(lambda: self.diag_value('open') == 'False', 'diagnostics report the port closed')
        d = self.fresh_diag()
        self.assertEqual(DiagnosticStatus.ERROR, d.level)
        time.sleep(1.0)  # a few failed reopen attempts
        type(self).pty = Pty(self.port)  # plugged back in
        self.wait_until(self.pty.opened, 'the bridge reopens the pty')
        time.sleep(0.5)  # grace
        f0 = self.count(self.forces)
        type(self).seq = 0  # the Nano rebooted on open: sequence restarts with the reset flag
        raws = [111, 222, 333]
        self.send_paced([self.next_frame(r, lc.FLAG_RATE_80 | lc.FLAG_RESET) for r in raws])
        self.wait_until(lambda: self.count(self.forces) >= f0 + 3, 'forces after the replug')
        with self.lock:
            got = [m.wrench.force.x for m in self.forces[f0:]]
        self.assertEqual([self.expect(r) for r in raws], got)
        d = {kv.key: kv.value for kv in self.fresh_diag().values}
        self.assertEqual('True', d['open'])
        self.assertGreaterEqual(int(d['sessions (opens)']), 2)


    def test_6_calibrate_tool(self):
        # calibrate --yes: tare on the still stream, then average under the "known" load.
        tool = roslib.packages.find_node('quadruped_loadcell', 'calibrate')[0]
        proc = subprocess.Popen([tool, '--force', '20.0', '--duration', '1.0', '--yes'], stdout=subprocess.PIPE,
                                stderr=subprocess.STDOUT, text=True)
        still, load = 40000, 40000 - 10000  # sign -1: 10000 counts fewer is a push of 5 N at 0.5 mN/count
        raw = [still]
        stop = threading.Event()
        th = threading.Thread(target=self._stream, args=(lambda: raw[0], stop))
        th.start()
        out = []
        try:
            for line in proc.stdout:
                out.append(line)
                if line.startswith('2/2'):
                    raw[0] = load  # the tare is done: apply the load
            proc.wait(timeout=WAIT)
        finally:
            stop.set()
            th.join()
        text = ''.join(out)
        self.assertEqual(0, proc.returncode, text)
        scales = [float(line.split()[1]) for line in out if line.strip().startswith('scale:')]
        self.assertEqual(1, len(scales), text)
        # Measured 5 N for a known 20 N: the scale was 4 times too small. The first samples after the
        # switch may still be the unloaded value; the mean then reads a little low.
        self.assertAlmostEqual(4.0 * self.scale, scales[0], delta=0.4 * self.scale)
        self.assertIn('sign: -1', text)


def lc_raw_max():
    return 0x7FFFFF


if __name__ == '__main__':
    rostest.rosrun('quadruped_loadcell', 'bridge_pty', BridgePtyTest)
