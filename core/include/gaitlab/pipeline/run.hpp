// Running a validated pipeline and writing its run folder.
#pragma once

#include <string>

#include "gaitlab/config/pipeline_config.hpp"

namespace gaitlab {

struct RunOptions {
  std::string out_dir;  // the run folder; empty: a new folder under config.output.folder
  // A progress line (sim time, real-time factor, ETA) on stderr, about once a second, when
  // stderr is a terminal.
  bool progress = true;
};

struct RunResult {
  std::string folder;
  bool completed = false;  // ran to its end (arrival or duration) without an error
  std::string error;       // why it stopped early, if it did
};

// Runs the pipeline and writes config.resolved.yaml, timeseries.csv, events.csv and
// summary.json into the run folder, each atomically. Without a physics stage this is a
// kinematics-only run: the body follows the waypoints at the gait's speed and each leg
// follows its planned foot path through inverse kinematics.
RunResult run_pipeline(const PipelineConfig& config, const RunOptions& options);

}  // namespace gaitlab
