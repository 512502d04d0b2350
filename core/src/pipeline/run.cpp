#include "gaitlab/pipeline/run.hpp"

#include <spdlog/spdlog.h>

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>

#include "gaitlab/pipeline/channel_filters.hpp"
#include "gaitlab/pipeline/divergence.hpp"
#include "gaitlab/pipeline/fall.hpp"
#include "gaitlab/pipeline/output_files.hpp"
#include "gaitlab/plan/walking_planner.hpp"
#include "gaitlab/plugin/analyser.hpp"
#include "gaitlab/plugin/controller.hpp"
#include "gaitlab/plugin/gait.hpp"
#include "gaitlab/plugin/physics_backend.hpp"
#include "gaitlab/plugin/terrain_source.hpp"
#include "gaitlab/robot/kinematics.hpp"
#include "gaitlab/version.hpp"

namespace gaitlab {
namespace fs = std::filesystem;
namespace {

// Sets "a.b.c" inside `root`, making objects on the way.
void set_path(nlohmann::json& root, const std::string& path, const nlohmann::json& value) {
  nlohmann::json* node = &root;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = path.find('.', start);
    if (dot == std::string::npos) {
      (*node)[path.substr(start)] = value;
      return;
    }
    node = &(*node)[path.substr(start, dot - start)];
    start = dot + 1;
  }
}

nlohmann::json plugin_json(const StageConfig& stage) {
  return {{"type", stage.type},
          {"version", stage.module->descriptor().version},
          {"file", stage.module->path()}};
}

// Collects analysers' channels into the time series and their events into one list.
class RunSink : public AnalysisSink {
 public:
  explicit RunSink(TimeSeries& series) : series_(series) {}
  int declare_channel(const std::string& name, const std::string& unit) override {
    return series_.declare(name, unit);
  }
  void set(int channel, double value) override {
    // A NaN in a result file is never written: it is an analyser's bug, stopped here.
    if (!std::isfinite(value)) throw std::runtime_error("an analyser recorded a non-finite value");
    series_.set(channel, value);
  }
  void raise(Event event) override { events.push_back(std::move(event)); }
  std::vector<Event> events;

 private:
  TimeSeries& series_;
};

// The core's own channels: the plan, and with physics everything the backend senses.
class StateChannels {
 public:
  StateChannels(const RobotModel& robot, TimeSeries& s, bool sensed) : sensed_(sensed) {
    time_ = s.declare("time", "s");
    for (const char* a : {"x", "y", "z"}) body_.push_back(s.declare(std::string("body_") + a, "m"));
    if (sensed) {
      for (const char* a : {"roll", "pitch", "yaw"}) body_.push_back(s.declare(a, "rad"));
      for (const char* a : {"vx", "vy", "vz"})
        body_.push_back(s.declare(std::string("body_") + a, "m/s"));
      for (const char* a : {"roll_rate", "pitch_rate", "yaw_rate"}) {
        body_.push_back(s.declare(a, "rad/s"));
      }
    }
    for (const LegModel& leg : robot.legs()) {
      swing_.push_back(s.declare(leg.name + "_swing", "bool"));
      for (const JointModel& joint : leg.joints) {
        const std::string& n = joint.name;
        joints_.push_back(s.declare(n + "_q_desired", "rad"));
        if (sensed) {
          joints_.push_back(s.declare(n + "_q", "rad"));
          joints_.push_back(s.declare(n + "_qd", "rad/s"));
          joints_.push_back(s.declare(n + "_torque", "N m"));
        }
      }
      if (sensed) {
        feet_.push_back(s.declare(leg.name + "_contact", "bool"));
        feet_.push_back(s.declare(leg.name + "_normal_force", "N"));
        feet_.push_back(s.declare(leg.name + "_friction_force", "N"));
        feet_.push_back(s.declare(leg.name + "_slip_speed", "m/s"));
      }
    }
  }

