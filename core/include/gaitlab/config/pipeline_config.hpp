// The YAML pipeline config: stages as {type, params}, the task and the outputs.
//
//   robot: robots/hexapod.yaml
//   terrain: {type: terrain.flat, params: {...}}
//   physics: {type: physics.bullet, params: {...}}      (optional: none is kinematics only)
//   gait: {type: gait.wave, params: {...}}               (optional: none stands still)
//   controller: {type: controller.computed_torque}       (optional)
//   analysers: [{type: analyser.slip}, ...]              (optional)
//   task: {waypoints: [[0, 0], [2, 0]], duration: 20, seed: 1, control_rate: 200}
//   planner: {speed: 0.05, terrain_known: false, ...}   (optional; plan/walking_planner.hpp)
//   output: {folder: runs, record_rate: 100}
//   filters:                                             (optional: filtered copies of channels)
//     - {channels: "*_torque *_normal_force", band: low, order: 6, cutoff: 5}
//   plugin_paths: [../my_plugins]                        (optional)
//
// Every error is reported at once with file:line:column and the key path; paths resolve
// relative to the config file. Validation reads plugins' descriptors (schemas, capabilities,
// command modes, channels) and creates no plugin object but the gait, whose own code is
// what says whether it can drive the robot.
#pragma once

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "gaitlab/channels/channels.hpp"
#include "gaitlab/common/diagnostics.hpp"
#include "gaitlab/plugin/loader.hpp"
#include "gaitlab/plugin/params.hpp"
#include "gaitlab/robot/robot_model.hpp"
#include "gaitlab/robot/urdf_import.hpp"
#include "gaitlab/terrain/heightfield.hpp"

namespace gaitlab {

struct StageConfig {
  SourceLocation where;  // the stage in the config
  std::string slot;      // "gait", "analysers[1]", ...
  std::string type;      // "gait.wave"
  Params params;
  std::shared_ptr<const PluginModule> module;
  // An analyser's channels, as its descriptor declares them for these params and the config's
  // robot (validation asks once; the run records exactly these).
  std::vector<ChannelSpec> channels;
};

struct TaskConfig {
  std::vector<Eigen::Vector2d> waypoints;  // m, world x, y
  double duration = 0;                     // s
  std::uint64_t seed = 0;
  double control_rate = 0;       // Hz
  bool stop_on_arrival = false;  // simulated runs; a kinematic run always stops there
  bool stop_on_fall = true;      // `on_fall: stop` (default) or `continue`
};

struct OutputConfig {
  std::string folder;      // absolute; run folders are made inside it
  double record_rate = 0;  // Hz
};

struct PipelineConfig {
  std::string file;        // the config file, as given
  std::string robot_file;  // absolute
  RobotSource robot;       // the file and, for a URDF given as a mapping, its overlay
  std::shared_ptr<const RobotModel> robot_model;  // loaded once, by validation
  std::optional<StageConfig> terrain;
  // The terrain stage's ground for the task's seed, produced once, by validation (to hold
  // the waypoints to it); null when validation did not get that far or production failed
  // (the run then produces it, and reports the failure naming the plugin).
  std::shared_ptr<const Heightfield> terrain_grid;
  std::optional<StageConfig> physics;
  std::optional<StageConfig> gait;  // none: the robot stands in its nominal stance
  std::optional<StageConfig> controller;
  std::vector<StageConfig> analysers;
  TaskConfig task;
  Params planner;  // the `planner:` section, every default filled in (planner_schema())
  OutputConfig output;
  std::vector<FilterConfig> filters;
  std::vector<std::string> plugin_paths;  // absolute, from the config
  YAML::Node resolved;                    // the whole config with every default filled in
};

// One `--set key.path=value` override; value is YAML ("physics.ode", "0.5", "[1, 2]").
struct Override {
  std::string key_path;
  std::string value;
};
// Parses "key.path=value"; throws InputError naming the argument when malformed.
Override parse_override(const std::string& argument);

// Loads, applies overrides to, and validates a pipeline config. Throws InputError with
// every error found. Plugins are looked up in `extra_plugin_folders` (the default search
// path), then in the config's plugin_paths.
PipelineConfig load_pipeline_config(const std::string& path, const std::vector<Override>& overrides,
                                    const std::vector<std::string>& plugin_folders);
// The same for a config held in memory (a Python dict, say): `source_name` stands in for
// the file in messages, and relative paths in it are taken from `base_dir`.
PipelineConfig load_pipeline_config_text(const std::string& text, const std::string& source_name,
                                         const std::string& base_dir,
                                         const std::vector<Override>& overrides,
                                         const std::vector<std::string>& plugin_folders);

// Resolved config as YAML text.
std::string to_yaml_text(const YAML::Node& node);

}  // namespace gaitlab
