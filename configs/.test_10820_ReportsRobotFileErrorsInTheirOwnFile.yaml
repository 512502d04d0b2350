robot: robots/missing.yaml
gait: {type: gait.wave}
