<?xml version="1.0"?>
<!-- Written by gaitlab robot export from hexapod.yaml; the stance and servo gains are in the overlay beside it. -->
<robot name="reference_hexapod">
  <link name="body">
    <inertial>
      <origin xyz="0 0 0" rpy="0 -0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0.0035125" ixy="0" ixz="0" iyy="0.0075125000000000001" iyz="0" izz="0.0104"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 -0 0"/>
      <geometry><box size="0.23999999999999999 0.16 0.050000000000000003"/></geometry>
    </collision>
  </link>
  <link name="L1_coxa_link">
    <inertial>
      <origin xyz="0.025000000000000001 0 0" rpy="0 -0 0"/>
      <mass value="0.050000000000000003"/>
      <inertia ixx="2.5000000000000002e-06" ixy="0" ixz="0" iyy="1.1666666666666666e-05" iyz="0" izz="1.1666666666666666e-05"/>
    </inertial>
  </link>
  <joint name="L1_coxa" type="revolute">
    <parent link="body"/>
    <child link="L1_coxa_link"/>
    <origin xyz="0.12 0.080000000000000002 0" rpy="0 -0 0.78539816339744828"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.0471975511965976" upper="1.0471975511965976" effort="4" velocity="6"/>
    <dynamics damping="0.01"/>
  </joint>
  <link name="L1_femur_link">
    <inertial>
      <origin xyz="0.040000000000000001 0 0" rpy="0 -0 0"/>
      <mass value="0.080000000000000002"/>
      <inertia ixx="3.9999999999999998e-06" ixy="0" ixz="0" iyy="4.4666666666666664e-05" iyz="0" izz="4.4666666666666664e-05"/>
    </inertial>
  </link>
  <joint name="L1_femur" type="revolute">
    <parent link="L1_coxa_link"/>
    <child link="L1_femur_link"/>
    <origin xyz="0.050000000000000003 0 0" rpy="0 -0 0"/>
    <axis xyz="-0 -1 -0"/>
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="4" velocity="6"/>
    <dynamics damping="0.01"/>
  </joint>
  <link name="L1_tibia_link">
    <inertial>
      <origin xyz="0.059999999999999998 0 0" rpy="0 -0 0"/>
      <mass value="0.059999999999999998"/>
      <inertia ixx="1.9199999999999998e-06" ixy="0" ixz="0" iyy="7.2960000000000006e-05" iyz="0" izz="7.2960000000000006e-05"/>
    </inertial>
  </link>
  <joint name="L1_tibia" type="revolute">
    <parent link="L1_femur_link"/>
    <child link="L1_tibia_link"/>
    <origin xyz="0.080000000000000002 0 0" rpy="0 -0 0"/>
    <axis xyz="-0 -1 -0"/>
    <limit lower="-2.7925268031909272" upper="0" effort="4" velocity="6"/>
    <dynamics damping="0.01"/>
  </joint>
  <link name="L1_foot">
    <collision>
      <geometry><sphere radius="0.012"/></geometry>
    </collision>
  </link>
  <joint name="L1_foot_fixed" type="fixed">
    <parent link="L1_tibia_link"/>
    <child link="L1_foot"/>
    <origin xyz="0.12 0 0" rpy="0 -0 0"/>
  </joint>
  <link name="L2_coxa_link">
    <inertial>
      <origin xyz="0.025000000000000001 0 0" rpy="0 -0 0"/>
      <mass value="0.050000000000000003"/>
      <inertia ixx="2.5000000000000002e-06" ixy="0" ixz="0" iyy="1.1666666666666666e-05" iyz="0" izz="1.1666666666666666e-05"/>
    </inertial>
  </link>
  <joint name="L2_coxa" type="revolute">
    <parent link="body"/>
    <child link="L2_coxa_link"/>
    <origin xyz="0 0.080000000000000002 0" rpy="0 -0 1.5707963267948966"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.0471975511965976" upper="1.0471975511965976" effort="4" velocity="6"/>
    <dynamics damping="0.01"/>
  </joint>
  <link name="L2_femur_link">
    <inertial>
      <origin xyz="0.040000000000000001 0 0" rpy="0 -0 0"/>
      <mass value="0.080000000000000002"/>
      <inertia ixx="3.9999999999999998e-06" ixy="0" ixz="0" iyy="4.4666666666666664e-05" iyz="0" izz="4.4666666666666664e-05"/>
    </inertial>
  </link>
  <joint name="L2_femur" type="revolute">
    <parent link="L2_coxa_link"/>
    <child link="L2_femur_link"/>
    <origin xyz="0.050000000000000003 0 0" rpy="0 -0 0"/>
    <axis xyz="-0 -1 -0"/>
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="4" velocity="6"/>
    <dynamics damping="0.01"/>
  </joint>
  <link name="L2_tibia_link">
    <inertial>
      <origin xyz="0.059999999999999998 0 0" rpy="0 -0 0"/>
      <mass value="0.059999999999999998"/>
      <inertia ixx="1.9199999999999998e-06" ixy="0" ixz="0" iyy="7.2960000000000006e-05" iyz="0" izz="7.2960000000000006e-05"/>
    </inertial>
  </link>
  <joint name="L2_tibia" type="revolute">
    <parent link="L2_femur_link"/>
    <child link="L2_tibia_link"/>
    <origin xyz="0.080000000000000002 0 0" rpy="0 -0 0"/>
    <axis xyz="-0 -1 -0"/>
    <limit lower="-2.7925268031909272" upper="0" effort="4" velocity="6"/>
    <dynamics damping="0.01"/>
  </joint>
  <link name="L2_foot">
    <collision>
      <geometry><sphere radius="0.012"/></geometry>
    </collision>
  </link>
  <joint name="L2_foot_fixed" type="fixed">
    <parent link="L2_tibia_link"/>
    <child link="L2_foot"/>
    <origin xyz="0.12 0 0" rpy="0 -0 0"/>
  </joint>
  <link name="L3_coxa_link">
    <inertial>
      <origin xyz="0.025000000000000001 0 0" rpy="0 -0 0"/>
      <mass value="0.050000000000000003"/>
      <inertia ixx="2.5000000000000002e-06" ixy="0" ixz="0" iyy="1.1666666666666666e-05" iyz="0" izz="1.1666666666666666e-05"/>
    </inertial>
  </link>
  <joint name="L3_coxa" type="revolute">
    <parent link="body"/>
    <child link="L3_coxa_link"/>
    <origin xyz="-0.12 0.080000000000000002 0" rpy="0 -0 2.3561944901923448"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.0471975511965976" upper="1.0471975511965976" effort="4" velocity="6"/>
    <dynamics damping="0.01"/>
  </joint>
  <link name="L3_femur_link">
    <inertial>
      <origin xyz="0.040000000000000001 0 0" rpy="0 -0 0"/>
      <mass value="0.080000000000000002"/>
      <inertia ixx="3.9999999999999998e-06" ixy="0" ixz="0" iyy="4.4666666666666664e-05" iyz="0" izz="4.4666666666666664e-05"/>
    </inertial>
  </link>
  <joint name="L3_femur" type="revolute">
    <parent link="L3_coxa_link"/>
    <child link="L3_femur_link"/>
    <origin xyz="0.050000000000000003 0 0" rpy="0 -0 0"/>
    <axis xyz="-0 -1 -0"/>
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="4" velocity="6"/>
    <dynamics damping="0.01"/>
  </joint>
  <link name="L3_tibia_link">
    <inertial>
      <origin xyz="0.059999999999999998 0 0" rpy="0 -0 0"/>
      <mass value="0.059999999999999998"/>
      <inertia ixx="1.9199999999999998e-06" ixy="0" ixz="0" iyy="7.2960000000000006e-05" iyz="0" izz="7.2960000000000006e-05"/>
    </inertial>
  </link>
  <joint name="L3_tibia" type="revolute">
    <parent link="L3_femur_link"/>
    <child link="L3_tibia_link"/>
    <origin xyz="0.080000000000000002 0 0" rpy="0 -0 0"/>
    <axis xyz="-0 -1 -0"/>
    <limit lower="-2.7925268031909272" upper="0" effort="4" velocity="6"/>
    <dynamics damping="0.01"/>
  </joint>
  <link name="L3_foot">
    <collision>
      <geometry><sphere radius="0.012"/></geometry>
    </collision>
  </link>
  <joint name="L3_foot_fixed" type="fixed">
    <parent link="L3_tibia_link"/>
    <child link="L3_foot"/>
    <origin xyz="0.12 0 0" rpy="0 -0 0"/>
  </joint>
  <link name="R1_coxa_link">
    <inertial>
      <origin xyz="0.025000000000000001 0 0" rpy="0 -0 0"/>
      <mass value="0.050000000000000003"/>
      <inertia ixx="2.5000000000000002e-06" ixy="0" ixz="0" iyy="1.1666666666666666e-05" iyz="0" izz="1.1666666666666666e-05"/>
    </inertial>
  </link>
  <joint name="R1_coxa" type="revolute">
    <parent link="body"/>
    <child link="R1_coxa_link"/>
    <origin xyz="0.12 -0.080000000000000002 0" rpy="0 -0 -0.78539816339744828"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.0471975511965976" upper="1.0471975511965976" effort="4" velocity="6"/>
    <dynamics damping="0.01"/>
  </joint>
  <link name="R1_femur_link">
    <inertial>
      <origin xyz="0.040000000000000001 0 0" rpy="0 -0 0"/>
      <mass value="0.080000000000000002"/>
      <inertia ixx="3.9999999999999998e-06" ixy="0" ixz="0" iyy="4.4666666666666664e-05" iyz="0" izz="4.4666666666666664e-05"/>
    </inertial>
  </link>
  <joint name="R1_femur" type="revolute">
    <parent link="R1_coxa_link"/>
    <child link="R1_femur_link"/>
    <origin xyz="0.050000000000000003 0 0" rpy="0 -0 0"/>
    <axis xyz="-0 -1 -0"/>
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="4" velocity="6"/>
    <dynamics damping="0.01"/>
  </joint>
  <link name="R1_tibia_link">
    <inertial>
      <origin xyz="0.059999999999999998 0 0" rpy="0 -0 0"/>
      <mass value="0.059999999999999998"/>
      <inertia ixx="1.9199999999999998e-06" ixy="0" ixz="0" iyy="7.2960000000000006e-05" iyz="0" izz="7.2960000000000006e-05"/>
    </inertial>
  </link>
  <joint name="R1_tibia" type="revolute">
    <parent link="R1_femur_link"/>
    <child link="R1_tibia_link"/>
    <origin xyz="0.080000000000000002 0 0" rpy="0 -0 0"/>
    <axis xyz="-0 -1 -0"/>
    <limit lower="-2.7925268031909272" upper="0" effort="4" velocity="6"/>
    <dynamics damping="0.01"/>
  </joint>
  <link name="R1_foot">
    <collision>
      <geometry><sphere radius="0.012"/></geometry>
    </collision>
  </link>
  <joint name="R1_foot_fixed" type="fixed">
    <parent link="R1_tibia_link"/>
    <child link="R1_foot"/>
    <origin xyz="0.12 0 0" rpy="0 -0 0"/>
  </joint>
  <link name="R2_coxa_link">
    <inertial>
      <origin xyz="0.025000000000000001 0 0" rpy="0 -0 0"/>
      <mass value="0.050000000000000003"/>
      <inertia ixx="2.5000000000000002e-06" ixy="0" ixz="0" iyy="1.1666666666666666e-05" iyz="0" izz="1.1666666666666666e-05"/>
    </inertial>
  </link>
  <joint name="R2_coxa" type="revolute">
    <parent link="body"/>
    <child link="R2_coxa_link"/>
    <origin xyz="0 -0.080000000000000002 0" rpy="0 -0 -1.5707963267948966"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.0471975511965976" upper="1.0471975511965976" effort="4" velocity="6"/>
    <dynamics damping="0.01"/>
  </joint>
  <link name="R2_femur_link">
    <inertial>
      <origin xyz="0.040000000000000001 0 0" rpy="0 -0 0"/>
      <mass value="0.080000000000000002"/>
      <inertia ixx="3.9999999999999998e-06" ixy="0" ixz="0" iyy="4.4666666666666664e-05" iyz="0" izz="4.4666666666666664e-05"/>
    </inertial>
  </link>
  <joint name="R2_femur" type="revolute">
    <parent link="R2_coxa_link"/>
    <child link="R2_femur_link"/>
    <origin xyz="0.050000000000000003 0 0" rpy="0 -0 0"/>
    <axis xyz="-0 -1 -0"/>
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="4" velocity="6"/>
    <dynamics damping="0.01"/>
  </joint>
  <link name="R2_tibia_link">
    <inertial>
      <origin xyz="0.059999999999999998 0 0" rpy="0 -0 0"/>
      <mass value="0.059999999999999998"/>
      <inertia ixx="1.9199999999999998e-06" ixy="0" ixz="0" iyy="7.2960000000000006e-05" iyz="0" izz="7.2960000000000006e-05"/>
    </inertial>
  </link>
  <joint name="R2_tibia" type="revolute">
    <parent link="R2_femur_link"/>
    <child link="R2_tibia_link"/>
    <origin xyz="0.080000000000000002 0 0" rpy="0 -0 0"/>
    <axis xyz="-0 -1 -0"/>
    <limit lower="-2.7925268031909272" upper="0" effort="4" velocity="6"/>
    <dynamics damping="0.01"/>
  </joint>
  <link name="R2_foot">
    <collision>
      <geometry><sphere radius="0.012"/></geometry>
    </collision>
  </link>
  <joint name="R2_foot_fixed" type="fixed">
    <parent link="R2_tibia_link"/>
    <child link="R2_foot"/>
    <origin xyz="0.12 0 0" rpy="0 -0 0"/>
  </joint>
  <link name="R3_coxa_link">
    <inertial>
      <origin xyz="0.025000000000000001 0 0" rpy="0 -0 0"/>
      <mass value="0.050000000000000003"/>
      <inertia ixx="2.5000000000000002e-06" ixy="0" ixz="0" iyy="1.1666666666666666e-05" iyz="0" izz="1.1666666666666666e-05"/>
    </inertial>
  </link>
  <joint name="R3_coxa" type="revolute">
    <parent link="body"/>
    <child link="R3_coxa_link"/>
    <origin xyz="-0.12 -0.080000000000000002 0" rpy="0 -0 -2.3561944901923448"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.0471975511965976" upper="1.0471975511965976" effort="4" velocity="6"/>
    <dynamics damping="0.01"/>
  </joint>
  <link name="R3_femur_link">
    <inertial>
      <origin xyz="0.040000000000000001 0 0" rpy="0 -0 0"/>
      <mass value="0.080000000000000002"/>
      <inertia ixx="3.9999999999999998e-06" ixy="0" ixz="0" iyy="4.4666666666666664e-05" iyz="0" izz="4.4666666666666664e-05"/>
    </inertial>
  </link>
  <joint name="R3_femur" type="revolute">
    <parent link="R3_coxa_link"/>
    <child link="R3_femur_link"/>
    <origin xyz="0.050000000000000003 0 0" rpy="0 -0 0"/>
    <axis xyz="-0 -1 -0"/>
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="4" velocity="6"/>
    <dynamics damping="0.01"/>
  </joint>
  <link name="R3_tibia_link">
    <inertial>
      <origin xyz="0.059999999999999998 0 0" rpy="0 -0 0"/>
      <mass value="0.059999999999999998"/>
      <inertia ixx="1.9199999999999998e-06" ixy="0" ixz="0" iyy="7.2960000000000006e-05" iyz="0" izz="7.2960000000000006e-05"/>
    </inertial>
  </link>
  <joint name="R3_tibia" type="revolute">
    <parent link="R3_femur_link"/>
    <child link="R3_tibia_link"/>
    <origin xyz="0.080000000000000002 0 0" rpy="0 -0 0"/>
    <axis xyz="-0 -1 -0"/>
    <limit lower="-2.7925268031909272" upper="0" effort="4" velocity="6"/>
    <dynamics damping="0.01"/>
  </joint>
  <link name="R3_foot">
    <collision>
      <geometry><sphere radius="0.012"/></geometry>
    </collision>
  </link>
  <joint name="R3_foot_fixed" type="fixed">
    <parent link="R3_tibia_link"/>
    <child link="R3_foot"/>
    <origin xyz="0.12 0 0" rpy="0 -0 0"/>
  </joint>
</robot>
