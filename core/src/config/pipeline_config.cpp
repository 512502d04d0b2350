#include "gaitlab/config/pipeline_config.hpp"

#include <filesystem>
#include <memory>
#include <sstream>

#include "gaitlab/config/format.hpp"
#include "gaitlab/config/yaml_source.hpp"
#include "gaitlab/plan/walking_planner.hpp"
#include "gaitlab/plugin/export.hpp"
#include "gaitlab/plugin/gait.hpp"
#include "gaitlab/plugin/loader.hpp"
#include "gaitlab/plugin/schema.hpp"
#include "gaitlab/robot/robot_model.hpp"
#include "gaitlab/robot/urdf_import.hpp"

namespace gaitlab {
namespace fs = std::filesystem;
namespace {

constexpr ParamSpec kTaskSchema[] = {
    real_param("duration", "20.0", 1e-3, 1e6, "s", "simulated time of the run"),
    integer_param("seed", "1", 0, 9.0e15,
                  "seed for every random choice of the run (terrain, engines)"),
    real_param("control_rate", "1000.0", 1, 1e5, "Hz",
               "rate of planner and controller updates (computed torque wants 1 kHz)"),
    bool_param("stop_on_arrival", "false",
               "a simulated run ends when the robot arrives, so its statistics are of the walk "
               "only (a kinematic run always does)"),
};

constexpr ParamSpec kOutputSchema[] = {
    string_param("folder", "runs",
                 "folder the run folders are made in, relative to the config file"),
    real_param("record_rate", "100.0", 1e-3, 1e5, "Hz", "rate of rows in timeseries.csv"),
};

// One entry of `filters:` (pipeline_config.hpp).
constexpr ParamSpec kFilterSchema[] = {
    string_param("channels", nullptr,
                 "recorded channels to filter: names or shell patterns, space-separated"),
    choice_param("band", "low", "low|high|band", "low-, high- or band-pass"),
    integer_param("order", "6", 1, 16, "filter order (each edge of a band-pass)"),
    real_param("cutoff", nullptr, 1e-9, 1e6, "Hz", "cutoff; a band-pass's lower edge"),
    real_param("upper_cutoff", "0.0", 0.0, 1e6, "Hz", "a band-pass's upper edge"),
    bool_param("zero_phase", "true", "forward and backward (no lag; the run is offline)"),
    string_param("suffix", "_filtered", "the filtered channel is NAME + suffix"),
};

constexpr const char* kTopLevelKeys[] = {"robot",      "terrain",   "physics",     "gait",
                                         "controller", "analysers", "task",        "planner",
                                         "output",     "filters",   "plugin_paths"};

std::vector<std::string> split_path(const std::string& key_path) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (start <= key_path.size()) {
    const std::size_t end = std::min(key_path.find('.', start), key_path.size());
    parts.push_back(key_path.substr(start, end - start));
    start = end + 1;
  }
  return parts;
}

bool is_index(const std::string& s) {
  return !s.empty() && s.size() < 6 && std::all_of(s.begin(), s.end(), ::isdigit);
}

// Sets root[a][b][c] = value for "a.b.c", making maps on the way; a number picks a list item.
void apply_override(YAML::Node& root, const Override& o) {
  const std::vector<std::string> parts = split_path(o.key_path);
  YAML::Node value = load_yaml_text(o.value, "--set " + o.key_path);
  std::vector<YAML::Node> chain{root};
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    YAML::Node current = chain.back();
    const std::string& key = parts[i];
    YAML::Node next;
    if (current.IsSequence() && is_index(key)) {
      const std::size_t index = std::stoul(key);
      if (index >= current.size()) {
        throw InputError({"--set", 0, 0}, o.key_path, "list index " + key + " is out of range");
      }
      next = current[index];
    } else {
      if (!current.IsMap() && !current.IsNull() && current.IsDefined()) {
        throw InputError({"--set", 0, 0}, o.key_path, "'" + key + "' is not inside a map");
      }
      next = current[key];
      if (!next.IsDefined() || next.IsNull() || next.IsScalar()) {
        current[key] = YAML::Node(YAML::NodeType::Map);
        next = current[key];
      }
    }
    chain.push_back(next);
  }
  YAML::Node parent = chain.back();
  const std::string& last = parts.back();
  if (parent.IsSequence() && is_index(last)) {
    const std::size_t index = std::stoul(last);
    if (index >= parent.size()) {
      throw InputError({"--set", 0, 0}, o.key_path, "list index " + last + " is out of range");
    }
    parent[index] = value;
  } else {
    parent[last] = value;
  }
}

