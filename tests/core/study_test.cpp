// Studies: the study file's errors at their place, the grid's order, the comparison table,
// and `gaitlab study` end to end (runs in parallel, each the same as a run made alone).
#include <gtest/gtest.h>
#include <unistd.h>

#include <fcntl.h>
#include <sys/file.h>
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <thread>

#include "file_checks.hpp"
#include "gaitlab/plugin/loader.hpp"
#include "gaitlab/study/study.hpp"
#include "gaitlab/study/study_folder.hpp"
#include "summary_checks.hpp"
#include "test_util.hpp"

namespace gaitlab {
namespace {
namespace fs = std::filesystem;

// A study file in a temporary folder whose base is the source tree's kinematic walk.
std::string write_study(const std::string& tag, const std::string& body) {
  const fs::path folder = test::fresh_temp_folder("study_" + tag);
  const fs::path path = folder / "study.yaml";
  std::ofstream(path) << "base: " << test::source_path("configs/examples/walk_kinematic.yaml")
                      << "\n"
                      << body;
  return path.string();
}

std::string errors_of(const std::string& path) {
  try {
    load_study_config(path);
  } catch (const InputError& e) {
    return e.diagnostics().str();
  }
  return "";
}

TEST(StudyConfig, EveryErrorNamesItsPlace) {
  const std::string path = write_study("bad",
                                       "vary:\n"
                                       "  gait.type: []\n"
                                       "  task.seed: [1, 1]\n"
                                       "repeat_over: task.duration\n"
                                       "colour: blue\n"
                                       "? [a, b]\n"
                                       ": 1\n");
  const std::string errors = errors_of(path);
  EXPECT_NE(errors.find(path + ":3:14: vary.gait.type: must be a non-empty list"),
            std::string::npos)
      << errors;
  EXPECT_NE(errors.find(path + ":4:14: vary.task.seed: has a value twice"), std::string::npos)
      << errors;
  EXPECT_NE(errors.find(path + ":5:14: repeat_over: 'task.duration' is not one of the keys"),
            std::string::npos)
      << errors;
  EXPECT_NE(errors.find(path + ":6:1: colour: unknown key"), std::string::npos) << errors;
  EXPECT_NE(errors.find(path + ":7:3: a key must be plain text"), std::string::npos) << errors;
}

// Every study the repository ships validates, every run of its grid (the chapter's, which
// `tools/run` runs by default, among them): a study that stops validating fails here, not
// on a user's first command.
TEST(StudyConfig, EveryShippedStudyValidates) {
  int found = 0, checked = 0;
  for (const auto& entry : fs::directory_iterator(test::source_path("configs/studies"))) {
    if (entry.path().extension() != ".yaml") continue;
    ++found;
    const StudyConfig study = load_study_config(entry.path().string());
    if (!test::needs_only_built_plugins(entry.path().string()) ||
        !test::needs_only_built_plugins(study.base))
      continue;
    const auto runs = expand_study(study, {});
    EXPECT_GT(runs.size(), 1u) << entry.path();
    EXPECT_NO_THROW(validate_study(study, runs, default_plugin_folders())) << entry.path();
    ++checked;
  }
  EXPECT_GE(found, 4);
  if (checked < found)
    GTEST_SKIP() << found - checked << " of " << found << " need plugins not built";
}

// 40 axes of 4 values make 4^40 = 2^80 runs: refused, not wrapped around to a small number.
TEST(StudyConfig, AGridTooLargeIsRefused) {
  std::string vary = "vary:\n";
  for (int i = 0; i < 40; ++i) vary += "  k" + std::to_string(i) + ": [1, 2, 3, 4]\n";
  const std::string path = write_study("huge", vary);
  EXPECT_NE(errors_of(path).find(path + ":3:3: vary: makes more than 10000 runs"),
            std::string::npos)
      << errors_of(path);
}

TEST(StudyConfig, TheGridHasTheLastAxisFastest) {
  const StudyConfig study = load_study_config(write_study("grid",
                                                          "set: {task.duration: 5}\n"
                                                          "vary:\n"
                                                          "  gait.type: [gait.wave, gait.ripple]\n"
                                                          "  task.seed: [1, 2, 3]\n"
                                                          "  terrain:\n"
                                                          "    bumpy:\n"
                                                          "      type: terrain.flat\n"
                                                          "      params: {friction: 0.5}\n"));
  const auto runs = expand_study(study, {{"task.control_rate", "100"}});
  ASSERT_EQ(runs.size(), 6u);
  EXPECT_EQ(runs[0].name, "1_gait.wave_1_bumpy");
  EXPECT_EQ(runs[1].name, "2_gait.wave_2_bumpy");
  EXPECT_EQ(runs[3].name, "4_gait.ripple_1_bumpy");
  ASSERT_EQ(runs[3].overrides.size(), 5u);  // set, three axes, the command line's
  EXPECT_EQ(runs[3].overrides[0].key_path, "task.duration");
  EXPECT_EQ(runs[3].overrides[1].value, "gait.ripple");
  EXPECT_EQ(runs[3].overrides[3].key_path, "terrain");
  EXPECT_EQ(runs[3].overrides[3].value, "{type: terrain.flat, params: {friction: 0.5}}");
  EXPECT_EQ(runs[3].overrides[4].key_path, "task.control_rate");
  EXPECT_EQ(study.metrics.size(), 12u);  // the default metrics
}

TEST(StudyConfig, AValueTheBaseConfigRefusesIsReportedAtItsPlaceInTheStudy) {
  const std::string path = write_study("refused",
                                       "vary:\n"
                                       "  gait.type: [gait.wave, gait.none]\n"
                                       "  gait.params.duty_factor: [0.9, 1.5]\n");
  const StudyConfig study = load_study_config(path);
  std::string errors;
  try {
    validate_study(study, expand_study(study, {}), default_plugin_folders());
  } catch (const InputError& e) {
    errors = e.diagnostics().str();
  }
  EXPECT_NE(errors.find(path + ":3:26: gait.type: "), std::string::npos) << errors;
  EXPECT_NE(errors.find(path + ":4:34: gait.params.duty_factor: 1.5 is above the maximum"),
            std::string::npos)
      << errors;
}

TEST(StudyTable, MeanAndSpreadOverTheRepeatedAxis) {
  const StudyConfig study = load_study_config(write_study(
      "table",
      "vary:\n  gait.type: [gait.wave]\n  task.seed: [1, 2]\nrepeat_over: task.seed\n"
      "metrics: [{key: analyser.trajectory.mean_speed, label: speed, unit: m/s}, run.fell]\n"));
  const auto runs = expand_study(study, {});
  std::vector<StudyOutcome> outcomes;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    StudyOutcome o{runs[i], "/x", "completed", {}, "arrived"};
    o.values = flatten_summary(R"({"analyser.trajectory": {"mean_speed": )" +
                               std::to_string(1.0 + 2.0 * static_cast<double>(i)) +
                               R"(}, "run": {"fell": false}, "plugins": {"gait": {"type": "g"}}})");
    outcomes.push_back(o);
  }
  const std::string csv = study_csv(study, outcomes);
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "run,gait.type,task.seed,status,ending,analyser.trajectory.mean_speed,run.fell");
  // Whole numbers and flags as integers (3 m/s here, fell 0), not 3.0 and 0.0.
  EXPECT_NE(csv.find("\n2_gait.wave_2,gait.wave,2,completed,arrived,3,0\n"), std::string::npos)
      << csv;
  const std::string md = study_markdown(study, outcomes, "gaitlab study x");
  // Speeds 1 and 3: mean 2, sample standard deviation sqrt(2).
  EXPECT_NE(md.find("| gait.wave | 2 | 2 ± 1.414 | 0 ± 0 |"), std::string::npos) << md;
  // The command writes study.md from the plan it reads back from study.json (which keeps each
  // axis's labels, not its values): the same grid line.
  EXPECT_NE(md.find("grid gait.type (1) × task.seed (2) = 2 runs."), std::string::npos) << md;
  const fs::path json = test::fresh_temp_folder("study_table_plan") / "study.json";
  std::ofstream(json) << study_json(study, outcomes, "gaitlab study x");
  const StudyPlan plan = read_study_json(json.string());
  const std::string from_plan = study_markdown(plan.study, outcomes, "gaitlab study x");
  EXPECT_NE(from_plan.find("grid gait.type (1) × task.seed (2) = 2 runs."), std::string::npos)
      << from_plan;
  // index.html: the same rows, each run's name linking its replay.
  const std::string index = study_index_html(study, outcomes);
  EXPECT_NE(index.find("<tr><td><a href=\"runs/2_gait.wave_2/replay.html\">2_gait.wave_2</a></td>"
                       "<td>gait.wave</td><td>2</td><td>completed</td><td>3</td><td>0</td></tr>"),
            std::string::npos)
      << index;
  EXPECT_THROW(flatten_summary("{\"run\": "), std::runtime_error);
}

