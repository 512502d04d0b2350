// Plugins that fail inside the step loop at a step of the test's choosing (`at_call`, their
// own call count from 0), for the tests of contained failures. FIXTURE_KIND picks the kind:
// 1 physics (read; or, with `diverge: true`, a divergence found in step), 3 gait (phases), 4
// controller (compute), 5 analyser (observe; with `nan: true` it records a NaN instead of
// throwing).
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "gaitlab/plugin/export.hpp"

namespace {

std::int64_t count_or_throw(std::int64_t& calls, std::int64_t at) {
  if (calls == at) throw std::runtime_error("thrown at call " + std::to_string(at));
  return calls++;
}

// Holds the robot where it was built, standing; never moves.
class ThrowingPhysics : public gaitlab::PhysicsBackend {
 public:
  static constexpr std::uint32_t kCapabilities =
      gaitlab::kCapHeightfield | gaitlab::kCapTorqueMode | gaitlab::kCapPositionServo;
  explicit ThrowingPhysics(const gaitlab::Params& p)
      : at_(p.integer("at_call")), diverge_(p.boolean("diverge")) {}
  void build(const gaitlab::RobotModel& robot, const gaitlab::Heightfield&,
             const gaitlab::WorldSetup& setup) override {
    robot_ = &robot;
    body_ = setup.initial_body;
  }
  double timestep() const override { return 0.001; }
  void apply(const gaitlab::JointCommand&) override {}
  // With `diverge`, the engine's own check finds a blow-up in the step at_call instead.
  void step() override {
    if (diverge_ && steps_++ == at_) {
      throw gaitlab::DivergenceError("joint L1_coxa acceleration = 1e+11");
    }
  }
  void read(gaitlab::RobotState& state) const override {
    if (!diverge_) count_or_throw(calls_, at_);
    state.body = body_;
    for (std::size_t leg = 0; leg < robot_->leg_count(); ++leg) {
      const gaitlab::LegModel& model = robot_->leg(leg);
      state.q.segment(model.first_joint, model.joint_count()) = model.stance;
    }
  }

 private:
  std::int64_t at_;
  bool diverge_;
  mutable std::int64_t calls_ = 0;
  std::int64_t steps_ = 0;
  const gaitlab::RobotModel* robot_ = nullptr;
  gaitlab::BodyState body_;
};

// Every leg in stance, its cycle phase advancing over a cycle of 1 s: the robot stands.
// With `fault: bad_phase` it returns a cycle phase of 1 at at_call instead of throwing; with
// `fault: crash_unless_six` it dereferences a null pointer at at_call on a robot without six
// legs (the undefined behaviour of a gait written for hexapods only); with `fault: stuck` its
// phases stay at 0.5 (a gait that never advances).
class ThrowingGait : public gaitlab::Gait {
 public:
  explicit ThrowingGait(const gaitlab::Params& p)
      : at_(p.integer("at_call")), fault_(p.text("fault")) {}
  void prepare(const gaitlab::RobotModel& robot) override { legs_ = robot.leg_count(); }
  double cycle_time() const override { return 1.0; }
  double duty_factor() const override { return 1.0; }
  gaitlab::StepShape step_shape() const override { return {0.02, 0.0}; }
  bool statically_stable() const override { return true; }
  void phases(double t, gaitlab::OptionalRef<const gaitlab::RobotState>,
              std::span<gaitlab::LegPhase> out) override {
    const double cycle = fault_ == "stuck" ? 0.5 : t - std::floor(t);
    for (auto& p : out) p = {false, cycle, cycle};
    if (fault_ == "throw") {
      count_or_throw(calls_, at_);
    } else if (calls_++ == at_) {
      if (fault_ == "bad_phase") out[0].cycle = 1.0;
      if (fault_ == "crash_unless_six" && legs_ != 6) {
        volatile int* nowhere = nullptr;
        *nowhere = 1;
      }
    }
  }

 private:
  std::int64_t at_;
  std::string fault_;
  std::size_t legs_ = 0;
  std::int64_t calls_ = 0;
};

class ThrowingController : public gaitlab::Controller {
 public:
  static constexpr gaitlab::CommandMode kCommandMode = gaitlab::CommandMode::PositionServo;
  explicit ThrowingController(const gaitlab::Params& p) : at_(p.integer("at_call")) {}
  void prepare(const gaitlab::RobotModel&) override {}
  void compute(const gaitlab::RobotState&, const gaitlab::JointTargets& desired,
               gaitlab::JointCommand& out) override {
    count_or_throw(calls_, at_);
    out.mode = gaitlab::CommandMode::PositionServo;
    out.target_position = desired.q;
    out.target_velocity = desired.qd;
  }

 private:
  std::int64_t at_;
  std::int64_t calls_ = 0;
};

class ThrowingAnalyser : public gaitlab::Analyser {
 public:
  explicit ThrowingAnalyser(const gaitlab::Params& p)
      : at_(p.integer("at_call")), nan_(p.boolean("nan")) {}
  static std::vector<gaitlab::ChannelSpec> channels(const gaitlab::Params&,
                                                    const gaitlab::RobotModel&) {
    return {{"calls", "count"}};
  }
  void prepare(const gaitlab::AnalysisContext& context, gaitlab::AnalysisSink& sink) override {
    channel_ = gaitlab::declare_channels(sink, channels({}, context.robot)).front();
  }
  void observe(const gaitlab::StepView&, gaitlab::AnalysisSink& sink) override {
    if (nan_ && calls_ == at_) {
      sink.set(channel_, std::numeric_limits<double>::quiet_NaN());
      return;
    }
    sink.set(channel_, static_cast<double>(count_or_throw(calls_, nan_ ? -1 : at_)));
  }
  gaitlab::SummarySection finish(gaitlab::AnalysisSink&) override { return {{"calls", calls_}}; }

 private:
  std::int64_t at_;
  bool nan_;
  int channel_ = 0;
  std::int64_t calls_ = 0;
};

constexpr gaitlab::ParamSpec kParams[] = {
    gaitlab::integer_param("at_call", "100", 0, 1e9, "the call (from 0) that fails"),
#if FIXTURE_KIND == 1
    gaitlab::bool_param("diverge", "false",
                        "throw DivergenceError from step() at_call instead of failing in read()"),
#endif
#if FIXTURE_KIND == 3
    gaitlab::choice_param("fault", "throw", "throw|bad_phase|crash_unless_six|stuck",
                          "what goes wrong at at_call"),
#endif
#if FIXTURE_KIND == 5
    gaitlab::bool_param("nan", "false", "record a NaN instead of throwing"),
#endif
};

}  // namespace

#if FIXTURE_KIND == 1
GAITLAB_PLUGIN(gaitlab::PluginKind::Physics, ThrowingPhysics, "physics.throwing", "0.0.1",
               "fails in read() at a given call", kParams)
#elif FIXTURE_KIND == 3
GAITLAB_PLUGIN(gaitlab::PluginKind::Gait, ThrowingGait, "gait.throwing", "0.0.1",
               "fails in phases() at a given call", kParams)
#elif FIXTURE_KIND == 4
GAITLAB_PLUGIN(gaitlab::PluginKind::Controller, ThrowingController, "controller.throwing", "0.0.1",
               "fails in compute() at a given call", kParams)
#else
GAITLAB_PLUGIN(gaitlab::PluginKind::Analyser, ThrowingAnalyser, "analyser.throwing", "0.0.1",
               "fails in observe() at a given call, or records a NaN", kParams)
#endif
