// The gaitlab command: plugins, validate, run, study, crosscheck, terrain, robot.
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "crosscheck.hpp"
#include "gaitlab/common/yaml_source.hpp"
#include "gaitlab/config/pipeline_config.hpp"
#include "gaitlab/pipeline/crash_report.hpp"
#include "gaitlab/pipeline/interrupt.hpp"
#include "gaitlab/pipeline/run.hpp"
#include "gaitlab/plugin/loader.hpp"
#include "gaitlab/plugin/schema.hpp"
#include "gaitlab/plugin/terrain_source.hpp"
#include "gaitlab/robot/robot_search.hpp"
#include "gaitlab/robot/urdf_import.hpp"
#include "gaitlab/terrain/terrain_tools.hpp"
#include "gaitlab/version.hpp"
#include "new_plugin.hpp"
#include "plots.hpp"
#include "replay.hpp"
#include "robot_info.hpp"
#include "study.hpp"
#include "terrain_convert.hpp"

namespace {

std::vector<gaitlab::Override> parse_overrides(const std::vector<std::string>& sets) {
  std::vector<gaitlab::Override> out;
  for (const std::string& s : sets) out.push_back(gaitlab::parse_override(s));
  return out;
}

int list_plugins() {
  const auto registry = gaitlab::PluginRegistry::scan(gaitlab::default_plugin_folders());
  std::cout << "kind        type                      version  summary\n";
  for (const auto& e : registry.entries()) {
    std::printf("%-11s %-25s %-8s %s\n            %s\n", gaitlab::to_string(e.kind), e.type.c_str(),
                e.version.c_str(), e.summary.c_str(), e.path.c_str());
  }
  std::cout << "searched:";
  for (const auto& f : registry.folders()) std::cout << " " << f;
  std::cout << "\n";
  for (const auto& p : registry.problems()) std::cerr << "error: " << p << "\n";
  return registry.problems().empty() ? 0 : 1;
}

int describe_plugin(const std::string& type) {
  auto registry = gaitlab::PluginRegistry::scan(gaitlab::default_plugin_folders());
  registry.set_python_folders({std::filesystem::current_path().string()});
  std::string why;
  const auto module = registry.find(type, why);
  if (!module) {
    std::cerr << "error: " << why << "\n";
    return 1;
  }
  const auto& d = module->descriptor();
  std::cout << d.type_name << " " << d.version << " (" << gaitlab::to_string(d.kind) << ")\n  "
            << d.summary << "\n  file: " << module->path() << "\nparameters:\n"
            << gaitlab::describe_schema(gaitlab::schema_of(d));
  // An analyser's channels depend on its params and the robot: those of its defaults on the
  // reference hexapod (the installed robot), as timeseries.csv would name them.
  if (d.kind == gaitlab::PluginKind::Analyser) {
    std::vector<std::string> searched;
    const std::string robot_file = gaitlab::find_robot_file("hexapod.yaml", "", searched);
    if (!robot_file.empty()) {
      gaitlab::Diagnostics diagnostics;
      const gaitlab::Params defaults = gaitlab::validate_params(
          gaitlab::schema_of(d), YAML::Node(), {"<defaults>", "params", ""}, diagnostics);
      const gaitlab::RobotModel robot = gaitlab::load_robot_file(robot_file);
      const auto channels = module->channels(defaults, robot);
      std::cout << "channels (default params, on the reference hexapod; per joint or leg for "
                   "another robot):\n";
      for (const gaitlab::ChannelSpec& c : channels)
        std::cout << "  " << c.name << " [" << c.unit << "]\n";
    }
  }
  return 0;
}

// The terrain a SOURCE names: a pipeline config's terrain stage, or a terrain file read by
// the plugin its extension picks, with `--param key=value` for that plugin's params.
gaitlab::Heightfield load_terrain(const std::string& source,
                                  const std::vector<std::string>& param_args,
                                  const std::vector<gaitlab::Override>& overrides) {
  std::string ext = std::filesystem::path(source).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  if (ext == ".yaml" || ext == ".yml") {
    const auto config =
        gaitlab::load_pipeline_config(source, overrides, gaitlab::default_plugin_folders());
    if (!config.terrain)
      throw gaitlab::InputError({source, 0, 0}, "terrain", "the config has no terrain stage");
    return gaitlab::run_terrain(config);
  }
  const std::string type = (ext == ".png" || ext == ".pgm" || ext == ".asc" || ext == ".csv")
                               ? "terrain.heightmap"
                           : (ext == ".pcd" || ext == ".ply") ? "terrain.pointcloud"
                           : (ext == ".bt" || ext == ".ot")   ? "terrain.octomap"
                                                              : "";
  if (type.empty()) {
    throw gaitlab::InputError({source, 0, 0}, "",
                              "unknown terrain file type '" + ext + "'; give a config instead");
  }
  const auto registry = gaitlab::PluginRegistry::scan(gaitlab::default_plugin_folders());
  std::string why;
  const auto module = registry.find(type, why);
  if (!module) throw gaitlab::InputError({source, 0, 0}, "", why);
  // A stage sidecar beside the file (FILE.yaml, as `terrain convert` writes one) gives the
  // params the file needs (an image's resolution and height range); --param overrides them.
  const std::string sidecar = source + ".yaml";
  std::string params_source = "--param";
  YAML::Node params(YAML::NodeType::Map);
  std::error_code ec;
  if (std::filesystem::is_regular_file(sidecar, ec)) {
    const YAML::Node stage = gaitlab::load_yaml_file(sidecar);
    if (!stage.IsMap() || !stage["type"].IsScalar() || stage["type"].Scalar() != type ||
        !stage["params"].IsMap()) {
      throw gaitlab::InputError(
          gaitlab::location_of(sidecar, stage), "",
          "a terrain sidecar is a " + type + " stage: {type: " + type + ", params: {...}}");
    }
    params = YAML::Clone(stage["params"]);
    params_source = sidecar;
  }
  params["file"] = std::filesystem::absolute(source).string();
  for (const std::string& arg : param_args) {
    const gaitlab::Override o = gaitlab::parse_override(arg);
    params[o.key_path] = gaitlab::load_yaml_text(o.value, "--param " + o.key_path);
  }
  gaitlab::Diagnostics d;
  const gaitlab::Params p = gaitlab::validate_params(gaitlab::schema_of(module->descriptor()),
                                                     params, {params_source, "params", ""}, d);
  if (!d.empty()) throw gaitlab::InputError(d);
  return gaitlab::create_plugin<gaitlab::TerrainSource>(module, p)->produce({0});
}

// A run's replay.html, after the run: a convenience on top of the result files like the plots,
// so a failure (no player built) is a warning.
void write_run_replay(const std::string& folder) {
  try {
    gaitlab::cli::write_replay({folder}, (std::filesystem::path(folder) / "replay.html").string());
  } catch (const std::exception& e) {
    spdlog::warn("no replay.html for {}: {}", folder, e.what());
  }
}

// A progress line on stderr (sim time, real-time factor, ETA) about once a second, when
// stderr is a terminal; nothing otherwise.
bool progress_shown = false;
gaitlab::ProgressCallback progress_line() {
  if (isatty(fileno(stderr)) == 0) return {};
  return [next = 0.0](const gaitlab::RunProgress& p) mutable {
    if (p.wall_time < next) return;
    next = p.wall_time + 1.0;
    const double rtf = p.wall_time > 0 ? p.sim_time / p.wall_time : 0.0;
    std::fprintf(stderr, "\r  t = %.1f / %.1f s   real-time factor %.1f   ETA %.0f s   ",
                 p.sim_time, p.duration, rtf, rtf > 0 ? (p.duration - p.sim_time) / rtf : 0.0);
    progress_shown = true;
  };
}
void clear_progress_line() {
  if (progress_shown) std::fprintf(stderr, "\r%70s\r", "");
  progress_shown = false;
}

// The executor's options, the same for a study and a crosscheck.
void add_executor_options(CLI::App* command, gaitlab::cli::StudyOptions& options,
                          std::string& executor) {
  command
      ->add_option("--executor", executor,
                   "local (this machine, -j at a time) or slurm (a job array, then a collect job)")
      ->check(CLI::IsMember({"local", "slurm"}));
  auto& slurm = options.slurm;
  command->add_option("--partition", slurm.partition, "slurm: the partition (default: Slurm's)");
  command->add_option("--time", slurm.time, "slurm: time limit per run, HH:MM:SS");
  command->add_option("--cpus", slurm.cpus, "slurm: CPUs per run (default 1)")
      ->check(CLI::PositiveNumber);
  command->add_option("--mem", slurm.mem, "slurm: memory per run, e.g. 2G");
  command->add_option("--array-parallelism", slurm.array_parallelism,
                      "slurm: at most K runs at a time (the array's %K; default: no limit)");
  command->add_option("--sbatch-arg", slurm.sbatch_args,
                      "slurm: an argument for sbatch as it is, e.g. --sbatch-arg=--qos=short "
                      "(repeatable)");
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"gaitlab: legged-robot gait analysis, headless, from a config file"};
  app.set_version_flag("--version", std::string(gaitlab::version()));
  std::string log_level = "info";
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error or off")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "off"}));
  app.require_subcommand(1);
  app.fallthrough();  // --log-level may come after the subcommand too

