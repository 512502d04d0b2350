robot: robots/hexapod.yaml
gait: {type: terrain.flat}
