# The reference hexapod of the chapter gaitlab began from: every number of its model.
# Units: m, kg, kg m^2, rad (keys ending in _deg are degrees), N m, rad/s.
# Link frames have x along the link; centres of mass sit at mid-link. Inertias are those of
# solid rods of the given radius about their centre of mass (x: m r^2 / 2; y, z:
# m (3 r^2 + l^2) / 12); the body is a uniform box. A test checks these against the formulas.
name: reference_hexapod

body:
  size: [0.24, 0.16, 0.05]
  mass: 1.5
  com: [0, 0, 0]
  inertia: [0.0035125, 0.0075125, 0.0104]

# Every leg has the same links and joints, so they are written once and referred to.
leg_defaults:
  links:
    coxa:  {length: 0.05, mass: 0.05, com: [0.025, 0, 0], radius: 0.01,
            inertia: [2.5e-6, 1.1666666666666667e-5, 1.1666666666666667e-5]}
    femur: {length: 0.08, mass: 0.08, com: [0.04, 0, 0], radius: 0.01,
            inertia: [4.0e-6, 4.4666666666666666e-5, 4.4666666666666666e-5]}
    tibia: {length: 0.12, mass: 0.06, com: [0.06, 0, 0], radius: 0.008,
            inertia: [1.92e-6, 7.296e-5, 7.296e-5]}
  # Actuators: 4 N m peak torque, 6 rad/s peak speed. Damping is not in the chapter's model:
  # a small viscous term such as a servo's gearbox has. Servo gains: kp 40 N m/rad (the peak
  # torque at 0.1 rad); kd 0.1 N m s/rad, because 0.2 made both engines chatter with six feet
  # held on uneven ground (the explicit D term on a light tibia in contact): feet loaded in
  # 1 ms impulses of 70-80 N, the robot hopping and sliding. 0.1 holds all six steadily.
  joints:
    coxa:  {lower_deg: -60, upper_deg: 60, max_torque: 4.0, max_speed: 6.0, damping: 0.01,
            servo_kp: 40, servo_kd: 0.1}
    femur: {lower_deg: -90, upper_deg: 90, max_torque: 4.0, max_speed: 6.0, damping: 0.01,
            servo_kp: 40, servo_kd: 0.1}
    tibia: {lower_deg: -160, upper_deg: 0, max_torque: 4.0, max_speed: 6.0, damping: 0.01,
            servo_kp: 40, servo_kd: 0.1}
  foot_radius: 0.012
  # foot_friction (here or in a leg): a factor on the terrain's friction coefficient; 1 unless
  # given, so the terrain's coefficient is the contact's.

# Mount: the BodyCoxa joint in the body frame; yaw: the leg's neutral direction.
legs:
  - {name: L1, mount: [0.12, 0.08, 0], yaw_deg: 45}
  - {name: L2, mount: [0.0, 0.08, 0], yaw_deg: 90}
  - {name: L3, mount: [-0.12, 0.08, 0], yaw_deg: 135}
  - {name: R1, mount: [0.12, -0.08, 0], yaw_deg: -45}
  - {name: R2, mount: [0.0, -0.08, 0], yaw_deg: -90}
  - {name: R3, mount: [-0.12, -0.08, 0], yaw_deg: -135}

# Joint angles of the nominal stance: the foot 0.147 m out and 0.095 m below the coxa joint.
nominal_stance: {coxa: 0.0, femur: 0.3, tibia: -1.7}
