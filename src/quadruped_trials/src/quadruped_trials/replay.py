"""Re-run the attitude filter (quadruped_attitude's attitude_node, the real node) over a bag's /imu/data_raw.

The replay has its own master (free port, temporary ROS_HOME) and its own attitude_node with the trial's
parameters (the bag's /attitude_node/* if it has them, else bringup's attitude.yaml). Samples are published in
the bag's order with flow control: at most WINDOW samples ahead of the last /imu/data received (the node's
queue holds 1000), so none is dropped however loaded the machine is, and the output depends only on the
input: two replays are identical. The filter's output carries its input's stamp, which pairs it with the bag's
live /imu/data."""
import os
import shutil
import signal
import subprocess
import tempfile
import threading
import time

import numpy as np
import yaml

from quadruped_gait.trial import own_master

from . import bagdata, metrics

WINDOW = 8  # samples in flight at most once the filter answers (attitude_node's /imu/data queue is 10)
START_MARGIN = 0.02  # [s] past the filter's init_duration before waiting for its first answer
STALL = 10.0  # [s, wall] no answer for this long: the sample was rejected (or the node starved); go on


def attitude_params(bag_params):
    if isinstance(bag_params, dict) and isinstance(bag_params.get("attitude_node"), dict):
        return bag_params["attitude_node"], "bag"
    import rospkg
    path = os.path.join(rospkg.RosPack().get_path("quadruped_bringup"), "config", "attitude.yaml")
    with open(path) as f:
        return yaml.safe_load(f), path


def live_start_ns(raw_ns, live_ns, init_duration):
    """Stamp of the input sample the live filter started on: its first output is the first sample at least
    init_duration after its first input, so that input is the last bag sample at or before first output -
    init_duration. None if the bag starts after it (the recorder connected later than the filter)."""
    if len(live_ns) == 0 or len(raw_ns) == 0:
        return None
    limit = int(live_ns[0]) - int(round(init_duration * 1e9))
    before = np.asarray(raw_ns)[np.asarray(raw_ns) <= limit]
    if len(before) == 0:
        return None
    # With regular sampling that is the live filter's first input; a bag started later has no sample there.
    return int(before[-1])


