#include "gaitlab/config/pipeline_config.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <sstream>

#include "gaitlab/common/format.hpp"
#include "gaitlab/common/yaml_source.hpp"
#include "gaitlab/plan/swing_profile.hpp"
#include "gaitlab/plan/walking_planner.hpp"
#include "gaitlab/plugin/export.hpp"
#include "gaitlab/plugin/gait.hpp"
#include "gaitlab/plugin/loader.hpp"
#include "gaitlab/plugin/schema.hpp"
#include "gaitlab/plugin/terrain_source.hpp"
#include "gaitlab/robot/dynamics.hpp"
#include "gaitlab/robot/kinematics.hpp"
#include "gaitlab/robot/robot_model.hpp"
#include "gaitlab/robot/robot_search.hpp"
#include "gaitlab/robot/urdf_import.hpp"

namespace gaitlab {
namespace fs = std::filesystem;
namespace {

// The longest spell of a gait's cycle, as a share of it, on one set of fewer than three feet
// (no support polygon: the body is carried on a line or a point, until a foot lands or
// lifts). Sampled from the gait's own phases over one cycle, taken as periodic (a spell may
// wrap).
double longest_share_on_a_line(Gait& gait, std::size_t legs) {
  constexpr int kSamples = 720;
  std::vector<LegPhase> phases(legs);
  std::vector<std::vector<bool>> down(kSamples, std::vector<bool>(legs));
  for (int k = 0; k < kSamples; ++k) {
    gait.phases(gait.cycle_time() * (k + 0.5) / kSamples, std::nullopt, phases);  // mid-sample
    for (std::size_t i = 0; i < legs; ++i) down[static_cast<std::size_t>(k)][i] = !phases[i].swing;
  }
  const auto on_a_line = [&](int k) {
    const std::vector<bool>& feet = down[static_cast<std::size_t>(k % kSamples)];
    return std::count(feet.begin(), feet.end(), true) < 3;
  };
  int longest = 0, run = 0;
  for (int k = 0; k < 2 * kSamples; ++k) {  // twice round, for a spell across the cycle's end
    const bool same = k > 0 && down[static_cast<std::size_t>(k % kSamples)] ==
                                   down[static_cast<std::size_t>((k - 1) % kSamples)];
    run = !on_a_line(k) ? 0 : same ? run + 1 : 1;
    longest = std::max(longest, std::min(run, kSamples));
  }
  return static_cast<double>(longest) / kSamples;
}

constexpr ParamSpec kTaskSchema[] = {
    real_param("duration", "20.0", 1e-3, 1e6, "s", "simulated time of the run"),
    integer_param("seed", "1", 0, 9.0e15,
                  "seed for every random choice of the run (terrain, engines)"),
    real_param("control_rate", "1000.0", 1, 1e5, "Hz",
               "rate of planner and controller updates (computed torque wants 1 kHz)"),
    bool_param("stop_on_arrival", "false",
               "a simulated run ends when the robot arrives, so its statistics are of the walk "
               "only (a kinematic run always does)"),
    choice_param("on_fall", "stop", "stop|continue",
                 "a fall (held for 0.25 s) ends the run, so no metric is of a fallen robot; "
                 "continue: it is recorded and the run goes on"),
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
    if (index == parent.size()) {  // one past the end: appended
      parent.push_back(value);
      return;
    }
    if (index > parent.size()) {
      throw InputError({"--set", 0, 0}, o.key_path, "list index " + last + " is out of range");
    }
    parent[index] = value;
  } else {
    parent[last] = value;
  }
}

// Reads one config file: one small reader per section, every error into one Diagnostics.
class ConfigReader {
 public:
  ConfigReader(std::string file, const std::string& base_dir, const YAML::Node& root,
               Diagnostics& d)
      : file_(std::move(file)),
        base_dir_(fs::absolute(base_dir).lexically_normal().string()),
        root_(root),
        d_(d) {}

