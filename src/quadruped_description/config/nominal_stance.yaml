# Nominal stance of quadruped.urdf [rad]: body (base_link) 0.15 m above flat ground, every foot-sphere
# centre directly below its hip pitch axis at z = -0.14 m in base_link (sphere radius 0.01 m).
# hip_pitch = +/-acos(0.07 / 0.10), knee = -/+2 acos(0.07 / 0.10); knees point inwards (X configuration).
# Loaded by display.launch (as joint_state_publisher's "zeros") and by the simulator (initial targets).
fr_hip_roll: 0.0
fr_hip_pitch: 0.795399
fr_knee: -1.590798
fl_hip_roll: 0.0
fl_hip_pitch: 0.795399
fl_knee: -1.590798
br_hip_roll: 0.0
br_hip_pitch: -0.795399
br_knee: 1.590798
bl_hip_roll: 0.0
bl_hip_pitch: -0.795399
bl_knee: 1.590798
