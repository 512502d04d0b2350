# A kinematics-only run: no physics stage. The body follows the waypoints at the gait's
# speed and every leg's joint angles come from the inverse kinematics of its planned foot
# path. Useful to look at a gait's joint motion before simulating it.
robot: ../robots/hexapod.yaml
gait:
  type: gait.ripple
task:
  waypoints: [[0, 0], [2, 0]]
  duration: 60
  seed: 1
  control_rate: 200
output:
  record_rate: 50
