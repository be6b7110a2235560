"""record.launch started and stopped from a trial driver (trial_driver), and the checks that it, or the whole
graph, is connected.

A recorder that subscribes is not yet recording: each publisher connects to it a moment later (TCPROS). The
trial driver holds the simulator (sim/pause) while unconnected() is not empty, so the bag holds the trial from
its first state. The check asks the master who publishes what the recorder subscribes, and each publisher's
slave API (getBusInfo) whether it has an outbound connection to the recorder: rospy and roscpp both name the
subscriber's caller id there."""
import os
import signal
import subprocess
import time
import xmlrpc.client

from quadruped_gait.trial import xmlrpc_proxy

CALLER = "/trial_driver_graph"


class RecorderError(RuntimeError):
    pass


def unconnected(master_uri, node=None, required=()):
    """[(topic, publisher, subscriber)] of the links not connected yet: of every topic `node` subscribes (None:
    every subscriber of every topic). Topics of `required` that have no publisher yet, or that `node` does not
    subscribe yet, count as (topic, None, node)."""
    master = xmlrpc_proxy(master_uri)
    code, msg, state = master.getSystemState(CALLER)
    if code != 1:
        raise RecorderError("master getSystemState: %s" % msg)
    pubs, subs, _ = state
    publishers = dict(pubs)
    subscribers = {topic: [n for n in nodes if node is None or n == node] for topic, nodes in subs}
    missing = [(t, None, node) for t in required
               if not publishers.get(t) or (node is not None and not subscribers.get(t))]
    bus = {}
    for topic in sorted(subscribers):
        for sub in subscribers[topic]:
            for pub in publishers.get(topic, []):
                if pub == sub or pub == CALLER:
                    continue
                if pub not in bus:
                    bus[pub] = _outbound(master, pub)
                if (topic, sub) not in bus[pub]:
                    missing.append((topic, pub, sub))
    return missing


def describe(missing):
    return ", ".join("%s from %s to %s" % (t, p or "(no publisher or not subscribed)", s or "any")
                     for t, p, s in missing[:10]) + (" and %d more" % (len(missing) - 10) if len(missing) > 10 else "")


def wait_connected(master_uri, timeout, node=None, required=(), alive=lambda: True):
    """Until unconnected(master_uri, node, required) is empty (RecorderError after timeout [s, wall])."""
    end = time.monotonic() + timeout
    missing = []
    while time.monotonic() < end:
        if not alive():
            raise RecorderError("stopped while waiting for connections")
        try:
            missing = unconnected(master_uri, node, required)
        except (OSError, xmlrpc.client.Error) as e:
            raise RecorderError("master %s: %s" % (master_uri, e))
        if not missing:
            return
        time.sleep(0.05)
    raise RecorderError("not connected after %.0f s: %s" % (timeout, describe(missing)))


def _outbound(master, pub):
    """{(topic, subscriber caller id)} of the connected outbound links of node `pub` (empty if it is gone)."""
    code, _, uri = master.lookupNode(CALLER, pub)
    if code != 1:
        return set()
    try:
        code, _, info = xmlrpc_proxy(uri).getBusInfo(CALLER)
    except (OSError, xmlrpc.client.Error):
        return set()
    # [connection id, destination caller id, direction, transport, topic, connected, info] in roscpp and rospy
    # (both name the subscriber's caller id; "connected" is always true: a link exists once its header is in).
    return {(c[4], c[1]) for c in info if code == 1 and len(c) >= 5 and c[2] == "o"}


class Recorder:
    """roslaunch quadruped_bringup record.launch in this process group: a SIGINT to the trial's group (its
    roslaunch stopping it, or the trial runner's wall-clock limit) reaches the recorder too, and closes the bag."""

    NODE = "/record"
    REQUIRED = ("/imu/data_raw", "/sim/ground_truth", "/joint_states")

    def __init__(self, prefix, launch_args, master_uri=None, log=None):
        self.prefix = prefix
        self.master_uri = master_uri or os.environ["ROS_MASTER_URI"]
        cmd = ["roslaunch", "--wait", "quadruped_bringup", "record.launch", "prefix:=" + prefix,
               "launch_args:=" + launch_args]
        self.log = open(log, "a") if log else subprocess.DEVNULL
        self.proc = subprocess.Popen(cmd, stdout=self.log, stderr=subprocess.STDOUT)

    def wait_connected(self, timeout):
        """Until the recorder subscribes REQUIRED and every publisher of what it subscribes is connected to it."""
        wait_connected(self.master_uri, timeout, self.NODE, self.REQUIRED, alive=lambda: self.proc.poll() is None)

    def stop(self, timeout=30.0):
        """SIGINT (roslaunch stops rosbag record, which closes the bag); SIGTERM, SIGKILL if it hangs. Returns
        True if the bag was closed (PREFIX.bag exists, no PREFIX.bag.active)."""
        for sig, wait in ((signal.SIGINT, timeout), (signal.SIGTERM, 5.0), (signal.SIGKILL, 5.0)):
            if self.proc.poll() is not None:
                break
            self.proc.send_signal(sig)
            try:
                self.proc.wait(timeout=wait)
            except subprocess.TimeoutExpired:
                continue
        if self.log is not subprocess.DEVNULL:
            self.log.close()
        return os.path.exists(self.prefix + ".bag") and not os.path.exists(self.prefix + ".bag.active")
