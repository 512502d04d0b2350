#include "run_writer.hpp"

#include <filesystem>
#include <nlohmann/json.hpp>

#include "gaitlab/pipeline/channel_filters.hpp"
#include "gaitlab/version.hpp"

namespace gaitlab {
namespace fs = std::filesystem;
namespace {

// Sets "a.b.c" inside `root`, making objects on the way.
void set_path(nlohmann::json& root, const std::string& path, const nlohmann::json& value) {
  nlohmann::json* node = &root;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = path.find('.', start);
    if (dot == std::string::npos) {
      (*node)[path.substr(start)] = value;
      return;
    }
    node = &(*node)[path.substr(start, dot - start)];
    start = dot + 1;
  }
}

nlohmann::json section_json(const SummarySection& section) {
  nlohmann::json out = nlohmann::json::object();
  for (const auto& [key, value] : section) {
    set_path(out, key, std::visit([](const auto& x) { return nlohmann::json(x); }, value));
  }
  return out;
}

nlohmann::json plugin_json(const StageConfig& stage) {
  return {{"type", stage.type},
          {"version", stage.module->descriptor().version},
          {"file", stage.module->path()}};
}

nlohmann::json summary_json(const BuiltRun& run, const RunRecord& record) {
  const PipelineConfig& config = run.config;
  nlohmann::json summary;
  summary["gaitlab_version"] = version();
  // The config file; a config given in memory has only its source name.
  std::error_code ec;
  summary["config"] = fs::is_regular_file(config.file, ec)
                          ? fs::absolute(config.file).lexically_normal().string()
                          : config.file;
  summary["seed"] = config.task.seed;
  if (config.gait) summary["plugins"]["gait"] = plugin_json(*config.gait);
  if (config.terrain) summary["plugins"]["terrain"] = plugin_json(*config.terrain);
  if (config.physics) summary["plugins"]["physics"] = plugin_json(*config.physics);
  if (config.controller) summary["plugins"]["controller"] = plugin_json(*config.controller);
  for (const StageConfig& s : config.analysers) {
    summary["plugins"]["analysers"].push_back(plugin_json(s));
  }
  for (std::size_t i = 0; i < config.analysers.size(); ++i) {
    // A type given twice (e.g. with other params) gets "type#2", "type#3", ...
    const std::string& type = config.analysers[i].type;
    std::string key = type;
    for (int n = 2; summary.contains(key); ++n) key = type + "#" + std::to_string(n);
    const auto& section = record.analyser_sections[i];
    summary[key] = section ? section_json(*section) : nlohmann::json::object();
  }
  if (record.controller_section) {
    summary[config.controller->type] = section_json(*record.controller_section);
  }
  const double sim_time = run.clock.time(record.last_step);
  // `completed`: ran its duration or arrived; never with a fall, an early end or an error.
  const std::string& status = record.ending.status;
  const bool completed = status == "completed" || status == "arrived";
  summary["run"] = {
      {"status", status},
      {"status_detail", record.ending.detail},
      {"status_time", record.ending.time},
      {"mode", run.physics ? "simulated" : "kinematic"},
      {"backend", config.physics ? config.physics->type : "none"},
      {"gait", config.gait ? config.gait->type : "none (standing)"},
      {"controller", config.controller ? config.controller->type : "none (position servo)"},
      {"timestep", run.clock.dt},
      {"sim_time", sim_time},
      {"wall_time", record.wall_time},
      {"real_time_factor", record.wall_time > 0 ? sim_time / record.wall_time : 0.0},
      {"completed", completed},
      {"fell", record.fell},
      {"arrived", record.arrived},
      {"distance_to_goal", record.distance_to_goal},
      {"speed_command", run.planner->speed()},
      {"events", record.events.size()}};
  if (!record.error.empty()) summary["run"]["error"] = record.error;
  // What the robot's import warned of: a repaired inertia or a missing mesh belongs to the
  // run's record.
  summary["robot"] = {{"name", config.robot_model ? config.robot_model->name() : ""},
                      {"warnings", config.robot_model ? config.robot_model->warnings()
                                                      : std::vector<std::string>{}}};
  if (record.failure) {
    const PluginFailure& f = *record.failure;
    summary["run"]["failure"] = {{"plugin", f.type},
                                 {"slot", f.slot},
                                 {"step", f.step},
                                 {"time", f.time},
                                 {"message", f.message}};
  }
  return summary;
}

}  // namespace

void write_run_folder(const std::string& folder, const BuiltRun& run, RunRecord& record,
                      StageClock& stage_clock) {
  const PipelineConfig& config = run.config;
  const fs::path dir(folder);
  std::vector<std::vector<double>> filtered;
  if (!record.filter_inputs.empty()) {
    const auto timing = stage_clock.time(stage_clock.stage("filters", false));
    filtered = filter_channels(config.filters, record.filter_inputs,
                               1.0 / (static_cast<double>(run.clock.record_every) * run.clock.dt),
                               record.series);
  }
  {
    const auto timing = stage_clock.time(stage_clock.stage("write timeseries.csv", false));
    record.series.write_csv(filtered);
  }
  const auto timing = stage_clock.time(stage_clock.stage("write events.csv, summary.json", false));
  write_file_atomically((dir / "events.csv").string(), events_to_csv(record.events));
  // summary.json last: its presence says the run folder is complete.
  write_file_atomically((dir / "summary.json").string(), summary_json(run, record).dump(2) + "\n");
}

}  // namespace gaitlab
