#include "simulation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <stdexcept>

#include "gaitlab/common/format.hpp"
#include "gaitlab/pipeline/channel_filters.hpp"
#include "gaitlab/pipeline/crash_report.hpp"
#include "gaitlab/pipeline/divergence.hpp"
#include "gaitlab/pipeline/fall.hpp"
#include "gaitlab/pipeline/interrupt.hpp"
#include "gaitlab/pipeline/recorded_channels.hpp"
#include "gaitlab/robot/kinematics.hpp"
#include "stage_clock.hpp"
#include "stepper.hpp"

namespace gaitlab {
namespace {

// A plugin's exception on its way out of the loop, with the stage it came from.
struct StageError {
  const StageConfig* stage;  // null: the core's planner
  std::string message;
};

// Runs a plugin's call: its exception becomes the stage's error, and while it runs the
// crash report (crash_report.hpp) can name it.
template <class Call>
void guarded(const StageConfig* stage, Call&& call) {
  set_running_stage(stage != nullptr ? stage->type.c_str() : nullptr);
  try {
    call();
  } catch (const std::exception& e) {
    set_running_stage(nullptr);
    throw StageError{stage, e.what()};
  }
  set_running_stage(nullptr);
}

// Collects the analysers' channels into the time series and their events into one list,
// holding each analyser to the channels its descriptor declared.
class RunSink : public AnalysisSink {
 public:
  RunSink(TimeSeries& series, const std::vector<StageConfig>& analysers)
      : series_(series), analysers_(analysers) {}

  void begin_prepare(std::size_t analyser) {
    current_ = analyser;
    next_ = 0;
  }
  // After prepare: every declared channel must have been declared.
  void end_prepare() const {
    const auto& expected = analysers_[current_].channels;
    if (next_ != expected.size()) {
      throw std::runtime_error("prepare() declared " + std::to_string(next_) +
                               " channels where its descriptor declares " +
                               std::to_string(expected.size()));
    }
  }

  int declare_channel(const std::string& name, const std::string& unit) override {
    const auto& expected = analysers_[current_].channels;
    if (next_ >= expected.size() || expected[next_].name != name || expected[next_].unit != unit) {
      throw std::runtime_error(
          "prepare() declared channel '" + name + "' [" + unit + "] where its descriptor " +
          (next_ < expected.size()
               ? "declares '" + expected[next_].name + "' [" + expected[next_].unit + "]"
               : std::string("declares no more")));
    }
    ++next_;
    return series_.declare(name, unit);
  }
  void set(int channel, double value) override {
    // A NaN in a result file is never written: it is the analyser's bug, stopped here.
    if (!std::isfinite(value)) {
      throw std::runtime_error("recorded " + format_number(value) + " in channel '" +
                               series_.names().at(static_cast<std::size_t>(channel)) + "'");
    }
    series_.set(channel, value);
  }
  void raise(Event event) override { events.push_back(std::move(event)); }

  std::vector<Event> events;

 private:
  TimeSeries& series_;
  const std::vector<StageConfig>& analysers_;  // each holds its declared channels
  std::size_t current_ = 0;
  std::size_t next_ = 0;
};

void raise_unreachable(const RobotModel& robot, const MotionPlan& plan, double t,
                       std::vector<bool>& unreachable, AnalysisSink& sink) {
  for (std::size_t leg = 0; leg < robot.leg_count(); ++leg) {
    const IkResult& ik = plan.ik[leg];
    if (!ik.ok() && !unreachable[leg]) {
      std::string detail = to_string(ik.status);
      if (ik.joint >= 0) {
        detail += " (" + robot.leg(leg).joints[static_cast<std::size_t>(ik.joint)].name + ")";
      }
      sink.raise({t, "unreachable", robot.leg(leg).name, detail});
    }
    unreachable[leg] = !ik.ok();
  }
}

// A controller's command must be numbers: a NaN torque or target would reach the engine.
void check_command(const RobotModel& robot, const JointCommand& command) {
  const auto check = [&](const Eigen::VectorXd& values, const char* what) {
    for (Eigen::Index j = 0; j < values.size(); ++j) {
      if (!std::isfinite(values[j])) {
        const std::string joint = static_cast<std::size_t>(j) < robot.joint_count()
                                      ? robot.joint(static_cast<std::size_t>(j)).name
                                      : std::to_string(j);
        throw std::runtime_error(std::string("commanded ") + what + " " + format_number(values[j]) +
                                 " for joint " + joint);
      }
    }
  };
  check(command.torque, "torque");
  check(command.target_position, "target angle");
  check(command.target_velocity, "target rate");
}

// Records the run's first plugin failure; `during` says when ("at step 12 (t = 0.012 s)",
// "in finish()"). Null `stage`: the core's planner.
void record_failure(RunRecord& record, const StageConfig* stage, std::size_t step, double time,
                    const std::string& during, const std::string& message) {
  if (record.failure) return;
  PluginFailure f{stage != nullptr ? stage->type : "planner",
                  stage != nullptr ? stage->slot : "planner", step, time, message};
  record.error = f.type + " (" + f.slot + ") failed " + during + ": " + message;
  record.failure = std::move(f);
}

// A fall is a fall once its check has held this long (s): a stumble that scrapes the body
// and recovers is not one.
constexpr double kFallSettleTime = 0.25;

std::string signal_name(int signal) {
  switch (signal) {
    case SIGINT: return "SIGINT";
    case SIGTERM: return "SIGTERM";
    case SIGHUP: return "SIGHUP";
    default: return "signal " + std::to_string(signal);
  }
}

std::string position_text(const Eigen::Vector3d& p) {
  char text[96];
  std::snprintf(text, sizeof text, "(%.3f, %.3f, %.3f) m", p.x(), p.y(), p.z());
  return text;
}

std::string metres(double m) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3f m", m);
  return text;
}

}  // namespace