  std::string resolve(const std::string& p) const {
    fs::path path(p);
    if (path.is_relative()) path = fs::path(base_dir_) / path;
    return path.lexically_normal().string();
  }

  void check_top_level_keys() {
    YamlMap top(root_, file_, "", d_);
    for (const char* key : kTopLevelKeys) top.mark_used(key);
    top.reject_unknown_keys();
  }

  // plugin_paths first: they decide which plugins the stages can name.
  void read_plugin_paths(PipelineConfig& config) {
    const YAML::Node pp = root_["plugin_paths"];
    if (!pp.IsDefined() || pp.IsNull()) return;
    if (!pp.IsSequence()) {
      d_.error(location_of(file_, pp), "plugin_paths", "expected a list of folders");
      return;
    }
    YAML::Node resolved_paths(YAML::NodeType::Sequence);
    for (std::size_t i = 0; i < pp.size(); ++i) {
      const std::string key = "plugin_paths[" + std::to_string(i) + "]";
      std::string folder;
      if (!read_string(pp[i], file_, key, d_, folder)) continue;
      const std::string p = resolve(folder);
      std::error_code ec;
      if (!fs::is_directory(p, ec)) {
        d_.error(location_of(file_, pp[i]), key, "folder not found: " + p);
        continue;
      }
      config.plugin_paths.push_back(p);
      resolved_paths.push_back(p);
    }
    resolved_["plugin_paths"] = resolved_paths;
  }

  // robot: a robot file, or for a URDF a mapping {urdf: FILE, ...} that is its overlay.
  // The model is loaded here, once: the run uses it.
  void read_robot(PipelineConfig& config) {
    const YAML::Node robot = root_["robot"];
    if (!robot.IsDefined()) {
      d_.error(location_of(file_, root_), "robot", "is required but missing");
      return;
    }
    std::string robot_path;
    bool named = false;
    if (robot.IsMap()) {
      if (!robot["urdf"].IsDefined()) {
        d_.error(location_of(file_, robot), "robot",
                 "a robot mapping is a URDF's overlay: it needs urdf: FILE");
        return;
      }
      named = read_string(robot["urdf"], file_, "robot.urdf", d_, robot_path);
    } else {
      named = read_string(robot, file_, "robot", d_, robot_path);
    }
    if (!named) return;
    // Beside the config first, then in the robot search path (robot_search.hpp).
    std::vector<std::string> searched;
    config.robot_file = find_robot_file(robot_path, base_dir_, searched);
    if (config.robot_file.empty()) {
      std::string where;
      for (const std::string& s : searched) where += (where.empty() ? "" : ", ") + s;
      d_.error(location_of(file_, robot.IsMap() ? robot["urdf"] : robot), "robot",
               "robot file '" + robot_path + "' not found (searched: " + where + ")");
      return;
    }
    config.robot = RobotSource{
        config.robot_file,
        robot.IsMap() ? std::make_shared<const YAML::Node>(YAML::Clone(robot)) : nullptr, file_};
    try {
      config.robot_model = std::make_shared<const RobotModel>(load_robot(config.robot));
    } catch (const InputError& e) {
      d_.append(e.diagnostics());
    }
    if (!robot.IsMap()) {
      resolved_["robot"] = config.robot_file;
      return;
    }
    YAML::Node resolved_robot = YAML::Clone(robot);
    resolved_robot["urdf"] = config.robot_file;
    if (resolved_robot["package_paths"].IsMap()) {
      for (auto kv : resolved_robot["package_paths"]) {
        if (kv.second.IsScalar()) kv.second = resolve(kv.second.as<std::string>());
      }
    }
    resolved_["robot"] = resolved_robot;
  }

