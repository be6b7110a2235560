"""What record.launch saves beside a bag: the parameter server, the git revision, the launch arguments."""
import os
import socket
import subprocess
import time


def git_revision(path=None):
    """{'revision', 'branch', 'dirty'} of the checkout holding `path` (default: this package), or unknown."""
    path = path or os.path.dirname(os.path.abspath(__file__))
    out = {"revision": "unknown", "branch": "unknown", "dirty": None}
    try:
        out["revision"] = subprocess.check_output(["git", "-C", path, "rev-parse", "HEAD"], stderr=subprocess.DEVNULL,
                                                  text=True, timeout=10).strip()
        out["branch"] = subprocess.check_output(["git", "-C", path, "rev-parse", "--abbrev-ref", "HEAD"],
                                                stderr=subprocess.DEVNULL, text=True, timeout=10).strip()
        status = subprocess.check_output(["git", "-C", path, "status", "--porcelain", "--untracked-files=no"],
                                         stderr=subprocess.DEVNULL, text=True, timeout=10)
        out["dirty"] = bool(status.strip())
    except (OSError, subprocess.SubprocessError):
        pass
    return out


def roslaunch_command_lines(master_uri):
    """Command lines of the roslaunch processes of this machine that talk to `master_uri` (the trial's
    launch arguments). Processes whose environment cannot be read are skipped."""
    import psutil
    lines = []
    for p in psutil.process_iter(["cmdline"]):
        try:
            cmd = p.info["cmdline"] or []
            if not any(os.path.basename(c) == "roslaunch" for c in cmd[:2]):
                continue
            env = p.environ()
            uri = env.get("ROS_MASTER_URI", "http://localhost:11311")
            if _same_master(uri, master_uri):
                lines.append(" ".join(cmd))
        except (psutil.Error, OSError):
            continue
    return sorted(lines)


def _same_master(a, b):
    def norm(u):
        u = u.rstrip("/").replace("http://", "")
        host, _, port = u.partition(":")
        if host in ("localhost", "127.0.0.1", socket.gethostname()):
            host = "localhost"
        return host, port
    return norm(a) == norm(b)


def info(master_uri, launch_args, prefix):
    return {"git": git_revision(), "launch_args": launch_args, "roslaunch": roslaunch_command_lines(master_uri),
            "host": socket.gethostname(), "ros_master_uri": master_uri, "prefix": os.path.abspath(prefix),
            "wall_time": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())}
