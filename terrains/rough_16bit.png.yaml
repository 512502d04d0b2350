# terrain.heightmap stage for rough_16bit.png (tools/make_sample_terrains.py)
type: terrain.heightmap
params:
  file: rough_16bit.png
  resolution: 0.02
  height_range: [0, 0.08]  # black..white
