// Running a validated pipeline and writing its run folder: build the run (plugins, terrain,
// planner, physics world), simulate it, write what it recorded.
#pragma once

#include <functional>
#include <string>

#include "gaitlab/config/pipeline_config.hpp"
#include "gaitlab/pipeline/run_profile.hpp"
#include "gaitlab/terrain/heightfield.hpp"

namespace gaitlab {

// Where a run is, for a progress display.
struct RunProgress {
  double sim_time = 0;   // s simulated so far
  double duration = 0;   // s, the task's
  double wall_time = 0;  // s since the step loop began
};
// Called every 500 steps of the loop; the caller decides what to show and how often.
using ProgressCallback = std::function<void(const RunProgress&)>;

struct RunOptions {
  std::string out_dir;            // the run folder; empty: a new folder under config.output.folder
  ProgressCallback progress;      // may be empty
  RunProfile* profile = nullptr;  // when given, filled with the time of every stage
};

struct RunResult {
  std::string folder;
  bool completed = false;  // ran without an error (a divergence, a plugin failure)
  std::string error;       // the error, if there was one
  std::string status;      // how it ended: summary.json's run.status
  std::string status_detail;
};

// Builds and runs the pipeline, and writes config.resolved.yaml, timeseries.csv,
// events.csv and summary.json into the run folder, each atomically (summary.json last).
// Without a physics stage this is a kinematics-only run: the body follows the waypoints at
// the gait's speed and each leg follows its planned foot path through inverse kinematics.
// A plugin failing while it is set up throws (naming it) before anything is written; one
// failing inside the run ends it like a divergence: completed false, the failure named.
RunResult run_pipeline(const PipelineConfig& config, const RunOptions& options);

// The ground a run of `config` walks on: its terrain stage's, produced for the task's seed (the
// same heights the run had), or the flat ground of a config without one.
Heightfield run_terrain(const PipelineConfig& config);

}  // namespace gaitlab
