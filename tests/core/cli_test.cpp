// The gaitlab command, end to end: its output, exit codes and run folder.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <yaml-cpp/yaml.h>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "file_checks.hpp"
#include "gaitlab/config/pipeline_config.hpp"
#include "gaitlab/plugin/loader.hpp"
#include "gaitlab/plugin/terrain_source.hpp"
#include "summary_checks.hpp"
#include "test_util.hpp"

namespace gaitlab {
namespace {

struct Result {
  int exit_code;
  std::string out;  // stdout and stderr together
};

Result gaitlab_cli(const std::string& args, const std::string& environment = "") {
  Result r{};
  r.exit_code = test::run_cli(args, &r.out, environment);
  return r;
}

std::string read(const std::filesystem::path& p) {
  return test::read_file(p);
}

TEST(Cli, ListsTheBuiltInPlugins) {
  const Result r = gaitlab_cli("plugins");
  EXPECT_EQ(r.exit_code, 0) << r.out;
  for (const char* type : {"gait.wave", "gait.ripple", "gait.tripod", "terrain.flat"}) {
    EXPECT_NE(r.out.find(type), std::string::npos) << type << "\n" << r.out;
  }
}

TEST(Cli, DescribesASchema) {
  const Result r = gaitlab_cli("plugins describe terrain.flat");
  EXPECT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("friction (real)  default: 0.8  [min 0.0, max 10.0]"), std::string::npos)
      << r.out;
  EXPECT_EQ(gaitlab_cli("plugins describe gait.none").exit_code, 1);
  // An analyser's description lists its channels, as timeseries.csv names them.
  const Result slip = gaitlab_cli("plugins describe analyser.slip");
  EXPECT_EQ(slip.exit_code, 0) << slip.out;
  EXPECT_NE(slip.out.find("channels (default params, on the reference hexapod"), std::string::npos)
      << slip.out;
  EXPECT_NE(slip.out.find("  L1_slipping [bool]\n"), std::string::npos) << slip.out;
}

TEST(Cli, ValidatePrintsEveryErrorAndFails) {
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("gaitlab_cli_bad_" + std::to_string(::getpid()) + ".yaml"))
                               .string();
  std::ofstream(path) << "robot: " << test::source_path("configs/robots/hexapod.yaml")
                      << "\ngait: {type: gait.wave, params: {duty_factor: 2}}\n"
                         "task: {control_rate: 0}\n";
  const Result r = gaitlab_cli("validate " + path);
  std::filesystem::remove(path);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.out.find(path + ":2:47: gait.params.duty_factor: 2 is above the maximum 0.999"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find(path + ":3:22: task.control_rate: 0 is below the minimum 1.0"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("2 error(s); nothing was run"), std::string::npos) << r.out;
}

TEST(Cli, ValidatePrintsTheResolvedConfig) {
  GAITLAB_SKIP_UNLESS_BUILT(GAITLAB_WITH_ODE);
  const Result r = gaitlab_cli("validate " + test::source_path("configs/default.yaml") +
                               " --set gait.type=gait.wave");
  EXPECT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("type: gait.wave"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("duty_factor: 0.8333333333333334"), std::string::npos) << r.out;
}

// --profile prints the table of the run's stages: the kinematic run's planner and the
// recording in it, timed once per step, and the writing after it.
TEST(Cli, RunProfilePrintsWhereTheTimeWent) {
  const auto out = test::fresh_temp_folder("cli_profile");
  const Result r =
      gaitlab_cli("run " + test::source_path("configs/examples/walk_kinematic.yaml") + " --out " +
                  out.string() + " --set task.duration=2 --no-plots --profile --log-level warn");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  for (const char* line :
       {"stage ", "planner ", "recording ", "write timeseries.csv ", "step loop "}) {
    EXPECT_NE(r.out.find(line), std::string::npos) << line << " in\n" << r.out;
  }
  EXPECT_EQ(r.out.find("physics step"), std::string::npos) << "a kinematic run has no physics";
  // The calls column: a kinematic run plans at every step.
  const auto calls = [&](const std::string& stage) {
    const std::size_t at = r.out.find("\n" + stage + " ");
    return at == std::string::npos ? -1L : std::stol(r.out.substr(at + 1 + stage.size()));
  };
  EXPECT_GT(calls("planner"), 100);
  EXPECT_EQ(calls("planner"), calls("step loop"));
  EXPECT_TRUE(std::filesystem::exists(out / "summary.json"));
}

TEST(Cli, RunWritesACompleteRunFolder) {
  const auto out = test::fresh_temp_folder("cli_run");
  const Result r =
      gaitlab_cli("run " + test::source_path("configs/examples/walk_kinematic.yaml") + " --out " +
                  out.string() + " --set gait.type=gait.tripod --log-level warn");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  // config.resolved.yaml is the config with the override and every default in it.
  const YAML::Node resolved = YAML::LoadFile((out / "config.resolved.yaml").string());
  EXPECT_EQ(resolved["gait"]["type"].as<std::string>(), "gait.tripod");
  EXPECT_TRUE(resolved["gait"]["params"]["cycle_time"].IsDefined());
  EXPECT_EQ(read(out / "events.csv").rfind("time[s],type,subject,detail", 0), 0u);
  // A kinematic run has no sensed channels: its plots are the track and the gait diagram,
  // whole PNGs of a readable size, and different pictures.
  const std::string track = read(out / "plots" / "trajectory.png");
  const std::string gait = read(out / "plots" / "gait.png");
  for (const auto& [name, png] : {std::pair{"trajectory", &track}, std::pair{"gait", &gait}}) {
    const auto [width, height] = test::png_size(*png);
    EXPECT_GE(width, 400) << name << ".png " << r.out;
    EXPECT_GE(height, 200) << name << ".png";
  }
  EXPECT_NE(track, gait);
  EXPECT_FALSE(std::filesystem::exists(out / "plots" / "joints.png"));
  const auto summary = test::read_summary(out);
  EXPECT_EQ(summary["plugins"]["gait"]["type"], "gait.tripod");
  EXPECT_EQ(summary["run"]["arrived"], true);
  EXPECT_LT(summary["run"]["distance_to_goal"].get<double>(), 0.05);
  // Tripod: 0.06 m per 0.5 s of stance is 0.12 m/s, so the 1.95 m to within the arrival
  // tolerance take 16.25 s, plus up to a second to speed up and to slow down at the end.
  EXPECT_GT(summary["run"]["sim_time"].get<double>(), 1.95 / 0.12);
  EXPECT_LT(summary["run"]["sim_time"].get<double>(), 2.0 / 0.12 + 1.0);
  const std::string csv = read(out / "timeseries.csv");
  EXPECT_EQ(
      csv.rfind("time[s],body_x[m],body_y[m],body_z[m],L1_swing[bool],L1_coxa_q_desired[rad]", 0),
      0u);
  EXPECT_EQ(csv.find("nan"), std::string::npos);
  // The same config and seed give the same bytes.
  const auto again = out.string() + "_again";
  ASSERT_EQ(
      gaitlab_cli("run " + test::source_path("configs/examples/walk_kinematic.yaml") + " --out " +
                  again + " --set gait.type=gait.tripod --no-plots --log-level warn")
          .exit_code,
      0);
  EXPECT_EQ(read(out / "timeseries.csv"), read(std::filesystem::path(again) / "timeseries.csv"));
  std::filesystem::remove_all(out);
  std::filesystem::remove_all(again);
}

// A run never writes into a folder that holds files (a rerun would mix its files with the
// last run's), nor into one another run is writing; automatic folders are claimed
// atomically, so runs started together each get their own.
// `gaitlab replay` on what is not a whole run folder: one message naming the file and the
// place, and no page written.
TEST(Cli, ReplayOfABadRunFolderNamesTheFileAndWritesNothing) {
  const auto dir = test::fresh_temp_folder("cli_replay");
  const Result missing = gaitlab_cli("replay " + (dir / "nothing").string());
  EXPECT_EQ(missing.exit_code, 2) << missing.out;
  EXPECT_NE(missing.out.find((dir / "nothing").string() + ": is not a run folder"),
            std::string::npos)
      << missing.out;
  const auto run = dir / "run";
  ASSERT_EQ(gaitlab_cli("run " + test::source_path("configs/examples/walk_kinematic.yaml") +
                        " --no-plots --no-replay --log-level warn --set task.duration=1 --out " +
                        run.string())
                .exit_code,
            0);
  const std::string rows = read(run / "timeseries.csv");
  const auto lines = std::count(rows.begin(), rows.end(), '\n');
  {
    std::ofstream append(run / "timeseries.csv", std::ios::app);
    append << "1.5,0.25\n";
  }
  const Result cut = gaitlab_cli("replay " + run.string());
  EXPECT_EQ(cut.exit_code, 2) << cut.out;
  EXPECT_NE(cut.out.find((run / "timeseries.csv").string() + ":" + std::to_string(lines + 1) +
                         ":1: fewer cells than the header has columns"),
            std::string::npos)
      << cut.out;
  EXPECT_FALSE(std::filesystem::exists(run / "replay.html"));
}

// A record longer than a page plays (15,000 frames) is shown at one row in N, its last row
// always: a 20 s kinematic walk recorded at 1 kHz (20,001 rows) plays 10,001 frames.
TEST(Cli, ReplayOfALongRecordShowsEveryNthRow) {
  const auto run = test::fresh_temp_folder("cli_replay_long") / "run";
  const Result r =
      gaitlab_cli("run " + test::source_path("configs/examples/walk_kinematic.yaml") +
                  " --no-plots --log-level warn --set task.duration=20 --set task.control_rate=1000"
                  " --set output.record_rate=1000 --out " +
                  run.string());
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const std::string rows = read(run / "timeseries.csv");
  ASSERT_EQ(std::count(rows.begin(), rows.end(), '\n'), 20002);
  const std::string page = read(run / "replay.html");
  EXPECT_NE(page.find("\"frames\":10001,\"every\":2,"), std::string::npos);
}

TEST(Cli, RunsNeverShareAFolder) {
  const auto dir = test::fresh_temp_folder("cli_out");
  const std::string walk = "run " + test::source_path("configs/examples/walk_kinematic.yaml") +
                           " --no-plots --no-replay --log-level warn --set task.duration=1";
  const std::filesystem::path out = dir / "run";
  ASSERT_EQ(gaitlab_cli(walk + " --out " + out.string()).exit_code, 0);
  EXPECT_FALSE(std::filesystem::exists(out / "replay.html")) << "--no-replay";
  const std::string summary = read(out / "summary.json");
  const Result again = gaitlab_cli(walk + " --set task.seed=2 --out " + out.string());
  EXPECT_EQ(again.exit_code, 2) << again.out;
  EXPECT_NE(again.out.find(out.string() + ": --out: the folder is not empty (it holds "
                                          "config.resolved.yaml, events.csv, summary.json, ..."),
            std::string::npos)
      << again.out;
  EXPECT_EQ(read(out / "summary.json"), summary) << "the first run's files are untouched";
  // Two runs given the same new --out at once: one writes it, the other is refused.
  const std::vector<std::string> args = {"run",
                                         test::source_path("configs/examples/walk_kinematic.yaml"),
                                         "--no-plots",
                                         "--set",
                                         "task.duration=3",
                                         "--out",
                                         (dir / "shared").string()};
  const pid_t first = test::start_in_own_group(args), second = test::start_in_own_group(args);
  int status_first = 0, status_second = 0;
  waitpid(first, &status_first, 0);
  waitpid(second, &status_second, 0);
  // A child killed by a signal has no exit code: -1, never a 0 that passes for success.
  const auto exit_code = [](int status) { return WIFEXITED(status) ? WEXITSTATUS(status) : -1; };
  const int codes[2] = {exit_code(status_first), exit_code(status_second)};
  EXPECT_EQ(std::count(codes, codes + 2, 0), 1) << codes[0] << " " << codes[1];
  EXPECT_EQ(std::count(codes, codes + 2, 2), 1) << codes[0] << " " << codes[1];
  test::expect_only_complete_files(dir / "shared");
  EXPECT_TRUE(std::filesystem::exists(dir / "shared" / "summary.json"));
  // Four runs started together without --out: four folders, each a whole run.
  std::vector<pid_t> pids;
  for (int k = 0; k < 4; ++k) {
    pids.push_back(test::start_in_own_group(
        {"run", test::source_path("configs/examples/walk_kinematic.yaml"), "--no-plots", "--set",
         "task.duration=1", "--set", "output.folder=" + (dir / "auto").string()}));
  }
  for (pid_t pid : pids) {
    int status = 0;
    waitpid(pid, &status, 0);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  }
  int folders = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir / "auto")) {
    ++folders;
    EXPECT_TRUE(std::filesystem::exists(entry.path() / "summary.json")) << entry.path();
    test::expect_only_complete_files(entry.path());
  }
  EXPECT_EQ(folders, 4);
  std::filesystem::remove_all(dir);
}

