"""Drive the gait with commands that take effect at defined cycles (README "Identical runs").

/cmd_vel (a Twist, stamped by the gait on arrival) makes a trial depend on when a message happens to
arrive. This helper schedules geometry_msgs/TwistStamped commands instead, through the gait's
gait/schedule_commands service (the schedule of cmd_vel_stamped, with a reply): the gait applies each
command from the first cycle whose stamp is >= the command's stamp, and its timeout counts from that
stamp in sim time. A whole profile is sent ahead of time, one command every `period` (shorter than the
gait's cmd_timeout), ending with a zero command. The reply says whether every command came before its
cycle. start_trial sends the profile while the simulator is held at t = 0 (sim/pause), so none can come
late however slow this process is (a loaded machine): every trial that runs is the same trial.

Typical trial:
    driver = TrialDriver()
    driver.wait_for_stack()          # sim, gait (and filter) connected and answering
    # /sim/reset (sim, attitude filter and gait start over at t = 0), then the profile, sent ahead of time
    end = driver.start_trial([(2.0, 0.1, 0.0, 0.0), (3.0, 0.0, 0.0, 0.5)], start=3.0)
    driver.wait_until(end + 0.5)     # sim time, joined to the lockstep through /clock
"""
import os
import socket
import subprocess
import threading
import time
import xmlrpc.client

import rospy
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import TwistStamped
from quadruped_msgs.msg import GaitState
from quadruped_msgs.srv import ScheduleCommands
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import Imu
from std_srvs.srv import Empty, SetBool


# Diagnostics that say a cycle ran without one of its inputs (then the run is not reproducible).
FALLBACKS = ("missed deadlines", "held cycles run without their /imu/data (wait bound passed)",
             "cmd_vel_stamped late (stamp before the last cycle)")


def free_port():
    """A TCP port free right now (someone may take it before it is bound: see own_master)."""
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _parent_pid(pid):
    with open("/proc/%d/stat" % pid) as f:
        return int(f.read().rsplit(")", 1)[1].split()[1])


class TimeoutTransport(xmlrpc.client.Transport):
    """XML-RPC over HTTP with a socket timeout [s]: a node that accepts a connection and never answers must not
    block a trial forever."""

    def __init__(self, timeout=5.0):
        super().__init__()
        self._timeout = timeout

    def make_connection(self, host):
        conn = super().make_connection(host)
        conn.timeout = self._timeout
        return conn


def xmlrpc_proxy(uri, timeout=5.0):
    return xmlrpc.client.ServerProxy(uri, transport=TimeoutTransport(timeout))


def own_master(env, prefix=(), log=None, attempts=10, timeout=20.0):
    """Starts a ROS master of its own on a free port, in its own session (stop it with os.killpg); returns
    (process, uri). `roslaunch -p PORT` joins whatever master already answers on PORT: another trial's that took
    the port between free_port() and the bind. This one checks that the master answering is the one it started
    (its pid, or the pid of the child of `prefix`, e.g. ["timeout", "600"]) and tries another port if not."""
    out = log if log is not None else subprocess.DEVNULL
    for _ in range(attempts):
        port = free_port()
        uri = "http://127.0.0.1:%d" % port
        master = subprocess.Popen(list(prefix) + ["rosmaster", "--core", "-p", str(port)], env=env, stdout=out,
                                  stderr=subprocess.STDOUT, start_new_session=True)
        end = time.monotonic() + timeout
        while time.monotonic() < end and master.poll() is None:
            try:
                code, _, pid = xmlrpc_proxy(uri).getPid("/own_master")
                if code == 1 and master.pid in (pid, _parent_pid(pid)):
                    return master, uri
            except (OSError, xmlrpc.client.Error):
                pass  # not up yet, or not a master
            time.sleep(0.1)
        try:
            os.killpg(master.pid, 9)
        except ProcessLookupError:
            pass
        master.wait()
    raise RuntimeError("no master of its own after %d ports" % attempts)


# [s, sim] the old timeline must have run this long before a /sim/reset (see restart()).
OLD_TIMELINE_MIN = 2.0


