# quadruped_sim/sim_node parameters (loaded into the node's private namespace by sim.launch).
# Initial joint angles come from quadruped_description/config/nominal_stance.yaml (~initial/joints).
# Units SI, angles in rad. sim_node requires every key below except joint_names (the values are written here
# only); the simulator core's config structs (quadruped_sim/simulator.h) document the same meanings.

# Order of /joint_states (and of the simulator's joints). Optional: without it, the URDF's order of movable joints.
joint_names: [fr_hip_roll, fr_hip_pitch, fr_knee, fl_hip_roll, fl_hip_pitch, fl_knee,
              br_hip_roll, br_hip_pitch, br_knee, bl_hip_roll, bl_hip_pitch, bl_knee]

# --- timing (docs/architecture.md, Control cycle) ---
lockstep: true            # wait for the /joint_commands stamped like each /joint_states (only while a publisher exists)
lockstep_timeout: 0.5     # [s, wall clock] give up waiting for a command (counted as a missed deadline)
real_time_factor: 1.0     # sim seconds per wall second, upper bound in both modes; <= 0: as fast as possible
ground_truth_rate: 0.0    # [Hz, sim time] /sim/ground_truth rate, on whole control steps; 0: every step (303 Hz)
world_frame: world        # frame_id of /sim/ground_truth
base_frame: base_link     # child_frame_id of /sim/ground_truth

physics:
  control_period: 0.0033  # [s] one control cycle: /joint_states period (Table 1 dt)
  substeps: 2             # ODE steps per control cycle (2 x 1.65 ms; quickstep wants 3 x 1.1 ms)
  gravity: 9.80665        # [m/s^2]
  # direct: dWorldStep (exact LCP, 100x closer to a converged solve than 50 quickstep iterations at the
  # same CPU cost, no jitter at rest); quickstep: dWorldQuickStep (iterative, below). See quadruped_sim README.
  solver: direct
  iterations: 50          # quickstep iterations (docs/architecture.md, Simulator); unused by the direct solver
  sor: 1.3                # quickstep successive over-relaxation factor [-]
  erp: 0.2                # joint error reduction parameter [-]
  cfm: 1.0e-9             # joint constraint force mixing [-]
  seed: 1                 # dRandSetSeed and sensor noise seed: same seed, same trial

contact:
  mu: 1.0                 # Coulomb friction coefficient foot/ground [-] (dContactApprox1)
  erp: 0.2                # contact error reduction parameter [-]
  cfm: 1.0e-5             # contact constraint force mixing [-] (softness)
  max_correcting_vel: 1.0 # [m/s] ODE contact max correcting velocity (Gazebo's 100 launches the robot)
  surface_layer: 0.001    # [m] allowed penetration before contacts push back

# --- XM430-W210-R position servos; torque and speed limits default to the URDF <limit> ---
servo:
  # [1/s] velocity command per rad of position error. Position P gain 800 gives PWM = 800/128 per pulse;
  # full PWM (885) at 141.6 pulses = 0.217 rad, i.e. the no-load speed 8.06 rad/s at 0.217 rad: 8.06/0.217 = 37.
  position_gain: 37.0
  back_emf_damping: -1.0  # [N m s/rad] motor torque-speed slope (stall / no-load = 0.37); < 0: URDF <dynamics damping>; 0: rigid
  max_torque: -1.0        # [N m] stall torque; < 0: URDF <limit effort> (3.0)
  max_velocity: -1.0      # [rad/s] no-load speed; < 0: URDF <limit velocity> (8.06)
  latency: 0.0033         # [s] command to motor (about one bus cycle)
  position_resolution: 4096   # [steps/turn] quantisation of /joint_states position; 0: none
  velocity_resolution: 0.02398 # [rad/s] /joint_states velocity unit (0.229 rpm); 0: none
  velocity_feedforward: false  # add /joint_commands velocity[] to the servo's velocity command
  # /joint_states effort like Present Current: rounded to 2.69 mA units through the 1.304 N m/A torque constant
  # (3.51 mN m steps), as the real servo reports it. Off by default (no change of the default behaviour): with it
  # the leg odometry trials move by at most 0.0001 in the drift ratio (quadruped_sim README "Effort like Present
  # Current"); test/current_quantised.yaml turns it on.
  current_quantisation: false
  current_noise_std: 0.0       # [current units, 2.69 mA] white noise before rounding (needs current_quantisation)

