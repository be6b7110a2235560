"""Read a trial bag into numpy arrays (rospy's rosbag API, offline: no master).

Every reader is tolerant: a topic that is absent (or of another type than expected) is simply missing
from the result, and the analysis reports which metrics it could not compute. A bag that cannot be read
(no such file, empty, not a bag, truncated/unindexed, a corrupt chunk) raises BagError with a message
saying what is wrong and what to do, never a traceback from deep inside rosbag.
"""
import os
import shutil

import numpy as np
import yaml

# Topics of a trial (the topic table of docs/architecture.md, without /clock) and the extra ones record.launch keeps.
TOPICS = {
    "truth": "/sim/ground_truth",
    "odom": "/odom",
    "cmd": "/cmd_vel",
    "cmd_stamped": "/cmd_vel_stamped",
    "assist_cmd": "/assist/cmd_vel",
    "assist_cmd_stamped": "/assist/cmd_vel_stamped",
    "mux_active": "/mux/active",
    "estop": "/estop",
    "gait_state": "/gait/state",
    "foot_targets": "/gait/foot_targets",
    "joint_states": "/joint_states",
    "joint_commands": "/joint_commands",
    "imu": "/imu/data",
    "imu_raw": "/imu/data_raw",
    "force": "/loadcell/force",
    "button": "/loadcell/button",
    "fallen": "/sim/fallen",
    "diagnostics": "/diagnostics",
    "event": "/trial/event",
    "info": "/trial/info",
}


class BagError(Exception):
    """A bag that cannot be analysed; the message is meant for the user."""


def _rosbag():
    import rosbag  # imported late: `analyze_trial --help` works without ROS sourced
    return rosbag


def open_bag(path):
    """Open a bag for reading or raise BagError with the reason."""
    rosbag = _rosbag()
    if not os.path.exists(path):
        raise BagError("%s: no such file" % path)
    if os.path.isdir(path):
        raise BagError("%s is a directory, not a bag" % path)
    size = os.path.getsize(path)
    if size == 0:
        raise BagError("%s is empty (0 bytes): the recorder wrote nothing" % path)
    try:
        return rosbag.Bag(path, "r")
    except rosbag.ROSBagUnindexedException:
        raise BagError("%s is unindexed: it was truncated or its recorder was killed before closing it. "
                       "Recover what it holds with `rosbag reindex %s` (keeps a .orig.bag), or run analyze_trial "
                       "with --reindex (works on a copy)" % (path, path))
    except rosbag.ROSBagFormatException as e:
        raise BagError("%s is not a readable bag (format): %s" % (path, e))
    except rosbag.ROSBagException as e:
        raise BagError("%s is not a readable bag: %s" % (path, e))
    except (OSError, ValueError, EOFError, KeyError, IndexError) as e:
        raise BagError("%s is corrupt (%s: %s)" % (path, type(e).__name__, e))
    except Exception as e:  # struct.error, genpy errors from a garbled header
        raise BagError("%s is corrupt (%s: %s)" % (path, type(e).__name__, e))


def reindexed_copy(path, out_dir):
    """Copy an unindexed (truncated) bag into out_dir and rebuild its index there; return the copy's path."""
    rosbag = _rosbag()
    os.makedirs(out_dir, exist_ok=True)
    copy = os.path.join(out_dir, os.path.basename(path).replace(".active", "") + ".reindexed.bag")
    shutil.copyfile(path, copy)
    try:
        with rosbag.Bag(copy, "a", allow_unindexed=True) as bag:
            for _ in bag.reindex():
                pass
    except Exception as e:
        raise BagError("%s could not be reindexed (%s: %s)" % (path, type(e).__name__, e))
    return copy


def _stamp(msg, t):
    """Header stamp if the message has a non-zero one, else the bag's receipt time."""
    h = getattr(msg, "header", None)
    if h is not None and (h.stamp.secs or h.stamp.nsecs):
        return h.stamp.to_sec()
    return t.to_sec()


def _yaw(q):
    return np.arctan2(2.0 * (q[..., 3] * q[..., 2] + q[..., 0] * q[..., 1]),
                      1.0 - 2.0 * (q[..., 1] ** 2 + q[..., 2] ** 2))


