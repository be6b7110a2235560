"""Trial metrics on plain numpy arrays (no ROS): the formulas of the package README, unit-tested on
synthetic data. Times in seconds, SI units, angles in radians unless a name says _deg."""
import math

import numpy as np


def wrap(a):
    """Wrap angles to (-pi, pi]."""
    a = np.asarray(a, dtype=float)
    w = np.arctan2(np.sin(a), np.cos(a))
    return np.where(w <= -math.pi, w + 2.0 * math.pi, w)


def rpy_from_quat(q):
    """Roll, pitch, yaw (ZYX; yaw = the paper's eq. 10) of quaternions q[..., (x, y, z, w)]."""
    q = np.asarray(q, dtype=float)
    x, y, z, w = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    roll = np.arctan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y))
    pitch = np.arcsin(np.clip(2.0 * (w * y - z * x), -1.0, 1.0))
    yaw = np.arctan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))
    return roll, pitch, yaw


def select(t, t0, t1):
    t = np.asarray(t)
    return (t >= t0) & (t <= t1)


def hold(t_src, v_src, t, before=0.0):
    """Sample-and-hold value of a command series at times t (the last value received at or before t)."""
    t_src = np.asarray(t_src)
    v_src = np.asarray(v_src, dtype=float)
    t = np.asarray(t, dtype=float)
    if len(v_src) == 0:
        return np.full(t.shape, float(before))
    idx = np.searchsorted(t_src, t, side="right") - 1
    return np.where(idx >= 0, v_src[np.clip(idx, 0, None)], before).astype(float)


def time_mean(t, v):
    """Time average of a sampled signal over its span (trapezoid)."""
    t = np.asarray(t, dtype=float)
    v = np.asarray(v, dtype=float)
    if len(t) < 2 or t[-1] <= t[0]:
        return float(np.mean(v)) if len(v) else float("nan")
    return float(np.trapz(v, t) / (t[-1] - t[0]))


def body_velocity(t, x, y, yaw):
    """Mean velocity in the body frame over the samples given (one window).

    forward = sum_k (p_{k+1} - p_k) . (cos yaw_k, sin yaw_k) / (t_N - t_0), lateral likewise with
    (-sin yaw_k, cos yaw_k); yaw rate = (unwrapped yaw_N - yaw_0) / (t_N - t_0); distance = path length
    of the positions. Returns a dict, or None if fewer than 2 samples or no elapsed time."""
    t = np.asarray(t, dtype=float)
    if len(t) < 2 or t[-1] <= t[0]:
        return None
    x, y, yaw = (np.asarray(a, dtype=float) for a in (x, y, yaw))
    dx, dy = np.diff(x), np.diff(y)
    c, s = np.cos(yaw[:-1]), np.sin(yaw[:-1])
    duration = t[-1] - t[0]
    fwd = float(np.sum(c * dx + s * dy))
    lat = float(np.sum(-s * dx + c * dy))
    yu = np.unwrap(yaw)
    return {"forward": fwd / duration, "lateral": lat / duration, "yaw_rate": float(yu[-1] - yu[0]) / duration,
            "duration": float(duration), "distance": float(np.sum(np.hypot(dx, dy))),
            "displacement_forward": fwd, "displacement_lateral": lat, "yaw_change": float(yu[-1] - yu[0])}


def smoothed_forward_speed(t, x, y, yaw, span):
    """Forward speed over a centred window of `span` seconds (one gait period removes the stride ripple):
    v_i = (F(t_i + span/2) - F(t_i - span/2)) / span, F the cumulative body-frame forward displacement.
    Returns (t_valid, v) for the samples whose whole window lies inside the data."""
    t = np.asarray(t, dtype=float)
    if len(t) < 3:
        return np.array([]), np.array([])
    dx, dy = np.diff(np.asarray(x, dtype=float)), np.diff(np.asarray(y, dtype=float))
    yaw = np.asarray(yaw, dtype=float)
    cum = np.concatenate([[0.0], np.cumsum(np.cos(yaw[:-1]) * dx + np.sin(yaw[:-1]) * dy)])
    lo = np.searchsorted(t, t - span / 2.0, side="left")
    hi = np.searchsorted(t, t + span / 2.0, side="right") - 1
    ok = (t - span / 2.0 >= t[0]) & (t + span / 2.0 <= t[-1]) & (hi > lo)
    dt = t[hi[ok]] - t[lo[ok]]
    return t[ok], (cum[hi[ok]] - cum[lo[ok]]) / dt