class ConfigReader {
 public:
  ConfigReader(std::string file, std::string base_dir, Diagnostics& d, const PluginRegistry& r)
      : file_(std::move(file)), base_dir_(std::move(base_dir)), d_(d), registry_(r) {}

  std::string resolve(const std::string& p) const {
    fs::path path(p);
    if (path.is_relative()) path = fs::path(base_dir_) / path;
    return path.lexically_normal().string();
  }

  // Reads {type, params} for `slot`, expecting a plugin of `kind`.
  std::optional<StageConfig> stage(const YAML::Node& node, const std::string& slot, PluginKind kind,
                                   YAML::Node& resolved_out) {
    if (!node.IsMap()) {
      d_.error(location_of(file_, node), slot, "expected a map with 'type' and 'params'");
      return std::nullopt;
    }
    YamlMap map(node, file_, slot, d_);
    const std::optional<std::string> type = map.text("type", std::nullopt);
    map.map("params", false);  // checked against the schema below
    map.reject_unknown_keys();
    if (!type) return std::nullopt;
    std::string why;
    std::shared_ptr<const PluginModule> module = registry_.find(*type, why);
    if (!module) {
      if (!registry_.problems().empty()) {
        why += "; " + std::to_string(registry_.problems().size()) +
               " module(s) in the search path could not be loaded";
      }
      d_.error(map.where("type"), map.path_of("type"), why);
      return std::nullopt;
    }
    if (module->kind() != kind) {
      d_.error(map.where("type"), map.path_of("type"),
               "'" + *type + "' is a " + to_string(module->kind()) + " plugin (" + module->path() +
                   "), but this slot takes a " + to_string(kind) + " plugin");
      return std::nullopt;
    }
    StageConfig stage;
    stage.slot = slot;
    stage.type = *type;
    stage.module = module;
    stage.params = validate_params(schema_of(module->descriptor()), node["params"],
                                   {file_, map.path_of("params"), base_dir_}, d_);
    resolved_out = YAML::Node(YAML::NodeType::Map);
    resolved_out["type"] = *type;
    resolved_out["params"] = params_to_yaml(schema_of(module->descriptor()), stage.params);
    return stage;
  }

 private:
  std::string file_;
  std::string base_dir_;
  Diagnostics& d_;
  const PluginRegistry& registry_;
};

// The backend must be able to do what the config asks of it (gz-physics' named features):
// collide with a heightfield, and take the command mode the controller produces.
void check_capabilities(const PipelineConfig& config, const YAML::Node& root,
                        const std::string& path, Diagnostics& d) {
  if (!config.physics) return;
  std::uint32_t needed = kCapHeightfield;
  std::string why_mode = "no controller: the joints follow the plan by position servo";
  JointCommand::Mode mode = JointCommand::Mode::PositionServo;
  try {
    if (config.controller) {
      const auto controller =
          create_plugin<Controller>(config.controller->module, config.controller->params);
      mode = controller->mode();
      why_mode = "controller " + config.controller->type + " commands " +
                 (mode == JointCommand::Mode::Torque ? "torques" : "position-servo targets");
    }
    needed |= mode == JointCommand::Mode::Torque ? kCapTorqueMode : kCapPositionServo;
    const auto backend =
        create_plugin<PhysicsBackend>(config.physics->module, config.physics->params);
    const std::uint32_t missing = needed & ~backend->capabilities();
    for (const std::string& name : capability_names(missing)) {
      d.error(location_of(path, root["physics"]["type"]), "physics.type",
              config.physics->type + " lacks the capability '" + name + "' this config needs" +
                  (name == "heightfield" ? std::string(" (terrain)") : " (" + why_mode + ")"));
    }
  } catch (const PluginLoadError& e) {
    d.error(location_of(path, root["physics"]), "physics", e.what());
  }
}

}  // namespace

Override parse_override(const std::string& argument) {
  const std::size_t eq = argument.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw InputError({"--set", 0, 0}, "", "'" + argument + "' is not of the form key.path=value");
  }
  return {argument.substr(0, eq), argument.substr(eq + 1)};
}

std::string to_yaml_text(const YAML::Node& node) {
  YAML::Emitter out;
  out << node;
  return std::string(out.c_str()) + "\n";
}

