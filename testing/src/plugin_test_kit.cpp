#include "gaitlab/testing/plugin_test_kit.hpp"
#include "gaitlab/robot/urdf_import.hpp"

#include <cmath>
#include <sstream>

#include "gaitlab/common/yaml_source.hpp"
#include "gaitlab/plugin/schema.hpp"
#include "gaitlab/robot/kinematics.hpp"
#include "gaitlab/robot/stability.hpp"

namespace gaitlab::testing {

// Generated from configs/robots/: hexapod.yaml, quadruped.urdf, hexapod_sideways.urdf,
// zoo_octopod.urdf.
extern const char* const kReferenceHexapodYaml;
extern const char* const kSampleQuadrupedUrdf;
extern const char* const kSidewaysHexapodUrdf;
extern const char* const kZooOctopodUrdf;

namespace {

Params validate(const PluginModule& module, const std::string& params_yaml, Diagnostics& d) {
  const YAML::Node node = load_yaml_text(params_yaml, "<params>");
  return validate_params(schema_of(module.descriptor()), node, {"<params>", "params", ""}, d);
}

// Distance between two phases on the unit circle.
double circular_distance(double a, double b) {
  const double d = std::abs(a - b);
  return std::min(d, 1.0 - d);
}

class RecordingSink : public AnalysisSink {
 public:
  int declare_channel(const std::string& name, const std::string& unit) override {
    channels.push_back(name + "[" + unit + "]");
    row.push_back(0.0);
    return static_cast<int>(channels.size() - 1);
  }
  void set(int channel, double value) override {
    row.at(static_cast<std::size_t>(channel)) = value;
  }
  void raise(Event event) override { events.push_back(std::move(event)); }
  std::vector<std::string> channels;
  std::vector<double> row;
  std::vector<Event> events;
};

}  // namespace

std::shared_ptr<const PluginModule> load_module(const std::string& path) {
  return PluginModule::open(path);
}

std::vector<std::string> validation_errors(const PluginModule& module,
                                           const std::string& params_yaml) {
  Diagnostics d;
  validate(module, params_yaml, d);
  std::vector<std::string> out;
  for (const auto& item : d.items()) out.push_back(item.str());
  return out;
}

Params validated_params(const PluginModule& module, const std::string& params_yaml) {
  Diagnostics d;
  Params p = validate(module, params_yaml, d);
  if (!d.empty()) throw InputError(std::move(d));
  return p;
}

const RobotModel& reference_hexapod() {
  static const RobotModel model = load_robot_text(kReferenceHexapodYaml, "reference_hexapod.yaml");
  return model;
}

const RobotModel& sample_quadruped() {
  static const RobotModel model = load_urdf_text(kSampleQuadrupedUrdf, "quadruped.urdf");
  return model;
}

const RobotModel& sideways_hexapod() {
  static const RobotModel model = load_urdf_text(kSidewaysHexapodUrdf, "hexapod_sideways.urdf");
  return model;
}

const RobotModel& zoo_octopod() {
  static const RobotModel model = load_urdf_text(kZooOctopodUrdf, "zoo_octopod.urdf");
  return model;
}

RobotModel small_legged_robot(const std::string& name, const std::string& joints,
                              const std::string& legs, const SmallRobotMasses& masses) {
  const SmallRobotMasses base;
  // "mass: m, inertia: [a, b, c]" with the inertia of the part at the base mass scaled to m.
  const auto mass_and_inertia = [](double mass, double base_mass, double a, double b, double c) {
    const double s = mass / base_mass;
    std::ostringstream out;
    out.precision(17);
    out << "mass: " << mass << ", inertia: [" << s * a << ", " << s * b << ", " << s * c << "]";
    return out.str();
  };
  const std::string yaml =
      "name: " + name + "\nbody: {size: [0.24, 0.16, 0.05], " +
      mass_and_inertia(masses.body, base.body, 0.0035125, 0.0075125, 0.0104) +
      "}\nleg_defaults:\n  links:\n    coxa:  {length: 0.05, com: [0.025, 0, 0], radius: 0.01, " +
      mass_and_inertia(masses.coxa, base.coxa, 2.5e-6, 1.2e-5, 1.2e-5) +
      "}\n    femur: {length: 0.08, com: [0.04, 0, 0], radius: 0.01, " +
      mass_and_inertia(masses.femur, base.femur, 4e-6, 4.5e-5, 4.5e-5) +
      "}\n    tibia: {length: 0.12, com: [0.06, 0, 0], radius: 0.008, " +
      mass_and_inertia(masses.tibia, base.tibia, 1.9e-6, 7.3e-5, 7.3e-5) +
      "}\n  joints: " + joints + "\n  foot_radius: 0.012\nlegs: " + legs +
      "\nnominal_stance: {coxa: 0.0, femur: 0.3, tibia: -1.7}\n";
  return load_robot_text(yaml, name + ".yaml");
}

RobotState standing_state(const RobotModel& robot, double t) {
  RobotState s(robot);
  s.time = t;
  s.body.position = {0, 0, stance_body_height(robot)};
  s.q = robot.standing_q();
  for (std::size_t leg = 0; leg < robot.leg_count(); ++leg) {
    const LegModel& model = robot.leg(leg);
    const Eigen::Vector3d p =
        s.body.position + leg_to_body(model, leg_forward_kinematics(model, model.stance));
    s.feet[leg].in_contact = true;
    s.feet[leg].point = {p.x(), p.y(), 0.0};
  }
  return s;
}

const Heightfield& flat_ground() {
  static const Heightfield ground = Heightfield::flat(20.0, 0.5, 0.0, 0.8);
  return ground;
}

std::vector<LegPhase> phases_at(Gait& gait, const RobotModel& robot, double t,
                                OptionalRef<const RobotState> measured) {
  std::vector<LegPhase> out(robot.leg_count());
  gait.phases(t, measured, out);
  return out;
}

JointCommand command_for(Controller& controller, const RobotState& measured,
                         const JointTargets& desired) {
  JointCommand command;
  controller.compute(measured, desired, command);
  return command;
}

AnalyserOutput run_analyser(Analyser& analyser, const RobotModel& robot,
                            const std::vector<RobotState>& states,
                            const std::vector<Eigen::Vector2d>& waypoints,
                            const Heightfield& terrain,
                            const std::vector<std::vector<LegPhase>>& phases,
                            std::optional<std::size_t> arrived_from) {
  RecordingSink sink;
  // The context lives until after finish(), as in a run (analyser.hpp): an analyser may
  // keep a pointer to it and read it in observe() and finish().
  const AnalysisContext context{robot, waypoints, terrain};
  analyser.prepare(context, sink);
  AnalyserOutput out;
  const JointTargets desired{Eigen::VectorXd::Zero(static_cast<Eigen::Index>(robot.joint_count())),
                             Eigen::VectorXd::Zero(static_cast<Eigen::Index>(robot.joint_count())),
                             Eigen::VectorXd::Zero(static_cast<Eigen::Index>(robot.joint_count()))};
  const JointCommand command;
  std::vector<LegFrames> frames;
  for (std::size_t i = 0; i < states.size(); ++i) {
    const std::span<const LegPhase> planned =
        i < phases.size() ? std::span<const LegPhase>(phases[i]) : std::span<const LegPhase>();
    const bool arrived = arrived_from.has_value() && i >= *arrived_from;
    const RobotState& s = states[i];
    robot_leg_frames(robot, s.q, frames);
    const Eigen::Vector3d centre_of_mass =
        robot_centre_of_mass(robot, s.body.position, s.body.orientation.toRotationMatrix(), frames);
    analyser.observe({s, desired, command, i, planned, arrived, frames, centre_of_mass}, sink);
    out.rows.push_back(sink.row);
  }
  out.channels = sink.channels;
  out.summary = analyser.finish(sink);
  out.events = sink.events;
  return out;
}

::testing::AssertionResult check_gait_contract(Gait& gait, const RobotModel& robot,
                                               const GaitContractOptions& options) {
  const double period = gait.cycle_time();
  const double duty = gait.duty_factor();
  if (!(period > 0) || !(duty > 0 && duty < 1)) {
    return ::testing::AssertionFailure() << "cycle_time " << period << " and duty_factor " << duty
                                         << " must be positive, the duty below 1";
  }
  const std::size_t legs = robot.leg_count();
  const double dt = period / options.samples_per_cycle;
  const int samples = options.samples_per_cycle * options.cycles;
  // Whole-robot centre of mass and the feet in the nominal stance, body frame.
  const Eigen::Vector3d com = robot_centre_of_mass(robot, Eigen::Vector3d::Zero(),
                                                   Eigen::Matrix3d::Identity(), robot.standing_q());
  std::vector<Eigen::Vector2d> feet;
  for (const LegModel& leg : robot.legs()) {
    feet.push_back(leg_to_body(leg, leg_forward_kinematics(leg, leg.stance)).head<2>());
  }

  std::vector<int> stance_samples(legs, 0);
  std::vector<LegPhase> previous;
  double worst_margin = std::numeric_limits<double>::infinity();
  for (int k = 0; k < samples; ++k) {
    const double t = k * dt;
    const std::vector<LegPhase> now = phases_at(gait, robot, t);
    const std::vector<LegPhase> later = phases_at(gait, robot, t + period);
    std::vector<Eigen::Vector2d> support;
    for (std::size_t i = 0; i < legs; ++i) {
      const LegPhase& p = now[i];
      const std::string where =
          "leg " + robot.leg(i).name + " at t = " + std::to_string(t) + " s: ";
      const bool cycle_outside = !(p.cycle >= 0 && p.cycle < 1);
      if (cycle_outside || !(p.progress >= 0 && p.progress < 1)) {
        std::ostringstream value;
        value.precision(17);
        value << (cycle_outside ? p.cycle : p.progress);
        return ::testing::AssertionFailure()
               << where << (cycle_outside ? "the cycle phase " : "the progress ") << value.str()
               << " is outside [0, 1): a phase wraps to 0 where it reaches 1";
      }
      // Exactly at a switch a rounding may put the leg on either side: only judge away from
      // it.
      const double to_switch =
          std::min(circular_distance(p.cycle, 0.0), circular_distance(p.cycle, 1 - duty));
      if (to_switch > 1e-9 && p.swing != (p.cycle < 1 - duty)) {
        return ::testing::AssertionFailure()
               << where << "swing is " << (p.swing ? "true" : "false") << " at cycle phase "
               << p.cycle << ", but with duty factor " << duty << " a leg swings exactly while "
               << "its cycle phase is below 1 - duty = " << 1 - duty;
      }
      if (circular_distance(later[i].cycle, p.cycle) > 1e-9 ||
          (to_switch > 1e-9 && later[i].swing != p.swing)) {
        return ::testing::AssertionFailure()
               << where << "one cycle_time (" << period << " s) later the cycle phase is "
               << later[i].cycle << " and swing " << (later[i].swing ? "true" : "false")
               << " where they were " << p.cycle << " and " << (p.swing ? "true" : "false")
               << ": a gait's pattern repeats every cycle_time";
      }
      if (!previous.empty() &&
          std::abs(circular_distance(p.cycle, previous[i].cycle) - dt / period) > 1e-9) {
        return ::testing::AssertionFailure()
               << where << "the cycle phase goes from " << previous[i].cycle << " to " << p.cycle
               << " in " << dt << " s, where it advances by dt / cycle_time = " << dt / period;
      }
      if (!p.swing) {
        ++stance_samples[i];
        support.push_back(feet[i]);
      }
    }
    if (gait.statically_stable()) {
      const double margin = static_stability_margin(support, com.head<2>());
      worst_margin = std::min(worst_margin, margin);
      if (!(margin > 0)) {
        return ::testing::AssertionFailure()
               << "claims static stability, but at t = " << t << " s the centre of mass is "
               << -margin << " m outside the support polygon of " << support.size() << " feet";
      }
    }
    previous = now;
  }
  for (std::size_t i = 0; i < legs; ++i) {
    const double measured = static_cast<double>(stance_samples[i]) / samples;
    // Sampling resolves the share to one sample per cycle at each switch.
    if (std::abs(measured - duty) > 2.0 / options.samples_per_cycle) {
      return ::testing::AssertionFailure()
             << "leg " << robot.leg(i).name << " is on the ground " << measured
             << " of the time; the gait declares " << duty;
    }
  }
  return ::testing::AssertionSuccess();
}

}  // namespace gaitlab::testing
