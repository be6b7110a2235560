"""Python side of quadruped_gait: the trial driver helper (quadruped_gait.trial)."""
