# Overrides of dynamixel.yaml for robot.launch emulate:=true only (loaded after it). The emulated servos answer
# from a thread of sim_node through a pty: on a loaded machine (CI, 2 shared cores) that thread can stall for
# tens of milliseconds, which a real bus never does. The robot itself keeps dynamixel.yaml's values.
timeout_margin: 0.003       # [s] added to every reply timeout (robot: 0.0005)
lost_after_cycles: 90       # consecutive cycles without a reply before a servo is lost: 0.3 s at 300 Hz (robot: 10) [-]
