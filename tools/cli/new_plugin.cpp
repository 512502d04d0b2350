#include "new_plugin.hpp"

#include <cctype>
#include <filesystem>
#include <fstream>
#include <map>
#include <stdexcept>

namespace gaitlab::cli {
namespace {

namespace fs = std::filesystem;

// @NAME@ the plugin's name, @KIND@ its kind, @TYPE@ its type name (kind.name), @CLASS@ its
// class, @TARGET@ the CMake target gaitlab_add_plugin makes.
constexpr const char* kCMakeLists =
    R"TPL(# @TYPE@: a gaitlab @KIND@ plugin and its unit test, built against the installed gaitlab:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<gaitlab's install prefix>
#   cmake --build build && ctest --test-dir build
# and run with it: GAITLAB_PLUGIN_PATH=build/plugins gaitlab plugins describe @TYPE@
cmake_minimum_required(VERSION 3.25)
project(@NAME@_@KIND@ LANGUAGES CXX)
# No C++ standard set here: gaitlab::core asks for the C++20 its headers need.

find_package(gaitlab REQUIRED)

# The module gaitlab-@KIND@-@NAME@.so in build/plugins.
gaitlab_add_plugin(NAME @NAME@ KIND @KIND@ SOURCES @NAME@_@KIND@.cpp
  OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/plugins)

# Its unit test, on gaitlab's test kit: the module's path from its target.
enable_testing()
add_executable(@NAME@_@KIND@_test test/@NAME@_@KIND@_test.cpp)
target_link_libraries(@NAME@_@KIND@_test PRIVATE gaitlab::testing GTest::gtest_main)
target_compile_definitions(@NAME@_@KIND@_test PRIVATE PLUGIN_MODULE="$<TARGET_FILE:@TARGET@>")
add_dependencies(@NAME@_@KIND@_test @TARGET@)
include(GoogleTest)
gtest_discover_tests(@NAME@_@KIND@_test)
)TPL";

constexpr const char* kGait =
    R"TPL(// @TYPE@: the legs lift in turn, in the robot's leg order, evenly spaced over the
// cycle, each for (1 - duty_factor) of it (one at a time where that is at most 1 / legs).
// Replace phases() with your pattern; the test checks the contract every gait keeps.
#include <cmath>
#include <vector>

#include "gaitlab/plugin/export.hpp"

namespace {

class @CLASS@ : public gaitlab::Gait {
 public:
  explicit @CLASS@(const gaitlab::Params& p)
      : cycle_time_(p.real("cycle_time")),
        duty_factor_(p.real("duty_factor")),
        shape_{p.real("step_height"), p.real("stride_length")} {}

  void prepare(const gaitlab::RobotModel& robot) override {
    offsets_.clear();
    for (std::size_t i = 0; i < robot.leg_count(); ++i)
      offsets_.push_back(static_cast<double>(i) / static_cast<double>(robot.leg_count()));
  }
  double cycle_time() const override { return cycle_time_; }
  double duty_factor() const override { return duty_factor_; }
  gaitlab::StepShape step_shape() const override { return shape_; }
  // Claim static stability only where the stance feet always hold the centre of mass.
  bool statically_stable() const override { return false; }

  void phases(double t, gaitlab::OptionalRef<const gaitlab::RobotState> /*measured*/,
              std::span<gaitlab::LegPhase> out) override {
    const double swing_share = 1.0 - duty_factor_;
    for (std::size_t i = 0; i < out.size() && i < offsets_.size(); ++i) {
      double cycle = t / cycle_time_ - offsets_[i];
      cycle -= std::floor(cycle);
      if (cycle >= 1.0) cycle = 0.0;  // floor of a value just below an integer
      const bool swing = cycle < swing_share;
      double progress = swing ? cycle / swing_share : (cycle - swing_share) / duty_factor_;
      if (progress >= 1.0) progress = std::nextafter(1.0, 0.0);
      out[i] = {swing, cycle, progress};
    }
  }