// Two gaits by two seeds of the kinematic walk, two at a time: every run's folder is
// complete, the table has its four rows, and a run is bit for bit the run made alone.
TEST(StudyCommand, RunsTheGridInParallelAndEachRunIsTheRunMadeAlone) {
  const std::string path = write_study("cli",
                                       "set: {task.duration: 4}\n"
                                       "vary:\n"
                                       "  gait.type: [gait.wave, gait.tripod]\n"
                                       "  task.seed: [1, 2]\n"
                                       "repeat_over: task.seed\n");
  const fs::path out = fs::path(path).parent_path() / "out";
  std::string log;
  ASSERT_EQ(test::run_cli("study " + path + " --list", &log), 0) << log;
  EXPECT_NE(log.find("4 runs"), std::string::npos) << log;
  EXPECT_NE(log.find("3_gait.tripod_1\n    --set task.duration=4\n    --set gait.type=gait.tripod\n"
                     "    --set task.seed=1\n"),
            std::string::npos)
      << log;
  EXPECT_FALSE(fs::exists(out));
  ASSERT_EQ(test::run_cli("study " + path + " -j 2 --no-plots --out " + out.string(), &log), 0)
      << log;
  EXPECT_NE(log.find("[4/4]"), std::string::npos) << log;
  // study.json: the grid's axes and every run, named, placed and completed.
  const auto study = nlohmann::json::parse(test::read_file(out / "study.json"));
  ASSERT_EQ(study["axes"].size(), 2u) << study.dump(1);
  EXPECT_EQ(study["axes"][0]["key"], "gait.type");
  EXPECT_EQ(study["axes"][1]["labels"], nlohmann::json::array({"1", "2"}));
  EXPECT_EQ(study["repeat_over"], "task.seed");
  const char* names[] = {"1_gait.wave_1", "2_gait.wave_2", "3_gait.tripod_1", "4_gait.tripod_2"};
  ASSERT_EQ(study["runs"].size(), 4u) << study.dump(1);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(study["runs"][i]["name"], names[i]);
    EXPECT_EQ(study["runs"][i]["status"], "completed") << names[i];
    EXPECT_EQ(fs::path(study["runs"][i]["folder"].get<std::string>()), out / "runs" / names[i]);
  }
  // study.yaml: the study as given, so the folder says what made it.
  const YAML::Node copy = YAML::LoadFile((out / "study.yaml").string());
  EXPECT_EQ(copy["vary"]["gait.type"].size(), 2u);
  EXPECT_EQ(copy["repeat_over"].as<std::string>(), "task.seed");
  const std::string csv = test::read_file(out / "study.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 5) << csv;
  EXPECT_NE(csv.find("\n3_gait.tripod_1,gait.tripod,1,completed,"), std::string::npos) << csv;
  test::expect_consistent_study(out);
  const fs::path run = out / "runs" / "3_gait.tripod_1";
  const auto summary = test::read_summary(run);
  EXPECT_EQ(summary["plugins"]["gait"]["type"], "gait.tripod");
  EXPECT_EQ(summary["run"]["completed"], true);
  EXPECT_EQ(test::read_file(run / "events.csv").rfind("time[s],type,subject,detail", 0), 0u);
  // run.log holds what the run printed: its folder, at least.
  EXPECT_NE(test::read_file(run / "run.log").find(run.string()), std::string::npos);
  const fs::path alone = fs::path(path).parent_path() / "alone";
  ASSERT_EQ(test::run_cli("run " + test::source_path("configs/examples/walk_kinematic.yaml") +
                              " --no-plots --set task.duration=4 --set gait.type=gait.tripod"
                              " --set task.seed=1 --out " +
                              alone.string(),
                          &log),
            0)
      << log;
  EXPECT_EQ(test::read_file(run / "timeseries.csv"), test::read_file(alone / "timeseries.csv"));
  const std::string md = test::read_file(out / "study.md");
  EXPECT_NE(md.find("| gait.tripod | 2 |"), std::string::npos) << md;
  // index.html links every run's replay, which each run wrote.
  const std::string index = test::read_file(out / "index.html");
  for (const char* name : names) {
    EXPECT_NE(index.find(std::string("href=\"runs/") + name + "/replay.html\""), std::string::npos)
        << index;
    EXPECT_TRUE(fs::exists(out / "runs" / name / "replay.html")) << name;
  }
}

