// A plugin that fails inside the step loop ends the run like a divergence: what was
// recorded is written, summary.json names the plugin, the step and the message, the exit
// code is 1. One fixture plugin of each kind fails at its 100th call
// (tests/plugin_fixtures/fixture_throwing.cpp).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "file_checks.hpp"
#include "gaitlab/config/pipeline_config.hpp"
#include "gaitlab/pipeline/run.hpp"
#include "summary_checks.hpp"
#include "test_util.hpp"

namespace gaitlab {
namespace {
namespace fs = std::filesystem;

struct FailureCase {
  std::string name;
  std::string stages;  // YAML lines naming the failing fixture in its slot
  std::string type;
  std::string slot;
  std::string message;
  std::size_t recorded_rows;  // rows before the failing step
};

void PrintTo(const FailureCase& c, std::ostream* os) {
  *os << c.name;
}

// Kinematic runs plan, control and record at every step (100 Hz); the physics fixture steps
// at 1 kHz and is recorded every 10th step.
std::string write_config(const fs::path& folder, const FailureCase& c) {
  const fs::path path = folder / "walk.yaml";
  std::ofstream(path) << "robot: " << test::source_path("configs/robots/hexapod.yaml") << "\n"
                      << "plugin_paths: [" << GAITLAB_FIXTURE_DIR << "/throwing]\n"
                      << c.stages << "task: {duration: 3, control_rate: 100}\n"
                      << "output: {record_rate: 100}\n";
  return path.string();
}

class PluginFailure : public ::testing::TestWithParam<FailureCase> {};

TEST_P(PluginFailure, EndsTheRunWithWhatWasRecordedAndNamesThePlugin) {
  const FailureCase& c = GetParam();
  const fs::path folder = test::fresh_temp_folder("failure_" + c.name);
  const PipelineConfig config =
      load_pipeline_config(write_config(folder, c), {}, default_plugin_folders());
  const RunResult r = run_pipeline(config, {(folder / "run").string(), {}});
  EXPECT_FALSE(r.completed);
  EXPECT_NE(r.error.find(c.type + " (" + c.slot + ") failed at step 100 (t = "), std::string::npos)
      << r.error;

  const nlohmann::json s = test::read_summary(folder / "run");
  EXPECT_FALSE(s["run"]["completed"].get<bool>());
  EXPECT_EQ(s["run"]["failure"]["plugin"], c.type);
  EXPECT_EQ(s["run"]["failure"]["slot"], c.slot);
  EXPECT_EQ(s["run"]["failure"]["step"], 100);
  EXPECT_NE(s["run"]["failure"]["message"].get<std::string>().find(c.message), std::string::npos)
      << s["run"]["failure"];
  const auto rows = test::csv_rows(test::read_file(folder / "run" / "timeseries.csv"));
  EXPECT_EQ(rows.size(), c.recorded_rows);
  for (const auto& row : rows) {
    for (const auto& [name, value] : row) EXPECT_TRUE(std::isfinite(value)) << name;
  }
  const std::string events = test::read_file(folder / "run" / "events.csv");
  EXPECT_NE(events.find("plugin_failure," + c.type), std::string::npos) << events;
}

const std::string kGait = "gait: {type: gait.throwing}\n";
INSTANTIATE_TEST_SUITE_P(
    EachKind, PluginFailure,
    ::testing::Values(
        FailureCase{"gait", kGait, "gait.throwing", "gait", "thrown at call 100", 100},
        // The gait's contract held at run time: a phase outside [0, 1), named with its value.
        FailureCase{"gait_bad_phase", "gait: {type: gait.throwing, params: {fault: bad_phase}}\n",
                    "gait.throwing", "gait",
                    "leg L1's cycle phase is 1 at t = 1 s: a phase lies in [0, 1)", 100},
        FailureCase{"controller",
                    "gait: {type: gait.wave}\ncontroller: {type: controller.throwing}\n",
                    "controller.throwing", "controller", "thrown at call 100", 100},
        FailureCase{"analyser",
                    "gait: {type: gait.wave}\nanalysers: [{type: analyser.trajectory},"
                    " {type: analyser.throwing}]\n",
                    "analyser.throwing", "analysers[1]", "thrown at call 100", 100},
        FailureCase{"analyser_nan",
                    "gait: {type: gait.wave}\nanalysers: [{type: analyser.throwing, "
                    "params: {nan: true}}]\n",
                    "analyser.throwing", "analysers[0]", "recorded nan in channel 'calls'", 100},
        FailureCase{"physics", "physics: {type: physics.throwing}\n", "physics.throwing", "physics",
                    "thrown at call 100", 10}),
    [](const auto& info) { return info.param.name; });

// A gait whose phases never advance: the robot would stand to `duration` and be reported as
// completed. Two cycles of the gait's clock without a wrap end the run as the gait's failure.
TEST(PluginFailure, AGaitWhosePhasesNeverAdvanceEndsTheRun) {
  const FailureCase c{"stuck", "gait: {type: gait.throwing, params: {fault: stuck}}\n", "", "", "",
                      0};
  const fs::path folder = test::fresh_temp_folder("failure_stuck");
  const PipelineConfig config =
      load_pipeline_config(write_config(folder, c), {}, default_plugin_folders());
  const RunResult r = run_pipeline(config, {(folder / "run").string(), {}});
  EXPECT_FALSE(r.completed);
  // Its cycle time is 1 s: at t = 2.01 s the phase has not wrapped for more than 2 s.
  EXPECT_NE(r.error.find("gait.throwing (gait) failed at step 201 (t = 2.01 s): leg L1's cycle "
                         "phase has not wrapped in 2.01 s of the gait, two cycles of 1 s (it "
                         "reads 0.5 at t = 2.01 s)"),
            std::string::npos)
      << r.error;
  const nlohmann::json s = test::read_summary(folder / "run");
  EXPECT_EQ(s["run"]["status"], "plugin_failed");
  EXPECT_EQ(s["run"]["failure"]["plugin"], "gait.throwing");
  // The run advancing, it stands to the end: no failure.
  const FailureCase advancing{
      "advancing", "gait: {type: gait.throwing, params: {at_call: 1000000}}\n", "", "", "", 0};
  const fs::path other = test::fresh_temp_folder("failure_advancing");
  const RunResult fine = run_pipeline(
      load_pipeline_config(write_config(other, advancing), {}, default_plugin_folders()),
      {(other / "run").string(), {}});
  EXPECT_TRUE(fine.completed) << fine.error;
}

// A gait that crashes the process (a null pointer on a robot it did not expect): the crash
// report names the signal and the gait on stderr, and the rows flushed before it survive in
// timeseries.partial.csv.
TEST(PluginCrash, IsReportedWithTheRunningStageAndTheRowsSurvive) {
  GAITLAB_SKIP_UNDER_SANITIZERS("the sanitizer's own report takes the crash");
  // Simulated (ODE), so the step loop is not far ahead of the row writer's thread when the
  // gait crashes 29 s in: a kinematic loop could outrun it by every row.
  GAITLAB_SKIP_UNLESS_BUILT(GAITLAB_WITH_ODE);
  const fs::path folder = test::fresh_temp_folder("failure_crash");
  const fs::path config = folder / "walk.yaml";
  std::ofstream(config) << "robot: " << test::source_path("configs/robots/quadruped.urdf") << "\n"
                        << "plugin_paths: [" << GAITLAB_FIXTURE_DIR << "/throwing]\n"
                        << "physics: {type: physics.ode}\n"
                        << "gait: {type: gait.throwing, params: {fault: crash_unless_six, "
                           "at_call: 2900}}\n"
                        << "task: {duration: 30, control_rate: 100}\noutput: {record_rate: 100}\n";
  std::string out;
  EXPECT_EQ(test::run_cli("run " + config.string() + " --out " + (folder / "run").string() +
                              " --no-plots --no-replay",
                          &out),
            128 + SIGSEGV)
      << out;  // ended by the signal (as the shell reports it)
  EXPECT_NE(out.find("gaitlab: the process crashed (SIGSEGV) while running gait.throwing"),
            std::string::npos)
      << out;
  const std::string partial = test::read_file(folder / "run" / "timeseries.partial.csv");
  // Of the 2900 rows recorded, those the writer's thread had reached, each whole.
  EXPECT_GE(std::count(partial.begin(), partial.end(), '\n'), 1000) << "the header and rows";
  test::expect_only_complete_files(folder / "run");
  EXPECT_FALSE(fs::exists(folder / "run" / "summary.json"));
  // The replay page shows what the killed run recorded (a row cut by the kill left out).
  const fs::path page = folder / "page.html";
  EXPECT_EQ(test::run_cli("replay " + (folder / "run").string() + " --out " + page.string(), &out),
            0)
      << out;
  EXPECT_NE(test::read_file(page).find("(killed: the rows it recorded)"), std::string::npos);
}

// A divergence the engine finds in its step (gaitlab::DivergenceError) ends the run as a
// divergence, not as a plugin failure: the error names the step it failed to reach.
TEST(EngineDivergence, EndsTheRunAsADivergenceWithWhatWasRecorded) {
  const FailureCase c{
      "diverge", "physics: {type: physics.throwing, params: {diverge: true}}\n", "", "", "", 0};
  const fs::path folder = test::fresh_temp_folder("engine_divergence");
  const PipelineConfig config =
      load_pipeline_config(write_config(folder, c), {}, default_plugin_folders());
  const RunResult r = run_pipeline(config, {(folder / "run").string(), {}});
  EXPECT_FALSE(r.completed);
  EXPECT_EQ(r.error,
            "the simulation diverged at step 101 (t = 0.101 s): joint L1_coxa "
            "acceleration = 1e+11");
  const nlohmann::json s = test::read_summary(folder / "run");
  EXPECT_FALSE(s["run"]["completed"].get<bool>());
  EXPECT_FALSE(s["run"].contains("failure")) << s["run"];
  // Steps 0 to 100 were sensed; recorded every 10th: 11 rows.
  EXPECT_EQ(test::csv_rows(test::read_file(folder / "run" / "timeseries.csv")).size(), 11u);
  const std::string events = test::read_file(folder / "run" / "events.csv");
  EXPECT_NE(events.find("divergence"), std::string::npos) << events;
}

// The command line's exit code for it is 1, and the folder is still written.
TEST(PluginFailureCli, ExitsWithOne) {
  const FailureCase c{"cli", kGait, "", "", "", 0};
  const fs::path folder = test::fresh_temp_folder("failure_cli");
  std::string out;
  EXPECT_EQ(test::run_cli(
                "run --no-plots " + write_config(folder, c) + " --out " + (folder / "run").string(),
                &out),
            1)
      << out;
  EXPECT_NE(out.find("gait.throwing (gait) failed at step 100"), std::string::npos) << out;
  EXPECT_TRUE(fs::exists(folder / "run" / "summary.json"));
}

}  // namespace
}  // namespace gaitlab
