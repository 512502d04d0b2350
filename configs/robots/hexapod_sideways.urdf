<?xml version="1.0"?>
<!-- A 2.74 kg hexapod whose legs extend along +-y, femur and tibia about x. Written by tools/make_sample_robots.py. -->
<robot name="sample_hexapod_sideways">
  <link name="base">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="1.6"/>
      <inertia ixx="0.00294666666667" ixy="0" ixz="0" iyy="0.0123333333333" iyz="0" izz="0.0146133333333"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0"/>
      <geometry><box size="0.3 0.14 0.05"/></geometry>
    </collision>
  </link>
  <link name="l_front_coxa">
    <inertial>
      <origin xyz="0 0.0225 0"/>
      <mass value="0.05"/>
      <inertia ixx="9.6875e-06" ixy="0" ixz="0" iyy="2.5e-06" iyz="0" izz="9.6875e-06"/>
    </inertial>
  </link>
  <joint name="l_front_coxa_joint" type="revolute">
    <parent link="base"/>
    <child link="l_front_coxa"/>
    <origin xyz="0.11 0.07 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.9" upper="0.9" effort="4" velocity="6"/>
    <dynamics damping="0.01"/>
  </joint>
  <link name="l_front_femur">
    <inertial>
      <origin xyz="0 0.045 0"/>
      <mass value="0.08"/>
      <inertia ixx="5.6e-05" ixy="0" ixz="0" iyy="4e-06" iyz="0" izz="5.6e-05"/>
    </inertial>
  </link>
  <joint name="l_front_femur_joint" type="revolute">
    <parent link="l_front_coxa"/>
    <child link="l_front_femur"/>
    <origin xyz="0 0.045 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.6" upper="1.6" effort="4" velocity="6"/>
    <dynamics damping="0.01"/>
  </joint>
  <link name="l_front_tibia">
    <inertial>
      <origin xyz="0 0.065 0"/>
      <mass value="0.06"/>
      <inertia ixx="8.546e-05" ixy="0" ixz="0" iyy="1.92e-06" iyz="0" izz="8.546e-05"/>
    </inertial>
    <collision>
      <origin xyz="0 0.13 0"/>
      <geometry><sphere radius="0.012"/></geometry>
    </collision>
  </link>
  <joint name="l_front_tibia_joint" type="revolute">
    <parent link="l_front_femur"/>
    <child link="l_front_tibia"/>
    <origin xyz="0 0.09 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-2.8" upper="0" effort="4" velocity="6"/>
    <dynamics damping="0.01"/>
  </joint>
  <link name="l_middle_coxa">
    <inertial>
      <origin xyz="0 0.0225 0"/>
      <mass value="0.05"/>
      <inertia ixx="9.6875e-06" ixy="0" ixz="0" iyy="2.5e-06" iyz="0" izz="9.6875e-06"/>
    </inertial>
  </link>
  <joint name="l_middle_coxa_joint" type="revolute">
    <parent link="base"/>
    <child link="l_middle_coxa"/>
    <origin xyz="0 0.07 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.9" upper="0.9" effort="4" velocity="6"/>
    <dynamics damping="0.01"/>
  </joint>
  <link name="l_middle_femur">
    <inertial>
      <origin xyz="0 0.045 0"/>
      <mass value="0.08"/>
      <inertia ixx="5.6e-05" ixy="0" ixz="0" iyy="4e-06" iyz="0" izz="5.6e-05"/>
    </inertial>
  </link>
  <joint name="l_middle_femur_joint" type="revolute">
    <parent link="l_middle_coxa"/>
    <child link="l_middle_femur"/>
    <origin xyz="0 0.045 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.6" upper="1.6" effort="4" velocity="6"/>
    <dynamics damping="0.01"/>
  </joint>
  <link name="l_middle_tibia">
    <inertial>
      <origin xyz="0 0.065 0"/>
      <mass value="0.06"/>
      <inertia ixx="8.546e-05" ixy="0" ixz="0" iyy="1.92e-06" iyz="0" izz="8.546e-05"/>
    </inertial>
    <collision>
      <origin xyz="0 0.13 0"/>
      <geometry><sphere radius="0.012"/></geometry>
    </collision>
  </link>
  <joint name="l_middle_tibia_joint" type="revolute">
    <parent link="l_middle_femur"/>
    <child link="l_middle_tibia"/>
    <origin xyz="0 0.09 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-2.8" upper="0" effort="4" velocity="6"/>
    <dynamics damping="0.01"/>
  </joint>
  <link name="l_rear_coxa">
    <inertial>
      <origin xyz="0 0.0225 0"/>
      <mass value="0.05"/>
      <inertia ixx="9.6875e-06" ixy="0" ixz="0" iyy="2.5e-06" iyz="0" izz="9.6875e-06"/>
    </inertial>
  </link>
  <joint name="l_rear_coxa_joint" type="revolute">
    <parent link="base"/>
    <child link="l_rear_coxa"/>
    <origin xyz="-0.11 0.07 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.9" upper="0.9" effort="4" velocity="6"/>
    <dynamics damping="0.01"/>
  </joint>
  <link name="l_rear_femur">
    <inertial>
      <origin xyz="0 0.045 0"/>
      <mass value="0.08"/>
      <inertia ixx="5.6e-05" ixy="0" ixz="0" iyy="4e-06" iyz="0" izz="5.6e-05"/>
    </inertial>
  </link>
  <joint name="l_rear_femur_joint" type="revolute">
    <parent link="l_rear_coxa"/>
    <child link="l_rear_femur"/>
    <origin xyz="0 0.045 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.6" upper="1.6" effort="4" velocity="6"/>
    <dynamics damping="0.01"/>
  </joint>
  <link name="l_rear_tibia">
    <inertial>
      <origin xyz="0 0.065 0"/>
      <mass value="0.06"/>
      <inertia ixx="8.546e-05" ixy="0" ixz="0" iyy="1.92e-06" iyz="0" izz="8.546e-05"/>
    </inertial>
    <collision>
      <origin xyz="0 0.13 0"/>
      <geometry><sphere radius="0.012"/></geometry>
    </collision>
  </link>
  <joint name="l_rear_tibia_joint" type="revolute">
    <parent link="l_rear_femur"/>
    <child link="l_rear_tibia"/>
    <origin xyz="0 0.09 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-2.8" upper="0" effort="4" velocity="6"/>
    <dynamics damping="0.01"/>
  </joint>
  <link name="r_front_coxa">
    <inertial>
      <origin xyz="0 -0.0225 0"/>
      <mass value="0.05"/>
      <inertia ixx="9.6875e-06" ixy="0" ixz="0" iyy="2.5e-06" iyz="0" izz="9.6875e-06"/>
    </inertial>
  </link>
  <joint name="r_front_coxa_joint" type="revolute">
    <parent link="base"/>
    <child link="r_front_coxa"/>
    <origin xyz="0.11 -0.07 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.9" upper="0.9" effort="4" velocity="6"/>
    <dynamics damping="0.01"/>
  </joint>
  <link name="r_front_femur">
    <inertial>
      <origin xyz="0 -0.045 0"/>
      <mass value="0.08"/>
      <inertia ixx="5.6e-05" ixy="0" ixz="0" iyy="4e-06" iyz="0" izz="5.6e-05"/>
    </inertial>
  </link>
  <joint name="r_front_femur_joint" type="revolute">
    <parent link="r_front_coxa"/>
    <child link="r_front_femur"/>
    <origin xyz="0 -0.045 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.6" upper="1.6" effort="4" velocity="6"/>
    <dynamics damping="0.01"/>
  </joint>
  <link name="r_front_tibia">
    <inertial>
      <origin xyz="0 -0.065 0"/>
      <mass value="0.06"/>
      <inertia ixx="8.546e-05" ixy="0" ixz="0" iyy="1.92e-06" iyz="0" izz="8.546e-05"/>
    </inertial>
    <collision>
      <origin xyz="0 -0.13 0"/>
      <geometry><sphere radius="0.012"/></geometry>
    </collision>
  </link>
  <joint name="r_front_tibia_joint" type="revolute">
    <parent link="r_front_femur"/>
    <child link="r_front_tibia"/>
    <origin xyz="0 -0.09 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="2.8" effort="4" velocity="6"/>
    <dynamics damping="0.01"/>
  </joint>
  <link name="r_middle_coxa">
    <inertial>
      <origin xyz="0 -0.0225 0"/>
      <mass value="0.05"/>
      <inertia ixx="9.6875e-06" ixy="0" ixz="0" iyy="2.5e-06" iyz="0" izz="9.6875e-06"/>
    </inertial>
  </link>
  <joint name="r_middle_coxa_joint" type="revolute">
    <parent link="base"/>
    <child link="r_middle_coxa"/>
    <origin xyz="0 -0.07 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.9" upper="0.9" effort="4" velocity="6"/>
    <dynamics damping="0.01"/>
  </joint>
  <link name="r_middle_femur">
    <inertial>
      <origin xyz="0 -0.045 0"/>
      <mass value="0.08"/>
      <inertia ixx="5.6e-05" ixy="0" ixz="0" iyy="4e-06" iyz="0" izz="5.6e-05"/>
    </inertial>
  </link>
  <joint name="r_middle_femur_joint" type="revolute">
    <parent link="r_middle_coxa"/>
    <child link="r_middle_femur"/>
    <origin xyz="0 -0.045 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.6" upper="1.6" effort="4" velocity="6"/>
    <dynamics damping="0.01"/>
  </joint>
  <link name="r_middle_tibia">
    <inertial>
      <origin xyz="0 -0.065 0"/>
      <mass value="0.06"/>
      <inertia ixx="8.546e-05" ixy="0" ixz="0" iyy="1.92e-06" iyz="0" izz="8.546e-05"/>
    </inertial>
    <collision>
      <origin xyz="0 -0.13 0"/>
      <geometry><sphere radius="0.012"/></geometry>
    </collision>
  </link>
  <joint name="r_middle_tibia_joint" type="revolute">
    <parent link="r_middle_femur"/>
    <child link="r_middle_tibia"/>
    <origin xyz="0 -0.09 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="2.8" effort="4" velocity="6"/>
    <dynamics damping="0.01"/>
  </joint>
  <link name="r_rear_coxa">
    <inertial>
      <origin xyz="0 -0.0225 0"/>
      <mass value="0.05"/>
      <inertia ixx="9.6875e-06" ixy="0" ixz="0" iyy="2.5e-06" iyz="0" izz="9.6875e-06"/>
    </inertial>
  </link>
  <joint name="r_rear_coxa_joint" type="revolute">
    <parent link="base"/>
    <child link="r_rear_coxa"/>
    <origin xyz="-0.11 -0.07 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.9" upper="0.9" effort="4" velocity="6"/>
    <dynamics damping="0.01"/>
  </joint>
  <link name="r_rear_femur">
    <inertial>
      <origin xyz="0 -0.045 0"/>
      <mass value="0.08"/>
      <inertia ixx="5.6e-05" ixy="0" ixz="0" iyy="4e-06" iyz="0" izz="5.6e-05"/>
    </inertial>
  </link>
  <joint name="r_rear_femur_joint" type="revolute">
    <parent link="r_rear_coxa"/>
    <child link="r_rear_femur"/>
    <origin xyz="0 -0.045 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.6" upper="1.6" effort="4" velocity="6"/>
    <dynamics damping="0.01"/>
  </joint>
  <link name="r_rear_tibia">
    <inertial>
      <origin xyz="0 -0.065 0"/>
      <mass value="0.06"/>
      <inertia ixx="8.546e-05" ixy="0" ixz="0" iyy="1.92e-06" iyz="0" izz="8.546e-05"/>
    </inertial>
    <collision>
      <origin xyz="0 -0.13 0"/>
      <geometry><sphere radius="0.012"/></geometry>
    </collision>
  </link>
  <joint name="r_rear_tibia_joint" type="revolute">
    <parent link="r_rear_femur"/>
    <child link="r_rear_tibia"/>
    <origin xyz="0 -0.09 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="2.8" effort="4" velocity="6"/>
    <dynamics damping="0.01"/>
  </joint>
</robot>