 private:
  double cycle_time_, duty_factor_;
  gaitlab::StepShape shape_;
  std::vector<double> offsets_;
};

constexpr gaitlab::ParamSpec kParams[] = {
    gaitlab::real_param("cycle_time", "2.4", 0.1, 100.0, "s", "duration of one gait cycle"),
    gaitlab::real_param("duty_factor", "0.8", 0.5, 0.99, "", "share of the cycle on the ground"),
    gaitlab::real_param("step_height", "0.03", 0.0, 0.5, "m", "swing foot clearance"),
    gaitlab::real_param("stride_length", "0.06", 0.0, 1.0, "m", "foot travel per cycle"),
};

}  // namespace

GAITLAB_PLUGIN(gaitlab::PluginKind::Gait, @CLASS@, "@TYPE@", "0.1.0",
               "the legs in turn, in leg order", kParams)
)TPL";

constexpr const char* kGaitTest = R"TPL(// @TYPE@'s unit test, on gaitlab's test kit only.
#include <gtest/gtest.h>

#include "gaitlab/testing/plugin_test_kit.hpp"

namespace kit = gaitlab::testing;

TEST(@CLASS@, KeepsTheGaitContractOnEveryKitRobot) {
  const auto module = kit::load_module(PLUGIN_MODULE);
  EXPECT_EQ(module->type_name(), "@TYPE@");
  for (const gaitlab::RobotModel* robot : {&kit::reference_hexapod(), &kit::sample_quadruped(),
                                           &kit::sideways_hexapod(), &kit::zoo_octopod()}) {
    auto gait = kit::create<gaitlab::Gait>(module, "{duty_factor: 0.85}");
    gait->prepare(*robot);
    EXPECT_TRUE(kit::check_gait_contract(*gait, *robot)) << robot->name();
  }
}

TEST(@CLASS@, LiftsTheFirstLegFirst) {
  auto gait = kit::create<gaitlab::Gait>(kit::load_module(PLUGIN_MODULE));
  const auto& robot = kit::reference_hexapod();
  gait->prepare(robot);
  const auto phases = kit::phases_at(*gait, robot, 0.01);
  EXPECT_TRUE(phases[0].swing);
  EXPECT_FALSE(phases[1].swing);
}

TEST(@CLASS@, RefusesParamsOutsideTheirRange) {
  const auto errors = kit::validation_errors(*kit::load_module(PLUGIN_MODULE), "{duty_factor: 0.2}");
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_NE(errors[0].find("duty_factor"), std::string::npos) << errors[0];
}
)TPL";

constexpr const char* kController =
    R"TPL(// @TYPE@: a joint-space PD in torque mode, tau = kp (q_d - q) + kd (qd_d - qd), clamped
// to each joint's peak torque. Replace compute() with your law.
#include <algorithm>

#include "gaitlab/plugin/export.hpp"

namespace {

class @CLASS@ : public gaitlab::Controller {
 public:
  explicit @CLASS@(const gaitlab::Params& p) : kp_(p.real("kp")), kd_(p.real("kd")) {}
  static constexpr gaitlab::CommandMode kCommandMode = gaitlab::CommandMode::Torque;

  void prepare(const gaitlab::RobotModel& robot) override { robot_ = &robot; }

  void compute(const gaitlab::RobotState& measured, const gaitlab::JointTargets& desired,
               gaitlab::JointCommand& out) override {
    out.mode = gaitlab::JointCommand::Mode::Torque;
    out.torque.resize(measured.q.size());
    for (Eigen::Index j = 0; j < measured.q.size(); ++j) {
      const double limit = robot_->joint(static_cast<std::size_t>(j)).max_torque;
      // The PD, plus the torque the plan expects the joint to carry (its share of the weight).
      const double planned = desired.tau.size() > j ? desired.tau[j] : 0.0;
      const double tau = kp_ * (desired.q[j] - measured.q[j]) +
                         kd_ * (desired.qd[j] - measured.qd[j]) + planned;
      out.torque[j] = limit > 0 ? std::clamp(tau, -limit, limit) : tau;
    }
  }

 private:
  double kp_, kd_;
  const gaitlab::RobotModel* robot_ = nullptr;
};

constexpr gaitlab::ParamSpec kParams[] = {
    gaitlab::real_param("kp", "20", 0.0, 1e6, "N m/rad", "stiffness"),
    gaitlab::real_param("kd", "0.5", 0.0, 1e4, "N m s/rad", "damping"),
};

}  // namespace