TEST(Cli, BadArgumentsFailWithAMessage) {
  EXPECT_NE(gaitlab_cli("run").exit_code, 0);
  const Result r = gaitlab_cli("run /nonexistent.yaml");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.out.find("/nonexistent.yaml: file not found"), std::string::npos) << r.out;
  EXPECT_NE(gaitlab_cli("validate " + test::source_path("configs/default.yaml") + " --set nokey")
                .exit_code,
            0);
}

// Every sample terrain loads through `terrain info`, alone and through a config.
TEST(Cli, TerrainInfoOnEverySampleAndItsConfig) {
  for (const char* source :
       {"terrains/rough_16bit.png", "terrains/steps.asc", "terrains/rubble_field.pcd",
        "terrains/steps_room.bt", "configs/examples/stand_on_heightmap.yaml",
        "configs/examples/stand_on_pointcloud.yaml", "configs/examples/stand_on_octomap.yaml"}) {
    if (!test::needs_only_built_plugins(test::source_path(source))) continue;
    const Result r = gaitlab_cli("terrain info " + test::source_path(source));
    EXPECT_EQ(r.exit_code, 0) << source << "\n" << r.out;
    EXPECT_NE(r.out.find("roughness:   RMS height"), std::string::npos) << source << r.out;
  }
}

