// An analyser and a controller small enough to know their answers, for the test kit's own
// drivers (run_analyser, command_for). FIXTURE_CONTROLLER picks which one this module is.
#include <algorithm>

#include "gaitlab/plugin/export.hpp"

namespace {

// Records the largest foot normal force each step and raises an event when a foot leaves
// the ground; summarises the number of steps seen and the terrain's width, read through the
// context it keeps (which lives until after finish(), in a run and under the kit).
class FixtureAnalyser : public gaitlab::Analyser {
 public:
  explicit FixtureAnalyser(const gaitlab::Params&) {}
  static std::vector<gaitlab::ChannelSpec> channels(const gaitlab::Params&,
                                                    const gaitlab::RobotModel&) {
    return {{"max_normal_force", "N"}};
  }
  void prepare(const gaitlab::AnalysisContext& context, gaitlab::AnalysisSink& sink) override {
    const gaitlab::RobotModel& robot = context.robot;
    robot_ = &robot;
    context_ = &context;
    channel_ = sink.declare_channel("max_normal_force", "N");
    was_in_contact_.assign(robot.leg_count(), true);
  }
  void observe(const gaitlab::StepView& step, gaitlab::AnalysisSink& sink) override {
    double largest = 0;
    for (std::size_t leg = 0; leg < step.state.feet.size(); ++leg) {
      const auto& f = step.state.feet[leg];
      largest = std::max(largest, f.normal_force.norm());
      if (was_in_contact_[leg] && !f.in_contact) {
        sink.raise({step.state.time, "lift_off", robot_->leg(leg).name, ""});
      }
      was_in_contact_[leg] = f.in_contact;
    }
    sink.set(channel_, largest);
    ++steps_;
    width_ = context_->terrain.extent_max().x() - context_->terrain.extent_min().x();
  }
  gaitlab::SummarySection finish(gaitlab::AnalysisSink& /*sink*/) override {
    return {{"steps", steps_}, {"terrain_width", width_}};
  }

 private:
  const gaitlab::RobotModel* robot_ = nullptr;
  const gaitlab::AnalysisContext* context_ = nullptr;
  double width_ = 0;
  int channel_ = 0;
  std::vector<bool> was_in_contact_;
  std::int64_t steps_ = 0;
};

// tau = kp (q_desired - q), per joint.
class FixtureController : public gaitlab::Controller {
 public:
  explicit FixtureController(const gaitlab::Params& p) : kp_(p.real("kp")) {}
  void prepare(const gaitlab::RobotModel&) override {}
  static constexpr gaitlab::CommandMode kCommandMode = gaitlab::CommandMode::Torque;
  void compute(const gaitlab::RobotState& measured, const gaitlab::JointTargets& desired,
               gaitlab::JointCommand& out) override {
    out.mode = gaitlab::JointCommand::Mode::Torque;
    out.torque = kp_ * (desired.q - measured.q);
  }

 private:
  double kp_;
};

constexpr gaitlab::ParamSpec kControllerParams[] = {
    gaitlab::real_param("kp", "2.0", 0.0, 100.0, "N m/rad", "stiffness")};

}  // namespace

#if defined(FIXTURE_CONTROLLER)
GAITLAB_PLUGIN(gaitlab::PluginKind::Controller, FixtureController, "controller.fixture", "0.0.1",
               "kit fixture: proportional torque", kControllerParams)
#else
GAITLAB_PLUGIN(gaitlab::PluginKind::Analyser, FixtureAnalyser, "analyser.fixture", "0.0.1",
               "kit fixture: largest normal force, lift-off events",
               std::span<const gaitlab::ParamSpec>{})
#endif