PipelineConfig load_pipeline_config(const std::string& path, const std::vector<Override>& overrides,
                                    const std::vector<std::string>& plugin_folders) {
  YAML::Node root = load_yaml_file(path);
  if (!root.IsMap())
    throw InputError(location_of(path, root), "", "a config must be a map of keys");
  for (const Override& o : overrides) apply_override(root, o);

  Diagnostics d;
  PipelineConfig config;
  config.file = path;
  const std::string base_dir = fs::absolute(path).parent_path().lexically_normal().string();
  YAML::Node resolved(YAML::NodeType::Map);

  for (const auto& kv : root) {
    const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : "<complex key>";
    if (std::find(std::begin(kTopLevelKeys), std::end(kTopLevelKeys), key) ==
        std::end(kTopLevelKeys)) {
      d.error(location_of(path, kv.first), key, "unknown key");
    }
  }

  // plugin_paths first: they decide which plugins the stages can name.
  std::vector<std::string> folders = plugin_folders;
  if (const YAML::Node pp = root["plugin_paths"]; pp.IsDefined() && !pp.IsNull()) {
    if (!pp.IsSequence()) {
      d.error(location_of(path, pp), "plugin_paths", "expected a list of folders");
    } else {
      YAML::Node resolved_paths(YAML::NodeType::Sequence);
      for (std::size_t i = 0; i < pp.size(); ++i) {
        std::string folder;
        if (!read_string(pp[i], path, "plugin_paths[" + std::to_string(i) + "]", d, folder))
          continue;
        fs::path p(folder);
        if (p.is_relative()) p = fs::path(base_dir) / p;
        p = p.lexically_normal();
        std::error_code ec;
        if (!fs::is_directory(p, ec)) {
          d.error(location_of(path, pp[i]), "plugin_paths[" + std::to_string(i) + "]",
                  "folder not found: " + p.string());
          continue;
        }
        config.plugin_paths.push_back(p.string());
        folders.push_back(p.string());
        resolved_paths.push_back(p.string());
      }
      resolved["plugin_paths"] = resolved_paths;
    }
  }
  const PluginRegistry registry = PluginRegistry::scan(folders);
  ConfigReader reader(path, base_dir, d, registry);

  std::optional<RobotModel> robot_model;  // to check that the gait can drive it
  // robot: a robot file, or for a URDF a mapping {urdf: FILE, ...} that is its overlay
  if (const YAML::Node robot = root["robot"]; !robot.IsDefined()) {
    d.error(location_of(path, root), "robot", "is required but missing");
  } else {
    std::string robot_path;
    YAML::Node overlay;
    bool named = false;
    if (robot.IsMap()) {
      if (!robot["urdf"].IsDefined()) {
        d.error(location_of(path, robot), "robot",
                "a robot mapping is a URDF's overlay: it needs urdf: FILE");
      } else {
        named = read_string(robot["urdf"], path, "robot.urdf", d, robot_path);
        overlay = YAML::Clone(robot);
      }
    } else {
      named = read_string(robot, path, "robot", d, robot_path);
    }
    if (named) {
      config.robot_file = reader.resolve(robot_path);
      std::error_code ec;
      if (!fs::is_regular_file(config.robot_file, ec)) {
        d.error(location_of(path, robot.IsMap() ? robot["urdf"] : robot), "robot",
                "robot file not found: " + config.robot_file);
      } else {
        config.robot = RobotSource{
            config.robot_file,
            robot.IsMap() ? std::make_shared<const YAML::Node>(overlay) : nullptr, path};
        try {
          robot_model.emplace(load_robot(config.robot));
        } catch (const InputError& e) {
          d.append(e.diagnostics());
        }
        if (robot.IsMap()) {
          YAML::Node resolved_robot = YAML::Clone(robot);
          resolved_robot["urdf"] = config.robot_file;
          if (resolved_robot["package_paths"].IsMap()) {
            for (auto kv : resolved_robot["package_paths"]) {
              if (kv.second.IsScalar()) kv.second = reader.resolve(kv.second.as<std::string>());
            }
          }
          resolved["robot"] = resolved_robot;
        } else {
          resolved["robot"] = config.robot_file;
        }
      }
    }
  }

  // stages
  struct Slot {
    const char* name;
    PluginKind kind;
    bool required;
    std::optional<StageConfig>* target;
  };
  for (const Slot& slot : {Slot{"terrain", PluginKind::Terrain, false, &config.terrain},
                           Slot{"physics", PluginKind::Physics, false, &config.physics},
                           Slot{"gait", PluginKind::Gait, false, &config.gait},
                           Slot{"controller", PluginKind::Controller, false, &config.controller}}) {
    const YAML::Node node = root[slot.name];
    if (!node.IsDefined() || node.IsNull()) {
      if (slot.required) d.error(location_of(path, root), slot.name, "is required but missing");
      continue;
    }
    YAML::Node resolved_stage;
    *slot.target = reader.stage(node, slot.name, slot.kind, resolved_stage);
    if (*slot.target) resolved[slot.name] = resolved_stage;
  }
  // A gait that cannot drive this robot (tripod on four legs) is refused here, not mid-run;
  // checked once the robot and the stages read so far are valid (a gait with invalid params
  // cannot be made).
  if (config.gait && robot_model && d.empty()) {
    try {
      create_plugin<Gait>(config.gait->module, config.gait->params)->prepare(*robot_model);
    } catch (const std::exception& e) {
      d.error(location_of(path, root["gait"]), "gait",
              config.gait->type + " cannot drive robot " + robot_model->name() + ": " + e.what());
    }
  }
  check_capabilities(config, root, path, d);
  if (const YAML::Node list = root["analysers"]; list.IsDefined() && !list.IsNull()) {
    if (!list.IsSequence()) {
      d.error(location_of(path, list), "analysers", "expected a list of {type, params}");
    } else {
      YAML::Node resolved_list(YAML::NodeType::Sequence);
      for (std::size_t i = 0; i < list.size(); ++i) {
        YAML::Node resolved_stage;
        auto stage = reader.stage(list[i], "analysers[" + std::to_string(i) + "]",
                                  PluginKind::Analyser, resolved_stage);
        if (!stage) continue;
        resolved_list.push_back(resolved_stage);
        config.analysers.push_back(std::move(*stage));
      }
      resolved["analysers"] = resolved_list;
    }
  }

  // task: waypoints, then the scalar settings against their schema
  {
    YAML::Node task = root["task"];
    if (task.IsDefined() && !task.IsNull() && !task.IsMap()) {
      d.error(location_of(path, task), "task", "expected a map of keys");
      task = YAML::Node(YAML::NodeType::Undefined);
    }
    YAML::Node resolved_task(YAML::NodeType::Map);
    YAML::Node waypoints_out(YAML::NodeType::Sequence);
    const YAML::Node waypoints = task.IsDefined() && task.IsMap()
                                     ? task["waypoints"]
                                     : YAML::Node(YAML::NodeType::Undefined);
    if (waypoints.IsDefined()) {
      if (!waypoints.IsSequence() || waypoints.size() == 0) {
        d.error(location_of(path, waypoints), "task.waypoints",
                "expected a non-empty list of [x, y]");
      } else {
        for (std::size_t i = 0; i < waypoints.size(); ++i) {
          const std::string wp_path = "task.waypoints[" + std::to_string(i) + "]";
          const YAML::Node wp = waypoints[i];
          Eigen::Vector2d p;
          if (!wp.IsSequence() || wp.size() != 2) {
            d.error(location_of(path, wp), wp_path, "expected [x, y] in metres");
            continue;
          }
          if (read_real(wp[0], path, wp_path + "[0]", d, p.x()) &&
              read_real(wp[1], path, wp_path + "[1]", d, p.y())) {
            config.task.waypoints.push_back(p);
          }
        }
      }
    } else {
      config.task.waypoints = {{0.0, 0.0}, {2.0, 0.0}};
    }
    for (const Eigen::Vector2d& p : config.task.waypoints) {
      YAML::Node wp(YAML::NodeType::Sequence);
      wp.push_back(format_number(p.x()));
      wp.push_back(format_number(p.y()));
      wp.SetStyle(YAML::EmitterStyle::Flow);
      waypoints_out.push_back(wp);
    }
    const Params p = validate_params(kTaskSchema, task, {path, "task", base_dir, {"waypoints"}}, d);
    if (p.has("duration")) config.task.duration = p.real("duration");
    if (p.has("seed")) config.task.seed = static_cast<std::uint64_t>(p.integer("seed"));
    if (p.has("control_rate")) config.task.control_rate = p.real("control_rate");
    if (p.has("stop_on_arrival")) config.task.stop_on_arrival = p.boolean("stop_on_arrival");
    resolved_task["waypoints"] = waypoints_out;
    for (const auto& kv : params_to_yaml(kTaskSchema, p)) resolved_task[kv.first] = kv.second;
    resolved["task"] = resolved_task;
  }

  // planner
  {
    const std::span<const ParamSpec> schema = planner_schema();
    const Params p = validate_params(schema, root["planner"], {path, "planner", base_dir}, d);
    config.planner = p;
    resolved["planner"] = params_to_yaml(schema, p);
  }

  // output
  {
    const YAML::Node output = root["output"];
    const Params p = validate_params(kOutputSchema, output, {path, "output", base_dir}, d);
    if (p.has("folder")) {
      const bool given = output.IsDefined() && output.IsMap() && output["folder"].IsDefined();
      // A folder the config names resolves like every path in it; the default is
      // "runs" in the working directory, where a user looks for results.
      config.output.folder = given ? reader.resolve(p.text("folder"))
                                   : (fs::current_path() / "runs").lexically_normal().string();
    }
    if (p.has("record_rate")) config.output.record_rate = p.real("record_rate");
    YAML::Node resolved_output = params_to_yaml(kOutputSchema, p);
    resolved_output["folder"] = config.output.folder;
    resolved["output"] = resolved_output;
  }
  // filters (after output: their cutoffs must lie below half the record rate)
  if (const YAML::Node filters = root["filters"]; filters.IsDefined() && !filters.IsNull()) {
    if (!filters.IsSequence()) {
      d.error(location_of(path, filters), "filters", "expected a list of filters");
    } else {
      YAML::Node resolved_filters(YAML::NodeType::Sequence);
      for (std::size_t i = 0; i < filters.size(); ++i) {
        const std::string key = "filters[" + std::to_string(i) + "]";
        const Params p = validate_params(kFilterSchema, filters[i], {path, key, base_dir}, d);
        if (!p.has("channels") || !p.has("cutoff")) continue;
        FilterConfig f;
        f.where = location_of(path, filters[i]);
        f.key_path = key;
        std::istringstream patterns(p.text("channels"));
        for (std::string pattern; patterns >> pattern;) f.channels.push_back(pattern);
        f.spec.band = parse_filter_band(p.text("band"));
        f.spec.order = static_cast<int>(p.integer("order"));
        f.spec.cutoff = p.real("cutoff");
        f.spec.upper_cutoff = p.real("upper_cutoff");
        f.zero_phase = p.boolean("zero_phase");
        f.suffix = p.text("suffix");
        const double nyquist = config.output.record_rate / 2;
        const double top =
            f.spec.band == FilterBand::BandPass ? f.spec.upper_cutoff : f.spec.cutoff;
        if (f.channels.empty()) {
          d.error(f.where, key + ".channels", "names no channel");
        } else if (f.spec.band == FilterBand::BandPass && f.spec.upper_cutoff <= f.spec.cutoff) {
          d.error(f.where, key + ".upper_cutoff", "must be above cutoff for a band-pass");
        } else if (nyquist > 0 && top >= nyquist) {
          d.error(f.where, key,
                  "a cutoff of " + format_number(top) +
                      " Hz is not below half of output.record_rate (" + format_number(nyquist) +
                      " Hz)");
        } else {
          config.filters.push_back(f);
        }
        resolved_filters.push_back(params_to_yaml(kFilterSchema, p));
      }
      resolved["filters"] = resolved_filters;
    }
  }
  if (config.output.record_rate > config.task.control_rate && config.task.control_rate > 0) {
    const YAML::Node output = root["output"];
    d.error(location_of(path, output.IsDefined() ? output : root), "output.record_rate",
            "is above task.control_rate (" + format_number(config.task.control_rate) + " Hz)");
  }

  // Errors in values given by --set point at the override, not at the file.
  std::vector<Diagnostic> items = d.items();
  std::stable_sort(items.begin(), items.end(), [](const Diagnostic& a, const Diagnostic& b) {
    return std::tie(a.where.file, a.where.line, a.where.column) <
           std::tie(b.where.file, b.where.line, b.where.column);
  });
  Diagnostics remapped;
  for (Diagnostic diag : items) {
    for (const Override& o : overrides) {
      if (diag.key_path == o.key_path || diag.key_path.rfind(o.key_path + ".", 0) == 0) {
        diag.where = {"--set " + o.key_path + "=" + o.value, 0, 0};
      }
    }
    remapped.error(diag.where, diag.key_path, diag.message);
  }
  if (!remapped.empty()) throw InputError(std::move(remapped));
  config.resolved = resolved;
  return config;
}

}  // namespace gaitlab
