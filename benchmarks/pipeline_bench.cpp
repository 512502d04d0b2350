// Where a run's time goes: the chapter's rough ripple walk (configs/seed/test3_rough_ripple.yaml:
// planner, servo controller, all six analysers, recording, the Butterworth filters) on each
// physics backend, profiled stage by stage (RunOptions::profile), then again with only the
// backend's calls timed. The framework's overhead is the step loop's time minus the
// backend's own (its read, apply and step calls), as a share of the backend's, both measured
// in the same run. Then the recording alone: the same rows
// written to timeseries.csv at 1 kHz, in MB/s, beside a plain write() of the same bytes. Then
// the start-up of a short run beside its step loop, and a 12-run study with -j 1 and -j 2.
//   build/release/bin/gaitlab_pipeline_bench [seconds simulated per walk, default 10]
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "gaitlab/config/pipeline_config.hpp"
#include "gaitlab/pipeline/output_files.hpp"
#include "gaitlab/pipeline/run.hpp"
#include "gaitlab/pipeline/run_profile.hpp"

namespace {

namespace fs = std::filesystem;
const std::string kRoughWalk =
    std::string(GAITLAB_SOURCE_DIR) + "/configs/seed/test3_rough_ripple.yaml";

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// A shell command's wall time, s; a command that fails is an error.
double timed_command(const std::string& command) {
  const auto start = std::chrono::steady_clock::now();
  if (std::system(command.c_str()) != 0) throw std::runtime_error("failed: " + command);
  return seconds_since(start);
}

// One run of the walk, profiled; `backend_only`: only the backend's calls timed.
gaitlab::RunProfile profiled_run(const gaitlab::PipelineConfig& config, const std::string& backend,
                                 bool backend_only) {
  const fs::path out = fs::temp_directory_path() / ("gaitlab_pipeline_bench_" + backend);
  fs::remove_all(out);
  gaitlab::RunProfile profile;
  profile.backend_only = backend_only;
  gaitlab::run_pipeline(config, {out.string(), {}, &profile});
  fs::remove_all(out);
  return profile;
}

// The walk twice on one backend: once timed stage by stage (the split), once with only the
// backend's calls timed (the overhead as a plain run has it: the stage clocks' own reads,
// two per stage and step, are not the framework's cost).
void profile_walk(const std::string& backend, double duration) {
  const gaitlab::PipelineConfig config = gaitlab::load_pipeline_config(
      kRoughWalk,
      {gaitlab::parse_override("physics.type=" + backend),
       gaitlab::parse_override("task.duration=" + std::to_string(duration))},
      gaitlab::default_plugin_folders());
  const gaitlab::RunProfile staged = profiled_run(config, backend, false);
  const double per_step = 1e6 / static_cast<double>(staged.steps);
  const double backend_s = staged.loop_seconds_of("physics ");
  const double framework_s = staged.loop_seconds - backend_s;
  // The framework's own mechanics, apart from the work its plugins and planner do.
  const double core_s = staged.loop_seconds_of("divergence check") +
                        staged.loop_seconds_of("fall check") + staged.loop_seconds_of("recording") +
                        staged.loop_untimed_seconds();
  std::printf("\n%s, %.0f s simulated, %zu steps\n%s", backend.c_str(), duration, staged.steps,
              staged.table().c_str());
  std::printf(
      "timed by stage: backend %.1f us/step, the rest of the loop %.1f us/step (%.1f %%); of it "
      "the core's checks, recording and the clocks %.1f us/step, the planner, controller and "
      "analysers %.1f us/step\n",
      backend_s * per_step, framework_s * per_step, 100 * framework_s / backend_s,
      core_s * per_step, (framework_s - core_s) * per_step);
  const gaitlab::RunProfile plain = profiled_run(config, backend, true);
  const double plain_backend_s = plain.loop_seconds_of("physics ");
  const double plain_framework_s = plain.loop_seconds - plain_backend_s;
  std::printf(
      "backend's calls alone timed: backend %.1f us/step, the rest of the loop %.1f us/step: "
      "framework overhead %.1f %% of the backend's time (target <= 3 %%)\n",
      plain_backend_s * per_step, plain_framework_s * per_step,
      100 * plain_framework_s / plain_backend_s);
}

// Rows like a 1 kHz recording of the rough walk: 224 channels of varied, full-precision values.
void recording_rate() {
  const fs::path dir = fs::temp_directory_path() / "gaitlab_pipeline_bench_csv";
  fs::remove_all(dir);
  fs::create_directories(dir);
  constexpr int kChannels = 224, kRows = 20000;
  gaitlab::TimeSeries series((dir / "timeseries.csv").string());
  for (int c = 0; c < kChannels; ++c) series.declare("channel_" + std::to_string(c), "N m");
  const auto start = std::chrono::steady_clock::now();
  for (int r = 0; r < kRows; ++r) {
    series.set(0, r * 0.001);
    for (int c = 1; c < kChannels; ++c) series.set(c, std::sin(0.37 * c + 0.001 * r) * (c % 7 + 1));
    series.commit_row();
  }
  series.write_csv({});
  const double csv_s = seconds_since(start);
  const auto bytes = static_cast<double>(fs::file_size(dir / "timeseries.csv"));
  // The baseline: the same bytes, already formatted, written with write() and fsync'd.
  std::vector<char> data(static_cast<std::size_t>(bytes));
  {
    const int in = ::open((dir / "timeseries.csv").c_str(), O_RDONLY);
    if (::read(in, data.data(), data.size()) != static_cast<ssize_t>(data.size())) std::abort();
    ::close(in);
  }
  const auto copy_start = std::chrono::steady_clock::now();
  {
    gaitlab::UnnamedFile copy((dir / "copy.csv").string());
    copy.write(std::string_view(data.data(), data.size()));
    copy.publish();
  }
  const double copy_s = seconds_since(copy_start);
  fs::remove_all(dir);
  std::printf(
      "\nrecording: %d rows x %d channels, %.1f MB of CSV: %.0f MB/s (target >= 200); "
      "a plain write of the same bytes %.0f MB/s; ratio %.2f\n",
      kRows, kChannels, bytes / 1e6, bytes / 1e6 / csv_s, bytes / 1e6 / copy_s, copy_s / csv_s);
}

// A short run end to end: 1 s simulated on flat ground (configs/default.yaml), as the
// command runs it (process start to exit, summary.json written), and the same run in this
// process split into reading the config, building, stepping and writing. The baseline is its
// own step loop: start-up is what the run costs beyond it.
void startup() {
  const std::string config = std::string(GAITLAB_SOURCE_DIR) + "/configs/default.yaml";
  const fs::path out = fs::temp_directory_path() / "gaitlab_pipeline_bench_startup";
  double process_s = 1e30;
  for (int repeat = 0; repeat < 3; ++repeat) {  // the best of three: a cold page cache once
    fs::remove_all(out);
    const std::string command = std::string(GAITLAB_CLI) + " run " + config +
                                " --set task.duration=1 --no-plots --out " + out.string() +
                                " > /dev/null 2>&1";
    process_s = std::min(process_s, timed_command(command));
  }
  fs::remove_all(out);
  const auto load_start = std::chrono::steady_clock::now();
  const gaitlab::PipelineConfig c = gaitlab::load_pipeline_config(
      config, {gaitlab::parse_override("task.duration=1")}, gaitlab::default_plugin_folders());
  const double load_s = seconds_since(load_start);
  gaitlab::RunProfile profile;
  gaitlab::run_pipeline(c, {out.string(), {}, &profile});
  fs::remove_all(out);
  const double build_s = profile.find("build run")->seconds;
  double write_s = 0;
  for (const gaitlab::StageTiming& t : profile.stages) {
    if (!t.in_loop && t.stage != "build run") write_s += t.seconds;
  }
  std::printf(
      "\nstart-up, 1 s simulated on flat ground: the command end to end %.0f ms; in process: "
      "config %.1f ms, build %.1f ms, step loop %.0f ms, finish and write %.1f ms; "
      "the process costs %.2f x its step loop\n",
      1e3 * process_s, 1e3 * load_s, 1e3 * build_s, 1e3 * profile.loop_seconds, 1e3 * write_s,
      process_s / profile.loop_seconds);
}

// The machine's own ceiling for two runs at once: the same 3 s run as a command, four times
// one after another and four times two side by side (independent processes, nothing shared
// but the machine): the ratio of their throughputs. A study on two cores can reach this,
// not 2: two busy cores of this machine share its caches, memory and clock.
double side_by_side_ceiling(const fs::path& dir) {
  const std::string run = std::string(GAITLAB_CLI) + " run " + GAITLAB_SOURCE_DIR +
                          "/configs/default.yaml --set task.duration=3 --no-plots";
  const auto command = [&](const std::string& folder) {
    return "rm -rf " + (dir / folder).string() + " && " + run + " --out " +
           (dir / folder).string() + " > /dev/null 2>&1";
  };
  std::string alone, pairs;
  for (int i = 0; i < 4; ++i) {
    alone += (i > 0 ? " && " : "") + command("alone");
    pairs +=
        std::string(i > 0 ? " && " : "") + "(" + command("a") + " & " + command("b") + " & wait)";
  }
  const double alone_s = timed_command(alone), pairs_s = timed_command(pairs);
  return 2 * alone_s / pairs_s;
}

// A study of 12 runs (three gaits x four seeds, 3 s each on flat ground) with -j 1 and with
// -j 2: runs per second of each, and their ratio (target >= 1.9 on two cores), beside the
// machine's ceiling for two runs at once measured in the same run.
void study_scaling() {
  const fs::path dir = fs::temp_directory_path() / "gaitlab_pipeline_bench_study";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path study = dir / "scaling.yaml";
  std::FILE* f = std::fopen(study.c_str(), "w");
  std::fprintf(f,
               "base: %s/configs/default.yaml\nset: {task.duration: 3}\nvary:\n"
               "  gait.type: [gait.wave, gait.ripple, gait.tripod]\n  task.seed: [1, 2, 3, 4]\n",
               GAITLAB_SOURCE_DIR);
  std::fclose(f);
  double rate[3] = {0, 0, 0};
  for (const int jobs : {1, 2}) {
    const fs::path out = dir / std::to_string(jobs);  // the folder of -j JOBS
    const std::string command = std::string(GAITLAB_CLI) + " study " + study.string() + " -j " +
                                std::to_string(jobs) + " --no-plots --out " + out.string() +
                                " > /dev/null 2>&1";
    rate[jobs] = 12 / timed_command(command);
  }
  const double ceiling = side_by_side_ceiling(dir);
  fs::remove_all(dir);
  const double ratio = rate[2] / rate[1];
  std::printf(
      "\nstudy of 12 runs: -j 1 %.2f runs/s, -j 2 %.2f runs/s: %.2f x (target >= 1.9 on 2 "
      "cores); two runs side by side, as independent commands: %.2f x; the study reaches "
      "%.0f %% of that\n",
      rate[1], rate[2], ratio, ceiling, 100 * ratio / ceiling);
}

}  // namespace

int main(int argc, char** argv) {
  constexpr const char* kUsage = "usage: gaitlab_pipeline_bench [seconds simulated per walk]\n";
  double duration = 10.0;
  if (argc > 2) {
    std::fputs(kUsage, stderr);
    return 2;
  }
  if (argc == 2) {
    char* end = nullptr;
    duration = std::strtod(argv[1], &end);
    if (end == argv[1] || *end != '\0' || !std::isfinite(duration) || duration <= 0) {
      std::fprintf(stderr, "gaitlab_pipeline_bench: '%s' is not a positive number of seconds\n%s",
                   argv[1], kUsage);
      return 2;
    }
  }
  try {
    for (const char* backend : {"physics.ode", "physics.bullet", "physics.mujoco"}) {
      profile_walk(backend, duration);
    }
    recording_rate();
    startup();
    study_scaling();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "gaitlab_pipeline_bench: %s\n", e.what());
    return 1;
  }
  return 0;
}
