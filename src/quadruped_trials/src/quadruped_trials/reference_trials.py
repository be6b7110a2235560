"""The sweep test's trials and metrics (shared by test/test_sweep_local.py and bench/measure_spread)."""

SPEC = {
    "name": "test_sweep",
    "time_limit": 300,
    "workers": 2,
    "base": {"settle": 1.0, "stand_time": 0.5, "profile": [[3.0, "${cmd_vx}", 0.0, 0.0]]},
    "grid": {"cmd_vx": [0.10, 0.15], "gait_node/period": [0.4, 0.5]},
    "summary": [{"name": "best", "type": "best", "by": ["gait_node/period"], "over": "cmd_vx",
                 "metric": "speed_error_rel", "tol": 0.5},
                {"name": "speed", "type": "plot", "x": "cmd_vx", "metric": "mean_speed", "group": "gait_node/period"}],
}
# The metrics the sweep test and bench/measure_spread print. A trial is the same trial every run (the trial
# driver holds the simulator across the reset and the schedule), so the sweep test requires every metric of a
# sweep row to equal the same trial run alone; before, these needed tolerances of 0.006 m/s, 0.004 m/s,
# 0.007 rad/s and 0.07 deg (3 sqrt(2) times the spread measured over 5 runs).
METRICS = ("mean_speed", "mean_lateral_speed", "mean_yaw_rate", "heading_rms_deg")