GAITLAB_PLUGIN(gaitlab::PluginKind::Controller, @CLASS@, "@TYPE@", "0.1.0",
               "joint-space PD and the planned torques, torque mode", kParams)
)TPL";

constexpr const char* kControllerTest = R"TPL(// @TYPE@'s unit test, on gaitlab's test kit only.
#include <gtest/gtest.h>

#include "gaitlab/testing/plugin_test_kit.hpp"

namespace kit = gaitlab::testing;

TEST(@CLASS@, PushesTowardTheTargetWithinThePeakTorque) {
  const auto& robot = kit::reference_hexapod();
  auto controller =
      kit::create<gaitlab::Controller>(kit::load_module(PLUGIN_MODULE), "{kp: 10, kd: 0}");
  controller->prepare(robot);
  const gaitlab::RobotState measured = kit::standing_state(robot);
  gaitlab::JointTargets desired{measured.q, measured.qd, measured.qdd};
  const gaitlab::JointCommand still = kit::command_for(*controller, measured, desired);
  EXPECT_EQ(still.mode, gaitlab::JointCommand::Mode::Torque);
  EXPECT_EQ(still.torque.cwiseAbs().maxCoeff(), 0.0);  // on target: no torque
  desired.q[0] += 0.01;
  EXPECT_NEAR(kit::command_for(*controller, measured, desired).torque[0], 0.1, 1e-12);
  desired.q[0] += 100;  // far off: the peak torque, no more
  EXPECT_EQ(kit::command_for(*controller, measured, desired).torque[0], robot.joint(0).max_torque);
}
)TPL";

constexpr const char* kAnalyser =
    R"TPL(// @TYPE@: the body's height above the ground under it at every step, and its mean
// and least over the run. Replace observe() and finish() with what you measure.
#include <algorithm>
#include <limits>

#include "gaitlab/plugin/export.hpp"

namespace {

class @CLASS@ : public gaitlab::Analyser {
 public:
  explicit @CLASS@(const gaitlab::Params& /*p*/) {}

  // The channels, declared up front so `gaitlab validate` can check filters on them.
  static std::vector<gaitlab::ChannelSpec> channels(const gaitlab::Params&,
                                                    const gaitlab::RobotModel&) {
    return {{"@NAME@_body_height", "m"}};
  }

  void prepare(const gaitlab::AnalysisContext& context, gaitlab::AnalysisSink& sink) override {
    context_ = &context;  // it lives until after finish()
    channel_ = gaitlab::declare_channels(sink, channels(gaitlab::Params{}, context.robot))[0];
  }

  void observe(const gaitlab::StepView& step, gaitlab::AnalysisSink& sink) override {
    const Eigen::Vector3d& p = step.state.body.position;
    const double height = p.z() - context_->terrain.height(p.x(), p.y());
    sink.set(channel_, height);
    sum_ += height;
    least_ = std::min(least_, height);
    ++samples_;
  }

  gaitlab::SummarySection finish(gaitlab::AnalysisSink& /*sink*/) override {
    return {{"mean_body_height", samples_ ? sum_ / static_cast<double>(samples_) : 0.0},
            {"min_body_height", samples_ ? least_ : 0.0},
            {"samples", samples_}};
  }

 private:
  const gaitlab::AnalysisContext* context_ = nullptr;
  int channel_ = -1;
  double sum_ = 0, least_ = std::numeric_limits<double>::infinity();
  std::int64_t samples_ = 0;
};

}  // namespace

GAITLAB_PLUGIN(gaitlab::PluginKind::Analyser, @CLASS@, "@TYPE@", "0.1.0",
               "the body's height above the ground", gaitlab::kNoParams)
)TPL";

constexpr const char* kAnalyserTest = R"TPL(// @TYPE@'s unit test, on gaitlab's test kit only.
#include <gtest/gtest.h>

#include <variant>

#include "gaitlab/testing/plugin_test_kit.hpp"

namespace kit = gaitlab::testing;