def read_trial(path):
    """Read every known topic of a trial bag. Returns a dict of numpy arrays per topic key (see TOPICS),
    plus 'bag' (path, duration, start, end, topics with types and counts) and 'warnings'."""
    bag = open_bag(path)
    warnings = []
    try:
        info = bag.get_type_and_topic_info()
        topics = {name: {"type": t.msg_type, "count": t.message_count} for name, t in info.topics.items()}
        try:
            start, end = bag.get_start_time(), bag.get_end_time()
        except Exception:
            start = end = None
        raw = {k: [] for k in TOPICS}
        wanted = {v: k for k, v in TOPICS.items() if v in topics}
        n_read = 0
        try:
            for topic, msg, t in bag.read_messages(topics=list(wanted)):
                raw[wanted[topic]].append((msg, t))
                n_read += 1
        except Exception as e:  # a corrupt chunk in a reindexed or damaged bag
            warnings.append("reading stopped after %d messages: %s: %s" % (n_read, type(e).__name__, e))
    finally:
        bag.close()
    if not topics:
        raise BagError("%s holds no messages" % path)
    data = {"bag": {"path": os.path.abspath(path), "start": start, "end": end,
                    "duration": (end - start) if start is not None else 0.0, "topics": topics},
            "warnings": warnings}
    for key, entries in raw.items():
        if not entries:
            continue
        try:
            conv = _CONVERTERS.get(key)
            if conv is not None:
                data[key] = conv(entries)
        except (AttributeError, TypeError, ValueError, IndexError) as e:
            warnings.append("%s (%s) not understood: %s: %s" % (TOPICS[key], topics.get(TOPICS[key], {}).get("type"),
                                                               type(e).__name__, e))
    # A lockstep trial commands the gait with stamped commands (the command mux in stamped mode, or a profile on
    # cmd_vel_stamped): when present they are the command, timed by the cycle they take effect at, not by when the
    # recorder received the plain Twist.
    for plain, stamped in (("cmd", "cmd_stamped"), ("assist_cmd", "assist_cmd_stamped")):
        if stamped in data:
            c = data[stamped]
            order = np.argsort(c["t"], kind="stable")  # a profile may be sent ahead, in any order
            data[plain] = {k: v[order] for k, v in c.items()}
            data.setdefault("notes", []).append("%s taken from %s" % (TOPICS[plain], TOPICS[stamped]))
            data.setdefault("sources", {})[plain] = TOPICS[stamped]
    # A profile scheduled through gait/schedule_commands travels on no topic: the trial driver's 'profile' event
    # gives it (start [s], steps [[duration, vx, vy, wz], ...], then zero), else /gait/state's cmd_vel (the command
    # each cycle ran with, after the gait's limits).
    if "cmd" not in data:
        profile = next((e["data"] for e in reversed(data.get("event", [])) if isinstance(e["data"], dict)
                        and e["data"].get("event") == "profile"), None)
        if profile is not None:
            t, rows = float(profile["start"]), []
            for duration, vx, vy, wz in profile["steps"]:
                rows.append((t, vx, vy, wz))
                t += float(duration)
            rows.append((t, 0.0, 0.0, 0.0))
            a = np.array(rows, dtype=float)
            data["cmd"] = {"t": a[:, 0], "vx": a[:, 1], "vy": a[:, 2], "wz": a[:, 3]}
            data.setdefault("sources", {})["cmd"] = TOPICS["event"] + " (profile)"
        elif "gait_state" in data:
            g = data["gait_state"]
            data["cmd"] = {"t": g["t"], "vx": g["cmd_vx"], "vy": g["cmd_vy"], "wz": g["cmd_wz"]}
            data.setdefault("sources", {})["cmd"] = TOPICS["gait_state"] + " cmd_vel"
        if "cmd" in data:
            data.setdefault("notes", []).append("%s taken from %s" % (TOPICS["cmd"], data["sources"]["cmd"]))
    return data


def _odometry(entries):
    n = len(entries)
    t = np.empty(n)
    p = np.empty((n, 3))
    q = np.empty((n, 4))
    for i, (m, rt) in enumerate(entries):
        t[i] = _stamp(m, rt)
        pp, qq = m.pose.pose.position, m.pose.pose.orientation
        p[i] = (pp.x, pp.y, pp.z)
        q[i] = (qq.x, qq.y, qq.z, qq.w)
    order = np.argsort(t, kind="stable")
    t, p, q = t[order], p[order], q[order]
    return {"t": t, "x": p[:, 0], "y": p[:, 1], "z": p[:, 2], "q": q, "yaw": _yaw(q)}


def _twist(entries):
    # Twist (no stamp: bag receipt time) or TwistStamped.
    n = len(entries)
    t = np.empty(n)
    v = np.empty((n, 3))
    for i, (m, rt) in enumerate(entries):
        tw = m.twist if hasattr(m, "twist") else m
        t[i] = _stamp(m, rt)
        v[i] = (tw.linear.x, tw.linear.y, tw.angular.z)
    return {"t": t, "vx": v[:, 0], "vy": v[:, 1], "wz": v[:, 2]}


def _bool(entries):
    return {"t": np.array([_stamp(m, rt) for m, rt in entries]), "value": np.array([bool(m.data) for m, _ in entries])}


def _string(entries):
    return {"t": np.array([_stamp(m, rt) for m, rt in entries]), "value": [str(m.data) for m, _ in entries]}