  auto* plugins = app.add_subcommand("plugins", "list every plugin found in the search path");
  auto* describe = plugins->add_subcommand("describe", "print a plugin's parameter schema");
  std::string describe_type;
  describe->add_option("TYPE", describe_type, "type name, e.g. gait.wave")->required();

  std::string config_path;
  std::vector<std::string> sets;
  auto* validate =
      app.add_subcommand("validate", "check a config; print every error or the resolved config");
  validate->add_option("CONFIG", config_path, "pipeline config (YAML)")->required();
  validate->add_option("--set", sets, "override key.path=value (repeatable)");

  std::string out_dir;
  auto* run = app.add_subcommand("run", "run a pipeline config");
  run->add_option("CONFIG", config_path, "pipeline config (YAML)")->required();
  run->add_option("--set", sets, "override key.path=value (repeatable)");
  run->add_option("--out", out_dir, "run folder (default: a new folder under output.folder)");
  bool no_plots = false;
  run->add_flag("--no-plots", no_plots, "skip plots/*.png (tools/plot_run.py, matplotlib)");
  bool no_replay = false;
  run->add_flag("--no-replay", no_replay, "skip replay.html (the 3D playback page)");
  bool profile_run = false;
  run->add_flag("--profile", profile_run,
                "print where the run's time went, stage by stage, to stderr");

