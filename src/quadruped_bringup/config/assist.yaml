# Force following and command mux (quadruped_assist). Loaded by launch/assist.launch into the
# namespace of the nodes: the section `force_follower` is that node's private namespace, and
# `command_mux` the mux's. Paper Table 1 values are marked [Table 1]. Defaults match the core's
# config structs (quadruped_assist/include/quadruped_assist/force_follower.h).

force_follower:
  # proportional: eq. (12) exactly, vx = K_f f (the paper's baseline; no filter, dead-band or rate limit)
  # admittance:   M dv/dt + D v = f_eff on force.x, D = 1/K_f (default)
  # planar:       the same on force.x -> vx, force.y -> vy, torque.z -> wz (three-axis handle)
  mode: admittance
  frame: loadcell_link      # expected frame_id of /loadcell/force (axes parallel to base_link); others warn
  require_button: true      # motion only while /loadcell/button is true (dead-man); sim.launch sets false
  sample_period: 0.0125     # [s] nominal force sample period: HX711 at 80 SPS (0.1 at 10 SPS)
  stale_periods: 2.0        # a force older than this many sample periods ramps the command down linearly
  timeout_periods: 3.0      # ... reaching zero at max(min_timeout, timeout_periods * sample_period),
  min_timeout: 0.25         # [s] ... then zero, latched until the force is inside the dead-band
  gait_period: 0.5          # [s] T used by the sway filter until /gait/state reports its period [Table 1]
  follow_gait_period: true  # the sway filter retunes to /gait/state's period (false: gait_period always)
  clock_jump_back: 1.0      # [s] a sample stamped this much before the previous one = clock reset (sim):
                            #     the follower starts over as freshly started (counted: "clock resets")
  command_delay: 0.0        # [s] assist/cmd_vel_stamped carries stamp = force stamp + command_delay, the
                            #     time the gait applies it (a late one at its next cycle). 0 on the robot
                            #     (apply at once); sim.launch assist:=true sets 0.02 (6 control periods
                            #     at 300 Hz, under the 12.5 ms sample period + margin) so that in lockstep
                            #     every command arrives before its cycle: reproducible runs
  timer_rate: 50.0          # [Hz] timer publishing the ramp and zeros while the force is stale or gone
  hold_zero: 0.5            # [s] zeros keep coming this long after the timeout, then the follower is
                            #     silent and the mux hands over to a lower-priority input
  max_yaw_rate: 0.6         # [rad/s] clamp of the merged yaw rate (turn input + planar yaw)

  push:                     # force.x (push along +x of loadcell_link) -> vx
    gain: 0.02              # K_f [m/(s N)] = 1/D, D = 50 N s/m [Table 1]
    mass: 10.0              # M [kg] virtual mass: time constant M K_f = 0.2 s (0: pure damper)
    deadband: 1.0           # [N] subtracted from |f|: f_eff = sign(f) (|f| - deadband)
    hysteresis: 0.5         # [N] engage above deadband + hysteresis, release below deadband
    max_speed: 0.25         # [m/s] forward speed limit (the paper's robot reached ~0.2 m/s)
    allow_reverse: false    # pulling the handle backs the robot up (forward only if false)
    max_reverse_speed: 0.1  # [m/s] reverse speed limit when allow_reverse
    max_accel: 0.5          # [m/s^2] speeding up
    max_decel: 1.0          # [m/s^2] slowing down
    f_max: 50.0             # [N] |force.x| beyond this: stop, latched until ~reset
  lateral:                  # planar only: force.y (+y left) -> vy
    gain: 0.01              # [m/(s N)]
    mass: 20.0              # [kg] time constant 0.2 s
    deadband: 1.5           # [N]
    hysteresis: 0.5         # [N]
    max_speed: 0.1          # [m/s] both directions
    max_accel: 0.3          # [m/s^2]
    max_decel: 0.6          # [m/s^2]
    f_max: 50.0             # [N]
  yaw:                      # planar only: torque.z (counter-clockwise seen from above) -> wz
    gain: 0.2               # [rad/(s N m)]
    mass: 1.0               # [kg m^2] virtual inertia: time constant 0.2 s
    deadband: 0.2           # [N m]
    hysteresis: 0.1         # [N m]
    max_speed: 0.5          # [rad/s] both directions
    max_accel: 1.0          # [rad/s^2]
    max_decel: 2.0          # [rad/s^2]
    f_max: 10.0             # [N m]

  sway_filter:              # on each force axis, at the trot's sway frequency 2/T (T from /gait/state)
    type: notch             # notch | lowpass | none
    q: 1.0                  # notch quality (bandwidth (2/T)/q); low-pass: its Q (0.707 Butterworth)
    lowpass_ratio: 0.5      # low-pass corner = lowpass_ratio * 2/T
    max_fraction: 0.45      # bypassed (reported) when its frequency exceeds this fraction of the sample rate

  turn:                     # /assist/turn (std_msgs/Float64, rad/s): twist grip or joystick axis
    enabled: true           # merged into the follower's yaw rate (only while the follower may move)
    max_rate: 0.5           # [rad/s] clamp
    timeout: 0.5            # [s] an older turn input counts as zero

command_mux:
  idle_rate: 10.0           # [Hz] a zero command at this rate while no input is active or /estop is on
  # stamped: false (robot): inputs are timed on arrival (ROS time), output geometry_msgs/Twist on /cmd_vel.
  # stamped: true (sim.launch assist:=true with lockstep): an input with a stamped_topic is subscribed there
  #   (TwistStamped, timed by its stamp = the time it takes effect); the others (plain Twist, e.g. teleop
  #   from the keyboard) are timed now + twist_delay; the output is TwistStamped on cmd_vel_stamped
  #   carrying the selected command's time (the e-stop zero: now; the idle zero: now + twist_delay) and
  #   nothing goes on /cmd_vel, so the gait applies every command at a defined cycle.
  stamped: false
  twist_delay: 0.02         # [s] stamped mode: timing of plain inputs and idle zeros after now (as the
                            #     follower's command_delay: they arrive before their cycle)
  max_lead: 0.5             # [s] stamped mode: a command timed further after now is rejected; the clock
                            #     going back by more than this is a reset (no old selection survives).
                            #     >= twist_delay; generous for a mux whose /clock lags the stamps
  # Inputs: the highest priority whose newest command is at most `timeout` old wins; priorities must
  # differ. teleop over follower over demo. stamped_topic: used instead of topic in stamped mode.
  inputs:
    - {name: teleop, topic: teleop/cmd_vel, priority: 100, timeout: 0.5}   # keyboard/joystick
    - {name: follower, topic: assist/cmd_vel, stamped_topic: assist/cmd_vel_stamped, priority: 50,
       timeout: 0.3}                                                        # force_follower (80 or 10 Hz)
    - {name: demo, topic: demo/cmd_vel, priority: 10, timeout: 0.5}        # scripted demo (20 Hz)