// A run folder another process holds (a `gaitlab run` writing into it: its flock) is not run
// twice: `study task` says so and exits 1, `--resume` skips it; once released, the task runs it.
TEST(StudyCommand, ARunAnotherProcessHoldsIsNotRunTwice) {
  const std::string path =
      write_study("held", "set: {task.duration: 2}\nvary:\n  task.seed: [1, 2]\n");
  const fs::path out = fs::path(path).parent_path() / "out";
  std::string log;
  ASSERT_EQ(test::run_cli("study " + path + " --no-plots --out " + out.string(), &log), 0) << log;
  const fs::path first = out / "runs" / "1_1";
  ASSERT_TRUE(fs::remove(first / "summary.json")) << "not a complete run any more";
  const int fd = ::open(first.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);
  EXPECT_EQ(test::run_cli("study task " + out.string() + " 0 --no-plots", &log), 1) << log;
  EXPECT_NE(log.find("1_1: being run by another process, not run twice"), std::string::npos) << log;
  test::run_cli("study --resume " + out.string() + " --no-plots", &log);
  EXPECT_NE(log.find("1_1: being run by another process, skipped"), std::string::npos) << log;
  EXPECT_FALSE(fs::exists(first / "summary.json"));
  ::close(fd);  // released
  EXPECT_EQ(test::run_cli("study task " + out.string() + " 0 --no-plots", &log), 0) << log;
  EXPECT_EQ(test::read_summary(first)["run"]["status"], "completed");
}

