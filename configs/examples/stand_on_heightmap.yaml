# The reference hexapod standing on the sample 16-bit heightmap (terrains/rough_16bit.png),
# 2 cm per pixel, black..white mapped onto 0..8 cm.
robot: ../robots/hexapod.yaml
terrain:
  type: terrain.heightmap
  params:
    file: ../../terrains/rough_16bit.png
    resolution: 0.02
    height_range: [0, 0.08]
physics: {type: physics.ode}
task: {duration: 2, seed: 1}
output: {record_rate: 100}