  gaitlab::cli::StudyOptions study_options;
  auto* study = app.add_subcommand(
      "study",
      "run a grid of variations of a config (here, or on Slurm); compare them in one table");
  study->add_option("STUDY", study_options.study_file, "study file (YAML)");
  study->add_option("--resume", study_options.resume_dir,
                    "run again the runs of a study folder with no complete result (failed, "
                    "cancelled, never run)");
  study->add_option("--set", sets, "override key.path=value in every run (repeatable)");
  study->add_option("--out", study_options.out_dir,
                    "study folder (default: a new folder under the study's output.folder)");
  study->add_option("-j,--jobs", study_options.jobs,
                    "local executor: runs at a time (default: one per core)");
  bool no_study_plots = false;
  study->add_flag("--no-plots", no_study_plots, "skip the runs' and the study's plots");
  study->add_flag("--list", study_options.list_only,
                  "check every run's config and list the runs with their overrides; run nothing");
  std::string executor = "local";
  add_executor_options(study, study_options, executor);
  std::string study_dir;
  bool no_collect_plots = false;
  auto* study_collect = study->add_subcommand(
      "collect", "write a study folder's tables and plots from whatever runs completed");
  study_collect->add_option("DIR", study_dir, "study folder")->required();
  study_collect->add_flag("--no-plots", no_collect_plots, "skip the study's plots");
  auto* study_status = study->add_subcommand(
      "status", "count a study folder's runs: done, failed, running, pending, not run");
  study_status->add_option("DIR", study_dir, "study folder")->required();
  std::size_t task_index = 0;
  bool no_task_plots = false;
  auto* study_task = study->add_subcommand(
      "task", "carry out one run of a study folder (what each Slurm array task runs)");
  study_task->add_option("DIR", study_dir, "study folder")->required();
  study_task->add_option("INDEX", task_index, "the run's index in DIR/runs.tsv")->required();
  study_task->add_flag("--no-plots", no_task_plots, "skip the run's plots");

