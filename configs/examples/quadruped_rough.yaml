# The sample quadruped crawls (gait.wave on four legs: left hind, left fore, right hind,
# right fore, the body swaying over the three feet that carry it) 2 m over the chapter's
# rough terrain (test 3's: random depressions and elevations up to 3 cm, features of 25 cm).
# The trot: --set gait.type=gait.trot --set gait.params={} ; Bullet:
# --set physics.type=physics.bullet.
robot: ../robots/quadruped.urdf
terrain:
  type: terrain.rough
  params: {size: 6, resolution: 0.02, amplitude: 0.03, feature_size: 0.25, coverage: 0.6}
physics: {type: physics.ode}
gait:
  type: gait.wave
  # Duty 0.9, not the hexapod's 5/6: the body sways across the diagonal between two carrying
  # triangles while all four feet are down, and 5/6 leaves it 0.2 s of each 0.6 s for that.
  params: {stride_length: 0.15, step_height: 0.05, duty_factor: 0.9}
controller: {type: controller.joint_servo}
analysers:
  - {type: analyser.trajectory}
  - {type: analyser.slip}
  - {type: analyser.attitude}
  - {type: analyser.stability}
  - {type: analyser.tracking}
  - {type: analyser.reaction_torques}
  # Mechanical only: the actuator defaults are the hexapod's servos, not these 25-35 N m joints.
  - {type: analyser.energetics, params: {electrical: false}}
task:
  waypoints: [[0, 0], [2, 0]]
  duration: 60
  seed: 1
  stop_on_arrival: true
output: {record_rate: 50}