TEST(@CLASS@, RecordsTheBodysHeightAndSummarisesIt) {
  const auto& robot = kit::sample_quadruped();
  auto analyser = kit::create<gaitlab::Analyser>(kit::load_module(PLUGIN_MODULE));
  std::vector<gaitlab::RobotState> states;
  for (int i = 0; i < 10; ++i) {
    states.push_back(kit::standing_state(robot, 0.01 * i));
    states.back().body.position.z() = 0.3 + 0.01 * i;
  }
  const kit::AnalyserOutput out = kit::run_analyser(*analyser, robot, states);
  ASSERT_EQ(out.channels, std::vector<std::string>{"@NAME@_body_height[m]"});
  ASSERT_EQ(out.rows.size(), 10u);
  EXPECT_DOUBLE_EQ(out.rows[9][0], 0.39);
  EXPECT_DOUBLE_EQ(std::get<double>(out.summary.at("min_body_height")), 0.3);
  EXPECT_NEAR(std::get<double>(out.summary.at("mean_body_height")), 0.345, 1e-12);
  EXPECT_EQ(std::get<std::int64_t>(out.summary.at("samples")), 10);
}
)TPL";

constexpr const char* kTerrain =
    R"TPL(// @TYPE@: a plane rising along x at `slope` (rise over run), square, centred on the
// origin. Replace produce() with your ground: any grid of heights, in metres.
#include <vector>

#include "gaitlab/plugin/export.hpp"

namespace {

class @CLASS@ : public gaitlab::TerrainSource {
 public:
  explicit @CLASS@(const gaitlab::Params& p)
      : size_(p.real("size")),
        resolution_(p.real("resolution")),
        slope_(p.real("slope")),
        friction_(p.real("friction")) {}

  gaitlab::Heightfield produce(const gaitlab::TerrainRequest& /*request*/) override {
    const int n = static_cast<int>(size_ / resolution_) + 1;
    const Eigen::Vector2d origin(-0.5 * (n - 1) * resolution_, -0.5 * (n - 1) * resolution_);
    std::vector<double> heights(static_cast<std::size_t>(n) * static_cast<std::size_t>(n));
    for (int iy = 0; iy < n; ++iy) {
      for (int ix = 0; ix < n; ++ix) {
        heights[static_cast<std::size_t>(iy) * static_cast<std::size_t>(n) +
                static_cast<std::size_t>(ix)] = slope_ * (origin.x() + ix * resolution_);
      }
    }
    return gaitlab::Heightfield(n, n, resolution_, origin, std::move(heights), friction_);
  }

 private:
  double size_, resolution_, slope_, friction_;
};

constexpr gaitlab::ParamSpec kParams[] = {
    gaitlab::real_param("size", "6", 0.1, 1e4, "m", "side of the square of ground"),
    gaitlab::real_param("resolution", "0.05", 0.001, 100.0, "m", "grid spacing"),
    gaitlab::real_param("slope", "0.05", -1.0, 1.0, "", "rise per metre along x"),
    gaitlab::real_param("friction", "0.8", 0.0, 10.0, "", "Coulomb friction coefficient"),
};

}  // namespace

GAITLAB_PLUGIN(gaitlab::PluginKind::Terrain, @CLASS@, "@TYPE@", "0.1.0",
               "a plane rising along x", kParams)
)TPL";

constexpr const char* kTerrainTest = R"TPL(// @TYPE@'s unit test, on gaitlab's test kit only.
#include <gtest/gtest.h>

#include "gaitlab/plugin/terrain_source.hpp"
#include "gaitlab/testing/plugin_test_kit.hpp"

namespace kit = gaitlab::testing;

TEST(@CLASS@, RisesAlongXAtItsSlope) {
  auto terrain =
      kit::create<gaitlab::TerrainSource>(kit::load_module(PLUGIN_MODULE), "{slope: 0.1, size: 4}");
  const gaitlab::Heightfield ground = terrain->produce({1});
  EXPECT_NEAR(ground.height(0, 0), 0.0, 1e-12);
  EXPECT_NEAR(ground.height(1.0, 0.5), 0.1, 1e-12);
  EXPECT_NEAR(ground.height(-1.5, -1.0), -0.15, 1e-12);
  EXPECT_NEAR(ground.extent_max().x() - ground.extent_min().x(), 4.0, 1e-9);
}
)TPL";

