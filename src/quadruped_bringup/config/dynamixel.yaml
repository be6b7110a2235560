# dynamixel_node / quadruped_dynamixel/DynamixelNodelet (private parameters): the 12 XM430-W210 servos on one
# Protocol 2.0 bus. Required here: port, baud, rate and the mapping; every other value below is also the node's
# built-in default (DriverConfig / BusOptions in quadruped_dynamixel).

# Bus
port: /dev/ttyDXL           # serial device; udev/99-quadruped-dynamixel.rules makes this link for the U2D2/FTDI [-]
baud: 3000000               # [bit/s] XM430 rates 57600..4500000; 300 Hz needs >= 3 Mbps (docs/architecture.md, Hardware)
rate: 300.0                 # [Hz] control loop (one Sync Read + one Sync Write per cycle); runs slower if the bus cannot
low_latency: true           # ask the serial driver for ASYNC_LOW_LATENCY [-]
fast_sync_read: true        # Fast Sync Read (one reply packet, firmware >= 45) instead of Sync Read [-]
retries: 1                  # re-asks of lost or corrupted replies within the same cycle [-]
latency: 0.001              # [s] USB-serial latency allowance in every reply timeout (FTDI latency timer 1 ms)
timeout_margin: 0.0005      # [s] added to every reply timeout (scheduling jitter)
startup_retry_period: 2.0   # [s] start-up (port, ping, model check) is retried this often until it succeeds

# Servos
model_number: 1030          # XM430-W210; a servo of another model stops the start-up [-]
position_p_gain: 800        # Position P/I/D gains written at start-up (XM430 units; factory 800/0/0) [-]
position_i_gain: 0
position_d_gain: 0
startup_velocity: 0.5       # [rad/s] profile velocity of the move from the present pose to the first command
startup_tolerance: 0.03     # [rad] the first command counts as reached when every joint is this close
startup_timeout_margin: 2.0 # [s] walking starts anyway after distance / startup_velocity + this

# Safety
lost_after_cycles: 10       # consecutive cycles without a reply before a servo is lost (an error) [-]
lost_servo_stop: hold       # on a lost servo: hold (torque on, goal = present) or torque_off [-]
estop_stop: torque_off      # on /estop true: hold for estop_hold_time, then hold on or torque_off [-]
estop_hold_time: 0.5        # [s]
status_period: 0.5          # [s] Bulk Read of supply voltage and temperature
min_voltage: 10.5           # [V] below: /gait/sit_down, then torque off (XM430 range 9.5-14.8 V, 12 V nominal)
max_temperature: 70.0       # [deg C] above: likewise (servo's own limit 80 deg C)
sit_down_time: 2.0          # [s] from the sit-down request to torque off (gait's sit_down_duration is 1.5 s)
sit_down_service: /gait/sit_down  # std_srvs/Trigger called on a power fault [-]

# Joint -> servo: ID on the bus, direction (+1: joint angle grows with the servo position) and zero_offset [rad]
# (joint angle when the servo is at its centre, 2048). Written by dynamixel_calibrate; IDs by dynamixel_setup.
mapping:
  fr_hip_roll:  {id: 1,  direction: 1, zero_offset: 0.0}
  fr_hip_pitch: {id: 2,  direction: 1, zero_offset: 0.0}
  fr_knee:      {id: 3,  direction: 1, zero_offset: 0.0}
  fl_hip_roll:  {id: 4,  direction: 1, zero_offset: 0.0}
  fl_hip_pitch: {id: 5,  direction: 1, zero_offset: 0.0}
  fl_knee:      {id: 6,  direction: 1, zero_offset: 0.0}
  br_hip_roll:  {id: 7,  direction: 1, zero_offset: 0.0}
  br_hip_pitch: {id: 8,  direction: 1, zero_offset: 0.0}
  br_knee:      {id: 9,  direction: 1, zero_offset: 0.0}
  bl_hip_roll:  {id: 10, direction: 1, zero_offset: 0.0}
  bl_hip_pitch: {id: 11, direction: 1, zero_offset: 0.0}
  bl_knee:      {id: 12, direction: 1, zero_offset: 0.0}
