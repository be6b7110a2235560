#!/usr/bin/env python3
"""Benchmark helper: real-time factor of sim_node from its diagnostics (sim time vs wall time of
arrival), over a number of wall seconds. Prints median, min and max of the per-report factor and the
overall factor, plus missed lockstep deadlines and the CPU time of the process that runs the simulator.
Usage: measure_rtf.py [seconds [node]]; node: the ROS node whose process is timed (default /sim_node; with
nodelets the manager, e.g. /quadruped_manager, which runs sim, gait, ik and the attitude filter)."""
import os
import statistics
import sys
import time
import xmlrpc.client

import rosgraph
import rospy
from diagnostic_msgs.msg import DiagnosticArray

samples = []


def on_diag(msg):
    for s in msg.status:
        if "simulator" in s.name:
            values = {kv.key: kv.value for kv in s.values}
            samples.append((time.time(), float(values["sim time [s]"]), int(values["missed deadlines"]),
                            values["controller connected"]))


def cpu_seconds(pid):
    """utime + stime of a process [s] (Linux /proc)."""
    with open("/proc/%d/stat" % pid) as f:
        fields = f.read().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def node_pid(node):
    uri = rosgraph.Master("/measure_rtf").lookupNode(node)
    return xmlrpc.client.ServerProxy(uri).getPid("/measure_rtf")[2]


def main():
    argv = rospy.myargv()
    seconds = float(argv[1]) if len(argv) > 1 else 20.0
    node = argv[2] if len(argv) > 2 else "/sim_node"
    rospy.init_node("measure_rtf")
    rospy.Subscriber("/diagnostics", DiagnosticArray, on_diag, queue_size=100)
    time.sleep(3.0)  # let everything connect
    pid = node_pid(node)
    cpu0 = cpu_seconds(pid)
    del samples[:]
    end = time.time() + seconds
    while time.time() < end and not rospy.is_shutdown():
        time.sleep(0.1)
    if len(samples) < 3:
        print("measure_rtf: too few diagnostics reports (%d)" % len(samples))
        sys.exit(1)
    rtf = [(b[1] - a[1]) / (b[0] - a[0]) for a, b in zip(samples, samples[1:]) if b[0] > a[0] and b[1] > a[1]]
    overall = (samples[-1][1] - samples[0][1]) / (samples[-1][0] - samples[0][0])
    cpu = cpu_seconds(pid) - cpu0
    print("measure_rtf: %d reports over %.1f s wall: RTF overall %.2f, per report median %.2f min %.2f max %.2f; "
          "missed deadlines %d; controller connected: %s; %s process CPU %.1f s = %.2f sim s per CPU s"
          % (len(samples), samples[-1][0] - samples[0][0], overall, statistics.median(rtf), min(rtf), max(rtf),
             samples[-1][2] - samples[0][2], samples[-1][3], node, cpu, (samples[-1][1] - samples[0][1]) / cpu))


if __name__ == "__main__":
    main()
