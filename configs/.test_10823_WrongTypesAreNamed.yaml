robot: robots/hexapod.yaml
gait: {type: gait.wave, params: {cycle_time: fast, offsets: 3}}
task: {seed: 1.5}
analysers: {type: x}
plugin_paths: [does/not/exist]
