# sim_node overrides: /joint_states effort as the XM430's Present Current (2.69 mA units, no noise). Used to
# measure the leg odometry trials with the effort model (quadruped_sim README "Effort like Present Current").
servo:
  current_quantisation: true
