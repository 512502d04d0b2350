// What a run leaves in its folder: filtered channels next to the raw ones, and only
// complete files, whenever the run is killed.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "file_checks.hpp"
#include "gaitlab/analysis/butterworth.hpp"
#include "gaitlab/common/format.hpp"
#include "gaitlab/config/pipeline_config.hpp"
#include "gaitlab/pipeline/output_files.hpp"
#include "gaitlab/pipeline/run.hpp"
#include "gaitlab/plugin/loader.hpp"
#include "test_util.hpp"

namespace gaitlab {
namespace {
namespace fs = std::filesystem;

// The robot walking in ODE for `duration` s, with every analyser.
std::string write_walk(const fs::path& folder, double duration, const std::string& extra = "") {
  const fs::path path = folder / "walk.yaml";
  std::ofstream(path) << "robot: " << test::source_path("configs/robots/hexapod.yaml") << "\n"
                      << "physics: {type: physics.ode}\n"
                      << "gait: {type: gait.ripple}\n"
                      << "analysers: [{type: analyser.trajectory}, {type: analyser.slip},"
                         " {type: analyser.reaction_torques}]\n"
                      << "task: {duration: " << duration << ", seed: 1, control_rate: 1000}\n"
                      << "output: {record_rate: 100}\n"
                      << extra;
  return path.string();
}

struct Table {
  std::vector<std::string> names;
  std::vector<std::vector<double>> columns;
};

Table read_csv(const fs::path& path) {
  std::ifstream in(path);
  Table t;
  std::string line;
  std::getline(in, line);
  std::stringstream header(line);
  for (std::string cell; std::getline(header, cell, ',');) t.names.push_back(cell);
  t.columns.resize(t.names.size());
  while (std::getline(in, line)) {
    std::stringstream row(line);
    std::size_t c = 0;
    for (std::string cell; std::getline(row, cell, ','); ++c)
      t.columns.at(c).push_back(std::stod(cell));
  }
  return t;
}

const std::vector<double>& column(const Table& t, const std::string& name) {
  const auto it = std::find(t.names.begin(), t.names.end(), name);
  if (it == t.names.end()) throw std::runtime_error("no column " + name);
  return t.columns[static_cast<std::size_t>(it - t.names.begin())];
}

TEST(RunOutputs, AFilteredChannelIsTheButterworthFilterOfTheRecordedOne) {
  GAITLAB_SKIP_UNLESS_BUILT(GAITLAB_WITH_ODE);
  const fs::path folder = test::fresh_temp_folder("outputs_filter");
  const std::string config = write_walk(
      folder, 3,
      "filters:\n"
      "  - {channels: \"L1_femur_torque *_normal_force\", order: 6, cutoff: 4}\n"
      "  - {channels: L2_femur_torque, band: band, cutoff: 1, upper_cutoff: 8, zero_phase: false,"
      " suffix: _band}\n");
  const auto c = load_pipeline_config(config, {}, default_plugin_folders());
  const RunResult r = run_pipeline(c, {(folder / "run").string(), {}});
  ASSERT_TRUE(r.completed) << r.error;
  const Table t = read_csv(folder / "run" / "timeseries.csv");
  const Butterworth low({6, FilterBand::LowPass, 4, 0, 100});
  const Butterworth band({6, FilterBand::BandPass, 1, 8, 100});
  const std::vector<double> expected_low = low.filter_zero_phase(column(t, "L1_femur_torque[N m]"));
  const std::vector<double> expected_band = band.filter(column(t, "L2_femur_torque[N m]"));
  const auto& got_low = column(t, "L1_femur_torque_filtered[N m]");
  const auto& got_band = column(t, "L2_femur_torque_band[N m]");
  ASSERT_EQ(got_low.size(), expected_low.size());
  for (std::size_t i = 0; i < got_low.size(); ++i) {
    ASSERT_EQ(got_low[i], expected_low[i]) << i;  // the CSV keeps doubles exactly
    ASSERT_EQ(got_band[i], expected_band[i]) << i;
  }
  EXPECT_NO_THROW(column(t, "R3_normal_force_filtered[N]"));
  // The filter smooths: the filtered torque's step-to-step changes are smaller.
  double raw = 0, smooth = 0;
  const auto& x = column(t, "L1_femur_torque[N m]");
  for (std::size_t i = 1; i < x.size(); ++i) {
    raw += std::abs(x[i] - x[i - 1]);
    smooth += std::abs(got_low[i] - got_low[i - 1]);
  }
  EXPECT_LT(smooth, 0.5 * raw);
}

// Found by validation, before anything runs or is written: the analysers' channels are
// known from their descriptors.
TEST(RunOutputs, AFilterNamingNoChannelIsAnErrorAtItsPlace) {
  GAITLAB_SKIP_UNLESS_BUILT(GAITLAB_WITH_ODE);
  const fs::path folder = test::fresh_temp_folder("outputs_filter_bad");
  const std::string config =
      write_walk(folder, 1, "filters:\n  - {channels: \"L1_femur_torque L9_*\", cutoff: 4}\n");
  try {
    load_pipeline_config(config, {}, default_plugin_folders());
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.diagnostics().str().find(config + ":8:5: filters[0].channels: 'L9_*' matches no "
                                                  "recorded channel"),
              0u)
        << e.diagnostics().str();
  }
  const std::string high =
      write_walk(folder, 1, "filters:\n  - {channels: L1_femur_torque, cutoff: 60}\n");
  std::string errors;
  try {
    load_pipeline_config(high, {}, default_plugin_folders());
  } catch (const InputError& e) {
    errors = e.diagnostics().str();
  }
  EXPECT_NE(errors.find(":8:5: filters[0]: a cutoff of 60.0 Hz is not below half of "
                        "output.record_rate (50.0 Hz)"),
            std::string::npos)
      << errors;
}

// A run (and its plots) killed with SIGKILL at moments spread over its writing leaves only
// complete files: every file of the run folder is written unnamed and named when whole.
TEST(RunOutputs, ARunKilledAtAnyMomentLeavesOnlyCompleteFiles) {
  GAITLAB_SKIP_UNLESS_BUILT(GAITLAB_WITH_ODE);
  GAITLAB_SKIP_UNDER_SANITIZERS("the processes it kills could never report a finding");
  const fs::path folder = test::fresh_temp_folder("outputs_kill");
  const std::string config = write_walk(folder, 4);
  // Every kill lands inside its run, after one file and before the last.
  EXPECT_EQ(test::kill_at_moments({"run", config}, folder, 6, "plots/gait.png"), 6);
}

// The time series goes to disk as it is recorded: rows are formatted into an unnamed file
// (nothing is named in the folder until the CSV is whole), only the kept channels stay in
// memory, and the columns appended at the end land on their own rows, across the scratch
// file's read-back chunks; without appended columns the rows go to the CSV directly.
TEST(RunOutputs, TheTimeSeriesStreamsItsRowsAndAppendsColumnsAtTheEnd) {
  const fs::path folder = test::fresh_temp_folder("outputs_stream");
  const fs::path csv = folder / "timeseries.csv";
  TimeSeries series(csv.string());
  const int time = series.declare("time", "s");
  const int a = series.declare("a", "N");
  const int b = series.declare("b, with a comma", "m");
  series.keep(static_cast<std::size_t>(a));
  series.announce_appended({"minus_a"}, {"N"});
  constexpr int kRows = 60000;  // about 3 MB of rows: several flushes and read-back chunks
  std::string expected_rows;
  std::vector<double> extra;
  for (int r = 0; r < kRows; ++r) {
    const double va = std::sin(0.001 * r) * 1e3, vb = 1.0 / (r + 3);
    series.set(time, r * 0.001);
    series.set(a, va);
    series.set(b, vb);
    series.commit_row();
    extra.push_back(-va);
    expected_rows += format_number(r * 0.001) + "," + format_number(va) + "," + format_number(vb) +
                     "," + format_number(-va) + "\n";
  }
  EXPECT_EQ(series.rows(), static_cast<std::size_t>(kRows));
  EXPECT_EQ(series.column(static_cast<std::size_t>(a)).size(), static_cast<std::size_t>(kRows));
  EXPECT_THROW(series.column(static_cast<std::size_t>(b)), std::logic_error);  // not kept
  // While recording, the rows are in timeseries.partial.csv, under the declared columns.
  EXPECT_EQ(std::distance(fs::directory_iterator(folder), fs::directory_iterator()), 1);
  EXPECT_EQ(test::read_file(folder / "timeseries.partial.csv").substr(0, 30),
            std::string("time[s],a[N],b, with a comma[m]\n").substr(0, 30));
  series.release(static_cast<std::size_t>(a));
  series.write_csv({extra});
  std::ifstream in(csv);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string header = "time[s],a[N],b, with a comma[m],minus_a[N]\n";
  ASSERT_EQ(text.substr(0, header.size()), header);
  EXPECT_TRUE(text.substr(header.size()) == expected_rows) << "the rows differ";
  // The partial file is gone: the folder holds the CSV alone.
  EXPECT_EQ(std::distance(fs::directory_iterator(folder), fs::directory_iterator()), 1);
}

TEST(RunOutputs, WithoutAppendedColumnsTheRowsGoStraightToTheCsv) {
  const fs::path folder = test::fresh_temp_folder("outputs_direct");
  TimeSeries series((folder / "timeseries.csv").string());
  const int x = series.declare("x", "m");
  std::string expected = "x[m]\n";
  for (int r = 0; r < 200000; ++r) {
    series.set(x, r / 7.0);
    series.commit_row();
    expected += format_number(r / 7.0) + "\n";
  }
  EXPECT_FALSE(fs::exists(folder / "timeseries.csv"));
  EXPECT_TRUE(fs::exists(folder / "timeseries.partial.csv"));
  EXPECT_THROW(series.write_csv({std::vector<double>(200000)}), std::invalid_argument);
  series.write_csv({});
  std::ifstream in(folder / "timeseries.csv");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_TRUE(text == expected);
  EXPECT_FALSE(fs::exists(folder / "timeseries.partial.csv")) << "renamed to the CSV";
}

// A write that fails on the writer's thread (here the file-size limit, as a full disk would)
// comes back to the step loop as an error naming the file; no CSV is named, and what was
// written stays in the partial file.
TEST(RunOutputs, AFailedWriteOfTheTimeSeriesIsAnErrorNamingTheFile) {
  const fs::path folder = test::fresh_temp_folder("outputs_full");
  const fs::path csv = folder / "timeseries.csv";
  rlimit saved{};
  ASSERT_EQ(getrlimit(RLIMIT_FSIZE, &saved), 0);
  const auto old_handler = std::signal(SIGXFSZ, SIG_IGN);  // write() fails with EFBIG instead
  rlimit small = saved;
  small.rlim_cur = 256 * 1024;
  ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &small), 0);
  std::string error;
  {
    TimeSeries series(csv.string());
    for (int c = 0; c < 20; ++c) series.declare("c" + std::to_string(c), "m");
    try {
      for (int r = 0; r < 100000; ++r) {  // about 40 MB of text
        for (int c = 0; c < 20; ++c) series.set(c, std::sqrt(r + c * 0.1));
        series.commit_row();
      }
      series.write_csv({});
    } catch (const std::runtime_error& e) {
      error = e.what();
    }
  }
  setrlimit(RLIMIT_FSIZE, &saved);
  std::signal(SIGXFSZ, old_handler);
  EXPECT_NE(error.find((folder / "timeseries.partial.csv").string() + ": write failed"),
            std::string::npos)
      << error;
  EXPECT_FALSE(fs::exists(csv));
  EXPECT_TRUE(fs::exists(folder / "timeseries.partial.csv"));
}

