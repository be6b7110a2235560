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
# Allowed |sweep - alone| per metric: the run-to-run spread of these trials alone, measured by
# bench/measure_spread (5 runs of each trial, one at a time, 2 shared cores at load 6-9): the largest max - min
# over the 4 trials (mean_speed 0.0038 m/s, mean_lateral_speed 0.0023 m/s, mean_yaw_rate 0.0044 rad/s,
# heading_rms_deg 0.049 deg), rounded up to one significant digit. The largest over the trials stands for each
# trial's own (5 runs give a noisy range; the 4 trials' ranges are alike).
TOLERANCE = {"mean_speed": 0.004, "mean_lateral_speed": 0.003, "mean_yaw_rate": 0.005, "heading_rms_deg": 0.05}
