<?xml version="1.0"?>
<!--
  Transport-assist quadruped (Ito et al., "Basic Study for Transportation Assistance on Rough Terrain
  with a Quadruped Robot"). Plain URDF: Debian ships no xacro.

  The paper gives only the overall size (0.25 x 0.20 x 0.20 m at the nominal stance), the mass (3.1 kg)
  and the servos (12 x DYNAMIXEL XM430-W210-R). Link lengths are ours and live only in this file:
  thigh 0.10 m, shank 0.10 m, foot sphere radius 0.01 m; hips at x = +/-0.09 m, y = +/-0.06 m, with a
  0.03 m lateral offset from the roll to the pitch axis. Knees point inwards ("X" configuration: front
  knees backwards, hind knees forwards) so that the legs stay inside the 0.25 m length.

  Nominal stance (body height h = 0.15 m above flat ground): every foot sphere centre directly below
  its hip pitch axis at z = -0.14 m in base_link, i.e. foot at (+/-0.09, +/-0.09, -0.14);
  front legs hip_pitch = +0.7954, knee = -1.5908; hind legs hip_pitch = -0.7954, knee = +1.5908 [rad].

  Joint limits: XM430-W210-R at 12 V: stall torque 3.0 N m, no-load speed 77 rpm = 8.06 rad/s.
  <dynamics damping> is the servo's back-EMF damping (N m s/rad) used by the simulator's servo model.
-->
<robot name="quadruped">
  <material name="body"><color rgba="0.25 0.35 0.55 1"/></material>
  <material name="servo"><color rgba="0.15 0.15 0.15 1"/></material>
  <material name="link"><color rgba="0.75 0.75 0.78 1"/></material>
  <material name="foot"><color rgba="0.9 0.4 0.1 1"/></material>

  <link name="base_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="2.1"/>
      <inertia ixx="4.2700e-03" ixy="0" ixz="0" iyy="1.2688e-02" iyz="0" izz="1.3458e-02"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.25 0.12 0.1"/></geometry>
      <material name="body"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.25 0.12 0.1"/></geometry>
    </collision>
  </link>
  <link name="imu_link"/>
  <joint name="imu_joint" type="fixed">
    <parent link="base_link"/>
    <child link="imu_link"/>
    <origin xyz="0 0 0.03" rpy="0 0 0"/>
  </joint>
  <!-- One-axis load cell at the rear handle; +x of this frame is the push direction (forward). -->
  <link name="loadcell_link"/>
  <joint name="loadcell_joint" type="fixed">
    <parent link="base_link"/>
    <child link="loadcell_link"/>
    <origin xyz="-0.125 0 0.03" rpy="0 0 0"/>
  </joint>

  <!-- ===================== leg fr ===================== -->
  <joint name="fr_hip_roll" type="revolute">
    <parent link="base_link"/>
    <child link="fr_hip"/>
    <origin xyz="0.09 -0.06 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.6" upper="0.6" effort="3.0" velocity="8.06"/>
    <dynamics damping="0.37" friction="0.0"/>
  </joint>
  <link name="fr_hip">
    <inertial>
      <origin xyz="0 -0.015 0" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="1.5000e-05" ixy="0" ixz="0" iyy="2.0833e-05" iyz="0" izz="2.0833e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 -0.015 0" rpy="0 0 0"/>
      <geometry><box size="0.04 0.03 0.03"/></geometry>
      <material name="servo"/>
    </visual>
  </link>
  <joint name="fr_hip_pitch" type="revolute">
    <parent link="fr_hip"/>
    <child link="fr_thigh"/>
    <origin xyz="0 -0.03 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.6" upper="1.6" effort="3.0" velocity="8.06"/>
    <dynamics damping="0.37" friction="0.0"/>
  </joint>
  <link name="fr_thigh">
    <inertial>
      <origin xyz="0 0 -0.04" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="8.6667e-05" ixy="0" ixz="0" iyy="8.6667e-05" iyz="0" izz="6.6667e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.05" rpy="0 0 0"/>
      <geometry><box size="0.02 0.02 0.1"/></geometry>
      <material name="servo"/>
    </visual>
  </link>
  <joint name="fr_knee" type="revolute">
    <parent link="fr_thigh"/>
    <child link="fr_shank"/>
    <origin xyz="0 0 -0.1" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.6" upper="0.0" effort="3.0" velocity="8.06"/>
    <dynamics damping="0.37" friction="0.0"/>
  </joint>
  <link name="fr_shank">
    <inertial>
      <origin xyz="0 0 -0.05" rpy="0 0 0"/>
      <mass value="0.04"/>
      <inertia ixx="3.4083e-05" ixy="0" ixz="0" iyy="3.4083e-05" iyz="0" izz="1.5000e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.05" rpy="0 0 0"/>
      <geometry><box size="0.015 0.015 0.1"/></geometry>
      <material name="link"/>
    </visual>
  </link>
  <joint name="fr_foot_joint" type="fixed">
    <parent link="fr_shank"/>
    <child link="fr_foot"/>
    <origin xyz="0 0 -0.1" rpy="0 0 0"/>
  </joint>
  <link name="fr_foot">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="4.0000e-07" ixy="0" ixz="0" iyy="4.0000e-07" iyz="0" izz="4.0000e-07"/>
    </inertial>
    <visual>
      <geometry><sphere radius="0.01"/></geometry>
      <material name="foot"/>
    </visual>
    <collision>
      <geometry><sphere radius="0.01"/></geometry>
    </collision>
  </link>

  <!-- ===================== leg fl ===================== -->
  <joint name="fl_hip_roll" type="revolute">
    <parent link="base_link"/>
    <child link="fl_hip"/>
    <origin xyz="0.09 0.06 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.6" upper="0.6" effort="3.0" velocity="8.06"/>
    <dynamics damping="0.37" friction="0.0"/>
  </joint>
  <link name="fl_hip">
    <inertial>
      <origin xyz="0 0.015 0" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="1.5000e-05" ixy="0" ixz="0" iyy="2.0833e-05" iyz="0" izz="2.0833e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0.015 0" rpy="0 0 0"/>
      <geometry><box size="0.04 0.03 0.03"/></geometry>
      <material name="servo"/>
    </visual>
  </link>
  <joint name="fl_hip_pitch" type="revolute">
    <parent link="fl_hip"/>
    <child link="fl_thigh"/>
    <origin xyz="0 0.03 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.6" upper="1.6" effort="3.0" velocity="8.06"/>
    <dynamics damping="0.37" friction="0.0"/>
  </joint>
  <link name="fl_thigh">
    <inertial>
      <origin xyz="0 0 -0.04" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="8.6667e-05" ixy="0" ixz="0" iyy="8.6667e-05" iyz="0" izz="6.6667e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.05" rpy="0 0 0"/>
      <geometry><box size="0.02 0.02 0.1"/></geometry>
      <material name="servo"/>
    </visual>
  </link>
  <joint name="fl_knee" type="revolute">
    <parent link="fl_thigh"/>
    <child link="fl_shank"/>
    <origin xyz="0 0 -0.1" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.6" upper="0.0" effort="3.0" velocity="8.06"/>
    <dynamics damping="0.37" friction="0.0"/>
  </joint>
  <link name="fl_shank">
    <inertial>
      <origin xyz="0 0 -0.05" rpy="0 0 0"/>
      <mass value="0.04"/>
      <inertia ixx="3.4083e-05" ixy="0" ixz="0" iyy="3.4083e-05" iyz="0" izz="1.5000e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.05" rpy="0 0 0"/>
      <geometry><box size="0.015 0.015 0.1"/></geometry>
      <material name="link"/>
    </visual>
  </link>
  <joint name="fl_foot_joint" type="fixed">
    <parent link="fl_shank"/>
    <child link="fl_foot"/>
    <origin xyz="0 0 -0.1" rpy="0 0 0"/>
  </joint>
  <link name="fl_foot">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="4.0000e-07" ixy="0" ixz="0" iyy="4.0000e-07" iyz="0" izz="4.0000e-07"/>
    </inertial>
    <visual>
      <geometry><sphere radius="0.01"/></geometry>
      <material name="foot"/>
    </visual>
    <collision>
      <geometry><sphere radius="0.01"/></geometry>
    </collision>
  </link>

  <!-- ===================== leg br ===================== -->
  <joint name="br_hip_roll" type="revolute">
    <parent link="base_link"/>
    <child link="br_hip"/>
    <origin xyz="-0.09 -0.06 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.6" upper="0.6" effort="3.0" velocity="8.06"/>
    <dynamics damping="0.37" friction="0.0"/>
  </joint>
  <link name="br_hip">
    <inertial>
      <origin xyz="0 -0.015 0" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="1.5000e-05" ixy="0" ixz="0" iyy="2.0833e-05" iyz="0" izz="2.0833e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 -0.015 0" rpy="0 0 0"/>
      <geometry><box size="0.04 0.03 0.03"/></geometry>
      <material name="servo"/>
    </visual>
  </link>
  <joint name="br_hip_pitch" type="revolute">
    <parent link="br_hip"/>
    <child link="br_thigh"/>
    <origin xyz="0 -0.03 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.6" upper="1.6" effort="3.0" velocity="8.06"/>
    <dynamics damping="0.37" friction="0.0"/>
  </joint>
  <link name="br_thigh">
    <inertial>
      <origin xyz="0 0 -0.04" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="8.6667e-05" ixy="0" ixz="0" iyy="8.6667e-05" iyz="0" izz="6.6667e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.05" rpy="0 0 0"/>
      <geometry><box size="0.02 0.02 0.1"/></geometry>
      <material name="servo"/>
    </visual>
  </link>
  <joint name="br_knee" type="revolute">
    <parent link="br_thigh"/>
    <child link="br_shank"/>
    <origin xyz="0 0 -0.1" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0.0" upper="2.6" effort="3.0" velocity="8.06"/>
    <dynamics damping="0.37" friction="0.0"/>
  </joint>
  <link name="br_shank">
    <inertial>
      <origin xyz="0 0 -0.05" rpy="0 0 0"/>
      <mass value="0.04"/>
      <inertia ixx="3.4083e-05" ixy="0" ixz="0" iyy="3.4083e-05" iyz="0" izz="1.5000e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.05" rpy="0 0 0"/>
      <geometry><box size="0.015 0.015 0.1"/></geometry>
      <material name="link"/>
    </visual>
  </link>
  <joint name="br_foot_joint" type="fixed">
    <parent link="br_shank"/>
    <child link="br_foot"/>
    <origin xyz="0 0 -0.1" rpy="0 0 0"/>
  </joint>
  <link name="br_foot">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="4.0000e-07" ixy="0" ixz="0" iyy="4.0000e-07" iyz="0" izz="4.0000e-07"/>
    </inertial>
    <visual>
      <geometry><sphere radius="0.01"/></geometry>
      <material name="foot"/>
    </visual>
    <collision>
      <geometry><sphere radius="0.01"/></geometry>
    </collision>
  </link>

  <!-- ===================== leg bl ===================== -->
  <joint name="bl_hip_roll" type="revolute">
    <parent link="base_link"/>
    <child link="bl_hip"/>
    <origin xyz="-0.09 0.06 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.6" upper="0.6" effort="3.0" velocity="8.06"/>
    <dynamics damping="0.37" friction="0.0"/>
  </joint>
  <link name="bl_hip">
    <inertial>
      <origin xyz="0 0.015 0" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="1.5000e-05" ixy="0" ixz="0" iyy="2.0833e-05" iyz="0" izz="2.0833e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0.015 0" rpy="0 0 0"/>
      <geometry><box size="0.04 0.03 0.03"/></geometry>
      <material name="servo"/>
    </visual>
  </link>
  <joint name="bl_hip_pitch" type="revolute">
    <parent link="bl_hip"/>
    <child link="bl_thigh"/>
    <origin xyz="0 0.03 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.6" upper="1.6" effort="3.0" velocity="8.06"/>
    <dynamics damping="0.37" friction="0.0"/>
  </joint>
  <link name="bl_thigh">
    <inertial>
      <origin xyz="0 0 -0.04" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="8.6667e-05" ixy="0" ixz="0" iyy="8.6667e-05" iyz="0" izz="6.6667e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.05" rpy="0 0 0"/>
      <geometry><box size="0.02 0.02 0.1"/></geometry>
      <material name="servo"/>
    </visual>
  </link>
  <joint name="bl_knee" type="revolute">
    <parent link="bl_thigh"/>
    <child link="bl_shank"/>
    <origin xyz="0 0 -0.1" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0.0" upper="2.6" effort="3.0" velocity="8.06"/>
    <dynamics damping="0.37" friction="0.0"/>
  </joint>
  <link name="bl_shank">
    <inertial>
      <origin xyz="0 0 -0.05" rpy="0 0 0"/>
      <mass value="0.04"/>
      <inertia ixx="3.4083e-05" ixy="0" ixz="0" iyy="3.4083e-05" iyz="0" izz="1.5000e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.05" rpy="0 0 0"/>
      <geometry><box size="0.015 0.015 0.1"/></geometry>
      <material name="link"/>
    </visual>
  </link>
  <joint name="bl_foot_joint" type="fixed">
    <parent link="bl_shank"/>
    <child link="bl_foot"/>
    <origin xyz="0 0 -0.1" rpy="0 0 0"/>
  </joint>
  <link name="bl_foot">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="4.0000e-07" ixy="0" ixz="0" iyy="4.0000e-07" iyz="0" izz="4.0000e-07"/>
    </inertial>
    <visual>
      <geometry><sphere radius="0.01"/></geometry>
      <material name="foot"/>
    </visual>
    <collision>
      <geometry><sphere radius="0.01"/></geometry>
    </collision>
  </link>
</robot>