  // terrain, physics, gait, controller: each optional, each {type, params}.
  void read_stages(PipelineConfig& config, const PluginRegistry& registry) {
    struct Slot {
      const char* name;
      PluginKind kind;
      std::optional<StageConfig>* target;
    };
    for (const Slot& slot : {Slot{"terrain", PluginKind::Terrain, &config.terrain},
                             Slot{"physics", PluginKind::Physics, &config.physics},
                             Slot{"gait", PluginKind::Gait, &config.gait},
                             Slot{"controller", PluginKind::Controller, &config.controller}}) {
      const YAML::Node node = root_[slot.name];
      if (!node.IsDefined() || node.IsNull()) continue;
      YAML::Node resolved_stage;
      *slot.target = stage(node, slot.name, slot.kind, registry, resolved_stage);
      if (*slot.target) resolved_[slot.name] = resolved_stage;
    }
  }

  void read_analysers(PipelineConfig& config, const PluginRegistry& registry) {
    const YAML::Node list = root_["analysers"];
    if (!list.IsDefined() || list.IsNull()) return;
    if (!list.IsSequence()) {
      d_.error(location_of(file_, list), "analysers", "expected a list of {type, params}");
      return;
    }
    YAML::Node resolved_list(YAML::NodeType::Sequence);
    for (std::size_t i = 0; i < list.size(); ++i) {
      YAML::Node resolved_stage;
      auto s = stage(list[i], "analysers[" + std::to_string(i) + "]", PluginKind::Analyser,
                     registry, resolved_stage);
      if (!s) continue;
      resolved_list.push_back(resolved_stage);
      config.analysers.push_back(std::move(*s));
    }
    resolved_["analysers"] = resolved_list;
  }

  // task: waypoints, then the scalar settings against their schema.
  void read_task(PipelineConfig& config) {
    YAML::Node task = root_["task"];
    if (task.IsDefined() && !task.IsNull() && !task.IsMap()) {
      d_.error(location_of(file_, task), "task", "expected a map of keys");
      task = YAML::Node(YAML::NodeType::Undefined);
    }
    const YAML::Node waypoints = task.IsDefined() && task.IsMap()
                                     ? task["waypoints"]
                                     : YAML::Node(YAML::NodeType::Undefined);
    config.task.waypoints = waypoints.IsDefined()
                                ? read_waypoints(waypoints)
                                : std::vector<Eigen::Vector2d>{{0.0, 0.0}, {2.0, 0.0}};
    YAML::Node waypoints_out(YAML::NodeType::Sequence);
    for (const Eigen::Vector2d& p : config.task.waypoints) {
      YAML::Node wp(YAML::NodeType::Sequence);
      wp.push_back(format_number(p.x()));
      wp.push_back(format_number(p.y()));
      wp.SetStyle(YAML::EmitterStyle::Flow);
      waypoints_out.push_back(wp);
    }
    const Params p =
        validate_params(kTaskSchema, task, {file_, "task", base_dir_, {"waypoints"}}, d_);
    if (p.has("duration")) config.task.duration = p.real("duration");
    if (p.has("seed")) config.task.seed = static_cast<std::uint64_t>(p.integer("seed"));
    if (p.has("control_rate")) config.task.control_rate = p.real("control_rate");
    if (p.has("stop_on_arrival")) config.task.stop_on_arrival = p.boolean("stop_on_arrival");
    if (p.has("on_fall")) config.task.stop_on_fall = p.text("on_fall") == "stop";
    YAML::Node resolved_task(YAML::NodeType::Map);
    resolved_task["waypoints"] = waypoints_out;
    for (const auto& kv : params_to_yaml(kTaskSchema, p)) resolved_task[kv.first] = kv.second;
    resolved_["task"] = resolved_task;
  }

  void read_planner(PipelineConfig& config) {
    const std::span<const ParamSpec> schema = planner_schema();
    config.planner = validate_params(schema, root_["planner"], {file_, "planner", base_dir_}, d_);
    resolved_["planner"] = params_to_yaml(schema, config.planner);
  }

