# configs/default.yaml's walk with its gait and one analyser written in Python
# (python_gaits.py beside this file): the reference hexapod walks 2 m with the chapter's
# ripple in ODE. `gaitlab run configs/examples/python_ripple.yaml` starts an interpreter for
# them; the run is gait.ripple's, bit for bit, with one more channel and summary section.
robot: ../robots/hexapod.yaml
terrain:
  type: terrain.flat
  params: {friction: 0.8}
physics:
  type: physics.ode
gait:
  type: python:python_gaits.Ripple
controller:
  type: controller.joint_servo
analysers:
  - {type: analyser.trajectory}
  - {type: analyser.slip}
  - {type: analyser.attitude}
  - {type: analyser.stability}
  - {type: python:python_gaits.BodyHeight}
task:
  waypoints: [[0, 0], [2, 0]]
  duration: 30
  seed: 1
  control_rate: 1000
output:
  record_rate: 50