  void record(TimeSeries& s, const RobotState& state, const MotionPlan& plan) const {
    s.set(time_, state.time);
    for (int i = 0; i < 3; ++i) s.set(body_[i], state.body.position[i]);
    if (sensed_) {
      const Eigen::Vector3d rpy = matrix_to_rpy(state.body.orientation.toRotationMatrix());
      // Rates about the body's own axes, as a gyro measures them.
      const Eigen::Vector3d rates =
          state.body.orientation.conjugate() * state.body.angular_velocity;
      for (int i = 0; i < 3; ++i) {
        s.set(body_[3 + i], rpy[i]);
        s.set(body_[6 + i], state.body.linear_velocity[i]);
        s.set(body_[9 + i], rates[i]);
      }
    }
    const std::size_t per_joint = sensed_ ? 4 : 1;
    for (Eigen::Index index = 0; index < plan.targets.q.size(); ++index) {
      const std::size_t c = static_cast<std::size_t>(index) * per_joint;
      s.set(joints_[c], plan.targets.q[index]);
      if (sensed_) {
        s.set(joints_[c + 1], state.q[index]);
        s.set(joints_[c + 2], state.qd[index]);
        s.set(joints_[c + 3], state.torque[index]);
      }
    }
    for (std::size_t leg = 0; leg < plan.phases.size(); ++leg) {
      s.set(swing_[leg], plan.phases[leg].swing ? 1.0 : 0.0);
      if (sensed_) {
        const FootContact& f = state.feet[leg];
        s.set(feet_[4 * leg], f.in_contact ? 1.0 : 0.0);
        s.set(feet_[4 * leg + 1], f.normal_force.norm());
        s.set(feet_[4 * leg + 2], f.friction_force.norm());
        s.set(feet_[4 * leg + 3], f.slip_velocity.norm());
      }
    }
    s.commit_row();
  }

 private:
  bool sensed_;
  int time_ = 0;
  std::vector<int> body_, swing_, joints_, feet_;
};

}  // namespace

