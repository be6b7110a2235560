"""analyze_trial: a trial bag -> metrics (JSON), plots (PNG) and a one-page HTML report.

Each metric is computed only from the topics it needs; a metric that cannot be computed is null in the JSON
and listed under "unavailable" with the reason (the topics it needs)."""
import json
import math
import os

import numpy as np
import yaml

from . import bagdata, metrics
from .bagdata import BagError

DEFAULT_PERIOD = 0.5  # [s] smoothing span if neither /gait/state nor the parameters give the gait period


def side_file(bag_path, suffix):
    base = bag_path[:-4] if bag_path.endswith(".bag") else bag_path
    return base + suffix


def load_params(data, bag_path, params_file=None):
    """Parameter server of the trial: --params file, else the /trial/info message in the bag, else the
    <prefix>.params.yaml beside the bag. Returns (dict or None, source)."""
    if params_file:
        with open(params_file) as f:
            return yaml.safe_load(f), params_file
    for ev in data.get("info", []):
        if isinstance(ev.get("data"), dict) and isinstance(ev["data"].get("params"), dict):
            return ev["data"]["params"], "/trial/info"
    side = side_file(bag_path, ".params.yaml")
    if os.path.exists(side):
        try:
            with open(side) as f:
                return yaml.safe_load(f), side
        except yaml.YAMLError:
            return None, None
    return None, None


def trial_window(data, window=None, settle=1.0):
    """Measured window [t0, t1] and where it comes from: --window, else the trial driver's 'measure' event on
    /trial/event, else from `settle` s after the first non-zero /cmd_vel to the last non-zero one, else the
    whole ground truth / odometry / bag span."""
    if window is not None:
        return float(window[0]), float(window[1]), "--window"
    for ev in reversed(data.get("event", [])):
        d = ev.get("data")
        if isinstance(d, dict) and d.get("event") == "measure" and "t0" in d and "t1" in d:
            return float(d["t0"]), float(d["t1"]), "/trial/event"
    cmd = data.get("cmd")
    if cmd is not None:
        moving = (np.abs(cmd["vx"]) + np.abs(cmd["vy"]) + np.abs(cmd["wz"])) > 1e-9
        if np.any(moving):
            t_first, t_last = cmd["t"][moving][0], cmd["t"][moving][-1]
            t0 = t_first + settle if t_first + settle < t_last else t_first
            return float(t0), float(t_last), "non-zero /cmd_vel (+%.2f s settle)" % settle
    for key in ("truth", "odom"):
        if key in data and len(data[key]["t"]) > 1:
            return float(data[key]["t"][0]), float(data[key]["t"][-1]), "whole %s" % bagdata.TOPICS[key]
    b = data["bag"]
    return float(b["start"] or 0.0), float(b["end"] or 0.0), "whole bag"


def _period(data, params, t0=-np.inf, t1=np.inf):
    """The gait period of the window [t0, t1]: the median of /gait/state's there (with speed tracking it moves with
    the speed; over the whole bag, what the simulator ran on after the window would count too)."""
    gs = data.get("gait_state")
    if gs is not None and len(gs["period"]):
        inside = (gs["t"] >= t0) & (gs["t"] <= t1)
        return float(np.median(gs["period"][inside] if np.any(inside) else gs["period"]))
    try:
        return float(params["gait_node"]["period"])
    except (KeyError, TypeError, ValueError):
        return DEFAULT_PERIOD


class Result:
    def __init__(self):
        self.metrics = {}
        self.unavailable = {}
        self.sources = {}
        self.series = {}  # for the plots

    def put(self, name, value, source):
        if value is None or (isinstance(value, float) and not math.isfinite(value)):
            self.metrics[name] = None
            self.unavailable.setdefault(name, "not enough samples in the window (%s)" % source)
        else:
            self.metrics[name] = value
            self.sources[name] = source

    def missing(self, names, reason):
        for n in names:
            self.metrics[n] = None
            self.unavailable[n] = reason


SPEED_METRICS = ["mean_speed", "mean_lateral_speed", "mean_yaw_rate", "distance", "mean_cmd_vx", "mean_cmd_vy",
                 "mean_cmd_wz", "speed_error", "speed_error_rel", "speed_tracking_rms"]
HEADING_METRICS = ["heading_rms_deg", "heading_max_deg"]
DRIFT_METRICS = ["heading_drift_deg", "heading_drift_deg_per_m"]
FORCE_METRICS = ["force_mean", "force_std", "force_ripple_rms", "force_ripple_p2p"]
CMD_RIPPLE_METRICS = ["cmd_ripple_rms", "cmd_ripple_p2p"]
ATTITUDE_METRICS = ["attitude_roll_rms_deg", "attitude_pitch_rms_deg", "attitude_yaw_rms_deg"]
RATE_METRICS = ["control_rate", "control_rate_recorded", "control_period_jitter"]
DEADLINE_METRICS = ["unanswered_cycles", "unanswered_fraction"]