  void read_output(PipelineConfig& config) {
    const YAML::Node output = root_["output"];
    const Params p = validate_params(kOutputSchema, output, {file_, "output", base_dir_}, d_);
    if (p.has("folder")) {
      const bool given = output.IsDefined() && output.IsMap() && output["folder"].IsDefined();
      // A folder the config names resolves like every path in it; the default is
      // "runs" in the working directory, where a user looks for results.
      config.output.folder = given ? resolve(p.text("folder"))
                                   : (fs::current_path() / "runs").lexically_normal().string();
    }
    if (p.has("record_rate")) config.output.record_rate = p.real("record_rate");
    YAML::Node resolved_output = params_to_yaml(kOutputSchema, p);
    resolved_output["folder"] = config.output.folder;
    resolved_["output"] = resolved_output;
    if (config.output.record_rate > config.task.control_rate && config.task.control_rate > 0) {
      d_.error(location_of(file_, output.IsDefined() ? output : root_), "output.record_rate",
               "is above task.control_rate (" + format_number(config.task.control_rate) + " Hz)");
    }
  }

  // filters (after output: their cutoffs must lie below half the record rate).
  void read_filters(PipelineConfig& config) {
    const YAML::Node filters = root_["filters"];
    if (!filters.IsDefined() || filters.IsNull()) return;
    if (!filters.IsSequence()) {
      d_.error(location_of(file_, filters), "filters", "expected a list of filters");
      return;
    }
    YAML::Node resolved_filters(YAML::NodeType::Sequence);
    for (std::size_t i = 0; i < filters.size(); ++i) {
      const std::string key = "filters[" + std::to_string(i) + "]";
      const Params p = validate_params(kFilterSchema, filters[i], {file_, key, base_dir_}, d_);
      if (!p.has("channels") || !p.has("cutoff")) continue;
      if (auto f = filter(p, location_of(file_, filters[i]), key, config.output.record_rate)) {
        config.filters.push_back(std::move(*f));
      }
      resolved_filters.push_back(params_to_yaml(kFilterSchema, p));
    }
    resolved_["filters"] = resolved_filters;
  }

