# gait_node overrides of the posture trials: posture and sway control on (the other posture/* values: gait.yaml).
posture:
  enable: true