def compute(data, params, window=None, settle=1.0):
    """All metrics of a trial from read_trial() data. Returns a Result."""
    r = Result()
    t0, t1, wsrc = trial_window(data, window, settle)
    r.window = {"t0": t0, "t1": t1, "source": wsrc}
    period = _period(data, params, t0, t1)
    r.period = period
    cmd = data.get("cmd")
    csrc = data.get("sources", {}).get("cmd", bagdata.TOPICS["cmd"])  # the topic (or event) the command came from

    # --- speed against command
    pose_key = "truth" if "truth" in data else ("odom" if "odom" in data else None)
    if pose_key is None:
        r.missing(SPEED_METRICS + DRIFT_METRICS, "needs /sim/ground_truth or /odom")
    else:
        p = data[pose_key]
        src = bagdata.TOPICS[pose_key]
        r.metrics["speed_source"] = src
        sel = metrics.select(p["t"], t0, t1)
        bv = metrics.body_velocity(p["t"][sel], p["x"][sel], p["y"][sel], p["yaw"][sel])
        if bv is None:
            r.missing(SPEED_METRICS + DRIFT_METRICS, "fewer than 2 %s samples in the window [%.3f, %.3f] (the bag has "
                      "them from %.3f to %.3f)" % (src, t0, t1, p["t"][0], p["t"][-1]))
        else:
            r.put("mean_speed", bv["forward"], src)
            r.put("mean_lateral_speed", bv["lateral"], src)
            r.put("mean_yaw_rate", bv["yaw_rate"], src)
            r.put("distance", bv["distance"], src)
            ts, vs = metrics.smoothed_forward_speed(p["t"], p["x"], p["y"], p["yaw"], period)
            r.series["speed"] = (ts, vs)
            if cmd is None:
                r.missing(["mean_cmd_vx", "mean_cmd_vy", "mean_cmd_wz", "speed_error", "speed_error_rel",
                           "speed_tracking_rms"], "needs /cmd_vel")
                wz_t, wz_v = np.array([]), np.array([])
            else:
                tw = p["t"][sel]
                cvx = metrics.hold(cmd["t"], cmd["vx"], tw)
                r.put("mean_cmd_vx", metrics.time_mean(tw, cvx), csrc)
                r.put("mean_cmd_vy", metrics.time_mean(tw, metrics.hold(cmd["t"], cmd["vy"], tw)), csrc)
                r.put("mean_cmd_wz", metrics.time_mean(tw, metrics.hold(cmd["t"], cmd["wz"], tw)), csrc)
                mc = r.metrics["mean_cmd_vx"]
                r.put("speed_error", bv["forward"] - mc, src + ", " + csrc)
                if abs(mc) > 1e-3:
                    r.put("speed_error_rel", (bv["forward"] - mc) / abs(mc), src + ", " + csrc)
                else:
                    r.missing(["speed_error_rel"], "mean commanded forward speed is zero")
                # From the window's samples only: what the bag holds after it (the simulator runs on until the
                # recorder stops) must not change the figure.
                tsw, vsw = metrics.smoothed_forward_speed(p["t"][sel], p["x"][sel], p["y"][sel], p["yaw"][sel], period)
                if len(tsw) > 1:
                    err = vsw - metrics.hold(cmd["t"], cmd["vx"], tsw)
                    r.put("speed_tracking_rms", metrics.rms(err), src + " (smoothed over one period), " + csrc)
                else:
                    r.missing(["speed_tracking_rms"], "window shorter than one gait period")
                wz_t, wz_v = cmd["t"], cmd["wz"]
            # True heading drift needs the true (or at least the estimated) yaw.
            dsrc = src if pose_key == "truth" else "/odom (IMU yaw)"
            d = metrics.yaw_drift(p["t"][sel], p["yaw"][sel], wz_t, wz_v, bv["distance"])
            if d is None:
                r.missing(DRIFT_METRICS, "fewer than 2 samples")
            else:
                r.put("heading_drift_deg", math.degrees(d["drift"]), dsrc)
                if d["per_m"] is None:
                    r.missing(["heading_drift_deg_per_m"], "travelled less than 5 cm")
                else:
                    r.put("heading_drift_deg_per_m", math.degrees(d["per_m"]), dsrc)
    if cmd is not None:
        r.series["cmd"] = (cmd["t"], cmd["vx"], cmd["wz"])

    # --- heading against its reference (Fig. 7)
    gs = data.get("gait_state")
    if gs is None:
        r.missing(HEADING_METRICS, "needs /gait/state (heading, heading_ref)")
    else:
        sel = metrics.select(gs["t"], t0, t1)
        if np.sum(sel) < 1:
            r.missing(HEADING_METRICS, "no /gait/state in the window")
        else:
            h = metrics.heading_tracking(gs["heading"][sel], gs["heading_ref"][sel])
            r.put("heading_rms_deg", math.degrees(h["rms"]), "/gait/state")
            r.put("heading_max_deg", math.degrees(h["max"]), "/gait/state")
        r.series["heading"] = (gs["t"], gs["heading"], gs["heading_ref"])

    # --- handle force and command ripple (Fig. 12)
    f = data.get("force")
    if f is None:
        r.missing(FORCE_METRICS, "needs /loadcell/force")
    else:
        sel = metrics.select(f["t"], t0, t1)
        rp = metrics.ripple(f["t"][sel], f["fx"][sel], period)
        if rp is None:
            r.missing(FORCE_METRICS, "fewer than 4 /loadcell/force samples in the window")
        else:
            r.put("force_mean", rp["mean"], "/loadcell/force")
            r.put("force_std", rp["std"], "/loadcell/force")
            r.put("force_ripple_rms", rp["rms"], "/loadcell/force")
            r.put("force_ripple_p2p", rp["p2p"], "/loadcell/force")
        r.series["force"] = (f["t"], f["fx"])
    ckey = "assist_cmd" if "assist_cmd" in data else ("cmd" if cmd is not None else None)
    if ckey is None:
        r.missing(CMD_RIPPLE_METRICS, "needs /assist/cmd_vel or /cmd_vel")
    else:
        c = data[ckey]
        sel = metrics.select(c["t"], t0, t1)
        rp = metrics.ripple(c["t"][sel], c["vx"][sel], period)
        if rp is None:
            r.missing(CMD_RIPPLE_METRICS, "fewer than 4 %s samples in the window" % bagdata.TOPICS[ckey])
        else:
            r.put("cmd_ripple_rms", rp["rms"], bagdata.TOPICS[ckey])
            r.put("cmd_ripple_p2p", rp["p2p"], bagdata.TOPICS[ckey])
        if ckey == "assist_cmd":
            r.series["assist_cmd"] = (c["t"], c["vx"])
    if "assist_cmd" not in data:
        r.unavailable["follower_command"] = "no /assist/cmd_vel in the bag (no force_follower): command ripple " \
                                            "is that of /cmd_vel"

    # --- falls
    if "fallen" in data:
        r.put("falls", metrics.falls(data["fallen"]["value"]), "/sim/fallen")
    else:
        r.missing(["falls"], "needs /sim/fallen (simulator only)")

    # --- control rate and missed deadlines
    js = data.get("joint_states")
    if js is None:
        r.missing(RATE_METRICS + DEADLINE_METRICS, "needs /joint_states")
    else:
        sel = metrics.select(js["t"], t0, t1)
        d = np.diff(js["t"][sel])
        # 1 / median period: the source's rate, unaffected by messages the recorder dropped; the recorded
        # rate (N - 1) / T counts what the bag holds.
        r.put("control_rate", (1.0 / float(np.median(d))) if len(d) and np.median(d) > 0 else None,
              "/joint_states stamps (1 / median period)")
        r.put("control_rate_recorded", metrics.rate(js["t"][sel]), "/joint_states stamps ((N - 1) / T)")
        r.put("control_period_jitter", float(np.std(d)) if len(d) > 1 else None, "/joint_states stamps")
        jc = data.get("joint_commands")
        if jc is None:
            r.missing(DEADLINE_METRICS, "needs /joint_commands")
        else:
            n, total = metrics.unanswered_cycles(js["stamp_ns"][sel], jc["stamp_ns"])
            r.put("unanswered_cycles", n, "/joint_states vs /joint_commands stamps")
            r.put("unanswered_fraction", (n / total) if total else None, "/joint_states vs /joint_commands stamps")
    # Gaps in the 300 Hz stamped topics: the recorder's per-topic queue (100 messages) overflowed while the
    # simulator ran faster than the recorder could write, or the source really paused. Unanswered cycles
    # include such recorder drops of /joint_commands.
    gaps = 0
    gap_src = []
    for key in ("joint_states", "joint_commands", "truth", "imu_raw"):
        if key in data and len(data[key]["t"]) > 2:
            d = np.diff(data[key]["t"])
            gaps += int(np.sum(d > 1.5 * np.median(d)))
            gap_src.append(bagdata.TOPICS[key])
    if gap_src:
        r.put("recorder_gaps", gaps, ", ".join(gap_src))
    else:
        r.missing(["recorder_gaps"], "needs /joint_states, /joint_commands, /sim/ground_truth or /imu/data_raw")
    diag = data.get("diagnostics")
    reported = None
    if diag is not None:
        for name, d in diag.items():
            vals = [v.get("missed deadlines") for v in d["values"]]
            vals = [float(v) for v in vals if v is not None]
            if vals:
                reported = (reported or 0.0) + (max(vals) - min(vals) if len(vals) > 1 else vals[0])
    if reported is None:
        r.missing(["missed_deadlines_reported"], "no 'missed deadlines' in /diagnostics")
    else:
        r.put("missed_deadlines_reported", int(reported), "/diagnostics")

    # --- attitude error against the ground truth
    imu, truth = data.get("imu"), data.get("truth")
    if imu is None or truth is None:
        r.missing(ATTITUDE_METRICS, "needs /imu/data and /sim/ground_truth")
    else:
        sel = metrics.select(imu["t"], t0, t1)
        ae = metrics.attitude_error(imu["t"][sel], imu["q"][sel], truth["t"], truth["q"]) if np.sum(sel) > 1 else None
        if ae is None:
            r.missing(ATTITUDE_METRICS, "/imu/data and /sim/ground_truth do not overlap in the window")
        else:
            for ax in ("roll", "pitch", "yaw"):
                r.put("attitude_%s_rms_deg" % ax, math.degrees(ae[ax + "_rms"]), "/imu/data vs /sim/ground_truth")
            r.series["attitude"] = ae
    return r