// Validating and running a kinematic walk on flat ground opens the modules it uses and no
// other: the built plugins' manifests name the rest (the dynamic loader's own log says
// which libraries were loaded).
TEST(Cli, ARunOpensOnlyThePluginsItUses) {
  const std::filesystem::path dir = test::fresh_temp_folder("opened_modules");
  const Result r =
      gaitlab_cli("run --no-plots " + test::source_path("configs/examples/walk_kinematic.yaml") +
                      " --out " + (dir / "run").string(),
                  "LD_DEBUG=files");
  EXPECT_EQ(r.exit_code, 0) << r.out;
  const auto loaded = [&](const std::string& module) {
    return r.out.find("file=" + std::string(GAITLAB_BUILD_PLUGIN_DIR) + "/" + module) !=
           std::string::npos;
  };
  EXPECT_TRUE(loaded("gaitlab-gait-ripple.so")) << r.out.substr(0, 3000);
  for (const char* unused : {"gaitlab-terrain-pointcloud.so", "gaitlab-terrain-octomap.so",
                             "gaitlab-physics-ode.so", "gaitlab-physics-bullet.so"}) {
    EXPECT_FALSE(loaded(unused)) << unused;
  }
  std::filesystem::remove_all(dir);
}

// A terrain that cannot be loaded prints its error alone, not after the header line of the
// description it never got.
TEST(Cli, TerrainInfoOnABadFilePrintsOnlyTheError) {
  GAITLAB_SKIP_UNLESS_BUILT(GAITLAB_WITH_PCL);
  const std::filesystem::path dir = test::fresh_temp_folder("terrain_info_bad");
  const std::string empty = (dir / "empty.pcd").string();
  std::ofstream{empty};
  const Result r = gaitlab_cli("terrain info " + empty);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.out, empty + ": the file is empty\n1 error(s); nothing was run\n");
  std::filesystem::remove_all(dir);
}

