#include "built_run.hpp"

#include <cmath>
#include <stdexcept>

#include "gaitlab/pipeline/run.hpp"
#include "gaitlab/plugin/terrain_source.hpp"

namespace gaitlab {
namespace {

// Runs a plugin's set-up call; what it throws comes back naming the plugin.
template <class Call>
void set_up(const StageConfig& stage, const char* what, Call&& call) {
  try {
    call();
  } catch (const PluginLoadError&) {
    throw;  // names the module already
  } catch (const std::exception& e) {
    throw std::runtime_error(stage.module->path() + ": " + stage.type + " (" + stage.slot +
                             "): " + what + ": " + e.what());
  }
}

RunClock make_clock(const PipelineConfig& config, const PhysicsBackend* physics) {
  RunClock clock;
  // Without physics the clock is the controller's; with it, the backend's step.
  clock.set_step(physics != nullptr ? physics->timestep() : 1.0 / config.task.control_rate);
  clock.steps = static_cast<std::size_t>(std::floor(config.task.duration / clock.dt + 1e-9));
  const auto every = [&](double rate) {
    return std::max<std::size_t>(1, static_cast<std::size_t>(std::lround(1.0 / (rate * clock.dt))));
  };
  clock.control_every = every(config.task.control_rate);
  clock.record_every = every(config.output.record_rate);
  return clock;
}

// Without a terrain stage the robot stands on flat ground (friction 0.8, the chapter's).
Heightfield flat_ground() {
  return Heightfield::flat(20.0, 0.5, 0.0, 0.8);
}

}  // namespace

BuiltRun::BuiltRun(const PipelineConfig& c)
    : config(c), robot(c.robot_model), terrain(flat_ground()) {}

Heightfield run_terrain(const PipelineConfig& config) {
  if (!config.terrain) return flat_ground();
  if (config.terrain_grid) return *config.terrain_grid;  // validation produced it
  auto source = create_plugin<TerrainSource>(config.terrain->module, config.terrain->params);
  Heightfield terrain = flat_ground();
  set_up(*config.terrain, "produce", [&] { terrain = source->produce({config.task.seed}); });
  return terrain;
}

std::unique_ptr<BuiltRun> build_run(const PipelineConfig& config) {
  if (!config.robot_model) throw std::logic_error("build_run: the config has no robot model");
  auto run = std::make_unique<BuiltRun>(config);
  const RobotModel& robot = *run->robot;
  if (config.gait) {
    run->gait = create_plugin<Gait>(config.gait->module, config.gait->params);
    set_up(*config.gait, "prepare", [&] { run->gait->prepare(robot); });
  }
  run->terrain = run_terrain(config);
  if (config.controller) {
    run->controller =
        create_plugin<Controller>(config.controller->module, config.controller->params);
    set_up(*config.controller, "prepare", [&] { run->controller->prepare(robot); });
  }
  for (const StageConfig& stage : config.analysers) {
    run->analysers.push_back(create_plugin<Analyser>(stage.module, stage.params));
  }
  run->planner = std::make_unique<WalkingPlanner>(robot, run->gait.get(), config.task.waypoints,
                                                  run->terrain, planner_settings(config.planner));
  if (config.physics) {
    run->physics = create_plugin<PhysicsBackend>(config.physics->module, config.physics->params);
    WorldSetup setup;
    setup.seed = config.task.seed;
    const Eigen::Vector2d start = config.task.waypoints.front();
    setup.initial_body.position = {
        start.x(), start.y(),
        run->terrain.height(start.x(), start.y()) + run->planner->body_height()};
    setup.initial_body.orientation =
        Eigen::AngleAxisd(run->planner->initial_yaw(), Eigen::Vector3d::UnitZ());
    set_up(*config.physics, "build", [&] { run->physics->build(robot, run->terrain, setup); });
  }
  run->clock = make_clock(config, run->physics.get());
  return run;
}

}  // namespace gaitlab