def foot_series(data, params, leg):
    """(t, target (N,3), measured (N,3)) of one leg in base_link, or a reason string."""
    ft, js = data.get("foot_targets"), data.get("joint_states")
    if ft is None:
        return "needs /gait/foot_targets"
    if leg not in ft["names"]:
        return "leg %s not in /gait/foot_targets" % leg
    if js is None:
        return "needs /joint_states"
    urdf = None
    if isinstance(params, dict):
        urdf = params.get("robot_description")
    if not urdf:
        return "needs the URDF (robot_description in /trial/info or <prefix>.params.yaml, or --params)"
    from . import kinematics
    try:
        meas = kinematics.foot_positions(urdf, leg, js["names"], js["position"])
    except (kinematics.UrdfError, ImportError) as e:
        return "FK failed: %s" % e
    k = ft["names"].index(leg)
    # Targets answer the /joint_states of the same stamp: pair them by stamp.
    idx = np.searchsorted(js["t"], ft["t"])
    idx = np.clip(idx, 0, len(js["t"]) - 1)
    ok = np.abs(js["t"][idx] - ft["t"]) < 1e-6
    return ft["t"][ok], ft["position"][ok, k, :], meas[idx[ok]]


def analyze(bag_path, out_dir, window=None, settle=1.0, leg="fr", plots=True, reindex=False, params_file=None):
    """Analyse one bag; write metrics.json (+ PNGs and report.html if plots) into out_dir; return the dict."""
    os.makedirs(out_dir, exist_ok=True)
    try:
        data = bagdata.read_trial(bag_path)
    except BagError:
        if not reindex:
            raise
        bag_path = bagdata.reindexed_copy(bag_path, out_dir)
        data = bagdata.read_trial(bag_path)
    params, params_src = load_params(data, bag_path, params_file)
    r = compute(data, params, window, settle)
    present = sorted(data["bag"]["topics"])
    # The stamped command topics stand in for the plain ones (bagdata.read_trial): either is the command.
    expected = sorted(v for k, v in bagdata.TOPICS.items()
                      if k not in ("event", "info", "cmd_stamped", "assist_cmd_stamped")
                      and not (k in ("cmd", "assist_cmd") and k + "_stamped" in data))
    out = {
        "bag": {k: v for k, v in data["bag"].items() if k != "topics"},
        "topics": data["bag"]["topics"],
        "topics_missing": [t for t in expected if t not in data["bag"]["topics"]],
        "window": r.window,
        "gait_period": r.period,
        "metrics": r.metrics,
        "unavailable": r.unavailable,
        "sources": r.sources,
        "warnings": data["warnings"],
        "notes": data.get("notes", []),
        "params_source": params_src,
        "info": _info(data),
        "plots": [],
    }
    if plots:
        from . import plots as plotmod
        out["plots"], plot_missing = plotmod.make_plots(data, params, r, out_dir, leg, foot_series)
        out["unavailable"].update(plot_missing)
    with open(os.path.join(out_dir, "metrics.json"), "w") as f:
        json.dump(out, f, indent=2, sort_keys=True, default=_json_default)
    if plots:
        from . import plots as plotmod
        plotmod.write_html(out, os.path.join(out_dir, "report.html"))
    return out


def _info(data):
    for ev in data.get("info", []):
        if isinstance(ev.get("data"), dict):
            return {k: v for k, v in ev["data"].items() if k != "params"}
    return None


def _json_default(o):
    if isinstance(o, (np.integer,)):
        return int(o)
    if isinstance(o, (np.floating,)):
        return float(o)
    if isinstance(o, np.ndarray):
        return o.tolist()
    return str(o)
