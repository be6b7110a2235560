"""Plots (matplotlib, Agg: no display) and the one-page HTML report of analyze_trial."""
import html
import math
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (after the backend choice)
import numpy as np  # noqa: E402

from . import metrics  # noqa: E402


def _window_span(ax, r):
    ax.axvspan(r.window["t0"], r.window["t1"], color="0.9", zorder=0, label="measured window")


def _save(fig, out_dir, name, files):
    path = os.path.join(out_dir, name)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)
    files.append(name)


def make_plots(data, params, r, out_dir, leg, foot_series):
    files, missing = [], {}
    # Speed against command.
    if "speed" in r.series and len(r.series["speed"][0]):
        fig, ax = plt.subplots(figsize=(8, 3.5))
        _window_span(ax, r)
        ts, vs = r.series["speed"]
        ax.plot(ts, vs, label="forward speed (%s, over %.2f s)" % (r.metrics.get("speed_source"), r.period))
        if "cmd" in r.series:
            ct, cvx, _ = r.series["cmd"]
            ax.step(ct, cvx, where="post", label="/cmd_vel linear.x")
        ax.set_xlabel("time [s]")
        ax.set_ylabel("speed [m/s]")
        ax.legend(loc="best", fontsize=8)
        ax.set_title("Speed against command")
        _save(fig, out_dir, "speed.png", files)
    else:
        missing["plot speed.png"] = "needs /sim/ground_truth or /odom"
    # Heading against its reference (Fig. 7).
    if "heading" in r.series:
        t, h, href = r.series["heading"]
        fig, ax = plt.subplots(figsize=(8, 3.5))
        _window_span(ax, r)
        ax.plot(t, np.degrees(np.unwrap(h)), label="heading theta (/gait/state)")
        ax.plot(t, np.degrees(np.unwrap(href)), "--", label="reference theta_ref")
        if "truth" in data:
            tr = data["truth"]
            # The filter's yaw starts at 0 (no magnetometer): show the truth in the same frame.
            off = np.interp(t[0], tr["t"], np.unwrap(tr["yaw"])) - h[0] if len(t) else 0.0
            ax.plot(tr["t"], np.degrees(np.unwrap(tr["yaw"]) - off), ":", label="true yaw (aligned at start)")
        ax.set_xlabel("time [s]")
        ax.set_ylabel("yaw [deg]")
        ax.legend(loc="best", fontsize=8)
        ax.set_title("Heading against its reference (Fig. 7)")
        _save(fig, out_dir, "heading.png", files)
    else:
        missing["plot heading.png"] = "needs /gait/state"
    # Handle force and speed over time (Fig. 12).
    if "force" in r.series:
        t, fx = r.series["force"]
        fig, ax = plt.subplots(figsize=(8, 3.5))
        _window_span(ax, r)
        ax.plot(t, fx, color="tab:red", lw=0.8, label="handle force /loadcell/force x")
        ax.set_xlabel("time [s]")
        ax.set_ylabel("force [N]", color="tab:red")
        ax2 = ax.twinx()
        if "speed" in r.series:
            ax2.plot(*r.series["speed"], color="tab:blue", label="forward speed")
        if "assist_cmd" in r.series:
            ax2.step(*r.series["assist_cmd"], where="post", color="tab:green", label="/assist/cmd_vel x")
        elif "cmd" in r.series:
            ax2.step(r.series["cmd"][0], r.series["cmd"][1], where="post", color="tab:green", label="/cmd_vel x")
        ax2.set_ylabel("speed [m/s]", color="tab:blue")
        lines = ax.get_legend_handles_labels()
        lines2 = ax2.get_legend_handles_labels()
        ax.legend(lines[0] + lines2[0], lines[1] + lines2[1], loc="best", fontsize=8)
        ax.set_title("Handle force and speed (Fig. 12)")
        _save(fig, out_dir, "force_speed.png", files)
    else:
        missing["plot force_speed.png"] = "needs /loadcell/force"
    # One leg's foot target and measured foot in base_link (Fig. 6).
    fs = foot_series(data, params, leg)
    if isinstance(fs, str):
        missing["plot foot_%s.png" % leg] = fs
    else:
        t, target, meas = fs
        t1 = r.window["t1"]
        sel = (t >= t1 - 3.0 * r.period) & (t <= t1)
        if np.sum(sel) < 2:
            sel = np.ones(len(t), dtype=bool)
        fig, axs = plt.subplots(1, 2, figsize=(10, 3.5))
        for k, lbl in ((0, "x"), (2, "z")):
            axs[0].plot(t[sel], target[sel, k], label="target %s" % lbl)
            axs[0].plot(t[sel], meas[sel, k], "--", label="measured %s (FK)" % lbl)
        axs[0].set_xlabel("time [s]")
        axs[0].set_ylabel("position in base_link [m]")
        axs[0].legend(fontsize=8)
        axs[1].plot(target[sel, 0], target[sel, 2], label="target")
        axs[1].plot(meas[sel, 0], meas[sel, 2], "--", label="measured (FK)")
        axs[1].set_xlabel("x [m]")
        axs[1].set_ylabel("z [m]")
        axs[1].set_aspect("equal", adjustable="datalim")
        axs[1].legend(fontsize=8)
        fig.suptitle("Leg %s: foot target and measured foot in base_link (Fig. 6)" % leg)
        err = np.linalg.norm(target[sel] - meas[sel], axis=1)  # the window's (the bag runs on after it)
        r.metrics["foot_tracking_rms_%s" % leg] = metrics.rms(err[np.isfinite(err)])
        _save(fig, out_dir, "foot_%s.png" % leg, files)
    # Gait phase diagram.
    ft = data.get("foot_targets")
    if ft is None:
        missing["plot gait_phases.png"] = "needs /gait/foot_targets"
    else:
        t1 = r.window["t1"]
        sel = (ft["t"] >= t1 - 4.0 * r.period) & (ft["t"] <= t1)
        if np.sum(sel) < 2:
            sel = np.ones(len(ft["t"]), dtype=bool)
        t = ft["t"][sel]
        fig, ax = plt.subplots(figsize=(8, 2.5))
        for k, name in enumerate(ft["names"]):
            st = ft["in_stance"][sel, k]
            edges = np.flatnonzero(np.diff(np.concatenate([[0], st.astype(int), [0]])))
            spans = [(t[a], t[min(b, len(t)) - 1] - t[a]) for a, b in zip(edges[::2], edges[1::2])]
            ax.broken_barh(spans, (k - 0.4, 0.8), color="k")
        ax.set_yticks(range(len(ft["names"])))
        ax.set_yticklabels(ft["names"])
        ax.set_xlabel("time [s] (black: stance)")
        ax.set_title("Gait phase diagram")
        _save(fig, out_dir, "gait_phases.png", files)
    # Attitude error against the ground truth.
    if "attitude" in r.series:
        ae = r.series["attitude"]
        fig, ax = plt.subplots(figsize=(8, 3.0))
        for ax_name in ("roll", "pitch", "yaw"):
            ax.plot(ae["t"], np.degrees(ae[ax_name]), lw=0.8, label=ax_name)
        ax.set_xlabel("time [s]")
        ax.set_ylabel("error [deg]")
        ax.legend(fontsize=8)
        ax.set_title("/imu/data attitude error against /sim/ground_truth")
        _save(fig, out_dir, "attitude_error.png", files)
    else:
        missing["plot attitude_error.png"] = "needs /imu/data and /sim/ground_truth"
    return files, missing