  gaitlab::cli::CrosscheckOptions crosscheck_options;
  auto* crosscheck = app.add_subcommand(
      "crosscheck",
      "run a config on every engine over terrain seeds; say which metrics hold in all of them");
  crosscheck->add_option("CONFIG", crosscheck_options.config, "pipeline config (YAML)")->required();
  crosscheck
      ->add_option("--backends", crosscheck_options.backends,
                   "the engines, e.g. physics.ode,physics.mujoco (default: every one "
                   "installed)")
      ->delimiter(',');
  crosscheck
      ->add_option("--seeds", crosscheck_options.seeds,
                   "terrain seeds 1..N each engine runs (default 3)")
      ->check(CLI::PositiveNumber);
  crosscheck->add_option(
      "--vary", crosscheck_options.vary,
      "compare values: key.path=V1,V2[,...], e.g. gait.type=gait.wave,gait.ripple");
  crosscheck
      ->add_option("--tolerance", crosscheck_options.tolerance,
                   "engines' means this close (a share of the largest) agree (default 0.05)")
      ->check(CLI::Range(0.0, 10.0));
  crosscheck
      ->add_option("--alpha", crosscheck_options.alpha,
                   "or when their difference is not significant at this level (default "
                   "0.05)")
      ->check(CLI::Range(0.0, 1.0));
  crosscheck->add_option("--set", sets, "override key.path=value in every run (repeatable)");
  crosscheck->add_option("--out", crosscheck_options.study.out_dir,
                         "the crosscheck's study folder (default: a new folder under the "
                         "config's output.folder/crosschecks)");
  crosscheck->add_option("-j,--jobs", crosscheck_options.study.jobs,
                         "local executor: runs at a time (default: one per core)");
  bool no_crosscheck_plots = false;
  crosscheck->add_flag("--no-plots", no_crosscheck_plots,
                       "skip the runs', the study's and the flagged metrics' plots");
  crosscheck->add_flag("--list", crosscheck_options.study.list_only,
                       "check every run's config and list the runs; run nothing");
  std::string crosscheck_executor = "local";
  add_executor_options(crosscheck, crosscheck_options.study, crosscheck_executor);

  std::vector<std::string> replay_runs;
  std::string replay_out;
  auto* replay = app.add_subcommand(
      "replay",
      "write a run folder's replay.html again, or one page playing two runs side by side");
  replay->add_option("RUN", replay_runs, "one or two run folders")->required()->expected(1, 2);
  replay->add_option("--out", replay_out, "the page (default: RUN/replay.html, the first RUN's)");

  auto* terrain = app.add_subcommand("terrain", "terrain tools");
  terrain->require_subcommand(1);
  auto* terrain_info =
      terrain->add_subcommand("info", "size, resolution, heights, roughness, filled share");
  std::string terrain_source;
  std::vector<std::string> terrain_params;
  terrain_info
      ->add_option("SOURCE", terrain_source, "a terrain file, or a config with a terrain stage")
      ->required();
  terrain_info->add_option("--param", terrain_params,
                           "a terrain file's plugin param key=value (repeatable)");
  terrain_info->add_option("--set", sets, "for a config: override key.path=value (repeatable)");
  auto* terrain_convert = terrain->add_subcommand(
      "convert", "write a terrain as a heightmap (.png or .asc) and a sidecar OUTPUT.yaml");
  std::string terrain_output;
  terrain_convert
      ->add_option("SOURCE", terrain_source, "a terrain file, or a config with a terrain stage")
      ->required();
  terrain_convert->add_option("OUTPUT", terrain_output, "OUTPUT.png (16-bit) or OUTPUT.asc")
      ->required();
  terrain_convert->add_option("--param", terrain_params,
                              "a terrain file's plugin param key=value (repeatable)");
  terrain_convert->add_option("--set", sets, "for a config: override key.path=value (repeatable)");

  auto* robot = app.add_subcommand("robot", "robot tools");
  robot->require_subcommand(1);
  std::string robot_file, export_format = "urdf", export_out;
  auto* robot_info = robot->add_subcommand(
      "info", "legs, joints (axes, limits, gains), masses, foot radii, stance, warnings");
  std::string robot_overlay;
  std::vector<std::string> robot_sets;
  robot_info
      ->add_option("FILE", robot_file,
                   "a robot file (.yaml or .urdf), or a pipeline config (its robot)")
      ->required();
  robot_info->add_option("--overlay", robot_overlay,
                         "for a URDF: overlay keys as YAML, e.g. '{forward: +y}' (instead of the "
                         "overlay file beside it)");
  robot_info->add_option("--set", robot_sets, "for a config: override key.path=value (repeatable)");
  auto* robot_export = robot->add_subcommand(
      "export",
      "write the robot as URDF (with the overlay for what URDF cannot hold) or as the MJCF "
      "physics.mujoco builds (on flat ground, for MuJoCo's viewer)");
  robot_export->add_option("FILE", robot_file, "a robot file (.yaml or .urdf)")->required();
  robot_export->add_option("--format", export_format, "urdf or mjcf")
      ->check(CLI::IsMember({"urdf", "mjcf"}));
  robot_export->add_option("--out", export_out,
                           "OUT.urdf or OUT.xml (default: FILE's name, .urdf or .xml, here)");

