<?xml version="1.0"?>
<!-- A sphere at the knee is not a foot; a sphere at the shank's end is. Written by tools/make_sample_robots.py. -->
<robot name="knee_bumper">
  <link name="body">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.00104166666667" ixy="0" ixz="0" iyy="0.00354166666667" iyz="0" izz="0.00416666666667"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0"/>
      <geometry><box size="0.2 0.1 0.05"/></geometry>
    </collision>
  </link>
  <link name="left_thigh">
    <inertial>
      <origin xyz="0 0 -0.05"/>
      <mass value="0.1"/>
      <inertia ixx="8.58333333333e-05" ixy="0" ixz="0" iyy="8.58333333333e-05" iyz="0" izz="5e-06"/>
    </inertial>
  </link>
  <joint name="left_hip" type="revolute">
    <parent link="body"/>
    <child link="left_thigh"/>
    <origin xyz="0 0.06 -0.02" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="5" velocity="5"/>
  </joint>
  <link name="left_shank">
    <inertial>
      <origin xyz="0 0 -0.05"/>
      <mass value="0.08"/>
      <inertia ixx="6.79466666667e-05" ixy="0" ixz="0" iyy="6.79466666667e-05" iyz="0" izz="2.56e-06"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0"/>
      <geometry><sphere radius="0.015"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 -0.06"/>
      <geometry><cylinder radius="0.01" length="0.12"/></geometry>
    </collision>
  </link>
  <joint name="left_knee" type="revolute">
    <parent link="left_thigh"/>
    <child link="left_shank"/>
    <origin xyz="0 0 -0.1" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="2" effort="5" velocity="5"/>
  </joint>
  <link name="right_thigh">
    <inertial>
      <origin xyz="0 0 -0.05"/>
      <mass value="0.1"/>
      <inertia ixx="8.58333333333e-05" ixy="0" ixz="0" iyy="8.58333333333e-05" iyz="0" izz="5e-06"/>
    </inertial>
  </link>
  <joint name="right_hip" type="revolute">
    <parent link="body"/>
    <child link="right_thigh"/>
    <origin xyz="0 -0.06 -0.02" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="5" velocity="5"/>
  </joint>
  <link name="right_shank">
    <inertial>
      <origin xyz="0 0 -0.05"/>
      <mass value="0.08"/>
      <inertia ixx="6.79466666667e-05" ixy="0" ixz="0" iyy="6.79466666667e-05" iyz="0" izz="2.56e-06"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.1"/>
      <geometry><sphere radius="0.02"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 -0.05"/>
      <geometry><cylinder radius="0.01" length="0.1"/></geometry>
    </collision>
  </link>
  <joint name="right_knee" type="revolute">
    <parent link="right_thigh"/>
    <child link="right_shank"/>
    <origin xyz="0 0 -0.1" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="2" effort="5" velocity="5"/>
  </joint>
</robot>