// Every line of `text` indented by two spaces (a YAML block nested one level).
std::string indented(const std::string& text) {
  std::string out;
  bool line_start = true;
  for (char c : text) {
    if (line_start && c != '\n') out += "  ";
    out += c;
    line_start = c == '\n';
  }
  return out;
}

// `terrain convert` writes a heightmap and a sidecar stage that loads back to the same
// terrain: exactly (to 9 digits) through .asc, mask included; within one gray level through
// a 16-bit .png.
// The terrain of a config's terrain stage, made in this process.
Heightfield terrain_of(const std::string& config) {
  const PipelineConfig c = load_pipeline_config(config, {}, default_plugin_folders());
  return create_plugin<TerrainSource>(c.terrain->module, c.terrain->params)->produce({c.task.seed});
}

// Cell by cell: the same grid, heights within `tolerance`, the same measured mask.
void expect_same_cells(const Heightfield& a, const Heightfield& b, double tolerance, bool mask,
                       const std::string& what) {
  ASSERT_EQ(a.nx(), b.nx()) << what;
  ASSERT_EQ(a.ny(), b.ny()) << what;
  EXPECT_NEAR(a.resolution(), b.resolution(), 1e-12) << what;
  EXPECT_NEAR((a.origin() - b.origin()).norm(), 0.0, 1e-9) << what;
  double worst = 0;
  int mask_mismatches = 0;
  for (int iy = 0; iy < a.ny(); ++iy) {
    for (int ix = 0; ix < a.nx(); ++ix) {
      worst = std::max(worst, std::abs(a.at(ix, iy) - b.at(ix, iy)));
      if (a.measured_at(ix, iy) != b.measured_at(ix, iy)) ++mask_mismatches;
    }
  }
  EXPECT_LE(worst, tolerance) << what << ": the largest height difference of a cell, m";
  if (mask) {
    EXPECT_EQ(mask_mismatches, 0) << what << ": cells measured in one, filled in the other";
  }
}

