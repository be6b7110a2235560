# sim_node overrides of sim_step_up_2cm.test: a 2 cm step up across the path, 0.3 m ahead of base_link's start.
terrain:
  type: step
  step_height: 0.02   # [m]
  step_x: 0.3         # [m] edge; the front feet reach it about 2 s into the walk
