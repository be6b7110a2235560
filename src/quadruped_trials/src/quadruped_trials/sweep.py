"""Parameter sweeps of simulated trials on Dask (see the package README for the spec format).

Each trial is a Dask task that runs trial.run() (its own master, port, ROS_HOME, wall-clock limit). Rows are
kept per trial under OUT/rows/<key>.json, the key hashing the trial's parameters and the git revision, so a
sweep started again skips what is done. The table (OUT/results.csv) and summary plots are rebuilt at the end."""
import copy
import csv
import itertools
import json
import math
import os
import random
import sys
import time
import traceback

import yaml

from . import metadata, trial


class SpecError(ValueError):
    pass


def load_spec(path):
    with open(path) as f:
        spec = yaml.safe_load(f)
    if not isinstance(spec, dict):
        raise SpecError("%s: a sweep spec is a YAML dictionary" % path)
    unknown = set(spec) - {"name", "base", "grid", "random", "repeat", "time_limit", "workers", "summary",
                           "description"}
    if unknown:
        raise SpecError("%s: unknown keys %s" % (path, sorted(unknown)))
    if "grid" not in spec and "random" not in spec:
        raise SpecError("%s: needs `grid` or `random`" % path)
    return spec


def _substitute(value, variables):
    """'${name}' (a whole string) in a value -> that variable's value, recursively through lists and dicts."""
    if isinstance(value, str) and value.startswith("${") and value.endswith("}"):
        name = value[2:-1]
        if name not in variables:
            raise SpecError("variable %s is not defined by the spec" % name)
        return variables[name]
    if isinstance(value, list):
        return [_substitute(v, variables) for v in value]
    if isinstance(value, dict):
        return {k: _substitute(v, variables) for k, v in value.items()}
    return value


def _sample(dist, rng):
    if not isinstance(dist, dict) or len(dist) != 1:
        raise SpecError("a random parameter is {uniform: [lo, hi]}, {log_uniform: [lo, hi]}, {integer: [lo, hi]} "
                        "or {choice: [...]}: got %r" % (dist,))
    kind, arg = next(iter(dist.items()))
    if kind == "uniform":
        return rng.uniform(float(arg[0]), float(arg[1]))
    if kind == "log_uniform":
        return math.exp(rng.uniform(math.log(float(arg[0])), math.log(float(arg[1]))))
    if kind == "integer":
        return rng.randint(int(arg[0]), int(arg[1]))
    if kind == "choice":
        return rng.choice(list(arg))
    raise SpecError("unknown distribution %s" % kind)


def expand(spec):
    """The list of trials of a spec: each a dict of parameters (ROS parameters by absolute name, and the
    trial's variables: profile, settle, stand_time, gait, drive, nodelet, and the spec's own ${variables})."""
    base = dict(spec.get("base") or {})
    combos = []
    if "grid" in spec:
        grid = spec["grid"] or {}
        names = list(grid)
        for n in names:
            if not isinstance(grid[n], list) or not grid[n]:
                raise SpecError("grid %s: a non-empty list of values" % n)
        for values in itertools.product(*(grid[n] for n in names)):
            combos.append(dict(zip(names, values)))
    if "random" in spec:
        r = spec["random"]
        rng = random.Random(r.get("seed", 0))
        for _ in range(int(r.get("n", 10))):
            combos.append({k: _sample(d, rng) for k, d in (r.get("params") or {}).items()})
    trials = []
    for rep in range(int(spec.get("repeat", 1))):
        for c in combos:
            p = copy.deepcopy(base)
            p.update(c)
            if int(spec.get("repeat", 1)) > 1:
                p["repeat"] = rep
            variables = {k: v for k, v in p.items() if "/" not in k}
            p = {k: _substitute(v, variables) for k, v in p.items()}
            trials.append(p)
    return trials


def ros_params(params):
    """The ROS parameters of a trial: the names with a '/'; the others are the trial's variables."""
    return {k: v for k, v in params.items() if "/" in k}


def trial_params(params):
    out = {k: v for k, v in params.items() if k in trial.SPECIAL}
    out.update(ros_params(params))
    return out


