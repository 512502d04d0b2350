// Running a validated pipeline and writing its run folder: build the run (plugins, terrain,
// planner, physics world), simulate it, write what it recorded.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "gaitlab/config/pipeline_config.hpp"
#include "gaitlab/pipeline/run_profile.hpp"
#include "gaitlab/plugin/physics_backend.hpp"
#include "gaitlab/robot/robot_state.hpp"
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

// A run its caller steps (gaitlab.Simulation in Python): built, its folder claimed and
// config.resolved.yaml written as run_pipeline does, then advanced as far as asked at a
// time, its commands the controller's or the caller's, and written by close(). Stepped to its
// end it is run_pipeline's run, bit for bit: run_pipeline is this. Throws as run_pipeline
// does while it is built; after, never for what a plugin does. `config` must outlive it.
class RunSession {
 public:
  RunSession(const PipelineConfig& config, const RunOptions& options);
  ~RunSession();  // closes it, if close() was not called
  RunSession(const RunSession&) = delete;
  RunSession& operator=(const RunSession&) = delete;

  // Up to `steps` more physics (or kinematic) steps; false once the run has ended.
  bool advance(std::size_t steps);
  bool running() const;
  std::size_t steps_taken() const;
  // The state the last step sensed; its `time` is when.
  const RobotState& state() const;
  const RobotModel& robot() const;
  const std::string& folder() const;
  // From the next control step on, `command` instead of the controller's (its mode and
  // sizes checked as a controller's are; throws std::invalid_argument); none: the
  // controller's again.
  void set_command(std::optional<JointCommand> command);
  // Ends the run where it is (one that had not ended is `interrupted` at the time it
  // reached, "stopped by its caller"), writes the folder and says how it ended. Once; later calls
  // give the same result.
  const RunResult& close();

 private:
  struct Parts;
  std::unique_ptr<Parts> parts_;
};

// The ground a run of `config` walks on: its terrain stage's, produced for the task's seed (the
// same heights the run had), or the flat ground of a config without one.
Heightfield run_terrain(const PipelineConfig& config);

}  // namespace gaitlab