def replay(bag_path, params=None, timeout=300.0, start_ns=None):
    """Run the filter over the bag's /imu/data_raw (from stamp start_ns on, if given); returns {'stamp_ns',
    'q', 'inputs', 'stalls', 'source'}. `params`: the trial's parameter dict (for /attitude_node), or None to
    read them from the bag."""
    from rosbag import Bag
    if params is None:
        from . import analysis
        data = bagdata.read_trial(bag_path)
        params, _ = analysis.load_params(data, bag_path)
    att, source = attitude_params(params)
    bag = bagdata.open_bag(bag_path)
    bag.close()
    home = tempfile.mkdtemp(prefix="replay_attitude_")
    env = dict(os.environ, ROS_HOME=home, ROS_LOG_DIR=os.path.join(home, "log"))
    procs = []
    log = open(os.path.join(home, "replay.log"), "w")
    try:
        master_proc, uri = own_master(env, log=log)
        env["ROS_MASTER_URI"] = uri
        procs.append(master_proc)
        import xmlrpc.client
        master = xmlrpc.client.ServerProxy(uri)
        master.setParam("/replay", "/attitude_node", att)
        master.setParam("/replay", "/use_sim_time", False)
        procs.append(subprocess.Popen(["rosrun", "quadruped_attitude", "attitude_node", "__name:=attitude_node"],
                                      env=env, stdout=log, stderr=subprocess.STDOUT, start_new_session=True))
        os.environ["ROS_MASTER_URI"] = uri  # this process's own node joins the replay's master
        import rospy
        from sensor_msgs.msg import Imu
        rospy.init_node("replay", anonymous=True, disable_signals=True)
        lock = threading.Lock()
        out_ns, out_q = [], []
        done = {"last": -1}
        index = {}

        def on_out(m):
            ns = m.header.stamp.to_nsec()
            with lock:
                if m.orientation_covariance[0] >= 0.0:  # -1: an answer of the start window, no orientation
                    out_ns.append(ns)
                    out_q.append((m.orientation.x, m.orientation.y, m.orientation.z, m.orientation.w))
                done["last"] = max(done["last"], index.get(ns, -1))

        sub = rospy.Subscriber("/imu/data", Imu, on_out, queue_size=10000, tcp_nodelay=True)
        pub = rospy.Publisher("/imu/data_raw", Imu, queue_size=10000, tcp_nodelay=True)
        end = time.monotonic() + 30.0
        while (pub.get_num_connections() < 1 or sub.get_num_connections() < 1) and time.monotonic() < end:
            time.sleep(0.05)
        if pub.get_num_connections() < 1:
            raise RuntimeError("replay: attitude_node did not subscribe to /imu/data_raw (log %s)" % log.name)
        inputs = 0
        stalls = 0
        t_first = None
        init_duration = float(att.get("init_duration", 0.5)) if isinstance(att, dict) else 0.5
        deadline = time.monotonic() + timeout
        with Bag(bag_path) as b:
            msgs = (m for _, m, _ in b.read_messages(topics=["/imu/data_raw"])
                    if start_ns is None or m.header.stamp.to_nsec() >= start_ns)
            for i, msg in enumerate(msgs):
                index[msg.header.stamp.to_nsec()] = i
                # The filter's start window (init_duration) answers nothing: those samples go at once; after it,
                # at most WINDOW samples are in flight, so that neither the node's input queue nor its output
                # queue can overflow however slowly either side runs.
                t = msg.header.stamp.to_sec()
                t_first = t if t_first is None else t_first
                starting = done["last"] < 0 and t - t_first < init_duration + START_MARGIN
                stall = time.monotonic() + STALL
                while not starting and i - done["last"] > WINDOW and time.monotonic() < stall:
                    time.sleep(0.0005)
                if not starting and i - done["last"] > WINDOW:
                    stalls += 1  # no answer for STALL s: a rejected sample (no output); go on
                pub.publish(msg)
                inputs += 1
                if time.monotonic() > deadline:
                    raise RuntimeError("replay: wall-clock limit of %.0f s reached" % timeout)
        # Wait for the last outputs: until the last input is answered or nothing came for STALL s.
        n = -1
        idle_end = time.monotonic() + STALL
        while time.monotonic() < idle_end:
            with lock:
                if done["last"] >= inputs - 1:
                    break
                if len(out_ns) != n:
                    n = len(out_ns)
                    idle_end = time.monotonic() + STALL
            time.sleep(0.01)
        rospy.signal_shutdown("replay done")
        with lock:
            return {"stamp_ns": np.array(out_ns, dtype=np.int64), "q": np.array(out_q), "inputs": inputs,
                    "stalls": stalls, "source": source}
    finally:
        for p in reversed(procs):
            try:
                os.killpg(p.pid, signal.SIGINT)
                p.wait(timeout=10)
            except (ProcessLookupError, subprocess.TimeoutExpired):
                try:
                    os.killpg(p.pid, signal.SIGKILL)
                except ProcessLookupError:
                    pass
        log.close()
        shutil.rmtree(home, ignore_errors=True)


def compare(replayed, live_ns, live_q):
    """Replayed orientations against the bag's live /imu/data, paired by stamp: RMS and max of the rotation
    angle between the two [rad], and how many pairs."""
    live = {int(ns): i for i, ns in enumerate(live_ns)}
    pairs = [(i, live[int(ns)]) for i, ns in enumerate(replayed["stamp_ns"]) if int(ns) in live]
    if not pairs:
        return None
    a = np.array([p[0] for p in pairs])
    b = np.array([p[1] for p in pairs])
    qr, ql = replayed["q"][a], np.asarray(live_q)[b]
    ang = metrics.quaternion_angle(qr, ql)
    # Without a magnetometer each filter's yaw is relative to its own first sample: a replay that starts on
    # another sample than the live filter (the bag began after it) differs by a constant yaw. Remove the yaw
    # offset at the first pair (a rotation about the world z axis) for the aligned figure.
    _, _, yr = metrics.rpy_from_quat(qr[0])
    _, _, yl = metrics.rpy_from_quat(ql[0])
    d = float(metrics.wrap(yl - yr))
    rot = np.array([0.0, 0.0, np.sin(d / 2.0), np.cos(d / 2.0)])
    ang_aligned = metrics.quaternion_angle(_qmul(rot, qr), ql)
    return {"pairs": len(pairs), "rms": metrics.rms(ang), "max": float(np.max(ang)),
            "rms_yaw_aligned": metrics.rms(ang_aligned), "max_yaw_aligned": float(np.max(ang_aligned)),
            "yaw_offset": d, "first_stamp_ns": int(replayed["stamp_ns"][a[0]])}


def _qmul(p, q):
    """Hamilton product p * q of quaternions (x, y, z, w); p a single quaternion, q an array."""
    px, py, pz, pw = p
    qx, qy, qz, qw = q[:, 0], q[:, 1], q[:, 2], q[:, 3]
    return np.stack([pw * qx + px * qw + py * qz - pz * qy, pw * qy - px * qz + py * qw + pz * qx,
                     pw * qz + px * qy - py * qx + pz * qw, pw * qw - px * qx - py * qy - pz * qz], axis=1)