def run_task(params, out_dir, time_limit, plots):
    """The Dask task: one trial; never raises (a failure is a row)."""
    try:
        row = trial.run(trial_params(params), out_dir, time_limit=time_limit, plots=plots)
    except Exception as e:  # noqa: BLE001 -- a failed trial is a row with its reason, and the sweep goes on
        row = {"status": "failed", "error": "%s: %s" % (type(e).__name__, e), "traceback": traceback.format_exc(),
               "out_dir": out_dir, "log": os.path.join(out_dir, "launch.log")}
    row["params"] = params
    return row


def _flat(row):
    out = {"key": row.get("key"), "status": row.get("status"), "wall_time": row.get("wall_time"),
           "error": row.get("error", ""), "warning": row.get("warning", ""), "log": row.get("log")}
    for k, v in sorted((row.get("params") or {}).items()):
        out["param:" + k] = json.dumps(v) if isinstance(v, (list, dict)) else v
    live = (row.get("live") or {}).get("live") or {}
    for k in ("forward", "lateral", "yaw_rate"):
        if k in live:
            out["live:" + k] = live[k]
    for k, v in sorted((row.get("metrics") or {}).items()):
        out[k] = v
    return out


def write_table(rows, path):
    flat = [_flat(r) for r in rows]
    cols = []
    for f in flat:
        for k in f:
            if k not in cols:
                cols.append(k)
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=cols)
        w.writeheader()
        for r in flat:
            w.writerow(r)
    return flat


def _value(row, name):
    if name in (row.get("params") or {}):
        return row["params"][name]
    return (row.get("metrics") or {}).get(name)