// A profiled run times every stage of its loop once per step (the planner, the controller
// and the recording at their rates), and the stages fit inside the loop's time.
TEST(RunOutputs, AProfiledRunTimesEveryStage) {
  GAITLAB_SKIP_UNLESS_BUILT(GAITLAB_WITH_ODE);
  const fs::path folder = test::fresh_temp_folder("outputs_profile");
  const auto c = load_pipeline_config(write_walk(folder, 1), {}, default_plugin_folders());
  RunProfile profile;
  const RunResult r = run_pipeline(c, {(folder / "run").string(), {}, &profile});
  ASSERT_TRUE(r.completed) << r.error;
  EXPECT_EQ(profile.steps, 1001u);
  for (const char* stage : {"physics read", "divergence check", "planner", "physics apply",
                            "analyser.trajectory (analysers[0])", "analyser.slip (analysers[1])",
                            "analyser.reaction_torques (analysers[2])"}) {
    const StageTiming* s = profile.find(stage);
    ASSERT_NE(s, nullptr) << stage;
    EXPECT_EQ(s->calls, 1001u) << stage;
    EXPECT_TRUE(s->in_loop) << stage;
  }
  EXPECT_EQ(profile.find("physics step")->calls, 1000u);  // none after the last step
  EXPECT_EQ(profile.find("recording")->calls, 101u);      // 100 Hz of 1 kHz steps
  ASSERT_NE(profile.find("write timeseries.csv"), nullptr);
  EXPECT_FALSE(profile.find("build run")->in_loop);
  EXPECT_GT(profile.loop_seconds_of("physics "), 0.0);
  EXPECT_LE(profile.loop_seconds_of(""), profile.loop_seconds);
  EXPECT_NE(profile.table().find("analyser.slip (analysers[1])"), std::string::npos);
}

