"""record.launch started and stopped from a trial driver (trial_driver), and the check that it is connected.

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

CALLER = "/trial_driver_graph"


class RecorderError(RuntimeError):
    pass


def unconnected(master_uri, node, required=()):
    """[(topic, publisher)] that `node` subscribes but is not connected to yet; topics of `required` that `node`
    does not subscribe yet count as ("topic", None)."""
    master = xmlrpc.client.ServerProxy(master_uri)
    code, msg, (pubs, subs, _) = master.getSystemState(CALLER)
    if code != 1:
        raise RecorderError("master getSystemState: %s" % msg)
    publishers = dict(pubs)
    subscribed = {topic for topic, nodes in subs if node in nodes}
    missing = [(t, None) for t in required if t not in subscribed]
    bus = {}
    for topic in sorted(subscribed):
        for pub in publishers.get(topic, []):
            if pub == node:
                continue
            if pub not in bus:
                bus[pub] = _outbound(master, pub)
            if (topic, node) not in bus[pub]:
                missing.append((topic, pub))
    return missing


def _outbound(master, pub):
    """{(topic, subscriber caller id)} of the connected outbound links of node `pub` (empty if it is gone)."""
    code, _, uri = master.lookupNode(CALLER, pub)
    if code != 1:
        return set()
    try:
        code, _, info = xmlrpc.client.ServerProxy(uri).getBusInfo(CALLER)
    except (OSError, xmlrpc.client.Error):
        return set()
    # [connection id, destination caller id, direction, transport, topic, connected, info]
    return {(c[4], c[1]) for c in info if code == 1 and len(c) >= 6 and c[2] == "o" and c[5]}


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
        end = time.monotonic() + timeout
        missing = None
        while time.monotonic() < end:
            if self.proc.poll() is not None:
                raise RecorderError("record.launch exited with %s" % self.proc.returncode)
            missing = unconnected(self.master_uri, self.NODE, self.REQUIRED)
            if not missing:
                return
            time.sleep(0.05)
        raise RecorderError("the recorder is not connected after %.0f s: %s" % (
            timeout, ", ".join("%s from %s" % (t, p or "(not subscribed)") for t, p in missing)))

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