TEST(Cli, TerrainConvertRoundTrips) {
  GAITLAB_SKIP_UNLESS_BUILT(GAITLAB_WITH_OCTOMAP);
  const auto dir = test::fresh_temp_folder("convert");
  const std::string room = test::source_path("terrains/steps_room.bt");
  const std::string before = gaitlab_cli("terrain info " + room).out;
  // The scan itself, as `terrain info` reads it: the octomap plugin on its defaults.
  const std::string room_config = (dir / "room.config.yaml").string();
  std::ofstream(room_config) << "robot: " << test::source_path("configs/robots/hexapod.yaml")
                             << "\nterrain: {type: terrain.octomap, params: {file: '" << room
                             << "'}}\n";
  const Heightfield scan = terrain_of(room_config);
  for (const char* name : {"room.asc", "room.png"}) {
    const std::string out = (dir / name).string();
    const Result r = gaitlab_cli("terrain convert " + room + " " + out);
    ASSERT_EQ(r.exit_code, 0) << r.out;
    const std::string sidecar = read(out + ".yaml");
    EXPECT_NE(sidecar.find("type: terrain.heightmap"), std::string::npos) << sidecar;
    // The sidecar is a terrain stage: wrap it in a config and read the terrain back.
    const std::string config = (dir / (std::string(name) + ".config.yaml")).string();
    std::ofstream(config) << "robot: " << test::source_path("configs/robots/hexapod.yaml")
                          << "\nterrain:\n"
                          << indented(sidecar);
    const std::string after = gaitlab_cli("terrain info " + config).out;
    const auto line = [](const std::string& text, const std::string& key) {
      const auto at = text.find(key);
      return at == std::string::npos ? std::string("missing ") + key
                                     : text.substr(at, text.find('\n', at) - at);
    };
    for (const char* key : {"size:", "resolution:", "height:", "roughness:"})
      EXPECT_EQ(line(after, key), line(before, key)) << name << "\n" << after;
    const Heightfield back = terrain_of(config);
    if (std::string(name) == "room.asc") {
      EXPECT_EQ(line(after, "filled:"), line(before, "filled:"));
      // %.9g of heights under 10 m: within 5e-9 m.
      expect_same_cells(scan, back, 5e-9 * std::max(1.0, scan.max_height()), true, name);
    } else {
      // 16 bits over the height range, rounded to the nearest level: half a level at most.
      const double level = (scan.max_height() - scan.min_height()) / 65535;
      expect_same_cells(scan, back, 0.5 * level + 1e-12, false, name);
    }
  }
  const Result bad = gaitlab_cli("terrain convert " + room + " " + (dir / "room.tif").string());
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.out.find("room.tif: the output must be a .png or an .asc file"), std::string::npos)
      << bad.out;
  EXPECT_FALSE(std::filesystem::exists(dir / "room.tif"));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace gaitlab