# --- MPU-9250 in imu_link (REP-145: /imu/data_raw has no orientation) ---
imu:
  frame: imu_link
  gyro_noise_density: 1.745e-4     # [rad/s/sqrt(Hz)] 0.01 deg/s/sqrt(Hz)
  accel_noise_density: 2.943e-3    # [m/s^2/sqrt(Hz)] 300 ug/sqrt(Hz)
  gyro_bias_random_walk: 1.0e-5    # [rad/s^2/sqrt(Hz)] gyro bias drift
  accel_bias_random_walk: 1.0e-4   # [m/s^3/sqrt(Hz)] accelerometer bias drift
  # Offsets drawn at start (and reset), per axis: what calibrate_imu leaves. Its gyro bias comes from 30 s at
  # rest, but the MPU-9250 zero-rate offset moves 0.024 deg/s per K: a few K since calibration leave about
  # 0.1 deg/s. Its 6-pose accelerometer fit leaves about 5 mg. Uncalibrated: up to 5 deg/s (0.087 rad/s), 60 mg.
  gyro_bias_initial_std: 0.002     # [rad/s] residual zero-rate offset (0.11 deg/s)
  accel_bias_initial_std: 0.05     # [m/s^2] residual accelerometer offset (5 mg)
  filter_delay: 0.0039             # [s] DLPF group delay (92 Hz setting): the samples lag the motion by this much
  # Stamp each sample one group delay before the physics step it is published at, as mpu9250_node does
  # (its stamp_subtract_filter_delay), rounded to whole control periods; false: stamp at the physics step.
  stamp_subtract_filter_delay: true
  mag_field: [0.0, 3.0e-5, -3.5e-5] # [T] Earth field in world (ENU: east, north, up), mid-latitude Japan
  mag_noise_std: 6.0e-7            # [T] magnetometer white noise per sample (AK8963: 0.6 uT/LSB)
  mag_rate: 100.0                  # [Hz] AK8963 continuous mode 2; /imu/mag publishes each new sample

# --- one-axis load cell at the handle (HX711), force along +x of loadcell_link ---
loadcell:
  frame: loadcell_link
  rate: 80.0              # [Hz] HX711 output data rate (80 or 10); /loadcell/force publishes each new sample
  noise_std: 0.05         # [N] white noise per sample (force x and force y)
  torque_noise_std: 0.005 # [N m] white noise per sample (torque z)

# --- the worker's hand on the handle ---
human:
  mode: "off"             # off | constant | walker
  constant_force: 10.0    # [N] push along loadcell_link +x (constant mode)
  stiffness: 300.0        # [N/m] arm spring, hand point to handle (walker)
  damping: 30.0           # [N s/m] arm damper (walker)
  max_force: 80.0         # [N] the worker never pushes harder
  profile: constant       # walker speed profile: constant | steps | ramp
  start_time: 1.0         # [s] the walker starts walking
  speed: 0.15             # [m/s] constant speed, or the final speed of the ramp
  ramp_time: 5.0          # [s] duration of the ramp
  step_times: []          # [s] steps profile: the speed changes to step_speeds[i] at step_times[i]
  step_speeds: []         # [m/s]
  grip_stiffness: 5.0     # [N m/rad] rotational grip about the vertical: hand heading to handle heading
  grip_damping: 0.5       # [N m s/rad] rotational grip damping
  max_torque: 10.0        # [N m] the grip never twists harder
  path: straight          # walker path: straight (the initial handle heading) | arc
  turn_distance: 0.5      # [m] arc path: distance walked straight before the arc
  turn_radius: 1.0        # [m] arc path: radius of the arc
  turn_angle: 1.5707963268  # [rad] arc path: angle of the arc, > 0 turns left (counter-clockwise), 90 deg
  button_release_time: -1.0  # [s] the worker releases the handle button (/loadcell/button false) and halts,
                             #     the hand staying on the handle; < 0: never

# --- what the robot carries: a uniform box rigidly on the trunk ---
payload:
  mass: 0.0               # [kg] 0: no payload
  offset: [0.0, 0.0, 0.0]   # [m] box centre in base_link (the trials set it)
  size: [0.10, 0.10, 0.05]  # [m] box edge lengths (its inertia)

# --- ground ---
terrain:
  type: flat              # flat | slope | bumps | csv | step
  slope_angle: 0.0        # [rad] slope: ground rises along world +x
  size_x: 6.0             # [m] bumps: heightfield extent along x, centred on the origin
  size_y: 6.0             # [m] bumps: extent along y
  resolution: 0.02        # [m] heightfield sample spacing (bumps and csv)
  amplitude: 0.02         # [m] bumps: heights uniform in [0, amplitude] on the bump lattice
  wavelength: 0.3         # [m] bumps: lattice spacing (bump size)
  seed: 1                 # bumps: random seed
  csv_file: ""            # csv: heights [m], one row per y sample (first row at -y), columns along x
  step_height: 0.02       # [m] step: ground height for x >= step_x (0 before); < 0 is a step down; non-zero, |h| <= 0.5
  step_x: 0.5             # [m] step: the straight edge is the line x = step_x, across the whole width

# --- initial state (also restored by /sim/reset) ---
initial:
  x: 0.0                  # [m] base_link in world
  y: 0.0                  # [m]
  yaw: 0.0                # [rad]
  height: 0.15            # [m] base_link above the highest ground point under the feet (h of Table 1)
  drop: 0.0               # [m] released this much higher (drop tests)
  fix_base: false         # weld base_link to the world (robot on a stand)

fall_tilt: 1.0471975512   # [rad] tilt beyond which the robot counts as fallen (60 deg); trunk contact also counts
