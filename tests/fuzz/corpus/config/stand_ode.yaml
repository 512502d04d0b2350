# The reference hexapod standing still on flat ground, simulated: the joints hold the
# nominal stance by position servo and every sensor stream is recorded. Swap the backend
# with one line (physics.type) or with --set physics.type=physics.bullet.
robot: ../robots/hexapod.yaml
terrain: {type: terrain.flat}
physics: {type: physics.ode}
task: {duration: 3, seed: 1}
output: {record_rate: 100}