// A study killed with SIGKILL (with its runs and their plotting) at moments spread over its
// writing leaves only complete files: its own, its runs', and no half run.log.
TEST(StudyCommand, AStudyKilledAtAnyMomentLeavesOnlyCompleteFiles) {
  GAITLAB_SKIP_UNDER_SANITIZERS("the processes it kills could never report a finding");
  const std::string path = write_study("kill",
                                       "set: {task.duration: 3}\n"
                                       "vary:\n"
                                       "  gait.type: [gait.wave, gait.tripod]\n"
                                       "  task.seed: [1, 2]\n");
  const fs::path folder = fs::path(path).parent_path();
  EXPECT_EQ(test::kill_at_moments({"study", path, "-j", "2"}, folder, 6, "plots/tracks.png"), 6);
}

// SIGINT, SIGTERM or SIGHUP to a study's parent: it starts no further run, passes the signal
// to the running ones (each stops at its next step and writes its record), writes its tables
// with them marked interrupted and exits 128 + the signal; `--resume` then completes the
// study (run after SIGINT: the resume is the same whichever signal stopped the runs).
class StudySignal : public ::testing::TestWithParam<int> {};

TEST_P(StudySignal, StopsItsRunsAndResumeCompletesThem) {
  GAITLAB_SKIP_UNLESS_BUILT(GAITLAB_WITH_ODE);
  const int signal = GetParam();
  const fs::path folder = test::fresh_temp_folder("study_signal_" + std::to_string(signal));
  const fs::path path = folder / "study.yaml";
  std::ofstream(path) << "base: " << test::source_path("configs/default.yaml") << "\n"
                      << "set: {gait.type: gait.wave, task.duration: 600, "
                         "task.waypoints: [[0, 0], [4, 0]], task.stop_on_arrival: true}\n"
                      << "vary:\n  task.seed: [1, 2, 3]\n";
  const fs::path out = folder / "out";
  const pid_t pid = test::start_in_own_group(
      {"study", path.string(), "-j", "2", "--no-plots", "--out", out.string()});
  // Both first runs have started (each writes its resolved config once built).
  const auto started = [&] {
    int n = 0;
    std::error_code ec;
    for (const char* run : {"1_1", "2_2"})
      n += fs::exists(out / "runs" / run / "config.resolved.yaml", ec);
    return n;
  };
  int status = 0;
  while (started() < 2 && waitpid(pid, &status, WNOHANG) == 0)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  ::kill(pid, signal);  // the parent alone, as `kill -INT` would
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 128 + signal);
  test::expect_only_complete_files(out);
  test::expect_consistent_study(out);
  const std::string csv = test::read_file(out / "study.csv");
  EXPECT_NE(csv.find("\n1_1,1,interrupted,interrupted,"), std::string::npos) << csv;
  EXPECT_NE(csv.find("\n2_2,2,interrupted,interrupted,"), std::string::npos) << csv;
  EXPECT_NE(csv.find("\n3_3,3,not run,"), std::string::npos) << csv;
  if (signal != SIGINT) return;
  std::string log;
  EXPECT_EQ(test::run_cli("study --resume " + out.string() + " --no-plots", &log), 0) << log;
  const std::string resumed = test::read_file(out / "study.csv");
  EXPECT_EQ(std::count(resumed.begin(), resumed.end(), '\n'), 4) << resumed;
  for (const char* run :
       {"1_1,1,completed,arrived,", "2_2,2,completed,arrived,", "3_3,3,completed,arrived,"}) {
    EXPECT_NE(resumed.find(run), std::string::npos) << run << "\n" << resumed;
  }
  test::expect_consistent_study(out);
}

INSTANTIATE_TEST_SUITE_P(EachStopSignal, StudySignal, ::testing::Values(SIGINT, SIGTERM, SIGHUP),
                         [](const auto& info) { return std::string(sigabbrev_np(info.param)); });

}  // namespace
}  // namespace gaitlab