// The loop's stages in the profile, registered in the order a step meets them.
struct LoopStages {
  // backend_only (RunProfile::backend_only): the physics calls alone.
  LoopStages(StageClock& clock, const PipelineConfig& config, bool physics, bool backend_only) {
    const auto framework = [&](const std::string& name, bool present = true) {
      return present && !backend_only ? clock.stage(name, true) : StageClock::kUntimed;
    };
    if (physics) read = clock.stage("physics read", true);
    divergence = framework("divergence check", physics);
    fall = framework("fall check", physics);
    planner = framework("planner");
    controller = framework(config.controller ? config.controller->type : "position servo");
    if (physics) apply = clock.stage("physics apply", true);
    kinematics = framework("posture kinematics", !config.analysers.empty());
    for (const StageConfig& a : config.analysers) {
      analysers.push_back(framework(a.type + " (" + a.slot + ")"));
    }
    recording = framework("recording");
    if (physics) step = clock.stage("physics step", true);
  }
  // The physics stages stay untimed in a kinematic run.
  std::size_t read = StageClock::kUntimed, divergence = StageClock::kUntimed,
              fall = StageClock::kUntimed, planner = StageClock::kUntimed,
              controller = StageClock::kUntimed, apply = StageClock::kUntimed,
              kinematics = StageClock::kUntimed, recording = StageClock::kUntimed,
              step = StageClock::kUntimed;
  std::vector<std::size_t> analysers;
};