  // A gait's timing and step, where the config leaves them to their defaults, fit the robot
  // (docs/robots.md, "Stance and stride").
  void fit_gait_to_robot(PipelineConfig& config, Gait* gait) {
    if (!config.gait || !config.robot_model || gait == nullptr || !d_.empty()) return;
    const RobotModel& robot = *config.robot_model;
    Params& params = config.gait->params;
    // The params the config itself gives (yaml-cpp's const lookups: nothing is added).
    const YAML::Node& root = root_;
    YAML::Node given_params;
    if (const YAML::Node node = root["gait"]; node.IsDefined() && node.IsMap()) {
      if (const YAML::Node p = node["params"]; p.IsDefined()) given_params = p;
    }
    const auto given = [&](const char* key) {
      return given_params.IsMap() && given_params[key].IsDefined();
    };
    const auto derivable = [&](const char* key) { return params.has(key) && !given(key); };
    const auto set = [&](const char* key, double value) {
      params.set(key, value);
      resolved_["gait"]["params"][key] = format_number(value);
    };
    const auto at_most = [&](const char* key, double value) {
      if (derivable(key)) set(key, std::min(value, params.real(key)));
    };
    const double default_cycle = params.has("cycle_time") ? params.real("cycle_time") : 0;
    const double default_stride = params.has("stride_length") ? params.real("stride_length") : 0;
    // The share of a cycle the gait carries the body on fewer than three feet (below).
    double line_share = 0;
    // Last, the swing within the joints' speeds (the URDF's velocity): the planner asks no
    // joint for more than it can give. A swing's joint rates scale with its step over its
    // time; where the fastest is r times its joint's speed (swing_speed_ratio), a gait that
    // keeps three feet down takes a cycle r times as long (slower, and as stable), and one
    // that carries the body on two feet, whose cycle its fall bounds, a step (stride and
    // height) 1 / r as long. Twice: the rates are not quite linear in the step.
    const auto fit_to_joint_speeds = [&] {
      for (const char* key : {"cycle_time", "duty_factor", "stride_length", "step_height"}) {
        if (!params.has(key)) return;
      }
      for (int pass = 0; pass < 2; ++pass) {
        const double r =
            swing_speed_ratio(robot, params.real("stride_length"), params.real("step_height"),
                              (1 - params.real("duty_factor")) * params.real("cycle_time"));
        if (r <= 1) return;
        if (line_share <= 0 && derivable("cycle_time")) {
          set("cycle_time", params.real("cycle_time") * r);
        } else if (derivable("stride_length") && derivable("step_height")) {
          set("stride_length", params.real("stride_length") / r);
          set("step_height", params.real("step_height") / r);
        } else {
          return;
        }
      }
    };

    // The step: at most three quarters of the largest step every leg can make about its stance
    // foot (RobotModel::step_room, found with the derived stance), the foot lifted by at most
    // half that room and never higher than the gait's default. A stance the robot file gives
    // has no room found, and the gait's own step holds (the reference hexapod's is the
    // chapter's).
    const double room = robot.step_room();
    if (room > 0) at_most("step_height", 0.5 * room);
    if (room > 0 && gait->statically_stable()) {
      // Where the gait's own pattern keeps a support polygon under the body (three feet down
      // or more, placed so, throughout) the stride is bounded by the legs alone: a robot with
      // more room than the default stride takes the longer stride, in a cycle lengthened so
      // that the swing foot's acceleration (stride / cycle^2 at a given duty) is the
      // default's. A big robot then walks faster, as the same gait scaled by dynamic
      // similarity would. The crawl on four legs is not such a gait: its body must sway into
      // each next triangle of feet, and a longer stride makes that sway longer (the sample
      // quadruped's at 0.24 m left its triangle 7 % of the time).
      const double stride = 1.5 * room;
      if (derivable("stride_length") && derivable("cycle_time") && stride > default_stride &&
          default_stride > 0) {
        set("stride_length", stride);
        set("cycle_time", default_cycle * std::sqrt(stride / default_stride));
      } else {
        at_most("stride_length", stride);
      }
      fit_to_joint_speeds();
      return;
    }
    if (room > 0) at_most("stride_length", 1.5 * room);
    if (!params.has("cycle_time")) return;  // nothing to time
    // The share of a cycle the gait carries the body on fewer than three feet (a trot's
    // diagonal pair); none for one that keeps three down throughout (the crawl).
    try {
      line_share = longest_share_on_a_line(*gait, robot.leg_count());
    } catch (const std::exception&) {
      return;  // a gait that fails on its phases fails its run, which names it
    }
    if (line_share <= 0) {
      fit_to_joint_speeds();
      return;
    }
    // The cycle: where the gait carries the body on fewer than three feet, it falls about their
    // line as a linear inverted pendulum of time constant tau = sqrt(z / g), z the standing
    // centre of mass's height: an error in where it stands over the line grows as
    // cosh(t / tau). The longest such spell lasts at most acosh(1.5) tau (0.96 tau), so that
    // the error grows by at most half before the next feet land (the zoo's quadrupeds measured
    // at 1.27, 1.5, 2 and 3: docs/notes/quadruped-balance.md).
    const double z = stance_body_height(robot) +
                     robot_centre_of_mass(robot, Eigen::Vector3d::Zero(),
                                          Eigen::Matrix3d::Identity(), robot.standing_q())
                         .z();
    if (!(z > 0)) return;
    at_most("cycle_time", std::acosh(1.5) * std::sqrt(z / kStandardGravity) / line_share);
    // The stride shortened with the cycle, so the feet swing no faster than at the gait's
    // defaults (the same stride in a shorter swing would land them harder: its acceleration
    // grows as the square of the time's inverse).
    if (params.has("stride_length")) {
      at_most("stride_length",
              params.real("stride_length") * params.real("cycle_time") / default_cycle);
    }
    fit_to_joint_speeds();
  }

