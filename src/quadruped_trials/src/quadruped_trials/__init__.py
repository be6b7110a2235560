"""Trials of the quadruped: bag analysis, attitude replay, trial runner and sweeps."""