void simulate(BuiltRun& run, RunRecord& record, const ProgressCallback& progress,
              RunProfile* profile) {
  const auto wall_start = std::chrono::steady_clock::now();
  StageClock stage_clock(profile);
  const PipelineConfig& config = run.config;
  const RobotModel& robot = *run.robot;
  const RunClock& clock = run.clock;
  const std::unique_ptr<Stepper> stepper = make_stepper(run);
  // What the stepper throws is the backend's; a kinematic stepper throws nothing.
  const StageConfig* physics_stage = config.physics ? &*config.physics : nullptr;
  const LoopStages timed(stage_clock, config, stepper->sensed(),
                         profile != nullptr && profile->backend_only);

  RunSink sink(record.series, config.analysers);
  const CoreChannelRecorder core_channels(robot, stepper->sensed(), record.series);
  const AnalysisContext context{robot, config.task.waypoints, run.terrain};
  std::vector<bool> failed(run.analysers.size(), false);

  MotionPlan plan;
  RobotState state(robot);
  JointCommand command;
  command.mode = JointCommand::Mode::PositionServo;
  std::vector<bool> leg_unreachable(robot.leg_count(), false);
  FallCheck fall_check(robot, run.terrain);
  std::vector<LegFrames> leg_frames;  // the measured posture's, for the analysers
  // A kinematic run ends on arrival; a simulated one runs its whole duration unless told.
  const bool stop_at_arrival = !stepper->sensed() || config.task.stop_on_arrival;
  double last_plan_time = 0;
  double falling_since = -1;        // s: the fall check has held since (-1: it does not hold)
  std::optional<RunEnding> ending;  // set by whatever ends the run first
  RunEnding this_fall;              // the fall, when there was one
  std::size_t step = 0;
  try {
    for (std::size_t i = 0; i < run.analysers.size(); ++i) {
      guarded(&config.analysers[i], [&] {
        sink.begin_prepare(i);
        run.analysers[i]->prepare(context, sink);
        sink.end_prepare();
      });
    }
    // What the filters read at the end stays in memory; the rest goes to the file only.
    record.filter_inputs = match_filter_channels(config.filters, record.series.names());
    for (const auto& channels : record.filter_inputs) {
      for (const std::size_t c : channels) record.series.keep(c);
    }
    ChannelNames appended =
        filtered_channel_names(config.filters, record.filter_inputs, record.series);
    record.series.announce_appended(std::move(appended.names), std::move(appended.units));
    for (; step <= clock.steps; ++step) {
      // The clock is the step count: no rounding accumulates in the time column.
      const double t = clock.time(step);
      std::optional<std::string> diverged;
      if (stepper->sensed()) {
        {
          const auto timing = stage_clock.time(timed.read);
          guarded(physics_stage, [&] { stepper->sense(state); });
        }
        const auto timing = stage_clock.time(timed.divergence);
        diverged = find_divergence(robot, state);
      }
      state.time = t;
      if (diverged) {
        record.error = "the simulation diverged at step " + std::to_string(step) +
                       " (t = " + format_number(t) + " s): " + *diverged;
        sink.raise({t, "divergence", "", *diverged});
        ending = RunEnding{"diverged", t, record.error};
        break;
      }
      if (const int signal = stop_signal(); signal != 0) {
        ending =
            RunEnding{"interrupted", t,
                      "stopped by " + signal_name(signal) + " at t = " + format_number(t) + " s"};
        sink.raise({t, "interrupted", "", signal_name(signal)});
        break;
      }
      if (stepper->sensed()) {
        const auto timing = stage_clock.time(timed.fall);
        const std::optional<GroundReport> ground = fall_check.check(state);
        using Kind = GroundReport::Kind;
        if (ground && ground->kind == Kind::LeftTerrain) {
          const std::string where = position_text(ground->where);
          ending = RunEnding{"left_terrain", t, "the robot left the terrain at " + where};
          sink.raise({t, "left_terrain", "", where});
          break;
        }
        if (ground && ground->kind == Kind::Sank) {
          ending = RunEnding{"sank", t, ground->what};
          sink.raise({t, "sank", "", ground->what});
          break;
        }
        if (!ground) {
          falling_since = -1;
        } else if (!record.fell) {  // fallen
          if (falling_since < 0) falling_since = t;
          if (t - falling_since >= kFallSettleTime - 1e-12) {
            record.fell = true;
            sink.raise({falling_since, "fell", "", ground->what});
            this_fall = RunEnding{"fell", falling_since, ground->what};
            if (config.task.stop_on_fall) {
              ending = this_fall;
              break;
            }
          }
        }
      }
      const bool control = step % clock.control_every == 0;
      if (control) {
        const auto timing = stage_clock.time(timed.planner);
        // The planner calls the gait: a crash in there is most likely the gait's.
        set_running_stage(config.gait ? config.gait->type.c_str() : "the planner");
        try {
          run.planner->plan(t, step == 0 ? 0.0 : t - last_plan_time,
                            stepper->sensed() ? &state : nullptr, plan);
        } catch (const GaitError& e) {
          throw StageError{&*config.gait, e.what()};
        } catch (const std::exception& e) {
          throw StageError{nullptr, e.what()};
        }
        set_running_stage(nullptr);
        last_plan_time = t;
        raise_unreachable(robot, plan, t, leg_unreachable, sink);
      }
      stepper->follow(plan, state);
      if (control) {
        {
          const auto timing = stage_clock.time(timed.controller);
          if (run.controller) {
            guarded(&*config.controller, [&] {
              run.controller->compute(state, plan.targets, command);
              check_command(robot, command);
            });
          } else {
            command.mode = JointCommand::Mode::PositionServo;
            command.target_position = plan.targets.q;
            command.target_velocity = plan.targets.qd;
          }
        }
        const auto timing = stage_clock.time(timed.apply);
        guarded(physics_stage, [&] { stepper->actuate(command); });
      }
      Eigen::Vector3d centre_of_mass = Eigen::Vector3d::Zero();
      if (!run.analysers.empty()) {
        const auto timing = stage_clock.time(timed.kinematics);
        robot_leg_frames(robot, state.q, leg_frames);
        centre_of_mass = robot_centre_of_mass(
            robot, state.body.position, state.body.orientation.toRotationMatrix(), leg_frames);
      }
      const StepView view{state,       plan.targets, command,    step,
                          plan.phases, plan.arrived, leg_frames, centre_of_mass};
      for (std::size_t i = 0; i < run.analysers.size(); ++i) {
        const auto timing = stage_clock.time(timed.analysers[i]);
        guarded(&config.analysers[i], [&] { run.analysers[i]->observe(view, sink); });
      }
      if (step % clock.record_every == 0) {
        const auto timing = stage_clock.time(timed.recording);
        core_channels.record(record.series, state, plan);
      }
      if (plan.arrived && stop_at_arrival) break;
      if (step < clock.steps) {
        std::optional<std::string> engine_diverged;
        const auto timing = stage_clock.time(timed.step);
        guarded(physics_stage, [&] {
          try {
            stepper->advance();
          } catch (const DivergenceError& e) {
            engine_diverged = e.what();
          }
        });
        if (engine_diverged) {
          // The step to step + 1 failed: what was sensed up to `step` stands, and the run
          // ended at the time it reached, t (the message names the step that failed).
          const double failed_at = clock.time(step + 1);
          record.error = "the simulation diverged at step " + std::to_string(step + 1) +
                         " (t = " + format_number(failed_at) + " s): " + *engine_diverged;
          sink.raise({t, "divergence", "", *engine_diverged});
          ending = RunEnding{"diverged", t, record.error};
          break;
        }
      }
      if (progress && step % 500 == 0) {
        progress(
            {t, config.task.duration,
             std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count()});
      }
    }
  } catch (const StageError& e) {
    set_running_stage(nullptr);
    const std::size_t at = std::min(step, clock.steps);
    const double time = clock.time(at);
    record_failure(record, e.stage, at, time,
                   "at step " + std::to_string(at) + " (t = " + format_number(time) + " s)",
                   e.message);
    sink.raise({time, "plugin_failure", record.failure->type, e.message});
    for (std::size_t i = 0; i < config.analysers.size(); ++i) {
      if (&config.analysers[i] == e.stage) failed[i] = true;
    }
  }
  record.last_step = std::min(step, clock.steps);
  if (profile != nullptr) {
    profile->steps = record.last_step + 1;
    profile->loop_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  }
  const auto finishing = stage_clock.time(stage_clock.stage("analysers finish", false));
  // A fallen robot has not arrived, whatever its planner says.
  record.arrived = plan.arrived && !record.fell;
  record.distance_to_goal = plan.distance_to_goal;

  // The sections of summary.json; a plugin failing here fails the run too.
  for (std::size_t i = 0; i < run.analysers.size(); ++i) {
    if (failed[i]) {
      record.analyser_sections.emplace_back();
      continue;
    }
    try {
      record.analyser_sections.emplace_back(run.analysers[i]->finish(sink));
    } catch (const std::exception& e) {
      record.analyser_sections.emplace_back();
      record_failure(record, &config.analysers[i], record.last_step, clock.time(record.last_step),
                     "in finish()", e.what());
    }
  }
  if (run.controller) {
    try {
      record.controller_section = run.controller->summary();
    } catch (const std::exception& e) {
      record_failure(record, &*config.controller, record.last_step, clock.time(record.last_step),
                     "in summary()", e.what());
    }
  }
  // The ending: a plugin's failure (in the loop or after it) above all; then what ended the
  // loop; else a fall the run went on after, the arrival, or the duration run out.
  const double end_time = clock.time(record.last_step);
  if (record.failure) {
    record.ending = RunEnding{"plugin_failed", record.failure->time, record.error};
  } else if (ending) {
    record.ending = *ending;
  } else if (record.fell) {
    record.ending = this_fall;  // and the run went on (on_fall: continue)
    record.ending.detail += "; the run went on to t = " + format_number(end_time) + " s";
  } else if (record.arrived) {
    record.ending =
        RunEnding{"arrived", end_time,
                  "arrived within " + metres(plan.distance_to_goal) + " of the last waypoint"};
  } else {
    record.ending = RunEnding{
        "completed", end_time,
        "ran its duration; " + metres(plan.distance_to_goal) + " short of the last waypoint"};
  }
  // In time order: an analyser raises some events when they end (a slip, an unstable spell).
  record.events = std::move(sink.events);
  std::stable_sort(record.events.begin(), record.events.end(),
                   [](const Event& a, const Event& b) { return a.time < b.time; });
  record.wall_time =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
}

}  // namespace gaitlab
