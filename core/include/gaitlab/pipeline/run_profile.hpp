// Where a run's wall time goes, stage by stage: building, each call of the step loop
// (physics, checks, planner, controller, each analyser, recording), and writing. Filled only
// when asked for (RunOptions::profile; `gaitlab run --profile`): a run that is not profiled
// reads no clock per stage.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace gaitlab {

struct StageTiming {
  std::string stage;  // "physics step", "planner", "analyser.slip", "write: timeseries.csv"
  double seconds = 0;
  std::size_t calls = 0;
  bool in_loop = false;  // timed inside the step loop (per-step figures apply)
};

struct RunProfile {
  // Set before the run: time only the backend's calls (physics read, apply, step) inside the
  // loop. The per-stage clocks cost about 50 ns per stage and step (two clock reads), which a
  // run that is not profiled does not pay; with them off, the loop's time minus the backend's
  // is the framework's own cost as a plain run has it.
  bool backend_only = false;
  std::vector<StageTiming> stages;  // in the order they were first timed
  std::size_t steps = 0;            // steps the loop ran
  double loop_seconds = 0;          // the step loop's wall time

  // The stage of that name; null when it was never timed.
  const StageTiming* find(std::string_view stage) const;
  // Seconds of the loop's stages whose name starts with `prefix` ("physics ").
  double loop_seconds_of(std::string_view prefix) const;
  // The loop's time between its timed calls: the loop itself and the clock reads.
  double loop_untimed_seconds() const { return loop_seconds - loop_seconds_of(""); }
  // A text table: stage, calls, total seconds, microseconds per step, share of the loop.
  std::string table() const;
};

}  // namespace gaitlab
