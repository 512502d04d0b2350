// Building a run from a validated config: every plugin object, the terrain, the planner and
// the physics world, wired together and fixed before the first step (Drake's
// DiagramBuilder::Build(), before the Simulator).
#pragma once

#include <cmath>
#include <cstddef>
#include <memory>
#include <vector>

#include "gaitlab/config/pipeline_config.hpp"
#include "gaitlab/plan/walking_planner.hpp"
#include "gaitlab/plugin/analyser.hpp"
#include "gaitlab/plugin/controller.hpp"
#include "gaitlab/plugin/gait.hpp"
#include "gaitlab/plugin/loader.hpp"
#include "gaitlab/plugin/physics_backend.hpp"

namespace gaitlab {

// The run's clock: a step is the backend's timestep (or the control period without
// physics); the planner and controller run every control_every steps, a row is recorded
// every record_every steps.
struct RunClock {
  // A step of dt s, at `rate` steps a second: the nearest whole rate when 1 / dt is one to
  // rounding (1 / 0.001 = 1000), so that times are exact decimals.
  void set_step(double step_seconds) {
    dt = step_seconds;
    const double per_second = 1.0 / step_seconds;
    const double whole = std::round(per_second);
    rate = std::abs(per_second - whole) <= 1e-9 * whole ? whole : per_second;
  }
  double dt = 0;          // s
  double rate = 0;        // steps per second
  std::size_t steps = 0;  // the last step index; the run covers steps 0..steps
  std::size_t control_every = 1;
  std::size_t record_every = 1;
  // The time of a step: its index over the rate, so no rounding accumulates (an engine's own
  // clock, summed step by step, read 72.01999999997983 s) and none is multiplied in (step
  // 700 times 0.001 is 0.7000000000000001; 700 / 1000 is 0.7).
  double time(std::size_t step) const { return static_cast<double>(step) / rate; }
};

// Objects and wiring. Not movable: the planner and the plugins hold references into it.
struct BuiltRun {
  explicit BuiltRun(const PipelineConfig& config);
  BuiltRun(const BuiltRun&) = delete;
  BuiltRun& operator=(const BuiltRun&) = delete;

  const PipelineConfig& config;
  std::shared_ptr<const RobotModel> robot;
  Heightfield terrain;
  PluginPtr<Gait> gait;                        // null: the robot stands
  PluginPtr<PhysicsBackend> physics;           // null: kinematics only
  PluginPtr<Controller> controller;            // null: position servo on the plan
  std::vector<PluginPtr<Analyser>> analysers;  // config.analysers[i]'s channels are theirs
  std::unique_ptr<WalkingPlanner> planner;
  RunClock clock;
};

// Builds everything; throws std::runtime_error naming the plugin (file and type) whose
// creation, preparation or terrain failed. Nothing is written.
std::unique_ptr<BuiltRun> build_run(const PipelineConfig& config);

}  // namespace gaitlab
