# gait_node overrides of the step trials: touchdown detection on (thresholds of gait.yaml).
touchdown:
  enable: true
