# The chapter's test 3 with the fast ripple gait: rough terrain of random depressions and
# elevations, straight between two waypoints 2 m apart with heading control (measured
# position and yaw), joints on the servo (forward dynamics mode). Compare with
# test3_rough_wave.yaml; swap the backend with --set physics.type=physics.bullet.
robot: ../robots/hexapod.yaml
terrain:
  type: terrain.rough
  params: {size: 6, resolution: 0.02, amplitude: 0.03, feature_size: 0.25, coverage: 0.6}
physics: {type: physics.ode}
gait: {type: gait.ripple}
controller: {type: controller.joint_servo}
task:
  waypoints: [[0, 0], [2, 0]]
  duration: 45
  seed: 1
output: {record_rate: 100}
