# The reference hexapod standing in the sample indoor scan (terrains/steps_room.bt): the
# terrain is the floor under the ceiling, taken from OctoMap's voxels. Try
# `gaitlab terrain info configs/examples/stand_on_octomap.yaml`, or another backend with
# --set physics.type=physics.bullet.
robot: ../robots/hexapod.yaml
terrain:
  type: terrain.octomap
  params:
    file: ../../terrains/steps_room.bt
    clearance: 0.3
physics: {type: physics.ode}
task: {duration: 2, seed: 1}
output: {record_rate: 100}