constexpr const char* kPhysics =
    R"TPL(// @TYPE@: a kinematic world: the joints go where the position servo is told, the body
// stays where it was set, and a foot is in contact where its sphere reaches the ground. A
// starting point for binding an engine: build() makes the world, apply() holds the command,
// step() advances it by one timestep, read() fills every sensed field.
#include "gaitlab/plugin/export.hpp"
#include "gaitlab/robot/kinematics.hpp"

namespace {

class @CLASS@ : public gaitlab::PhysicsBackend {
 public:
  explicit @CLASS@(const gaitlab::Params& p) : timestep_(p.real("timestep")) {}
  // Claim only what the backend does: here, the position servo (no torque mode, no contact
  // forces, no terrain collision).
  static constexpr std::uint32_t kCapabilities = gaitlab::kCapPositionServo;

  void build(const gaitlab::RobotModel& robot, const gaitlab::Heightfield& terrain,
             const gaitlab::WorldSetup& setup) override {
    robot_ = &robot;
    terrain_ = &terrain;
    body_ = setup.initial_body;
    q_ = setup.initial_q.size() > 0 ? setup.initial_q : robot.standing_q();
    qd_ = Eigen::VectorXd::Zero(q_.size());
    command_.target_position = q_;
  }
  double timestep() const override { return timestep_; }
  void apply(const gaitlab::JointCommand& command) override { command_ = command; }

  void step() override {
    if (command_.mode == gaitlab::JointCommand::Mode::PositionServo &&
        command_.target_position.size() == q_.size()) {
      qd_ = (command_.target_position - q_) / timestep_;
      q_ = command_.target_position;
    }
    time_ += timestep_;
  }

  void read(gaitlab::RobotState& state) const override {
    state.time = time_;
    state.body = body_;
    state.q = q_;
    state.qd = qd_;
    state.qdd.setZero(q_.size());
    state.torque.setZero(q_.size());
    const Eigen::Matrix3d to_world = body_.orientation.toRotationMatrix();
    for (std::size_t i = 0; i < robot_->leg_count(); ++i) {
      const gaitlab::LegModel& leg = robot_->leg(i);
      const Eigen::Vector3d foot =
          body_.position + to_world * gaitlab::leg_to_body(
                                          leg, gaitlab::leg_forward_kinematics(
                                                   leg, q_.segment(leg.first_joint, leg.joint_count())));
      gaitlab::FootContact& contact = state.feet[i];
      contact = gaitlab::FootContact{};
      const double ground = terrain_->height(foot.x(), foot.y());
      contact.in_contact = foot.z() - leg.foot_radius <= ground + 1e-6;
      contact.point = {foot.x(), foot.y(), ground};
    }
  }

 private:
  double timestep_;
  const gaitlab::RobotModel* robot_ = nullptr;
  const gaitlab::Heightfield* terrain_ = nullptr;
  gaitlab::BodyState body_;
  Eigen::VectorXd q_, qd_;
  gaitlab::JointCommand command_;
  double time_ = 0;
};

constexpr gaitlab::ParamSpec kParams[] = {
    gaitlab::real_param("timestep", "0.001", 1e-5, 0.05, "s", "physics step"),
};

}  // namespace

GAITLAB_PLUGIN(gaitlab::PluginKind::Physics, @CLASS@, "@TYPE@", "0.1.0",
               "a kinematic world: joints where they are told", kParams)
)TPL";

constexpr const char* kPhysicsTest = R"TPL(// @TYPE@'s unit test, on gaitlab's test kit only.
#include <gtest/gtest.h>

#include "gaitlab/testing/plugin_test_kit.hpp"

namespace kit = gaitlab::testing;