def ripple(t, v, span):
    """Ripple of a signal about its moving mean over `span` seconds (one gait period):
    resampled on a uniform grid at the signal's median sample period, RMS of (v - moving mean) and the
    peak-to-peak of the same residual. Also the plain mean and standard deviation."""
    t = np.asarray(t, dtype=float)
    v = np.asarray(v, dtype=float)
    if len(t) < 4 or t[-1] <= t[0]:
        return None
    dt = float(np.median(np.diff(t)))
    if not dt > 0.0:
        return None
    grid = np.arange(t[0], t[-1], dt)
    g = np.interp(grid, t, v)
    n = max(1, int(round(span / dt)))
    if n >= len(g):
        resid = g - np.mean(g)
    else:
        kernel = np.ones(n) / n
        mm = np.convolve(g, kernel, mode="valid")  # mean of g[i : i + n]
        centre = g[n // 2: n // 2 + len(mm)]
        resid = centre - mm
    return {"rms": float(np.sqrt(np.mean(resid ** 2))), "p2p": float(np.ptp(resid)), "mean": float(np.mean(v)),
            "std": float(np.std(v))}


def rate(t):
    """Mean rate of a stamped series [Hz]: (N - 1) / (t_N - t_0)."""
    t = np.asarray(t, dtype=float)
    if len(t) < 2 or t[-1] <= t[0]:
        return None
    return float((len(t) - 1) / (t[-1] - t[0]))


def unanswered_cycles(state_ns, command_ns):
    """Control cycles without an answer: /joint_states stamps (within the span both topics cover) that no
    /joint_commands carries. Returns (count, cycles considered)."""
    state_ns = np.asarray(state_ns, dtype=np.int64)
    command_ns = np.asarray(command_ns, dtype=np.int64)
    if len(state_ns) == 0 or len(command_ns) == 0:
        return None, 0
    lo, hi = max(state_ns.min(), command_ns.min()), min(state_ns.max(), command_ns.max())
    cycles = state_ns[(state_ns >= lo) & (state_ns <= hi)]
    missed = np.setdiff1d(cycles, command_ns, assume_unique=False)
    return int(len(missed)), int(len(cycles))


def falls(values):
    """Number of false -> true transitions of /sim/fallen (a first sample true counts as one)."""
    v = np.asarray(values, dtype=bool)
    if len(v) == 0:
        return 0
    return int(v[0]) + int(np.sum(v[1:] & ~v[:-1]))


def rms(v):
    v = np.asarray(v, dtype=float)
    return float(np.sqrt(np.mean(v ** 2))) if len(v) else float("nan")


def heading_tracking(heading, heading_ref):
    """Heading error e = wrap(theta_ref - theta) (eq. 11): RMS and max |e|."""
    e = wrap(np.asarray(heading_ref) - np.asarray(heading))
    return {"rms": rms(e), "max": float(np.max(np.abs(e))) if len(e) else float("nan")}


def yaw_drift(t, yaw_true, t_cmd, wz_cmd, distance):
    """True heading drift: unwrapped true yaw change minus the commanded turn (integral of the held
    /cmd_vel angular.z over the same samples), and that per metre travelled."""
    t = np.asarray(t, dtype=float)
    if len(t) < 2:
        return None
    yu = np.unwrap(np.asarray(yaw_true, dtype=float))
    w = hold(t_cmd, wz_cmd, t) if len(t_cmd) else np.zeros_like(t)
    turned_cmd = float(np.trapz(w, t))
    drift = float(yu[-1] - yu[0]) - turned_cmd
    return {"drift": drift, "per_m": drift / distance if distance > 0.05 else None, "commanded_turn": turned_cmd}


def attitude_error(t_est, q_est, t_true, q_true):
    """Attitude of an estimate against the truth, truth interpolated at the estimate's stamps.
    Yaw is compared after removing the offset at the first sample (without a magnetometer the filter's yaw
    starts at 0). Returns per-axis RMS/max errors [rad], or None without overlap."""
    t_est = np.asarray(t_est, dtype=float)
    t_true = np.asarray(t_true, dtype=float)
    sel = (t_est >= t_true[0]) & (t_est <= t_true[-1])
    if np.sum(sel) < 2:
        return None
    re, pe, ye = rpy_from_quat(np.asarray(q_est)[sel])
    rt, pt, yt = rpy_from_quat(q_true)
    ts = t_est[sel]
    rti = np.interp(ts, t_true, np.unwrap(rt))
    pti = np.interp(ts, t_true, pt)
    yti = np.interp(ts, t_true, np.unwrap(yt))
    er, ep = wrap(re - rti), wrap(pe - pti)
    ey = wrap(ye - yti)
    ey = wrap(ey - ey[0])
    return {"t": ts, "roll": er, "pitch": ep, "yaw": ey, "roll_rms": rms(er), "pitch_rms": rms(ep), "yaw_rms": rms(ey),
            "roll_max": float(np.max(np.abs(er))), "pitch_max": float(np.max(np.abs(ep))),
            "yaw_max": float(np.max(np.abs(ey)))}


def quaternion_angle(q1, q2):
    """Rotation angle between two quaternion arrays [rad] (sign-invariant)."""
    q1 = np.asarray(q1, dtype=float)
    q2 = np.asarray(q2, dtype=float)
    d = np.abs(np.sum(q1 * q2, axis=-1) / (np.linalg.norm(q1, axis=-1) * np.linalg.norm(q2, axis=-1)))
    return 2.0 * np.arccos(np.clip(d, 0.0, 1.0))
