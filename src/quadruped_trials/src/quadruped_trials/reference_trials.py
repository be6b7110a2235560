"""The sweep test's trials and tolerances (shared by test/test_sweep_local.py and bench/measure_spread)."""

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
# Allowed |sweep - alone| per metric, from the run-to-run spread of these trials measured by bench/measure_spread
# (5 runs of each trial alone, 2 shared cores at load 6-9): the largest per-trial standard deviation sigma over
# the 4 trials (mean_speed 0.00132 m/s, mean_lateral_speed 0.00085 m/s, mean_yaw_rate 0.00158 rad/s,
# heading_rms_deg 0.0161 deg) gives the 3-sigma bound of the difference of two independent runs, 3 sqrt(2) sigma,
# rounded up. (The largest max - min of 5 runs, 0.0038, 0.0023, 0.0044, 0.049, underestimates it: a first
# tolerance of that size failed once by 0.0010 rad/s on mean_yaw_rate with the sweep's two trials at once.)
TOLERANCE = {"mean_speed": 0.006, "mean_lateral_speed": 0.004, "mean_yaw_rate": 0.007, "heading_rms_deg": 0.07}
