# sim_node overrides: Present Current units plus 2 units (5.4 mA, 7 mN m) of white noise.
servo:
  current_quantisation: true
  current_noise_std: 2.0
