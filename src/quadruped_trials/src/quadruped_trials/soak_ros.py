"""ROS side of the soak trial (scripts/soak, launch/soak.launch): see scripts/soak for the parameters."""
import json
import sys
import time
import xmlrpc.client

import rosgraph
import rospy
from std_msgs.msg import Bool

from quadruped_gait.trial import TrialDriver, TrialError
from quadruped_trials import soak


def rss_bytes(pid):
    """Resident set size of a process [bytes], or None if it is gone."""
    try:
        with open("/proc/%d/status" % pid) as f:
            for line in f:
                if line.startswith("VmRSS:"):
                    return int(line.split()[1]) * 1024
    except OSError:
        return None
    return None


class Soak:
    def __init__(self):
        self.me = rospy.get_name()
        self.driver = TrialDriver(wall_timeout=float(rospy.get_param("~wall_timeout", 120.0)))
        self.fallen_at = None
        self.t_reset_done = None
        rospy.Subscriber("sim/fallen", Bool, self.on_fallen, queue_size=10)

    def on_fallen(self, msg):
        now = self.driver.now()
        # The latched state of before the reset arrives first: count only what the new timeline reports.
        if msg.data and self.t_reset_done is not None and now is not None and now >= self.t_reset_done:
            self.fallen_at = self.fallen_at if self.fallen_at is not None else now

    def node_pids(self):
        """{node name: pid} of every node on the master but this one."""
        master = rosgraph.Master(self.me)
        pub, sub, srv = master.getSystemState()
        names = sorted({n for _, nodes in pub + sub + srv for n in nodes} - {self.me})
        pids = {}
        for name in names:
            try:
                code, _, pid = xmlrpc.client.ServerProxy(master.lookupNode(name)).getPid(self.me)
                if code == 1:
                    pids[name] = pid
            except Exception:  # a node that ends while we ask (e.g. a rostest helper) is not ours to soak
                continue
        return pids

    def run(self):
        duration = float(rospy.get_param("~duration", 1800.0))
        seed = int(rospy.get_param("~seed", 1))
        warmup = float(rospy.get_param("~warmup", 60.0))
        period = float(rospy.get_param("~memory_period", 5.0))
        start = float(rospy.get_param("~start", 3.0))
        max_growth = float(rospy.get_param("~max_growth_mb", 2.0)) * 1e6
        max_fraction = float(rospy.get_param("~max_growth_fraction", 0.05))
        profile = soak.make_profile(seed, duration)
        d = self.driver
        d.wait_for_stack()
        pids = self.node_pids()
        wall0 = time.monotonic()
        end = d.start_trial([seg[:4] for seg in profile], start)
        self.t_reset_done = 0.2
        before = self.driver.fallbacks_at(1.0, "before the profile")
        memory = {name: [] for name in pids}
        restarts = {}
        t = start
        while t <= end:
            d.wait_until(t)
            for name, pid in pids.items():
                rss = rss_bytes(pid)
                if rss is None:
                    restarts.setdefault(name, "process %d gone at t = %.1f s" % (pid, t))
                else:
                    memory[name].append((t - start, rss))
            if self.fallen_at is not None:
                break
            t += period
        after_pids = self.node_pids()
        for name, pid in pids.items():
            if name not in after_pids:
                restarts.setdefault(name, "no longer on the master")
            elif after_pids[name] != pid:
                restarts.setdefault(name, "restarted (pid %d, then %d)" % (pid, after_pids[name]))
        d.wait_until(end + 1.0)
        after = self.driver.fallbacks_at(end + 1.0, "after the profile")
        report = {
            "seed": seed, "duration": duration, "warmup": warmup, "segments": len(profile),
            "fallen": self.fallen_at is not None, "fallen_at": self.fallen_at, "restarts": restarts,
            "memory": memory, "fallbacks": {k: (before.get(k, 0), v) for k, v in after.items()},
            "wall_time": time.monotonic() - wall0, "nodes": sorted(pids),
        }
        report["problems"] = soak.verdict(report, max_growth, max_fraction)
        for name, samples in sorted(memory.items()):
            g = soak.memory_growth(samples, warmup)
            if g:
                rospy.loginfo("soak: %s: %.1f MB after the warm-up, %.1f MB at the end", name, g[0] / 1e6, g[1] / 1e6)
        rospy.loginfo("soak: %.0f s of sim time (%d segments, seed %d) in %.0f s wall: %s", duration, len(profile),
                      seed, report["wall_time"], "; ".join(report["problems"]) or "passed")
        path = rospy.get_param("~report", "")
        if path:
            with open(path, "w") as f:
                json.dump(report, f, indent=1)
        return report


def main():
    rospy.init_node("soak")
    try:
        report = Soak().run()
    except TrialError as e:
        rospy.logerr("soak: %s", e)
        sys.exit(2)
    sys.exit(1 if report["problems"] else 0)