class Timeline:
    """What one topic published on the current timeline, each message as convert(msg) = (t [s], ...): a stamp
    earlier than the last one (/sim/reset) starts a new timeline. Unbounded queue: a trial's figures need every
    message."""

    def __init__(self, topic, msg_type, convert):
        self._lock = threading.Lock()
        self._samples = []
        self._convert = convert
        self._sub = rospy.Subscriber(topic, msg_type, self._on_msg, queue_size=None, tcp_nodelay=True)

    def _on_msg(self, msg):
        sample = self._convert(msg)
        with self._lock:
            if self._samples and sample[0] < self._samples[-1][0]:
                self._samples = []
            self._samples.append(sample)

    def last_stamp(self):
        """t [s] of the newest sample (-1 before the first)."""
        with self._lock:
            return self._samples[-1][0] if self._samples else -1.0

    def between(self, t0, t1):
        """The samples with t0 <= t <= t1, in order."""
        with self._lock:
            return [x for x in self._samples if t0 <= x[0] <= t1]


class Service:
    """A persistent service connection (after a /sim/reset the sim runs on at once; a new connection per call costs
    time then) that reconnects once if it broke (the node restarted)."""

    def __init__(self, name, srv_type):
        self.name, self.srv_type = name, srv_type
        self.proxy = rospy.ServiceProxy(name, srv_type, persistent=True)

    def wait_for_service(self, timeout):
        self.proxy.wait_for_service(timeout=timeout)

    def __call__(self, **request):
        try:
            return self.proxy(**request)
        except rospy.ServiceException as e:
            if "responded with an error" in str(e):
                raise  # the handler failed: calling again would repeat it (e.g. a reset)
            self.proxy.close()
            self.proxy = rospy.ServiceProxy(self.name, self.srv_type, persistent=True)
            self.proxy.wait_for_service(timeout=10.0)
            return self.proxy(**request)


class TrialError(RuntimeError):
    pass


class TooLate(TrialError):
    """The profile was not sent: the sim was already too close to its start."""


class Late(TooLate):
    """The profile was scheduled, but some commands came after their cycle (applied at the next one): only a
    restart (start_trial) makes that the same trial again."""