  // A gait that cannot drive this robot (tripod on four legs) is refused here, not mid-run.
  // Only the gait's own code can tell, so this is the one plugin object validation makes;
  // checked once the robot and the stages are valid (a gait with invalid params cannot be
  // made). Returns the gait, prepared for the robot (none where it was refused).
  PluginPtr<Gait> check_gait(const PipelineConfig& config) {
    if (!config.gait || !config.robot_model || !d_.empty()) return nullptr;
    try {
      PluginPtr<Gait> gait = create_plugin<Gait>(config.gait->module, config.gait->params);
      gait->prepare(*config.robot_model);
      return gait;
    } catch (const std::exception& e) {
      d_.error(config.gait->where, "gait",
               config.gait->type + " cannot drive robot " + config.robot_model->name() + ": " +
                   e.what());
    }
    return nullptr;
  }

  // Every waypoint (the first is the start) of a walk must lie on the terrain, the robot's
  // footprint (its standing feet, with their radius) inside the grid: a walk off its edge would
  // fall off the known ground (the run would end as left_terrain). The terrain is produced for the
  // task's seed, as the run will, once the rest is valid; one that fails to produce is the
  // run's to report, naming it.
  void check_waypoints_on_terrain(PipelineConfig& config) {
    if (!config.terrain || !config.robot_model || !d_.empty()) return;
    try {
      config.terrain_grid = std::make_shared<const Heightfield>(
          create_plugin<TerrainSource>(config.terrain->module, config.terrain->params)
              ->produce({config.task.seed}));
    } catch (const std::exception&) {
      return;
    }
    const Heightfield* terrain = config.terrain_grid.get();
    double footprint = 0;
    for (const LegModel& leg : config.robot_model->legs()) {
      const Eigen::Vector3d foot = standing_foot(leg);
      footprint = std::max(footprint, foot.head<2>().norm() + leg.foot_radius);
    }
    const Eigen::Vector2d lo = terrain->extent_min().array() + footprint;
    const Eigen::Vector2d hi = terrain->extent_max().array() - footprint;
    const YAML::Node& root = root_;
    YAML::Node list;
    if (const YAML::Node task = root["task"]; task.IsDefined() && task.IsMap())
      list = task["waypoints"];
    // A robot without a gait stands where it starts: only the start must be on the ground.
    const std::size_t checked = config.gait ? config.task.waypoints.size() : 1;
    for (std::size_t i = 0; i < std::min(checked, config.task.waypoints.size()); ++i) {
      const Eigen::Vector2d& p = config.task.waypoints[i];
      if ((p.array() >= lo.array()).all() && (p.array() <= hi.array()).all()) continue;
      const SourceLocation where = list.IsDefined() && list.IsSequence() && i < list.size()
                                       ? location_of(file_, list[i])
                                       : location_of(file_, root);
      char text[320];
      std::snprintf(text, sizeof text,
                    "(%g, %g) is off the terrain %s: waypoints must lie within x %.3f..%.3f m, "
                    "y %.3f..%.3f m (the grid less the robot's %.3f m footprint)",
                    p.x(), p.y(), config.terrain->type.c_str(), lo.x(), hi.x(), lo.y(), hi.y(),
                    footprint);
      d_.error(where, "task.waypoints[" + std::to_string(i) + "]", text);
    }
  }

  // The backend must be able to do what the config asks of it (gz-physics' named features):
  // collide with a heightfield, and take the command mode the controller produces. Both
  // are descriptor data: no plugin object is made.
  void check_capabilities(const PipelineConfig& config) {
    if (!config.physics) return;
    CommandMode mode = CommandMode::PositionServo;
    std::string why_mode = "no controller: the joints follow the plan by position servo";
    if (config.controller) {
      mode = config.controller->module->descriptor().command_mode;
      why_mode = "controller " + config.controller->type + " commands " +
                 (mode == CommandMode::Torque ? "torques" : "position-servo targets");
    }
    const std::uint32_t needed =
        kCapHeightfield | (mode == CommandMode::Torque ? kCapTorqueMode : kCapPositionServo);
    const std::uint32_t missing = needed & ~config.physics->module->descriptor().capabilities;
    for (const std::string& name : capability_names(missing)) {
      d_.error(location_of(file_, root_["physics"]["type"]), "physics.type",
               config.physics->type + " lacks the capability '" + name + "' this config needs" +
                   (name == "heightfield" ? std::string(" (terrain)") : " (" + why_mode + ")"));
    }
  }

