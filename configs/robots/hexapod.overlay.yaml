# gaitlab's overlay for the URDF beside it (written by gaitlab robot export): what
# URDF has no element for. Units: rad, N m/rad, N m s/rad, kg m^2.
name: reference_hexapod
legs:
  - {joint: L1_coxa, name: L1, foot_link: L1_foot}
  - {joint: L2_coxa, name: L2, foot_link: L2_foot}
  - {joint: L3_coxa, name: L3, foot_link: L3_foot}
  - {joint: R1_coxa, name: R1, foot_link: R1_foot}
  - {joint: R2_coxa, name: R2, foot_link: R2_foot}
  - {joint: R3_coxa, name: R3, foot_link: R3_foot}
stance:
  L1_coxa: 0
  L1_femur: 0.29999999999999999
  L1_tibia: -1.7
  L2_coxa: 0
  L2_femur: 0.29999999999999999
  L2_tibia: -1.7
  L3_coxa: 0
  L3_femur: 0.29999999999999999
  L3_tibia: -1.7
  R1_coxa: 0
  R1_femur: 0.29999999999999999
  R1_tibia: -1.7
  R2_coxa: 0
  R2_femur: 0.29999999999999999
  R2_tibia: -1.7
  R3_coxa: 0
  R3_femur: 0.29999999999999999
  R3_tibia: -1.7
joints:
  L1_coxa: {servo_kp: 40, servo_kd: 0.10000000000000001}
  L1_femur: {servo_kp: 40, servo_kd: 0.10000000000000001}
  L1_tibia: {servo_kp: 40, servo_kd: 0.10000000000000001}
  L2_coxa: {servo_kp: 40, servo_kd: 0.10000000000000001}
  L2_femur: {servo_kp: 40, servo_kd: 0.10000000000000001}
  L2_tibia: {servo_kp: 40, servo_kd: 0.10000000000000001}
  L3_coxa: {servo_kp: 40, servo_kd: 0.10000000000000001}
  L3_femur: {servo_kp: 40, servo_kd: 0.10000000000000001}
  L3_tibia: {servo_kp: 40, servo_kd: 0.10000000000000001}
  R1_coxa: {servo_kp: 40, servo_kd: 0.10000000000000001}
  R1_femur: {servo_kp: 40, servo_kd: 0.10000000000000001}
  R1_tibia: {servo_kp: 40, servo_kd: 0.10000000000000001}
  R2_coxa: {servo_kp: 40, servo_kd: 0.10000000000000001}
  R2_femur: {servo_kp: 40, servo_kd: 0.10000000000000001}
  R2_tibia: {servo_kp: 40, servo_kd: 0.10000000000000001}
  R3_coxa: {servo_kp: 40, servo_kd: 0.10000000000000001}
  R3_femur: {servo_kp: 40, servo_kd: 0.10000000000000001}
  R3_tibia: {servo_kp: 40, servo_kd: 0.10000000000000001}