class TrialDriver:
    def __init__(self, period=0.1, wall_timeout=120.0):
        """period [s, sim]: spacing of the repeated commands; wall_timeout [s]: bound of every wait."""
        self.period_ns = int(round(period * 1e9))
        self.wall_timeout = wall_timeout
        self.clock_ns = None  # last /clock [ns]
        self.state = None     # last /gait/state
        self.schedule = Service("gait/schedule_commands", ScheduleCommands)
        self.reset = Service("sim/reset", Empty)
        self.pause = Service("sim/pause", SetBool)
        rospy.Subscriber("/clock", Clock, self._on_clock, queue_size=10, tcp_nodelay=True)
        rospy.Subscriber("gait/state", GaitState, self._on_state, queue_size=10)
        self.fallbacks = {}  # "<status name>: <key>" -> count, from /diagnostics
        self.fallback_stamps = {}  # the same -> sim time [s] of its last report
        self.expected_fallbacks = set()  # the counters reported before the last restart()
        self._diag_lock = threading.Lock()
        rospy.Subscriber("diagnostics", DiagnosticArray, self._on_diag, queue_size=100)

    def _on_clock(self, msg):
        self.clock_ns = msg.clock.to_nsec()

    def _on_state(self, msg):
        self.state = msg

    def _on_diag(self, msg):
        with self._diag_lock:
            # A report stamped ahead of the clock belongs to the timeline before a /sim/reset, delivered after it
            # (a report of this timeline that overtook its /clock is dropped too: that only delays a wait).
            if self.clock_ns is not None and msg.header.stamp.to_nsec() > self.clock_ns + int(0.05e9):
                return
            for status in msg.status:
                for kv in status.values:
                    if kv.key in FALLBACKS:
                        name = status.name + ": " + kv.key
                        self.fallbacks[name] = kv.value
                        self.fallback_stamps[name] = msg.header.stamp.to_sec()

    def fallback_report(self):
        """The fallback counters as last reported (cumulative since the nodes started; after a restart() only those
        reported again on the new timeline), e.g. for a trial's RESULT line."""
        return ", ".join("%s %s" % kv for kv in sorted(self.fallbacks.items()))

    def fallbacks_at(self, t, what):
        """The fallback counters {name: int}, once every one was reported at or after sim time t [s] (waits)."""
        def reported():
            stamps = dict(self.fallback_stamps)
            return stamps and all(stamps.get(n, -1.0) >= t for n in set(stamps) | self.expected_fallbacks)

        self._wait(reported, "diagnostics of every fallback counter at t >= %.1f s (%s)" % (t, what))
        return {k: int(float(v)) for k, v in list(self.fallbacks.items())}

    def now(self):
        """Sim time of the last /clock [s] (None before the first)."""
        return None if self.clock_ns is None else self.clock_ns * 1e-9

    def _wait(self, condition, what):
        end = time.monotonic() + self.wall_timeout
        while not condition():
            if rospy.is_shutdown():
                raise TrialError("shut down while waiting for " + what)
            if time.monotonic() > end:
                raise TrialError("timed out (%.0f s wall) waiting for %s" % (self.wall_timeout, what))
            time.sleep(0.002)

    def wait_for_stack(self, mode="standing", imu=True):
        """Waits until /clock runs, the gait offers gait/schedule_commands and reports `mode` (None: any) on
        /gait/state, and
        (imu) the attitude filter publishes an orientation on /imu/data: it has been receiving the simulator's
        samples for its whole start window. Without that a filter that connected late (a loaded machine) started
        on a later sample after the next /sim/reset, and that trial was not the same trial."""
        self._wait(lambda: self.clock_ns is not None, "/clock")
        self._wait_for_schedule()
        if imu:
            oriented = []

            def on_imu(m):
                if isinstance(m, rospy.AnyMsg):  # rospy shares one subscription per topic: maybe a raw one
                    m = Imu().deserialize(m._buff)
                if m.orientation_covariance[0] >= 0.0:
                    oriented.append(True)

            sub = rospy.Subscriber("imu/data", Imu, on_imu, queue_size=10)
            try:
                self._wait(lambda: any(oriented), "an orientation on /imu/data (the attitude filter)")
            finally:
                sub.unregister()
        self._wait(lambda: self.state is not None and (mode is None or self.state.mode == mode),
                   "/gait/state mode '%s'" % (mode or "any"))

    def _wait_for_schedule(self):
        try:
            self.schedule.wait_for_service(timeout=self.wall_timeout)
        except rospy.ROSException as e:
            raise TrialError("gait/schedule_commands (gait_node) not offered: %s" % e)

    def hold(self, pause, timeout=None):
        """sim/pause: hold the simulator after the answer of the state in progress (True), or run on (False).
        timeout [s, wall]: for the service to be there (default wall_timeout)."""
        self.pause.wait_for_service(timeout=self.wall_timeout if timeout is None else timeout)
        reply = self.pause(data=pause)
        if not reply.success:
            raise TrialError("sim/pause %s refused: %s" % (pause, reply.message))

    def restart(self, settle=0.1, while_held=None, run_on=True):
        """The new timeline, held at t = 0. Once the old one has run OLD_TIMELINE_MIN s: sim/pause, while_held()
        (e.g. start a recorder: it then gets the whole new timeline), /sim/reset (sim, attitude filter and gait
        start over at t = 0; the held sim publishes its t = 0 state and holds after the gait's answer), and waits
        until the gait has answered t = 0: it has restarted (dropping the old timeline's scheduled commands), so
        commands sent from now on belong to the new timeline. run_on: run on and wait until sim time `settle` [s].
        Holding changes nothing in the run (quadruped_sim README, sim/pause). If a step fails, the sim runs on."""
        self.reset.wait_for_service(timeout=self.wall_timeout)
        # Every node must see the jump back as one: the force follower takes a stamp less than its clock_jump_back
        # (1 s) before the last one for a late sample, not for a new timeline.
        self.wait_until(OLD_TIMELINE_MIN)
        self.hold(True)
        try:
            if while_held is not None:
                while_held()
            self.reset()
            self._wait(lambda: self.clock_ns == 0 and self.state is not None
                       and self.state.header.stamp.to_nsec() == 0, "/clock and /gait/state at t = 0 after /sim/reset")
            # The fallback counters as reported on the new timeline from now on (fallbacks_at waits for each one
            # seen before).
            with self._diag_lock:
                self.expected_fallbacks = set(self.fallbacks)
                self.fallbacks.clear()
                self.fallback_stamps.clear()
        except BaseException:
            self._release()
            raise
        if run_on:
            self.hold(False)
            self._wait(lambda: self.clock_ns >= int(settle * 1e9), "/clock to reach %.2f s after the reset" % settle)

    def _release(self):
        """Run on after a failed step; a failure to do so must not hide the first one."""
        try:
            self.hold(False, timeout=5.0)
        except Exception as e:  # noqa: BLE001 -- the caller re-raises the first error
            rospy.logwarn("trial: could not release the simulator's hold: %s", e)

    def start_trial(self, steps, start, while_held=None):
        """restart() held at t = 0, send_profile(steps, start) while held (so no command can come after its cycle,
        whatever the load), run on. while_held: see restart(). Returns the profile's end [s]."""
        self._wait_for_schedule()
        self.restart(while_held=while_held, run_on=False)
        try:
            end = self.send_profile(steps, start)
        except BaseException:
            self._release()
            raise
        self.hold(False)
        return end

    def wait_until(self, t):
        """Blocks until /clock >= t [s] (sim time)."""
        t_ns = int(round(t * 1e9))
        self._wait(lambda: self.clock_ns is not None and self.clock_ns >= t_ns, "sim time %.3f s" % t)

    def wait_for(self, condition, what):
        """Blocks until condition() is true (bounded by wall_timeout), e.g. until a subscriber of the test has
        the messages up to a stamp (/clock runs ahead of them)."""
        self._wait(condition, what)

    def profile_messages(self, steps, start):
        """The TwistStamped messages of a profile: steps [(duration, vx, vy, wz)] from sim time `start` [s],
        each step repeated every period, then a zero command at the end. Returns (messages, end [s])."""
        msgs = []
        t_ns = int(round(start * 1e9))
        for duration, vx, vy, wz in steps:
            step_end = t_ns + int(round(duration * 1e9))
            k = t_ns
            while k < step_end:
                msgs.append(self._msg(k, vx, vy, wz))
                k += self.period_ns
            t_ns = step_end
        msgs.append(self._msg(t_ns, 0.0, 0.0, 0.0))
        return msgs, t_ns * 1e-9

    @staticmethod
    def _msg(stamp_ns, vx, vy, wz):
        m = TwistStamped()
        m.header.stamp = rospy.Time(0, stamp_ns)
        m.header.frame_id = "base_link"
        m.twist.linear.x, m.twist.linear.y, m.twist.angular.z = vx, vy, wz
        return m

    def send_profile(self, steps, start, lead=0.5):
        """Schedules a whole profile ahead of time (see profile_messages); returns its end [s, sim]. Raises
        TooLate if the sim is already within `lead` s of the start, or if the gait's reply says a command came
        after its cycle; TrialError if the gait refused one."""
        msgs, end = self.profile_messages(steps, start)
        if self.now() is None or self.now() > start - lead:
            raise TooLate("sim time %s s is not %.2f s before the profile start %.3f s" % (self.now(), lead, start))
        try:
            reply = self.schedule(commands=msgs)
        except rospy.ServiceException as e:
            raise TrialError("gait/schedule_commands failed: %s" % e)
        if reply.rejected or reply.dropped:
            raise TrialError("the gait refused %d of %d commands (%d non-finite, %d too far ahead)" % (
                reply.rejected + reply.dropped, len(msgs), reply.rejected, reply.dropped))
        if reply.late:
            raise Late("%d of %d commands came after their cycle (the gait was at %.4f s)" % (
                reply.late, len(msgs), reply.last_cycle))
        return end
