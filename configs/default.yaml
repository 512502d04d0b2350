# The default study of `tools/run`: the reference hexapod walks 2 m with the ripple gait.
# Until a physics backend is part of gaitlab this is a kinematics-only run: the body follows
# the waypoints at the gait's speed and every foot follows its planned path through IK.
robot: robots/hexapod.yaml
terrain:
  type: terrain.flat
  params: {friction: 0.8}
gait:
  type: gait.ripple
task:
  waypoints: [[0, 0], [2, 0]]
  duration: 60
  seed: 1
  control_rate: 200
output:
  record_rate: 50
