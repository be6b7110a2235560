"""One simulated trial in its own ROS master (own port, own ROS_HOME), with a wall-clock limit that the
trial enforces itself by killing its own process group. Used by run_trial, sweep and the tests."""
import hashlib
import json
import os
import signal
import subprocess
import time
import xmlrpc.client

import yaml

from quadruped_gait.trial import own_master, xmlrpc_proxy

from . import metadata


# Real-time factor of a recorded trial unless its `real_time_factor` says otherwise. rosbag record queues 100
# messages per topic: uncapped (6.4x alone here) it lost 45 % of /sim/ground_truth, and the bag's metrics then
# depend on which were lost. At 1x the simulator never outruns the recorder by more than 0.33 s of messages.
RECORDED_RTF = 1.0

# Keys of a trial's parameters that are not ROS parameters.
SPECIAL = ("profile", "settle", "stand_time", "gait", "drive", "real_time_factor", "nodelet", "assist")


def nest(flat):
    """{'gait_node/period': 0.4} -> {'gait_node': {'period': 0.4}} (rosparam load of the overrides)."""
    out = {}
    for key, value in flat.items():
        parts = [p for p in key.strip("/").split("/") if p]
        d = out
        for p in parts[:-1]:
            d = d.setdefault(p, {})
            if not isinstance(d, dict):
                raise ValueError("parameter %s is below a non-dictionary value" % key)
        d[parts[-1]] = value
    return out


def trial_key(params, revision):
    """Hash of a trial's parameters and the code's git revision (a sweep's resume key)."""
    blob = json.dumps({"params": params, "git": revision}, sort_keys=True, default=str)
    return hashlib.sha1(blob.encode()).hexdigest()[:16]


def _node_pids(master_uri):
    """{node: pid} of every node on the master (best effort: a node that does not answer is left out)."""
    pids = {}
    try:
        master = xmlrpc_proxy(master_uri)
        code, _, state = master.getSystemState("/run_trial")
        names = {n for group in state for _, nodes in group for n in nodes} if code == 1 else set()
        for name in sorted(names):
            code, _, uri = master.lookupNode("/run_trial", name)
            if code == 1:
                try:
                    code, _, pid = xmlrpc_proxy(uri).getPid("/run_trial")
                    if code == 1:
                        pids[name] = pid
                except (OSError, xmlrpc.client.Error):
                    continue
    except (OSError, xmlrpc.client.Error):
        pass
    return pids


def _stop_stragglers(pids, grace=10.0):
    """SIGINT, then SIGKILL, the process groups of nodes still alive after their roslaunch is gone (roslaunch
    puts each node in its own session; killed mid-shutdown, it leaves them behind)."""
    groups = set()
    for pid in pids.values():
        try:
            groups.add(os.getpgid(pid))
        except ProcessLookupError:
            continue
    groups.discard(os.getpgrp())  # never this process's own group (a pid reused meanwhile could lead there)
    for sig, wait in ((signal.SIGINT, grace), (signal.SIGKILL, 0.0)):
        for g in list(groups):
            try:
                os.killpg(g, sig)
            except ProcessLookupError:
                groups.discard(g)
        end = time.monotonic() + wait
        while groups and time.monotonic() < end:
            time.sleep(0.1)
            for g in list(groups):
                try:
                    os.killpg(g, 0)
                except ProcessLookupError:
                    groups.discard(g)


def _kill_group(proc, grace=30.0):
    """SIGINT the trial's process group (roslaunch shuts its nodes down and closes the bag; it gives each node 15 s
    to SIGINT and 2 s to SIGTERM, the trial driver then stops its recorder), then SIGTERM, then SIGKILL whatever
    is left."""
    for sig, wait in ((signal.SIGINT, grace), (signal.SIGTERM, 5.0), (signal.SIGKILL, 5.0)):
        try:
            os.killpg(proc.pid, sig)
        except ProcessLookupError:
            return
        try:
            proc.wait(timeout=wait)
        except subprocess.TimeoutExpired:
            continue
        # roslaunch is gone; its children may linger in the group a moment.
        time.sleep(0.2)
        try:
            os.killpg(proc.pid, 0)
        except ProcessLookupError:
            return