  // Every channel the run will record is known now: the analysers' from their descriptors.
  // A filter naming none, or two stages recording one name, is an error before the run.
  void check_channels(PipelineConfig& config) {
    if (!config.robot_model || !d_.empty()) return;
    for (StageConfig& stage : config.analysers) {
      try {
        stage.channels = stage.module->channels(stage.params, *config.robot_model);
      } catch (const std::exception& e) {
        d_.error(stage.where, stage.slot,
                 stage.type + " could not declare its channels (" + stage.module->path() +
                     "): " + e.what());
      }
    }
    if (!d_.empty()) return;
    try {
      std::vector<StageChannels> analysers;
      for (const StageConfig& stage : config.analysers)
        analysers.push_back({stage.where, stage.slot, stage.type, stage.channels});
      std::vector<std::string> names;
      for (const ChannelSpec& c :
           run_channels(*config.robot_model, config.physics.has_value(), analysers))
        names.push_back(c.name);
      match_filter_channels(config.filters, names);
    } catch (const InputError& e) {
      d_.append(e.diagnostics());
    }
  }

  YAML::Node resolved() const { return resolved_; }

 private:
  std::vector<Eigen::Vector2d> read_waypoints(const YAML::Node& waypoints) {
    std::vector<Eigen::Vector2d> out;
    if (!waypoints.IsSequence() || waypoints.size() == 0) {
      d_.error(location_of(file_, waypoints), "task.waypoints",
               "expected a non-empty list of [x, y]");
      return out;
    }
    for (std::size_t i = 0; i < waypoints.size(); ++i) {
      const std::string wp_path = "task.waypoints[" + std::to_string(i) + "]";
      const YAML::Node wp = waypoints[i];
      Eigen::Vector2d p;
      if (!wp.IsSequence() || wp.size() != 2) {
        d_.error(location_of(file_, wp), wp_path, "expected [x, y] in metres");
        continue;
      }
      if (read_real(wp[0], file_, wp_path + "[0]", d_, p.x()) &&
          read_real(wp[1], file_, wp_path + "[1]", d_, p.y())) {
        out.push_back(p);
      }
    }
    return out;
  }

  std::optional<FilterConfig> filter(const Params& p, const SourceLocation& where,
                                     const std::string& key, double record_rate) {
    FilterConfig f;
    f.where = where;
    f.key_path = key;
    std::istringstream patterns(p.text("channels"));
    for (std::string pattern; patterns >> pattern;) f.channels.push_back(pattern);
    f.spec.band = parse_filter_band(p.text("band"));
    f.spec.order = static_cast<int>(p.integer("order"));
    f.spec.cutoff = p.real("cutoff");
    f.spec.upper_cutoff = p.real("upper_cutoff");
    f.zero_phase = p.boolean("zero_phase");
    f.suffix = p.text("suffix");
    const double nyquist = record_rate / 2;
    const double top = f.spec.band == FilterBand::BandPass ? f.spec.upper_cutoff : f.spec.cutoff;
    if (f.channels.empty()) {
      d_.error(f.where, key + ".channels", "names no channel");
    } else if (f.spec.band == FilterBand::BandPass && f.spec.upper_cutoff <= f.spec.cutoff) {
      d_.error(f.where, key + ".upper_cutoff", "must be above cutoff for a band-pass");
    } else if (nyquist > 0 && top >= nyquist) {
      d_.error(f.where, key,
               "a cutoff of " + format_number(top) +
                   " Hz is not below half of output.record_rate (" + format_number(nyquist) +
                   " Hz)");
    } else {
      return f;
    }
    return std::nullopt;
  }

