robot: robots/hexapod.yaml
gait: {type: gait.wave}
