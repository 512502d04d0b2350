robot: robots/hexapod.yaml
gait:
  type: gait.wave
  params:
    duty_factor: 1.4
    stride: 3
terrain:
  type: terrain.nope
task:
  duration: -1
  waypoints: [[0, 0], [2]]
outptu: {}
