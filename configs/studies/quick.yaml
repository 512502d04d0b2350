# A small study for a first look (and for the tests): the three gaits on flat ground, in both
# backends, 2 m each. `gaitlab study configs/studies/quick.yaml` (about a minute on 2 cores).
base: ../default.yaml
vary:
  gait.type: [gait.wave, gait.ripple, gait.tripod]
  physics.type: [physics.ode, physics.bullet]