TEST(@CLASS@, MovesTheJointsToTheirTargetsAndSeesTheFeetOnTheGround) {
  const auto& robot = kit::reference_hexapod();
  auto world = kit::create<gaitlab::PhysicsBackend>(kit::load_module(PLUGIN_MODULE));
  gaitlab::WorldSetup setup;
  setup.initial_body = kit::standing_state(robot).body;
  world->build(robot, kit::flat_ground(), setup);
  gaitlab::RobotState state(robot);
  world->read(state);
  for (const gaitlab::FootContact& foot : state.feet) EXPECT_TRUE(foot.in_contact);

  gaitlab::JointCommand command;
  command.mode = gaitlab::JointCommand::Mode::PositionServo;
  command.target_position = robot.standing_q();
  command.target_position[0] += 0.1;
  world->apply(command);
  world->step();
  world->read(state);
  EXPECT_DOUBLE_EQ(state.time, world->timestep());
  EXPECT_DOUBLE_EQ(state.q[0], robot.standing_q()[0] + 0.1);
}
)TPL";

struct Template {
  const char* source;
  const char* test;
  const char* suffix;  // of the class name
};

const std::map<std::string, Template>& templates() {
  static const std::map<std::string, Template> kTemplates = {
      {"gait", {kGait, kGaitTest, "Gait"}},
      {"controller", {kController, kControllerTest, "Controller"}},
      {"analyser", {kAnalyser, kAnalyserTest, "Analyser"}},
      {"terrain", {kTerrain, kTerrainTest, "Terrain"}},
      {"physics", {kPhysics, kPhysicsTest, "Physics"}},
  };
  return kTemplates;
}

std::string fill(std::string text, const std::map<std::string, std::string>& values) {
  for (const auto& [key, value] : values) {
    for (std::size_t at = text.find(key); at != std::string::npos;
         at = text.find(key, at + value.size())) {
      text.replace(at, key.size(), value);
    }
  }
  return text;
}

void write_file(const fs::path& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
  if (!out.flush()) throw std::runtime_error(path.string() + ": cannot be written");
}

}  // namespace

std::string write_new_plugin(const std::string& kind, const std::string& name,
                             const std::string& folder) {
  const auto it = templates().find(kind);
  if (it == templates().end()) {
    throw std::invalid_argument(
        "new-plugin: KIND is one of physics, terrain, gait, controller, "
        "analyser, not '" +
        kind + "'");
  }
  bool valid = !name.empty() && std::islower(static_cast<unsigned char>(name[0]));
  for (const char c : name) {
    valid = valid && (std::islower(static_cast<unsigned char>(c)) ||
                      std::isdigit(static_cast<unsigned char>(c)) || c == '_');
  }
  if (!valid) {
    throw std::invalid_argument("new-plugin: NAME '" + name +
                                "' must be lower case letters, digits and underscores, "
                                "starting with a letter (it becomes " +
                                kind + ".NAME and part of a C++ class and a CMake target)");
  }
  const fs::path root(folder);
  if (fs::exists(root) && !(fs::is_directory(root) && fs::is_empty(root))) {
    throw std::invalid_argument(folder +
                                ": exists and is not an empty folder; new-plugin writes "
                                "a new project: give another --out");
  }
  std::string class_name;
  bool upper = true;
  for (const char c : name) {
    if (c == '_') {
      upper = true;
    } else {
      class_name += upper ? static_cast<char>(std::toupper(static_cast<unsigned char>(c))) : c;
      upper = false;
    }
  }
  class_name += it->second.suffix;
  const std::map<std::string, std::string> values = {{"@NAME@", name},
                                                     {"@KIND@", kind},
                                                     {"@TYPE@", kind + "." + name},
                                                     {"@CLASS@", class_name},
                                                     {"@TARGET@", "gaitlab_" + kind + "_" + name}};
  fs::create_directories(root / "test");
  const std::string source = name + "_" + kind + ".cpp";
  const std::string test = "test/" + name + "_" + kind + "_test.cpp";
  write_file(root / "CMakeLists.txt", fill(kCMakeLists, values));
  write_file(root / source, fill(it->second.source, values));
  write_file(root / test, fill(it->second.test, values));
  return (root / "CMakeLists.txt").string() + "\n" + (root / source).string() + "\n" +
         (root / test).string();
}

}  // namespace gaitlab::cli