def run(params, out_dir, time_limit=300.0, record=True, analyze=True, plots=False):
    """Run one trial. params: {'profile': [[dur, vx, vy, wz], ...], 'settle': s, 'gait': preset,
    '<node>/<param path>': value, ...}. Returns the row: status (ok | failed | timeout), wall time, log,
    bag, the live measurement, and the bag's metrics (analyze_trial's)."""
    os.makedirs(out_dir, exist_ok=True)
    out_dir = os.path.abspath(out_dir)
    ros_params = {k: v for k, v in params.items() if k not in SPECIAL}
    overrides = os.path.join(out_dir, "overrides.yaml")
    with open(overrides, "w") as f:
        yaml.safe_dump(nest(ros_params), f, default_flow_style=False)
    prefix = os.path.join(out_dir, "trial")
    result_file = os.path.join(out_dir, "live.json")
    log_path = os.path.join(out_dir, "launch.log")
    row = {"params": params, "out_dir": out_dir, "log": log_path, "bag": prefix + ".bag" if record else None}
    for stale in (result_file, prefix + ".bag", prefix + ".bag.active"):
        if os.path.exists(stale):
            os.remove(stale)
    env = dict(os.environ)
    env["ROS_HOME"] = os.path.join(out_dir, "ros_home")
    env["ROS_LOG_DIR"] = os.path.join(env["ROS_HOME"], "log")
    os.makedirs(env["ROS_LOG_DIR"], exist_ok=True)
    cmd = ["roslaunch", "quadruped_trials", "trial.launch", "prefix:=" + prefix,
           "record:=%s" % ("true" if record else "false"), "overrides:=" + overrides,
           "profile:=" + json.dumps(params.get("profile", [[4.0, 0.15, 0.0, 0.0]])),
           "settle:=%s" % params.get("settle", 1.0), "stand_time:=%s" % params.get("stand_time", 1.0),
           "gait:=%s" % params.get("gait", "trot"), "drive:=%s" % params.get("drive", "schedule"),
           "nodelet:=%s" % ("true" if params.get("nodelet", False) else "false"),
           "assist:=%s" % ("true" if params.get("assist", False) else "false"),
           "real_time_factor:=%s" % params.get("real_time_factor", RECORDED_RTF if record else 0.0),
           "result_file:=" + result_file]
    row["command"] = " ".join(cmd)
    start = time.monotonic()
    with open(log_path, "w") as log:
        # A master of its own: `roslaunch -p PORT` would join another trial's master that took the port first.
        master, env["ROS_MASTER_URI"] = own_master(env, log=log)
        row["master"] = env["ROS_MASTER_URI"]
        rosout = None
        try:
            # roslaunch starts rosout (/rosout_agg, the rosout log) only with a master of its own.
            rosout = subprocess.Popen(["rosrun", "rosout", "rosout"], stdout=log, stderr=subprocess.STDOUT, env=env,
                                      cwd=out_dir, start_new_session=True)
            # The trial driver starts the recorder itself, with the simulator held, before the reset that begins
            # the trial (scripts/trial_driver): the bag holds the trial from its t = 0 state.
            proc = subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT, env=env, cwd=out_dir,
                                    start_new_session=True)
            try:
                rc = proc.wait(timeout=time_limit)
                status = "ok" if rc == 0 else "failed"
            except subprocess.TimeoutExpired:
                rc, status = None, "timeout"
            nodes = _node_pids(env["ROS_MASTER_URI"]) if status == "timeout" else {}
            _kill_group(proc)
            _stop_stragglers(nodes)
        finally:
            if rosout is not None:
                _kill_group(rosout, grace=5.0)
            _kill_group(master, grace=5.0)
    row.update({"status": status, "returncode": rc, "wall_time": time.monotonic() - start})
    live = None
    if os.path.exists(result_file):
        with open(result_file) as f:
            live = json.load(f)
    row["live"] = live
    if live and live.get("warning"):
        row["warning"] = live["warning"]
    if status == "ok" and (live is None or live.get("status") != "ok"):
        row["status"] = "failed"
        row["error"] = (live or {}).get("error", "the trial driver wrote no result")
    if status == "timeout":
        row["error"] = "wall-clock limit of %.0f s reached: process group killed" % time_limit
    elif row["status"] == "failed" and "error" not in row:
        row["error"] = "roslaunch exited with %s (see %s)" % (rc, log_path)
    row["metrics"] = None
    if record and analyze and os.path.exists(prefix + ".bag"):
        from . import analysis
        from .bagdata import BagError
        try:
            a = analysis.analyze(prefix + ".bag", os.path.join(out_dir, "analysis"), plots=plots)
            row["metrics"] = a["metrics"]
            row["unavailable"] = a["unavailable"]
            gaps = a["metrics"].get("recorder_gaps") or 0
            if gaps:
                # The trial is the same; the bag is not complete (rosbag record starved past its topic queues).
                warning = ("the bag lost messages (%d recorder gaps): its metrics may differ from another run of the "
                           "same trial; live.json is complete" % gaps)
                row["warning"] = "; ".join(w for w in (row.get("warning"), warning) if w)
        except BagError as e:
            row["status"] = "failed"
            row["error"] = "analysis: %s" % e
    elif record and analyze and row["status"] == "ok":
        row["status"] = "failed"
        row["error"] = "no bag was written (see %s)" % log_path
    row["git"] = metadata.git_revision()["revision"]
    with open(os.path.join(out_dir, "row.json"), "w") as f:
        json.dump(row, f, indent=2, default=str)
    return row
