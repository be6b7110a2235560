"""The git revision of the code a trial runs (a sweep row's key; record.launch's record_metadata saves it too)."""
import os
import subprocess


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
