<?xml version="1.0"?>
<!-- No legs at all. Written by tools/make_sample_robots.py. -->
<robot name="no_legs">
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
  <link name="mast">
    <inertial>
      <origin xyz="0 0 0.05"/>
      <mass value="0.1"/>
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="1e-05"/>
    </inertial>
  </link>
  <joint name="mast_fixed" type="fixed">
    <parent link="body"/>
    <child link="mast"/>
    <origin xyz="0 0 0.03" rpy="0 0 0"/>
  </joint>
</robot>
