# Overrides of assist.yaml for the simulator in lockstep (sim.launch assist:=true lockstep:=true, loaded by
# launch/assist.launch after assist.yaml): the whole force chain in the lockstep, so that a trial is
# reproducible bit for bit (quadruped_assist README, "Stamped command path").
force_follower:
  command_delay: 0.02       # [s] the stamped command applies 20 ms (6 control periods at 300 Hz) after its
                            #     force sample: in lockstep the follower and the mux have that much sim time
                            #     to deliver it before its cycle (the load cell runs at 80 Hz: 12.5 ms)
command_mux:
  stamped: true             # follower input on assist/cmd_vel_stamped, output on cmd_vel_stamped only