// With backend_only, the loop times the backend's calls and nothing else of the loop: the
// framework's share is then the loop's time less the backend's, without the stage clocks.
TEST(RunOutputs, ABackendOnlyProfileTimesOnlyThePhysicsCalls) {
  GAITLAB_SKIP_UNLESS_BUILT(GAITLAB_WITH_ODE);
  const fs::path folder = test::fresh_temp_folder("outputs_profile_backend");
  const auto c = load_pipeline_config(write_walk(folder, 1), {}, default_plugin_folders());
  RunProfile profile;
  profile.backend_only = true;
  const RunResult r = run_pipeline(c, {(folder / "run").string(), {}, &profile});
  ASSERT_TRUE(r.completed) << r.error;
  EXPECT_EQ(profile.steps, 1001u);
  EXPECT_EQ(profile.find("physics read")->calls, 1001u);
  EXPECT_EQ(profile.find("physics apply")->calls, 1001u);
  EXPECT_EQ(profile.find("physics step")->calls, 1000u);
  for (const StageTiming& s : profile.stages) {
    if (s.in_loop) {
      EXPECT_TRUE(s.stage.starts_with("physics ")) << s.stage;
    }
  }
  EXPECT_EQ(profile.find("planner"), nullptr);
  EXPECT_GT(profile.loop_untimed_seconds(), 0.0);
}

}  // namespace
}  // namespace gaitlab

namespace gaitlab {
namespace {

// events.csv: the events' numbers as columns, one per name in the order they first appear,
// headed name[unit] (a pure number without the brackets), empty where an event lacks one.
TEST(RunOutputs, EventsCarryTheirNumbersAsTypedColumns) {
  const std::vector<Event> events = {
      {0.5, "unreachable", "L1", "joint limit (L1_tibia)"},
      {1.25,
       "slip",
       "R2",
       "from 1.2 s, peak 1.5",
       {{"duration", "s", 0.05}, {"peak_ratio", "", 1.5}}},
      {2.0,
       "unstable",
       "",
       "a spell, \"short\"",
       {{"min_margin", "m", -0.01}, {"duration", "s", 0.2}}},
  };
  EXPECT_EQ(events_to_csv(events),
            "time[s],type,subject,detail,duration[s],peak_ratio,min_margin[m]\n"
            "0.5,unreachable,L1,joint limit (L1_tibia),,,\n"
            "1.25,slip,R2,\"from 1.2 s, peak 1.5\",0.05,1.5,\n"
            "2.0,unstable,,\"a spell, \"\"short\"\"\",0.2,,-0.01\n");
}

}  // namespace
}  // namespace gaitlab
