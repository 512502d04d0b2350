# The pipeline config of the README's "Concepts": every kind of stage, one line each.
robot: ../robots/hexapod.yaml         # or a .urdf, or {urdf: FILE, ...overlay keys}
terrain: {type: terrain.rough, params: {amplitude: 0.03}}
physics: {type: physics.ode}          # none: a kinematics-only run
gait: {type: gait.ripple}             # none: the robot stands
controller: {type: controller.joint_servo}
analysers: [{type: analyser.trajectory}, {type: analyser.slip}]
task: {waypoints: [[0, 0], [2, 0]], duration: 60, seed: 1}
output: {record_rate: 50}
filters: [{channels: "*_femur_torque", cutoff: 5}]   # filtered copies of channels