def summarise(spec, rows, out_dir):
    """Summary tables and plots of spec['summary']: `best` (the highest value of `over` whose |metric| <= tol,
    per combination of `by`) and `plot` (metric against x, one line per value of `group`)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    ok = [r for r in rows if r.get("status") == "ok" and r.get("metrics")]
    written = []
    for i, s in enumerate(spec.get("summary") or []):
        kind = s.get("type")
        name = s.get("name", "summary_%d" % i)
        if kind == "best":
            by, over, metric, tol = s["by"], s["over"], s["metric"], float(s["tol"])
            table = {}
            for r in ok:
                key = tuple(_value(r, b) for b in by)
                m, o = _value(r, metric), _value(r, over)
                table.setdefault(key, None)
                if m is not None and o is not None and abs(m) <= tol:
                    table[key] = o if table[key] is None else max(table[key], o)
            path = os.path.join(out_dir, name + ".csv")
            with open(path, "w", newline="") as f:
                w = csv.writer(f)
                w.writerow(list(by) + ["best " + over])
                for key in sorted(table, key=lambda k: tuple(str(x) for x in k)):
                    w.writerow(list(key) + [table[key]])
            written.append(path)
            if len(by) == 2 and table:
                xs = sorted({k[0] for k in table})
                ys = sorted({k[1] for k in table})
                import numpy as np
                z = np.full((len(ys), len(xs)), np.nan)
                for (x, y), v in table.items():
                    if v is not None:
                        z[ys.index(y), xs.index(x)] = v
                fig, ax = plt.subplots(figsize=(6, 4))
                im = ax.imshow(z, origin="lower", aspect="auto", cmap="viridis")
                ax.set_xticks(range(len(xs)))
                ax.set_xticklabels([str(x) for x in xs])
                ax.set_yticks(range(len(ys)))
                ax.set_yticklabels([str(y) for y in ys])
                ax.set_xlabel(by[0])
                ax.set_ylabel(by[1])
                for (yi, xi), v in np.ndenumerate(z):
                    ax.text(xi, yi, "-" if not np.isfinite(v) else "%.3g" % v, ha="center", va="center", color="w")
                fig.colorbar(im, label="highest %s with |%s| <= %g" % (over, metric, tol))
                fig.tight_layout()
                p = os.path.join(out_dir, name + ".png")
                fig.savefig(p, dpi=90)
                plt.close(fig)
                written.append(p)
        elif kind == "plot":
            x, metric, group = s["x"], s["metric"], s.get("group")
            lines = {}
            for r in ok:
                g = _value(r, group) if group else ""
                xv, mv = _value(r, x), _value(r, metric)
                if xv is not None and mv is not None:
                    lines.setdefault(json.dumps(g, default=str), []).append((xv, mv))
            fig, ax = plt.subplots(figsize=(6, 4))
            for g, pts in sorted(lines.items()):
                pts.sort(key=lambda p: p[0])
                ax.plot([p[0] for p in pts], [p[1] for p in pts], "o-", label="%s = %s" % (group, g) if group else None)
            ax.set_xlabel(x)
            ax.set_ylabel(metric)
            if group:
                ax.legend(fontsize=8)
            fig.tight_layout()
            p = os.path.join(out_dir, name + ".png")
            fig.savefig(p, dpi=90)
            plt.close(fig)
            written.append(p)
        else:
            raise SpecError("summary %s: type is best or plot" % name)
    return written


def _progress(done, total, failed, start, n_run, stream):
    elapsed = time.monotonic() - start
    left = total - done
    eta = (elapsed / n_run * left) if n_run else float("nan")
    stream.write("sweep: %d/%d trials done, %d failed, %.0f s elapsed, about %s left\n" % (
        done, total, failed, elapsed, ("%.0f s" % eta) if math.isfinite(eta) else "?"))
    stream.flush()


def run_sweep(spec, out_dir, scheduler=None, workers=None, time_limit=None, retry_failed=False, plots=False,
              stream=sys.stderr):
    """Run (or resume) a sweep; returns the rows of every trial of the spec (table and summary written)."""
    rows = run_trials(expand(spec), out_dir, scheduler=scheduler, workers=workers or spec.get("workers", 2),
                      time_limit=float(time_limit or spec.get("time_limit", 300.0)), retry_failed=retry_failed,
                      plots=plots, stream=stream)
    summarise(spec, rows, os.path.abspath(out_dir))
    return rows


def run_trials(trials, out_dir, scheduler=None, workers=2, time_limit=300.0, retry_failed=False, plots=False,
               stream=sys.stderr):
    """Run (or resume) a list of trials on Dask; writes OUT/rows/<key>.json and OUT/results.csv."""
    from dask.distributed import Client, LocalCluster, as_completed
    os.makedirs(os.path.join(out_dir, "rows"), exist_ok=True)
    out_dir = os.path.abspath(out_dir)
    revision = metadata.git_revision()["revision"]
    limit = float(time_limit)
    keys = [trial.trial_key(p, revision) for p in trials]
    rows, todo = {}, []
    for key, p in zip(keys, trials):
        path = os.path.join(out_dir, "rows", key + ".json")
        if os.path.exists(path):
            with open(path) as f:
                row = json.load(f)
            if row.get("status") == "ok" or not retry_failed:
                rows[key] = row
                continue
        todo.append((key, p))
    total = len(trials)
    stream.write("sweep: %d trials, %d done before, %d to run (git %s)\n" % (total, len(rows), len(todo),
                                                                             revision[:12]))
    failed = sum(1 for r in rows.values() if r.get("status") != "ok")
    if todo:
        cluster = None
        if scheduler:
            client = Client(scheduler)
        else:
            cluster = LocalCluster(n_workers=int(workers), threads_per_worker=1, processes=True,
                                   dashboard_address=None, silence_logs=40)
            client = Client(cluster)
        start = time.monotonic()
        try:
            futures = {}
            for key, p in todo:
                # A trial's own time_limit variable overrides the sweep's.
                f = client.submit(run_task, p, os.path.join(out_dir, "trials", key),
                                  float(p.get("time_limit", limit)), plots, key=key, pure=False)
                futures[f] = (key, p)
            n_run = 0
            for f in as_completed(futures):
                key, p = futures[f]
                try:
                    row = f.result()
                except Exception as e:  # noqa: BLE001 -- the worker died: the trial is a failed row
                    row = {"status": "failed", "error": "task: %s: %s" % (type(e).__name__, e), "params": p}
                row["key"] = key
                row["git"] = revision
                with open(os.path.join(out_dir, "rows", key + ".json"), "w") as fo:
                    json.dump(row, fo, indent=2, default=str)
                rows[key] = row
                n_run += 1
                failed += row.get("status") != "ok"
                _progress(len(rows), total, failed, start, n_run, stream)
        finally:
            client.close()
            if cluster is not None:
                cluster.close()
    ordered = [rows[k] for k in keys if k in rows]
    write_table(ordered, os.path.join(out_dir, "results.csv"))
    return ordered
