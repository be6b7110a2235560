# sim_node overrides of sim_step_down_2cm.test: a 2 cm step down across the path, 0.3 m ahead of base_link's start.
terrain:
  type: step
  step_height: -0.02  # [m]
  step_x: 0.3         # [m] edge
