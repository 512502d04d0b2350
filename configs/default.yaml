# The default study of `tools/run`: the reference hexapod walks 2 m with the chapter's fast
# ripple gait, simulated in ODE. The walk is open loop (the body is planned to follow the
# waypoints at the gait's speed; nothing corrects its heading yet), so expect some drift
# in yaw. Swap the backend with --set physics.type=physics.bullet, or the gait with
# --set gait.type=gait.wave.
robot: robots/hexapod.yaml
terrain:
  type: terrain.flat
  params: {friction: 0.8}
physics:
  type: physics.ode
gait:
  type: gait.ripple
task:
  waypoints: [[0, 0], [2, 0]]
  duration: 30
  seed: 1
  control_rate: 1000
output:
  record_rate: 50