def _gait_state(entries):
    n = len(entries)
    out = {"t": np.empty(n), "period": np.empty(n), "duty_factor": np.empty(n), "phase": np.empty(n),
           "heading": np.empty(n), "heading_ref": np.empty(n), "cmd_vx": np.empty(n), "cmd_vy": np.empty(n),
           "cmd_wz": np.empty(n), "active": np.empty(n, dtype=bool), "mode": []}
    for i, (m, rt) in enumerate(entries):
        out["t"][i] = _stamp(m, rt)
        out["period"][i] = m.period
        out["duty_factor"][i] = m.duty_factor
        out["phase"][i] = m.phase
        out["heading"][i] = m.heading
        out["heading_ref"][i] = m.heading_ref
        out["cmd_vx"][i] = m.cmd_vel.linear.x
        out["cmd_vy"][i] = m.cmd_vel.linear.y
        out["cmd_wz"][i] = m.cmd_vel.angular.z
        out["active"][i] = m.heading_correction_active
        out["mode"].append(m.mode)
    return out


def _foot_targets(entries):
    names = list(entries[0][0].name)
    n = len(entries)
    pos = np.full((n, len(names), 3), np.nan)
    stance = np.zeros((n, len(names)), dtype=bool)
    t = np.empty(n)
    for i, (m, rt) in enumerate(entries):
        t[i] = _stamp(m, rt)
        for j, name in enumerate(m.name):
            if name in names:
                k = names.index(name)
                pos[i, k] = (m.position[j].x, m.position[j].y, m.position[j].z)
                stance[i, k] = m.in_stance[j] if j < len(m.in_stance) else False
    return {"t": t, "names": names, "position": pos, "in_stance": stance}


def _joint_states(entries):
    names = list(entries[0][0].name)
    n = len(entries)
    pos = np.full((n, len(names)), np.nan)
    t = np.empty(n)
    ns = np.empty(n, dtype=np.int64)
    for i, (m, rt) in enumerate(entries):
        t[i] = _stamp(m, rt)
        ns[i] = m.header.stamp.to_nsec()
        if list(m.name) == names:
            pos[i, :len(m.position)] = m.position[:len(names)]
        else:
            for j, name in enumerate(m.name):
                if name in names and j < len(m.position):
                    pos[i, names.index(name)] = m.position[j]
    return {"t": t, "stamp_ns": ns, "names": names, "position": pos}


def _stamps(entries):
    return {"t": np.array([_stamp(m, rt) for m, rt in entries]),
            "stamp_ns": np.array([m.header.stamp.to_nsec() for m, _ in entries], dtype=np.int64)}


def _imu(entries):
    # orientation_covariance[0] = -1 (REP-145): no orientation (the attitude filter answers so while it starts).
    first_answer = entries[0][0].header.stamp.to_nsec() if entries else None
    entries = [(m, rt) for m, rt in entries if m.orientation_covariance[0] >= 0.0]
    t = np.array([_stamp(m, rt) for m, rt in entries])
    q = np.array([(m.orientation.x, m.orientation.y, m.orientation.z, m.orientation.w) for m, _ in entries])
    ns = np.array([m.header.stamp.to_nsec() for m, _ in entries], dtype=np.int64)
    return {"t": t, "q": q, "stamp_ns": ns, "first_answer_ns": first_answer}


def _force(entries):
    t = np.array([_stamp(m, rt) for m, rt in entries])
    fx = np.array([m.wrench.force.x for m, _ in entries])
    return {"t": t, "fx": fx}


def _diagnostics(entries):
    # Per status name: times and key/value dicts (values kept as strings, parsed on use).
    out = {}
    for m, rt in entries:
        t = _stamp(m, rt)
        for s in m.status:
            d = out.setdefault(s.name, {"t": [], "level": [], "values": []})
            d["t"].append(t)
            d["level"].append(int.from_bytes(s.level, "little") if isinstance(s.level, bytes) else int(s.level))
            d["values"].append({kv.key: kv.value for kv in s.values})
    return out


def _events(entries):
    out = []
    for m, rt in entries:
        try:
            ev = yaml.safe_load(m.data)
        except yaml.YAMLError:
            ev = {"text": m.data}
        out.append({"t": rt.to_sec(), "data": ev})
    return out


_CONVERTERS = {
    "truth": _odometry,
    "odom": _odometry,
    "cmd": _twist,
    "cmd_stamped": _twist,
    "assist_cmd": _twist,
    "assist_cmd_stamped": _twist,
    "mux_active": _string,
    "estop": _bool,
    "gait_state": _gait_state,
    "foot_targets": _foot_targets,
    "joint_states": _joint_states,
    "joint_commands": _stamps,
    "imu": _imu,
    "imu_raw": _stamps,
    "force": _force,
    "button": _bool,
    "fallen": _bool,
    "diagnostics": _diagnostics,
    "event": _events,
    "info": _events,
}