RunResult run_pipeline(const PipelineConfig& config, const RunOptions& options) {
  const auto wall_start = std::chrono::steady_clock::now();
  RunResult result;
  const RobotModel robot = load_robot(config.robot);
  const ResultFolder claimed(options.out_dir, config.output.folder,
                             fs::path(config.file).stem().string());
  result.folder = claimed.path();
  const fs::path folder(result.folder);
  write_file_atomically((folder / "config.resolved.yaml").string(), to_yaml_text(config.resolved));

  PluginPtr<Gait> gait;
  if (config.gait) {
    gait = create_plugin<Gait>(config.gait->module, config.gait->params);
    try {
      gait->prepare(robot);
    } catch (const std::exception& e) {
      throw std::runtime_error(config.gait->module->path() + ": " + config.gait->type + ": " +
                               e.what());
    }
  }
  // Without a terrain stage the robot stands on flat ground (friction 0.8, the chapter's).
  Heightfield terrain = Heightfield::flat(20.0, 0.5, 0.0, 0.8);
  if (config.terrain) {
    terrain = create_plugin<TerrainSource>(config.terrain->module, config.terrain->params)
                  ->produce({config.task.seed});
  }
  PluginPtr<PhysicsBackend> physics;
  if (config.physics)
    physics = create_plugin<PhysicsBackend>(config.physics->module, config.physics->params);
  PluginPtr<Controller> controller;
  if (config.controller) {
    controller = create_plugin<Controller>(config.controller->module, config.controller->params);
    controller->prepare(robot);
  }
  std::vector<PluginPtr<Analyser>> analysers;
  for (const StageConfig& stage : config.analysers) {
    analysers.push_back(create_plugin<Analyser>(stage.module, stage.params));
  }

  WalkingPlanner planner(robot, gait.get(), config.task.waypoints, terrain,
                         planner_settings(config.planner));
  MotionPlan plan;
  RobotState state(robot);
  if (physics) {
    WorldSetup setup;
    setup.seed = config.task.seed;
    const Eigen::Vector2d start = config.task.waypoints.front();
    setup.initial_body.position = {start.x(), start.y(),
                                   terrain.height(start.x(), start.y()) + planner.body_height()};
    setup.initial_body.orientation =
        Eigen::AngleAxisd(planner.initial_yaw(), Eigen::Vector3d::UnitZ());
    physics->build(robot, terrain, setup);
  }

  TimeSeries series;
  RunSink sink(series);
  const StateChannels channels(robot, series, physics != nullptr);
  const AnalysisContext context{robot, config.task.waypoints, &terrain};
  for (auto& a : analysers) a->prepare(context, sink);

  // Without physics the clock is the controller's; with it, the backend's step.
  const double dt = physics ? physics->timestep() : 1.0 / config.task.control_rate;
  const auto steps = static_cast<std::size_t>(std::floor(config.task.duration / dt + 1e-9));
  const auto every = [&](double rate) {
    return std::max<std::size_t>(1, static_cast<std::size_t>(std::lround(1.0 / (rate * dt))));
  };
  const std::size_t control_every = every(config.task.control_rate);
  const std::size_t record_every = every(config.output.record_rate);
  // Every channel is declared by now: a filter naming none is an error before the run.
  const auto filtered = match_filter_channels(config.filters, series);

  JointCommand command;
  command.mode = JointCommand::Mode::PositionServo;
  std::vector<bool> leg_unreachable(robot.leg_count(), false);
  std::size_t step = 0;
  bool stopped_at_goal = false;
  std::optional<FallReport> fell;
  const bool show_progress = options.progress && isatty(fileno(stderr)) != 0;
  double next_progress = 0;
  double last_plan_time = 0;
  for (; step <= steps; ++step) {
    const double t = static_cast<double>(step) * dt;
    if (physics) {
      physics->read(state);
      if (const auto what = find_divergence(robot, state)) {
        result.error = "the simulation diverged at step " + std::to_string(step) +
                       " (t = " + std::to_string(t) + " s): " + *what;
        sink.raise({t, "divergence", "", *what});
        break;
      }
      if (!fell) {
        fell = find_fall(robot, state, terrain);
        if (fell) sink.raise({t, "fell", "", fell->what});
      }
    }
    if (step % control_every == 0) {
      planner.plan(t, step == 0 ? 0.0 : t - last_plan_time, physics ? &state : nullptr, plan);
      last_plan_time = t;
      for (std::size_t leg = 0; leg < robot.leg_count(); ++leg) {
        const IkResult& ik = plan.ik[leg];
        if (!ik.ok() && !leg_unreachable[leg]) {
          std::string detail = to_string(ik.status);
          if (ik.joint >= 0) {
            detail += " (" + robot.leg(leg).joints[static_cast<std::size_t>(ik.joint)].name + ")";
          }
          sink.raise({t, "unreachable", robot.leg(leg).name, detail});
        }
        leg_unreachable[leg] = !ik.ok();
      }
    }
    if (!physics) {
      // Kinematics only: the robot is where the plan puts it.
      state.time = t;
      state.body.position = plan.body_position;
      state.body.orientation = Eigen::AngleAxisd(plan.body_yaw, Eigen::Vector3d::UnitZ());
      state.q = plan.targets.q;
      state.qd = plan.targets.qd;
      state.qdd = plan.targets.qdd;
      for (std::size_t leg = 0; leg < robot.leg_count(); ++leg) {
        state.feet[leg].in_contact = !plan.phases[leg].swing;
        state.feet[leg].point = plan.feet[leg];
      }
    }
    if (step % control_every == 0) {
      if (controller) {
        controller->compute(state, plan.targets, command);
      } else {
        command.mode = JointCommand::Mode::PositionServo;
        command.target_position = plan.targets.q;
        command.target_velocity = plan.targets.qd;
      }
      if (physics) physics->apply(command);
    }
    for (auto& a : analysers) a->observe({state, plan.targets, command, step, plan.phases}, sink);
    if (step % record_every == 0) channels.record(series, state, plan);
    // A kinematic run ends on arrival; a simulated one runs its whole duration unless told.
    if (plan.arrived && (!physics || config.task.stop_on_arrival)) {
      stopped_at_goal = true;
      break;
    }
    if (physics && step < steps) physics->step();
    if (show_progress && step % 500 == 0) {
      const double wall_now =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
      if (wall_now >= next_progress) {
        next_progress = wall_now + 1.0;
        const double rtf = wall_now > 0 ? t / wall_now : 0.0;
        std::fprintf(stderr, "\r  t = %.1f / %.1f s   real-time factor %.1f   ETA %.0f s   ", t,
                     config.task.duration, rtf, rtf > 0 ? (config.task.duration - t) / rtf : 0.0);
      }
    }
  }
  if (show_progress && next_progress > 0) std::fprintf(stderr, "\r%70s\r", "");
  result.completed = result.error.empty();
  const std::size_t last_step = std::min(step, steps);

  nlohmann::json summary;
  summary["gaitlab_version"] = version();
  summary["config"] = fs::absolute(config.file).lexically_normal().string();
  summary["seed"] = config.task.seed;
  if (config.gait) summary["plugins"]["gait"] = plugin_json(*config.gait);
  if (config.terrain) summary["plugins"]["terrain"] = plugin_json(*config.terrain);
  if (config.physics) summary["plugins"]["physics"] = plugin_json(*config.physics);
  if (config.controller) summary["plugins"]["controller"] = plugin_json(*config.controller);
  for (const StageConfig& s : config.analysers) {
    summary["plugins"]["analysers"].push_back(plugin_json(s));
  }
  for (std::size_t i = 0; i < analysers.size(); ++i) {
    nlohmann::json section = nlohmann::json::object();
    for (const auto& [key, value] : analysers[i]->finish(sink)) {
      set_path(section, key, std::visit([](const auto& x) { return nlohmann::json(x); }, value));
    }
    // A type given twice (e.g. with other params) gets "type#2", "type#3", ...
    std::string key = config.analysers[i].type;
    for (int n = 2; summary.contains(key); ++n)
      key = config.analysers[i].type + "#" + std::to_string(n);
    summary[key] = section;
  }
  if (controller) {
    nlohmann::json section = nlohmann::json::object();
    for (const auto& [key, value] : controller->summary()) {
      set_path(section, key, std::visit([](const auto& x) { return nlohmann::json(x); }, value));
    }
    summary[config.controller->type] = section;
  }
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  const double sim_time = static_cast<double>(last_step) * dt;
  summary["run"] = {
      {"mode", physics ? "simulated" : "kinematic"},
      {"backend", config.physics ? config.physics->type : "none"},
      {"gait", config.gait ? config.gait->type : "none (standing)"},
      {"controller", config.controller ? config.controller->type : "none (position servo)"},
      {"timestep", dt},
      {"sim_time", sim_time},
      {"wall_time", wall},
      {"real_time_factor", wall > 0 ? sim_time / wall : 0.0},
      {"completed", result.completed},
      {"fell", fell.has_value()},
      {"arrived", stopped_at_goal || plan.arrived},
      {"distance_to_goal", plan.distance_to_goal},
      {"speed_command", planner.speed()},
      {"events", sink.events.size()}};
  if (!result.completed) summary["run"]["error"] = result.error;
  add_filtered_channels(config.filters, filtered, 1.0 / (static_cast<double>(record_every) * dt),
                        series);
  write_file_atomically((folder / "timeseries.csv").string(), series.to_csv());
  // In time order: an analyser raises some events when they end (a slip, an unstable spell).
  std::stable_sort(sink.events.begin(), sink.events.end(),
                   [](const Event& a, const Event& b) { return a.time < b.time; });
  write_file_atomically((folder / "events.csv").string(), events_to_csv(sink.events));
  // summary.json last: its presence says the run folder is complete.
  write_file_atomically((folder / "summary.json").string(), summary.dump(2) + "\n");
  if (result.completed) {
    spdlog::info("run written to {}", result.folder);
  } else {
    spdlog::error("{}; what was recorded until then is in {}", result.error, result.folder);
  }
  return result;
}

}  // namespace gaitlab
