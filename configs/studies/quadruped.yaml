# The sample quadruped from URDF (configs/robots/quadruped.urdf, no overlay): the crawl
# (gait.wave on four legs, the body swaying over the feet that carry it) against the trot,
# flat and on the chapter's rough terrain, in both backends; 2 m each, ending on arrival.
# `build/release/bin/gaitlab study configs/studies/quadruped.yaml`.
name: quadruped_crawl_vs_trot
base: ../examples/quadruped_rough.yaml
set:
  task.duration: 80
vary:
  gait:
    crawl: {type: gait.wave, params: {stride_length: 0.15, step_height: 0.05, duty_factor: 0.9}}
    trot: {type: gait.trot}
  terrain:
    flat: {type: terrain.flat}
    rough: {type: terrain.rough, params: {size: 6, resolution: 0.02, amplitude: 0.03,
                                           feature_size: 0.25, coverage: 0.6}}
  physics.type: [physics.ode, physics.bullet]
metrics:
  - {key: analyser.trajectory.mean_speed, label: speed, unit: m/s}
  - {key: analyser.trajectory.arrival_time, label: arrival, unit: s}
  - {key: analyser.trajectory.max_lateral_deviation, label: max lateral, unit: m}
  - {key: analyser.slip.slip_share, label: slip share of loaded time}
  - {key: analyser.attitude.roll_rms, label: roll RMS, unit: rad}
  - {key: analyser.attitude.pitch_rms, label: pitch RMS, unit: rad}
  - {key: analyser.stability.margin_p05, label: margin 5th pct, unit: m}
  - {key: analyser.reaction_torques.model_vs_sensed.stance.rms_all, label: model-sensed stance RMS, unit: N m}
  - {key: analyser.tracking.rms_angle_error_all, label: angle error RMS, unit: rad}
  - {key: analyser.energetics.cost_of_transport.mechanical, label: CoT mechanical}
  - {key: analyser.energetics.mean_mechanical_power, label: mechanical power, unit: W}
  - {key: run.fell, label: fell}
