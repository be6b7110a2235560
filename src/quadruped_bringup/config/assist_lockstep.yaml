# Overrides of assist.yaml for the simulator in lockstep (sim.launch assist:=true lockstep:=true, loaded by
# launch/assist.launch after assist.yaml): the whole force chain in the lockstep, so that a trial is
# reproducible bit for bit (quadruped_assist README, "Stamped command path").
force_follower:
  command_delay: 0.02       # [s] the stamped command applies 20 ms (6 control periods at 300 Hz) after its
                            #     force sample. Must exceed the load cell's sample interval (80 Hz: up to 13.2 ms
                            #     on the 3.3 ms step grid) + one period, so that the stream always covers the next
                            #     cycle and gait_node's hold (below) is always answered
  follow_gait_period: false # /gait/state reaches the follower outside the lockstep, not in step with the force
                            #     samples: which sample saw which period (speed tracking moves it while walking;
                            #     the follower keeps it across a /sim/reset) would depend on delivery order.
                            #     gait.yaml's period is gait_period's, 0.5 s
command_mux:
  stamped: true             # follower input on assist/cmd_vel_stamped, output on cmd_vel_stamped only
gait_node:
  lockstep_cmd_gap: 0.1     # [s] gait_node holds a cycle (bound lockstep_imu_wait) while the stamped command
                            #     stream is at most this far behind it: the follower and mux are inside the
                            #     lockstep (0.02 s of delay alone left 1.3 % of the commands late on a loaded
                            #     2-core machine)