  // Reads {type, params} for `slot`, expecting a plugin of `kind`.
  std::optional<StageConfig> stage(const YAML::Node& node, const std::string& slot, PluginKind kind,
                                   const PluginRegistry& registry, YAML::Node& resolved_out) {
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
    std::shared_ptr<const PluginModule> module = registry.find(*type, why);
    if (!module) {
      if (!registry.problems().empty()) {
        why += "; " + std::to_string(registry.problems().size()) +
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
    stage.where = location_of(file_, node);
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

  std::string file_;
  std::string base_dir_;
  YAML::Node root_;
  Diagnostics& d_;
  YAML::Node resolved_{YAML::NodeType::Map};
};

// Errors in values given by --set point at the override, not at the file; all in file order.
Diagnostics point_at_overrides(const Diagnostics& d, const std::vector<Override>& overrides) {
  std::vector<Diagnostic> items = d.items();
  std::stable_sort(items.begin(), items.end(), [](const Diagnostic& a, const Diagnostic& b) {
    return std::tie(a.where.file, a.where.line, a.where.column) <
           std::tie(b.where.file, b.where.line, b.where.column);
  });
  Diagnostics remapped;
  for (Diagnostic diag : items) {
    for (const Override& o : overrides) {
      if (diag.key_path == o.key_path || diag.key_path.rfind(o.key_path + ".", 0) == 0 ||
          diag.key_path.rfind(o.key_path + "[", 0) == 0) {
        diag.where = {"--set " + o.key_path + "=" + o.value, 0, 0};
      }
    }
    remapped.error(diag.where, diag.key_path, diag.message);
  }
  return remapped;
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

namespace {

PipelineConfig read_pipeline_config(YAML::Node root, const std::string& source,
                                    const std::string& base_dir,
                                    const std::vector<Override>& overrides,
                                    const std::vector<std::string>& plugin_folders) {
  if (!root.IsMap())
    throw InputError(location_of(source, root), "", "a config must be a map of keys");
  for (const Override& o : overrides) apply_override(root, o);

  Diagnostics d;
  PipelineConfig config;
  config.file = source;
  ConfigReader reader(source, base_dir, root, d);
  reader.check_top_level_keys();
  reader.read_plugin_paths(config);
  std::vector<std::string> folders = plugin_folders;
  folders.insert(folders.end(), config.plugin_paths.begin(), config.plugin_paths.end());
  PluginRegistry registry = PluginRegistry::scan(folders);
  registry.set_python_folders({base_dir});
  reader.read_robot(config);
  reader.read_stages(config, registry);
  reader.read_analysers(config, registry);
  reader.read_task(config);
  reader.read_planner(config);
  reader.read_output(config);
  reader.read_filters(config);
  reader.fit_gait_to_robot(config, reader.check_gait(config).get());
  reader.check_waypoints_on_terrain(config);
  reader.check_capabilities(config);
  reader.check_channels(config);

  const Diagnostics located = point_at_overrides(d, overrides);
  if (!located.empty()) throw InputError(located);
  config.resolved = reader.resolved();
  return config;
}

}  // namespace

PipelineConfig load_pipeline_config(const std::string& path, const std::vector<Override>& overrides,
                                    const std::vector<std::string>& plugin_folders) {
  return read_pipeline_config(load_yaml_file(path), path, fs::absolute(path).parent_path().string(),
                              overrides, plugin_folders);
}

PipelineConfig load_pipeline_config_text(const std::string& text, const std::string& source_name,
                                         const std::string& base_dir,
                                         const std::vector<Override>& overrides,
                                         const std::vector<std::string>& plugin_folders) {
  return read_pipeline_config(load_yaml_text(text, source_name), source_name, base_dir, overrides,
                              plugin_folders);
}

}  // namespace gaitlab