  auto* new_plugin = app.add_subcommand(
      "new-plugin",
      "write a plugin project (source, unit test, CMakeLists) to build against gaitlab");
  std::string new_kind, new_name, new_out;
  new_plugin->add_option("KIND", new_kind, "physics, terrain, gait, controller or analyser")
      ->required();
  new_plugin->add_option("NAME", new_name, "the plugin's name: its type is KIND.NAME")->required();
  new_plugin->add_option("--out", new_out, "the project's folder (default: KIND_NAME, here)");

  CLI11_PARSE(app, argc, argv);
  auto logger = spdlog::stderr_color_mt("gaitlab");
  spdlog::set_default_logger(logger);
  spdlog::set_level(spdlog::level::from_str(log_level));
  spdlog::set_pattern("%^%l%$: %v");

  try {
    if (terrain_info->parsed()) {
      const auto overrides = parse_overrides(sets);
      // Loaded before anything is printed: an error is then the only output.
      const auto statistics =
          gaitlab::terrain_statistics(load_terrain(terrain_source, terrain_params, overrides));
      std::cout << terrain_source << "\n" << gaitlab::to_text(statistics);
      return 0;
    }
    if (terrain_convert->parsed()) {
      const auto overrides = parse_overrides(sets);
      const std::string sidecar = gaitlab::cli::convert_terrain(
          load_terrain(terrain_source, terrain_params, overrides), terrain_source, terrain_output);
      std::cout << terrain_output << "\n" << sidecar << "\n";
      return 0;
    }
    if (new_plugin->parsed()) {
      const std::string folder = new_out.empty() ? new_kind + "_" + new_name : new_out;
      try {
        std::cout << gaitlab::cli::write_new_plugin(new_kind, new_name, folder) << "\n";
      } catch (const std::invalid_argument& e) {
        std::cerr << "error: " << e.what() << "\n";
        return 2;  // invalid input: nothing was written
      }
      return 0;
    }
    if (robot_info->parsed()) {
      // A pipeline config names its robot (with its overlay) under `robot:`.
      const bool is_yaml =
          robot_file.size() > 5 && (robot_file.ends_with(".yaml") || robot_file.ends_with(".yml"));
      if (is_yaml && gaitlab::load_yaml_file(robot_file)["robot"].IsDefined()) {
        const auto config = gaitlab::load_pipeline_config(robot_file, parse_overrides(robot_sets),
                                                          gaitlab::default_plugin_folders());
        std::cout << gaitlab::cli::robot_info(*config.robot_model);
      } else if (!robot_overlay.empty()) {
        const auto overlay =
            std::make_shared<const YAML::Node>(gaitlab::load_yaml_text(robot_overlay, "--overlay"));
        std::cout << gaitlab::cli::robot_info(
            gaitlab::load_robot({robot_file, overlay, "--overlay"}));
      } else {
        std::cout << gaitlab::cli::robot_info(gaitlab::load_robot_file(robot_file));
      }
      return 0;
    }
    if (robot_export->parsed()) {
      const gaitlab::RobotModel model = gaitlab::load_robot_file(robot_file);
      const bool mjcf = export_format == "mjcf";
      if (export_out.empty()) {
        export_out = std::filesystem::path(robot_file).stem().string() + (mjcf ? ".xml" : ".urdf");
      }
      if (!mjcf) {
        std::cout << gaitlab::cli::export_robot(model, export_out) << "\n";
        return 0;
      }
      // The model physics.mujoco builds on its defaults, read from the plugin's own schema.
      const auto registry = gaitlab::PluginRegistry::scan(gaitlab::default_plugin_folders());
      std::string why;
      const auto module = registry.find("physics.mujoco", why);
      if (!module) {
        std::cerr << "error: --format mjcf writes the model physics.mujoco builds: " << why << "\n";
        return 1;
      }
      gaitlab::Diagnostics diagnostics;
      const gaitlab::Params defaults =
          gaitlab::validate_params(gaitlab::schema_of(module->descriptor()), YAML::Node(),
                                   {"<defaults>", "params", ""}, diagnostics);
      std::cout << gaitlab::cli::export_robot_mjcf(model, export_out, defaults) << "\n";
      return 0;
    }
    if (replay->parsed()) {
      if (replay_out.empty())
        replay_out = (std::filesystem::path(replay_runs.front()) / "replay.html").string();
      const auto stats = gaitlab::cli::write_replay(replay_runs, replay_out);
      std::cout << replay_out << "\n";
      spdlog::info("{} frames{}, {:.1f} MB{}", stats.frames,
                   stats.every > 1 ? fmt::format(" (one record in {})", stats.every) : "",
                   static_cast<double>(stats.bytes) / 1e6,
                   stats.terrain_decimation > 1 ? fmt::format(", terrain decimated {}x for display",
                                                              stats.terrain_decimation)
                                                : std::string());
      return 0;
    }
    if (study_collect->parsed()) return gaitlab::cli::collect_study(study_dir, !no_collect_plots);
    if (study_status->parsed()) return gaitlab::cli::print_study_status(study_dir);
    if (study_task->parsed())
      return gaitlab::cli::run_study_task(study_dir, task_index, !no_task_plots);
    if (crosscheck->parsed()) {
      crosscheck_options.study.overrides = parse_overrides(sets);
      crosscheck_options.study.plots = !no_crosscheck_plots;
      crosscheck_options.study.executor = crosscheck_executor == "slurm"
                                              ? gaitlab::cli::Executor::slurm
                                              : gaitlab::cli::Executor::local;
      return gaitlab::cli::run_crosscheck(crosscheck_options);
    }
    if (study->parsed()) {
      if (study_options.study_file.empty() == study_options.resume_dir.empty()) {
        std::cerr << "error: gaitlab study needs a study file, or --resume DIR (not both)\n";
        return 2;
      }
      study_options.overrides = parse_overrides(sets);
      study_options.plots = !no_study_plots;
      study_options.executor =
          executor == "slurm" ? gaitlab::cli::Executor::slurm : gaitlab::cli::Executor::local;
      return gaitlab::cli::run_study(study_options);
    }
    if (plugins->parsed())
      return describe->parsed() ? describe_plugin(describe_type) : list_plugins();
    const auto config = gaitlab::load_pipeline_config(config_path, parse_overrides(sets),
                                                      gaitlab::default_plugin_folders());
    // What the robot's import warned of (repaired inertias, missing meshes, ...), before
    // anything runs; summary.json lists them too.
    if (config.robot_model) {
      for (const std::string& w : config.robot_model->warnings())
        std::cerr << "warning: " << w << "\n";
    }
    if (validate->parsed()) {
      std::cout << gaitlab::to_yaml_text(config.resolved);
      return 0;
    }
    gaitlab::RunProfile profile;
    // SIGINT, SIGTERM, SIGHUP stop the run at its next step, its record written; a second
    // one skips the plots and the replay page; a third ends the process at once.
    const gaitlab::StopOnSignals stop_on_signals;
    gaitlab::install_crash_report();
    const auto result =
        gaitlab::run_pipeline(config, {out_dir, progress_line(), profile_run ? &profile : nullptr});
    clear_progress_line();
    if (profile_run) std::cerr << profile.table();
    const bool hurry = gaitlab::stop_requests() >= 2;
    if (!no_plots && !hurry) gaitlab::cli::run_plot_script("plot_run.py", result.folder);
    if (!no_replay && !hurry) write_run_replay(result.folder);
    std::cout << result.folder << "\n";
    // As shells expect of a process a signal stopped: 128 + the signal.
    if (result.status == "interrupted") return 128 + gaitlab::stop_signal();
    return result.completed ? 0 : 1;
  } catch (const gaitlab::InputError& e) {
    for (const auto& d : e.diagnostics().items()) std::cerr << d.str() << "\n";
    std::cerr << e.diagnostics().size() << " error(s); nothing was run\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
}
