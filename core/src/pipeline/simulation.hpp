// The step loop of a built run (Drake's Simulator): sense, plan, control, actuate, observe,
// record, advance, until the duration, the arrival, a divergence or a plugin's failure.
#pragma once

#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "built_run.hpp"
#include "gaitlab/pipeline/output_files.hpp"
#include "gaitlab/pipeline/run.hpp"
#include "gaitlab/pipeline/run_profile.hpp"

namespace gaitlab {

// A plugin that threw (or recorded a non-finite value) inside the run.
struct PluginFailure {
  std::string type;  // "analyser.slip"
  std::string slot;  // "analysers[2]"; "planner" for the core's own planner
  std::size_t step = 0;
  double time = 0;  // s
  std::string message;
};

// How a run ended: the first of these to happen ends it (docs/outputs.md, "How a run ends").
//   arrived, completed (ran to its duration), fell, left_terrain, sank, diverged,
//   interrupted, plugin_failed
struct RunEnding {
  std::string status = "completed";
  double time = 0;     // s, when it happened
  std::string detail;  // a sentence
};

// What a run leaves, before it is written. Its rows are on their way to `csv_path` already.
struct RunRecord {
  explicit RunRecord(std::string csv_path) : series(std::move(csv_path)) {}
  TimeSeries series;
  // Per filter, the recorded channels it reads, found once all are declared; empty when the
  // run never got that far (an analyser failed to prepare).
  std::vector<std::vector<std::size_t>> filter_inputs;
  std::vector<Event> events;  // in time order
  // Per analyser its section of summary.json; absent for one that failed.
  std::vector<std::optional<SummarySection>> analyser_sections;
  std::optional<SummarySection> controller_section;
  std::size_t last_step = 0;
  bool fell = false;
  bool arrived = false;
  double distance_to_goal = 0;  // m
  std::string error;            // a divergence or a plugin failure; empty: none
  std::optional<PluginFailure> failure;
  RunEnding ending;
  double wall_time = 0;  // s, the step loop's
};

// A command must be numbers (a controller's, or a caller's): a NaN torque or target would
// reach the engine. Throws std::runtime_error naming the joint and the value.
void check_command(const RobotModel& robot, const JointCommand& command);

class Loop;

// The loop one step at a time, as a caller drives it (gaitlab.Simulation): simulate() is
// this, advanced to its end. Never throws for what a plugin does (as simulate).
class Simulation {
 public:
  // Prepares the analysers; a plugin failing there ends the run before its first step.
  Simulation(BuiltRun& run, RunRecord& record, const ProgressCallback& progress,
             RunProfile* profile);
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  // Takes up to `steps` more steps; false once the run has ended (its duration, an arrival
  // that stops it, a fall, a divergence, a stop request, a plugin's failure).
  bool advance(std::size_t steps);
  bool ended() const { return ended_; }
  std::size_t steps_taken() const { return step_; }
  // What the last step sensed; its time is when (a step before the physics' own time).
  const RobotState& state() const;
  // From the next control step on, `command` instead of the controller's; none: the
  // controller's again.
  void override_command(std::optional<JointCommand> command);
  // The summary's sections and the ending, into the record; once. A run that had not ended
  // is interrupted where it is ("stopped by its caller").
  void finish();

 private:
  std::unique_ptr<Loop> loop_;
  std::size_t step_ = 0;  // the next step's index
  std::size_t last_step_;
  bool ended_ = false, finished_ = false;
};

// Runs the loop until the run ends (RunEnding). Never throws for what a plugin does: a
// failure ends the run like a divergence, with what was recorded until then kept. A stop
// request (interrupt.hpp) ends it at the next step. With a profile, times every stage.
void simulate(BuiltRun& run, RunRecord& record, const ProgressCallback& progress,
              RunProfile* profile);

}  // namespace gaitlab
