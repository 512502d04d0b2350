// gaitlab::testing: unit-test a plugin the way gaitlab tests its own. Link gaitlab::testing
// (it brings GoogleTest) and:
//
//   auto module = gaitlab::testing::load_module(PATH_TO_MY_PLUGIN);
//   auto gait = gaitlab::testing::create<gaitlab::Gait>(module, "{cycle_time: 2.0}");
//   gait->prepare(gaitlab::testing::reference_hexapod());
//   EXPECT_TRUE(gaitlab::testing::check_gait_contract(*gait,
//   gaitlab::testing::reference_hexapod()));
#pragma once

#include <gtest/gtest.h>

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "gaitlab/plugin/analyser.hpp"
#include "gaitlab/plugin/controller.hpp"
#include "gaitlab/plugin/gait.hpp"
#include "gaitlab/plugin/loader.hpp"
#include "gaitlab/plugin/params.hpp"
#include "gaitlab/robot/robot_model.hpp"

namespace gaitlab::testing {

// Opens and checks a module by path; throws PluginLoadError naming the file.
std::shared_ptr<const PluginModule> load_module(const std::string& path);

// Every error validating `params_yaml` (a YAML map) against the module's schema, formatted
// as gaitlab prints them ("<params>:1:2: params.key: ..."); empty when valid.
std::vector<std::string> validation_errors(const PluginModule& module,
                                           const std::string& params_yaml);

// Validated params; throws InputError listing the errors.
Params validated_params(const PluginModule& module, const std::string& params_yaml);

// Creates a plugin of the module's kind from YAML params (defaults filled in).
template <class Interface>
PluginPtr<Interface> create(const std::shared_ptr<const PluginModule>& module,
                            const std::string& params_yaml = "{}") {
  return create_plugin<Interface>(module, validated_params(*module, params_yaml));
}

// The chapter's reference hexapod (the same file as configs/robots/hexapod.yaml,
// compiled into the kit).
const RobotModel& reference_hexapod();
// The robots a plugin should meet besides it, from URDF with derived stance and gains, also
// compiled in: the sample quadruped (configs/robots/quadruped.urdf), the hexapod whose legs
// extend along +-y (hexapod_sideways.urdf) and a robot of the zoo with eight spread legs and
// joint frames turned at random (zoo_octopod.urdf, tools/make_zoo_robots.py).
const RobotModel& sample_quadruped();
const RobotModel& sideways_hexapod();
const RobotModel& zoo_octopod();
// The masses of small_legged_robot's body and of each leg's links (kg); each part's inertia
// scales with its mass.
struct SmallRobotMasses {
  double body = 1.5, coxa = 0.05, femur = 0.08, tibia = 0.06;
};
// A small legged robot for a test that needs its own joint limits or legs: the 1.5 kg body
// and the 5, 8 and 12 cm coxa, femur and tibia such tests share (or the masses given),
// standing at coxa 0, femur 0.3 and tibia -1.7 rad. `joints` is the YAML map of its
// leg_defaults' joints (coxa, femur, tibia), `legs` the YAML list of its legs; read as the
// file NAME.yaml.
RobotModel small_legged_robot(const std::string& name, const std::string& joints,
                              const std::string& legs, const SmallRobotMasses& masses = {});

// A state of `robot` standing in its nominal stance, body level at the origin, every foot
// in contact, at time t.
RobotState standing_state(const RobotModel& robot, double t = 0.0);

// Flat ground at z = 0, friction 0.8 (what a run without a terrain stage stands on).
const Heightfield& flat_ground();

// The phases of every leg at t.
std::vector<LegPhase> phases_at(Gait& gait, const RobotModel& robot, double t,
                                OptionalRef<const RobotState> measured = std::nullopt);

// One controller step.
JointCommand command_for(Controller& controller, const RobotState& measured,
                         const JointTargets& desired);

// An analyser driven over hand-made states: what it recorded, raised and summarised.
struct AnalyserOutput {
  std::vector<std::string> channels;      // "name[unit]"
  std::vector<std::vector<double>> rows;  // one per observed step
  std::vector<Event> events;
  SummarySection summary;
};
// `phases`: the planned leg phases at each step; empty: every leg in stance throughout.
// `arrived_from`: the first step at which the run has arrived (StepView::arrived); none:
// it never does. Each step's StepView carries the state's leg frames and centre of mass, as
// a run's does.
AnalyserOutput run_analyser(Analyser& analyser, const RobotModel& robot,
                            const std::vector<RobotState>& states,
                            const std::vector<Eigen::Vector2d>& waypoints = {{0, 0}, {2, 0}},
                            const Heightfield& terrain = flat_ground(),
                            const std::vector<std::vector<LegPhase>>& phases = {},
                            std::optional<std::size_t> arrived_from = std::nullopt);

struct GaitContractOptions {
  int samples_per_cycle = 2000;  // time resolution of the checks
  int cycles = 3;                // how many cycles are sampled
};

// The contract every gait keeps, for any gait plugin: phases and progress in [0, 1); each
// leg's cycle phase advances continuously at 1 / cycle_time; swing exactly when the cycle
// phase is below 1 - duty factor; the measured share of stance equals the declared duty
// factor; the pattern repeats after cycle_time; and, for a gait that claims static
// stability, the centre of mass stays inside the support polygon of the stance feet of
// the nominal stance. `gait` must be prepared for `robot`.
::testing::AssertionResult check_gait_contract(Gait& gait, const RobotModel& robot,
                                               const GaitContractOptions& options = {});

}  // namespace gaitlab::testing
