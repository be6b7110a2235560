# Settings of the bridge in the rostests, loaded over quadruped_bringup/config/loadcell.yaml.
silence_reopen: 30.0   # [s] the tests pause the stream between cases; a reopen would drop their frames
calibration:
  scale: 0.0005        # [N/count]
  offset: 1000.0       # [counts]
  sign: -1             # [-]