def _fmt(v):
    if v is None:
        return "&mdash;"
    if isinstance(v, float):
        return "%.4g" % v if math.isfinite(v) else str(v)
    return html.escape(str(v))


def write_html(out, path):
    m = out["metrics"]
    rows = "\n".join("<tr><td>%s</td><td>%s</td><td>%s</td></tr>" % (
        html.escape(k), _fmt(m[k]), html.escape(out["sources"].get(k, out["unavailable"].get(k, ""))))
        for k in sorted(m))
    un = "\n".join("<li><b>%s</b>: %s</li>" % (html.escape(k), html.escape(v)) for k, v in sorted(
        out["unavailable"].items()))
    imgs = "\n".join('<figure><img src="%s" alt="%s"></figure>' % (html.escape(p), html.escape(p))
                     for p in out["plots"])
    info = out.get("info") or {}
    w = out["window"]
    doc = """<!DOCTYPE html>
<html><head><meta charset="utf-8"><title>Trial report: {bag}</title>
<style>body{{font-family:sans-serif;margin:1em;max-width:1100px}} table{{border-collapse:collapse}}
td{{border:1px solid #ccc;padding:2px 6px;font-size:90%}} img{{max-width:100%}} figure{{margin:0.5em 0}}</style>
</head><body>
<h1>Trial report</h1>
<p>Bag <code>{bag}</code>, {dur:.2f} s; window {t0:.3f}&ndash;{t1:.3f} s ({wsrc}); gait period {period:.3f} s.<br>
git {git}; launch: <code>{args}</code></p>
<h2>Metrics</h2><table><tr><td><b>metric</b></td><td><b>value</b></td><td><b>source / reason</b></td></tr>
{rows}</table>
<h2>Not available</h2><ul>{un}</ul>
<h2>Topics missing from the bag</h2><p>{tm}</p>
<h2>Plots</h2>{imgs}
<p>Warnings: {warn}</p>
</body></html>
""".format(bag=html.escape(out["bag"]["path"]), dur=out["bag"]["duration"] or 0.0, t0=w["t0"], t1=w["t1"],
           wsrc=html.escape(w["source"]), period=out["gait_period"], git=html.escape(str(info.get("git", "unknown"))),
           args=html.escape(str(info.get("launch_args", ""))), rows=rows, un=un,
           tm=html.escape(", ".join(out["topics_missing"]) or "none"), imgs=imgs,
           warn=html.escape("; ".join(out["warnings"]) or "none"))
    with open(path, "w") as f:
        f.write(doc)
