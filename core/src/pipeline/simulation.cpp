#include "simulation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "gaitlab/common/format.hpp"
#include "gaitlab/pipeline/channel_filters.hpp"
#include "gaitlab/pipeline/crash_report.hpp"
#include "gaitlab/pipeline/divergence.hpp"
#include "gaitlab/pipeline/fall.hpp"
#include "gaitlab/pipeline/interrupt.hpp"
#include "gaitlab/pipeline/recorded_channels.hpp"
#include "gaitlab/plugin/stage_error.hpp"
#include "gaitlab/robot/kinematics.hpp"
#include "stage_clock.hpp"
#include "stepper.hpp"

namespace gaitlab {
namespace {

// Runs a plugin's call: its exception becomes the stage's error, and while it runs the
// crash report (crash_report.hpp) can name it.
template <class Call>
void guarded(const StageConfig* stage, Call&& call) {
  set_running_stage(stage != nullptr ? stage->type.c_str() : nullptr);
  try {
    call();
  } catch (const PluginInterrupted&) {
    set_running_stage(nullptr);
    throw;  // a stop request (Loop::interrupt_in_plugin), not the plugin's failure
  } catch (const std::exception& e) {
    set_running_stage(nullptr);
    throw StageError(stage != nullptr ? stage->slot : "planner", e.what());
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

}  // namespace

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

namespace {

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

// One run's loop in named parts, as Drake's Simulator has Initialize, AdvanceTo and its
// handlers: prepare() once, step() for each step until it says the run ends, fail() for a
// plugin's failure on the way, finish() once. A step's stages run in this order: sense (and
// the divergence and stop checks), the ground check, plan, the kinematic follow, control,
// observe, record, advance. A part that ends the run sets `ending_` (an arrival, a fall the
// run goes on after and the duration run out are told by finish()).
class Loop {
 public:
  Loop(BuiltRun& run, RunRecord& record, const ProgressCallback& progress, RunProfile* profile)
      : run_(run),
        config_(run.config),
        robot_(*run.robot),
        clock_(run.clock),
        record_(record),
        progress_(progress),
        profile_(profile),
        stage_clock_(profile),
        stepper_(make_stepper(run)),
        physics_stage_(config_.physics ? &*config_.physics : nullptr),
        timed_(stage_clock_, config_, stepper_->sensed(),
               profile != nullptr && profile->backend_only),
        sink_(record.series, config_.analysers),
        core_channels_(robot_, stepper_->sensed(), record.series),
        context_{robot_, config_.task.waypoints, run.terrain},
        failed_(run.analysers.size(), false),
        state_(robot_),
        leg_unreachable_(robot_.leg_count(), false),
        fall_check_(robot_, run.terrain),
        stop_at_arrival_(!stepper_->sensed() || config_.task.stop_on_arrival) {
    command_.mode = JointCommand::Mode::PositionServo;
  }

  // The analysers prepared (each held to its declared channels), then the filters matched.
  void prepare() {
    for (std::size_t i = 0; i < run_.analysers.size(); ++i) {
      guarded(&config_.analysers[i], [&] {
        sink_.begin_prepare(i);
        run_.analysers[i]->prepare(context_, sink_);
        sink_.end_prepare();
      });
    }
    // What the filters read at the end stays in memory; the rest goes to the file only.
    record_.filter_inputs = match_filter_channels(config_.filters, record_.series.names());
    for (const auto& channels : record_.filter_inputs) {
      for (const std::size_t c : channels) record_.series.keep(c);
    }
    ChannelNames appended =
        filtered_channel_names(config_.filters, record_.filter_inputs, record_.series);
    record_.series.announce_appended(std::move(appended.names), std::move(appended.units));
  }

  // One step; false when the run ends at it (ending_ says how, or it arrived). Throws
  // StageError for a plugin's failure.
  bool step(std::size_t step) {
    // The clock is the step count: no rounding accumulates in the time column.
    const double t = clock_.time(step);
    if (!sense(step, t) || !check_ground(t)) return false;
    const bool control_step = step % clock_.control_every == 0;
    if (control_step) plan(step, t);
    stepper_->follow(plan_, state_);
    if (control_step) control();
    observe(step);
    if (step % clock_.record_every == 0) {
      const auto timing = stage_clock_.time(timed_.recording);
      core_channels_.record(record_.series, state_, plan_);
    }
    if (plan_.arrived && stop_at_arrival_) return false;
    if (step < clock_.steps && !advance(step, t)) return false;
    if (progress_ && step % 500 == 0) progress_({t, config_.task.duration, wall_seconds()});
    return true;
  }

  // A plugin's failure in the loop, at `step`: recorded, raised, and an analyser that failed
  // gives no section.
  void fail(const StageError& e, std::size_t step) {
    set_running_stage(nullptr);
    const std::size_t at = std::min(step, clock_.steps);
    const double time = clock_.time(at);
    record_failure(record_, stage_in(e.slot()), at, time,
                   "at step " + std::to_string(at) + " (t = " + format_number(time) + " s)",
                   e.what());
    sink_.raise({time, "plugin_failure", record_.failure->type, e.what()});
    for (std::size_t i = 0; i < config_.analysers.size(); ++i) {
      if (config_.analysers[i].slot == e.slot()) failed_[i] = true;
    }
  }

  // A stop request that a plugin's call saw first (PluginInterrupted, at `step`): the run ends
  // there as at a stop request the loop sees.
  void interrupt_in_plugin(std::size_t step) {
    set_running_stage(nullptr);
    const double t = clock_.time(std::min(step, clock_.steps));
    const std::string by = stop_signal() != 0 ? signal_name(stop_signal()) : "a stop request";
    end_with(RunEnding{"interrupted", t, "stopped by " + by + " at t = " + format_number(t) + " s"},
             t, "interrupted", by);
  }

  // The state the last step sensed (its time is when).
  const RobotState& state() const { return state_; }
  // The caller ends the run before it ended by itself, with steps up to `step` taken: it was
  // interrupted there, as by a stop request.
  void stop_by_caller(std::size_t step) {
    const double t = clock_.time(std::min(step, clock_.steps));
    end_with(RunEnding{"interrupted", t, "stopped by its caller at t = " + format_number(t) + " s"},
             t, "interrupted", "its caller");
  }
  // From the next control step on, `command` instead of the controller's (none: the
  // controller's again).
  void override_command(std::optional<JointCommand> command) { override_ = std::move(command); }

  // After the last step: the summary's sections, how the run ended, the events in order.
  void finish(std::size_t step) {
    record_.last_step = std::min(step, clock_.steps);
    if (profile_ != nullptr) {
      profile_->steps = record_.last_step + 1;
      profile_->loop_seconds = wall_seconds();
    }
    const auto finishing = stage_clock_.time(stage_clock_.stage("analysers finish", false));
    // A fallen robot has not arrived, whatever its planner says.
    record_.arrived = plan_.arrived && !record_.fell;
    record_.distance_to_goal = plan_.distance_to_goal;
    collect_sections();
    record_.ending = how_it_ended();
    // In time order: an analyser raises some events when they end (a slip, an unstable spell).
    record_.events = std::move(sink_.events);
    std::stable_sort(record_.events.begin(), record_.events.end(),
                     [](const Event& a, const Event& b) { return a.time < b.time; });
    record_.wall_time = wall_seconds();
  }

 private:
  // The config's stage in `slot`; null for the planner's own.
  const StageConfig* stage_in(const std::string& slot) const {
    for (const std::optional<StageConfig>* one :
         {&config_.physics, &config_.gait, &config_.controller}) {
      if (*one && (*one)->slot == slot) return &**one;
    }
    for (const StageConfig& a : config_.analysers) {
      if (a.slot == slot) return &a;
    }
    return nullptr;
  }

  double wall_seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start_).count();
  }

  // The ending that stops the loop now, raised as an event of the same name.
  bool end_with(RunEnding ending, double t, const std::string& event_type,
                const std::string& event_detail) {
    sink_.raise({t, event_type, "", event_detail});
    ending_ = std::move(ending);
    return false;
  }

  // The backend's readings, then the checks that end a run before it goes on: a divergence,
  // a stop request. False: the run ends here.
  bool sense(std::size_t step, double t) {
    std::optional<std::string> diverged;
    if (stepper_->sensed()) {
      {
        const auto timing = stage_clock_.time(timed_.read);
        guarded(physics_stage_, [&] { stepper_->sense(state_); });
      }
      const auto timing = stage_clock_.time(timed_.divergence);
      diverged = find_divergence(robot_, state_);
    }
    state_.time = t;
    if (diverged) {
      record_.error = "the simulation diverged at step " + std::to_string(step) +
                      " (t = " + format_number(t) + " s): " + *diverged;
      return end_with(RunEnding{"diverged", t, record_.error}, t, "divergence", *diverged);
    }
    if (const int signal = stop_signal(); signal != 0) {
      return end_with(
          RunEnding{"interrupted", t,
                    "stopped by " + signal_name(signal) + " at t = " + format_number(t) + " s"},
          t, "interrupted", signal_name(signal));
    }
    return true;
  }

  // Where the robot is against the ground: off the terrain or sunk into it ends the run; a
  // fall once it has held kFallSettleTime (and on_fall: stop). False: the run ends here.
  bool check_ground(double t) {
    if (!stepper_->sensed()) return true;
    const auto timing = stage_clock_.time(timed_.fall);
    const std::optional<GroundReport> ground = fall_check_.check(state_);
    using Kind = GroundReport::Kind;
    if (ground && ground->kind == Kind::LeftTerrain) {
      const std::string where = position_text(ground->where);
      return end_with(RunEnding{"left_terrain", t, "the robot left the terrain at " + where}, t,
                      "left_terrain", where);
    }
    if (ground && ground->kind == Kind::Sank) {
      return end_with(RunEnding{"sank", t, ground->what}, t, "sank", ground->what);
    }
    if (!ground) {
      falling_since_ = -1;
    } else if (!record_.fell) {  // fallen
      if (falling_since_ < 0) falling_since_ = t;
      if (t - falling_since_ >= kFallSettleTime - 1e-12) {
        record_.fell = true;
        sink_.raise({falling_since_, "fell", "", ground->what});
        this_fall_ = RunEnding{"fell", falling_since_, ground->what};
        if (config_.task.stop_on_fall) {
          ending_ = this_fall_;
          return false;
        }
      }
    }
    return true;
  }

  // The planner (which calls the gait: its error is the gait's, any other the planner's).
  void plan(std::size_t step, double t) {
    const auto timing = stage_clock_.time(timed_.planner);
    // A crash in there is most likely the gait's.
    set_running_stage(config_.gait ? config_.gait->type.c_str() : "the planner");
    try {
      run_.planner->plan(t, step == 0 ? 0.0 : t - last_plan_time_,
                         stepper_->sensed() ? &state_ : nullptr, plan_);
    } catch (const StageError&) {
      throw;  // the gait's, as the planner found it
    } catch (const PluginInterrupted&) {
      throw;
    } catch (const std::exception& e) {
      throw StageError("planner", e.what());
    }
    set_running_stage(nullptr);
    last_plan_time_ = t;
    raise_unreachable(robot_, plan_, t, leg_unreachable_, sink_);
  }

  // The controller's command (or the plan's targets to the position servo), to the backend.
  void control() {
    {
      const auto timing = stage_clock_.time(timed_.controller);
      if (run_.controller) {
        guarded(&*config_.controller, [&] {
          run_.controller->compute(state_, plan_.targets, command_);
          check_command(robot_, command_);
        });
      } else {
        command_.mode = JointCommand::Mode::PositionServo;
        command_.target_position = plan_.targets.q;
        command_.target_velocity = plan_.targets.qd;
      }
      if (override_) command_ = *override_;
    }
    const auto timing = stage_clock_.time(timed_.apply);
    guarded(physics_stage_, [&] { stepper_->actuate(command_); });
  }

  // The measured posture's kinematics once, then every analyser's observe.
  void observe(std::size_t step) {
    Eigen::Vector3d centre_of_mass = Eigen::Vector3d::Zero();
    if (!run_.analysers.empty()) {
      const auto timing = stage_clock_.time(timed_.kinematics);
      robot_leg_frames(robot_, state_.q, leg_frames_);
      centre_of_mass = robot_centre_of_mass(
          robot_, state_.body.position, state_.body.orientation.toRotationMatrix(), leg_frames_);
    }
    const StepView view{state_,       plan_.targets, command_,    step,
                        plan_.phases, plan_.arrived, leg_frames_, centre_of_mass};
    for (std::size_t i = 0; i < run_.analysers.size(); ++i) {
      const auto timing = stage_clock_.time(timed_.analysers[i]);
      guarded(&config_.analysers[i], [&] { run_.analysers[i]->observe(view, sink_); });
    }
  }

  // The physics step to step + 1. False: the engine found it blown up, and the run ends at
  // the time it reached, t (the message names the step that failed).
  bool advance(std::size_t step, double t) {
    std::optional<std::string> engine_diverged;
    const auto timing = stage_clock_.time(timed_.step);
    guarded(physics_stage_, [&] {
      try {
        stepper_->advance();
      } catch (const DivergenceError& e) {
        engine_diverged = e.what();
      }
    });
    if (!engine_diverged) return true;
    const double failed_at = clock_.time(step + 1);
    record_.error = "the simulation diverged at step " + std::to_string(step + 1) +
                    " (t = " + format_number(failed_at) + " s): " + *engine_diverged;
    return end_with(RunEnding{"diverged", t, record_.error}, t, "divergence", *engine_diverged);
  }

  // The sections of summary.json; a plugin failing here fails the run too.
  void collect_sections() {
    const double last_time = clock_.time(record_.last_step);
    for (std::size_t i = 0; i < run_.analysers.size(); ++i) {
      if (failed_[i]) {
        record_.analyser_sections.emplace_back();
        continue;
      }
      try {
        record_.analyser_sections.emplace_back(run_.analysers[i]->finish(sink_));
      } catch (const std::exception& e) {
        record_.analyser_sections.emplace_back();
        record_failure(record_, &config_.analysers[i], record_.last_step, last_time, "in finish()",
                       e.what());
      }
    }
    if (run_.controller) {
      try {
        record_.controller_section = run_.controller->summary();
      } catch (const std::exception& e) {
        record_failure(record_, &*config_.controller, record_.last_step, last_time, "in summary()",
                       e.what());
      }
    }
  }

  // A plugin's failure (in the loop or after it) above all; then what ended the loop; else
  // a fall the run went on after, the arrival, or the duration run out.
  RunEnding how_it_ended() const {
    const double end_time = clock_.time(record_.last_step);
    if (record_.failure) return RunEnding{"plugin_failed", record_.failure->time, record_.error};
    if (ending_) return *ending_;
    if (record_.fell) {  // and the run went on (on_fall: continue)
      RunEnding fall = this_fall_;
      fall.detail += "; the run went on to t = " + format_number(end_time) + " s";
      return fall;
    }
    if (record_.arrived) {
      return RunEnding{
          "arrived", end_time,
          "arrived within " + metres(plan_.distance_to_goal) + " of the last waypoint"};
    }
    return RunEnding{
        "completed", end_time,
        "ran its duration; " + metres(plan_.distance_to_goal) + " short of the last waypoint"};
  }

  const std::chrono::steady_clock::time_point wall_start_ = std::chrono::steady_clock::now();
  BuiltRun& run_;
  const PipelineConfig& config_;
  const RobotModel& robot_;
  const RunClock& clock_;
  RunRecord& record_;
  const ProgressCallback& progress_;
  RunProfile* profile_;
  StageClock stage_clock_;
  const std::unique_ptr<Stepper> stepper_;
  // What the stepper throws is the backend's; a kinematic stepper throws nothing.
  const StageConfig* physics_stage_;
  const LoopStages timed_;
  RunSink sink_;
  const CoreChannelRecorder core_channels_;
  const AnalysisContext context_;
  std::vector<bool> failed_;  // per analyser: failed in the loop (it gives no section)
  MotionPlan plan_;
  RobotState state_;
  JointCommand command_;
  std::vector<bool> leg_unreachable_;
  FallCheck fall_check_;
  std::vector<LegFrames> leg_frames_;  // the measured posture's, for the analysers
  // A kinematic run ends on arrival; a simulated one runs its whole duration unless told.
  const bool stop_at_arrival_;
  double last_plan_time_ = 0;
  double falling_since_ = -1;             // s: the fall check has held since (-1: it does not hold)
  std::optional<RunEnding> ending_;       // set by whatever ends the loop first
  RunEnding this_fall_;                   // the fall, when there was one
  std::optional<JointCommand> override_;  // a caller's command (Simulation::override_command)
};

namespace {

// Runs a part of the loop at `step`; true when a plugin ended the run there: its failure, or
// a stop request its call saw first.
template <class Part>
bool ended_by_a_plugin(Loop& loop, std::size_t step, Part&& part) {
  try {
    part();
    return false;
  } catch (const StageError& e) {
    loop.fail(e, step);
  } catch (const PluginInterrupted&) {
    loop.interrupt_in_plugin(step);
  }
  return true;
}

}  // namespace

Simulation::Simulation(BuiltRun& run, RunRecord& record, const ProgressCallback& progress,
                       RunProfile* profile)
    : loop_(std::make_unique<Loop>(run, record, progress, profile)), last_step_(run.clock.steps) {
  ended_ = ended_by_a_plugin(*loop_, step_, [&] { loop_->prepare(); });
}

Simulation::~Simulation() = default;

bool Simulation::advance(std::size_t steps) {
  for (std::size_t k = 0; k < steps && !ended_; ++k) {
    // Ended at step_ (the step said so), or after the last step: its whole duration.
    bool done = false;
    const bool failed = ended_by_a_plugin(
        *loop_, step_, [&] { done = !loop_->step(step_) || ++step_ > last_step_; });
    ended_ = failed || done;
  }
  return !ended_;
}

const RobotState& Simulation::state() const {
  return loop_->state();
}

void Simulation::override_command(std::optional<JointCommand> command) {
  loop_->override_command(std::move(command));
}

void Simulation::finish() {
  if (finished_) return;
  finished_ = true;
  if (!ended_) loop_->stop_by_caller(step_);
  loop_->finish(step_);
}

void simulate(BuiltRun& run, RunRecord& record, const ProgressCallback& progress,
              RunProfile* profile) {
  Simulation simulation(run, record, progress, profile);
  while (simulation.advance(std::numeric_limits<std::size_t>::max())) {
  }
  simulation.finish();
}

}  // namespace gaitlab
