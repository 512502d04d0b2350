// The pipeline config: every mistake at once with file:line:column, overrides, defaults.
#include "gaitlab/config/pipeline_config.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "gaitlab/plan/swing_profile.hpp"
#include "gaitlab/robot/dynamics.hpp"
#include "gaitlab/robot/kinematics.hpp"
#include "test_util.hpp"

namespace gaitlab {
namespace {
namespace fs = std::filesystem;

std::vector<std::string> folders() {
  return {GAITLAB_BUILD_PLUGIN_DIR};
}

// Writes a config into a fresh temporary folder that links robots/ to the real configs'
// robots, so `robot: robots/hexapod.yaml` resolves and nothing is left in the source tree.
struct TempConfig {
  explicit TempConfig(const std::string& text) {
    const std::string name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
    dir = std::filesystem::temp_directory_path() /
          ("gaitlab_config_test_" + std::to_string(::getpid()) + "_" + name);
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    std::filesystem::create_directory_symlink(test::source_path("configs/robots"), dir / "robots");
    path = (dir / "config.yaml").string();
    std::ofstream(path) << text;
  }
  ~TempConfig() { std::filesystem::remove_all(dir); }
  std::filesystem::path dir;
  std::string path;
};

std::vector<std::string> errors_of(const std::string& path, const std::vector<Override>& o = {}) {
  try {
    load_pipeline_config(path, o, folders());
  } catch (const InputError& e) {
    std::vector<std::string> out;
    for (const auto& d : e.diagnostics().items()) out.push_back(d.str());
    return out;
  }
  return {};
}

TEST(Config, ReportsEveryMistakeWithItsPlace) {
  TempConfig c(R"(robot: robots/hexapod.yaml
gait:
  type: gait.wave
  params:
    duty_factor: 1.4
    stride: 3
terrain:
  type: terrain.nope
task:
  duration: -1
  waypoints: [[0, 0], [2]]
outptu: {}
)");
  const auto errors = errors_of(c.path);
  const std::vector<std::string> expected = {
      c.path + ":5:18: gait.params.duty_factor: 1.4 is above the maximum 0.999",
      c.path +
          ":6:5: gait.params.stride: unknown parameter (known: cycle_time, duty_factor, "
          "step_height, stride_length, offsets)",
      c.path + ":8:9: terrain.type: no plugin offers type 'terrain.nope' (searched: " +
          std::filesystem::weakly_canonical(GAITLAB_BUILD_PLUGIN_DIR).string() +
          "; `gaitlab plugins` lists what is found)",
      c.path + ":10:13: task.duration: -1 is below the minimum 0.001",
      c.path + ":11:23: task.waypoints[1]: expected [x, y] in metres",
      c.path +
          ":12:1: outptu: unknown key (known: analysers, controller, filters, gait, "
          "output, physics, planner, plugin_paths, robot, task, terrain)",
  };
  EXPECT_EQ(errors, expected);
}

TEST(Config, FillsInEveryDefault) {
  TempConfig c("robot: robots/hexapod.yaml\ngait: {type: gait.tripod}\n");
  const PipelineConfig config = load_pipeline_config(c.path, {}, folders());
  EXPECT_DOUBLE_EQ(config.gait->params.real("duty_factor"), 0.5);
  EXPECT_DOUBLE_EQ(config.task.duration, 20.0);
  EXPECT_EQ(config.task.waypoints.size(), 2u);
  const YAML::Node r = config.resolved;
  EXPECT_EQ(r["gait"]["params"]["cycle_time"].as<double>(), 1.0);
  EXPECT_EQ(r["task"]["control_rate"].as<double>(), 1000.0);
  EXPECT_EQ(r["robot"].as<std::string>(), (c.dir / "robots/hexapod.yaml").string());
  // The resolved form is itself a valid config that resolves to the same thing.
  TempConfig again(to_yaml_text(r));
  EXPECT_EQ(to_yaml_text(load_pipeline_config(again.path, {}, folders()).resolved),
            to_yaml_text(r));
}

// A config held in memory (the Python package's dicts): relative paths from the base folder
// given, messages under the source name given, the resolved form that of the same file.
TEST(Config, AConfigInMemoryIsItsFileWithItsOwnBaseAndName) {
  const std::string text = "robot: robots/hexapod.yaml\ngait: {type: gait.tripod}\n";
  TempConfig c(text);
  const PipelineConfig from_text =
      load_pipeline_config_text(text, "<dict>", c.dir.string(), {}, folders());
  EXPECT_EQ(from_text.file, "<dict>");
  EXPECT_EQ(to_yaml_text(from_text.resolved),
            to_yaml_text(load_pipeline_config(c.path, {}, folders()).resolved));
  try {
    load_pipeline_config_text("robot: robots/hexapod.yaml\ngait: {type: gait.none}\n", "<dict>",
                              c.dir.string(), {}, folders());
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.diagnostics().str().rfind("<dict>:2:14: gait.type: no plugin offers type "
                                          "'gait.none'",
                                          0),
              0u)
        << e.diagnostics().str();
  }
  // Another base folder has no robots/: the relative robot is looked for there.
  const fs::path elsewhere = test::fresh_temp_folder("config_text_elsewhere");
  EXPECT_THROW(load_pipeline_config_text(text, "<dict>", elsewhere.string(), {}, folders()),
               InputError);
}

TEST(Config, OverridesAreValidatedAndNamedInErrors) {
  TempConfig c("robot: robots/hexapod.yaml\ngait: {type: gait.wave}\n");
  const PipelineConfig config = load_pipeline_config(
      c.path, {parse_override("gait.type=gait.ripple"), parse_override("task.seed=7")}, folders());
  EXPECT_EQ(config.gait->type, "gait.ripple");
  EXPECT_EQ(config.task.seed, 7u);
  EXPECT_EQ(errors_of(c.path, {parse_override("gait.params.duty_factor=1.4")}),
            std::vector<std::string>{"--set gait.params.duty_factor=1.4: gait.params.duty_factor: "
                                     "1.4 is above the maximum 0.999"});
  EXPECT_THROW(parse_override("no_equals_sign"), InputError);
}

// An index one past a list's end appends (gaitlab.run adds its analysers so); beyond, it is
// out of range.
TEST(Config, AnOverrideOnePastAListsEndAppends) {
  TempConfig c(
      "robot: robots/hexapod.yaml\ngait: {type: gait.wave}\nanalysers: [{type: "
      "analyser.trajectory}]\n");
  const PipelineConfig config = load_pipeline_config(
      c.path, {parse_override("analysers.1={type: analyser.slip}")}, folders());
  ASSERT_EQ(config.analysers.size(), 2u);
  EXPECT_EQ(config.analysers[1].type, "analyser.slip");
  EXPECT_EQ(errors_of(c.path, {parse_override("analysers.2={type: analyser.slip}")}),
            std::vector<std::string>{"--set: analysers.2: list index 2 is out of range"});
}

TEST(Config, RefusesAPluginOfTheWrongKind) {
  TempConfig c("robot: robots/hexapod.yaml\ngait: {type: terrain.flat}\n");
  const auto errors = errors_of(c.path);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_NE(errors[0].find(":2:14: gait.type: 'terrain.flat' is a terrain plugin"),
            std::string::npos)
      << errors[0];
}

TEST(Config, ReportsRobotFileErrorsInTheirOwnFile) {
  TempConfig c("robot: robots/missing.yaml\ngait: {type: gait.wave}\n");
  const auto errors = errors_of(c.path);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_NE(errors[0].find(":1:8: robot: robot file 'robots/missing.yaml' not found (searched: " +
                           c.dir.string()),
            std::string::npos)
      << errors[0];
}

// A config copied out of the repository finds an installed robot by name: beside the config
// first, then GAITLAB_ROBOT_PATH, then the robots installed beside the core library (the
// build tree's share/gaitlab/robots here).
TEST(Config, ARobotIsFoundByNameInTheRobotSearchPath) {
  TempConfig c("robot: quadruped.urdf\ngait: {type: gait.trot}\n");
  ::unsetenv("GAITLAB_ROBOT_PATH");
  const auto installed = load_pipeline_config(c.path, {}, folders());
  EXPECT_EQ(fs::canonical(installed.robot_file),
            fs::canonical(test::source_path("configs/robots/quadruped.urdf")));
  // GAITLAB_ROBOT_PATH comes before the installed robots.
  const fs::path mine = c.dir / "my_robots";
  fs::create_directories(mine);
  fs::copy_file(test::source_path("configs/robots/quadruped.urdf"), mine / "quadruped.urdf");
  ::setenv("GAITLAB_ROBOT_PATH", ("/nonexistent:" + mine.string()).c_str(), 1);
  const auto from_path = load_pipeline_config(c.path, {}, folders());
  ::unsetenv("GAITLAB_ROBOT_PATH");
  EXPECT_EQ(from_path.robot_file, (mine / "quadruped.urdf").string());
}

// A gait's timing and step as the config fits them to a robot (docs/robots.md, "Stance and
// stride"), the robot's step room they are fitted to, and the fastest joint rate the swing asks
// for as a share of that joint's speed (swing_speed_ratio).
struct GaitTiming {
  double cycle, duty, stride, step_height, room, speed_ratio;
};
GaitTiming fitted_timing(const std::string& robot, const std::string& gait) {
  TempConfig c("robot: " + robot + "\ngait: " + gait + "\n");
  const PipelineConfig config = load_pipeline_config(c.path, {}, folders());
  const Params& p = config.gait->params;
  GaitTiming t{p.real("cycle_time"),  p.real("duty_factor"),           p.real("stride_length"),
               p.real("step_height"), config.robot_model->step_room(), 0};
  t.speed_ratio =
      swing_speed_ratio(*config.robot_model, t.stride, t.step_height, (1 - t.duty) * t.cycle);
  return t;
}

// Where the config leaves a gait's cycle to its default, a gait that carries the body on fewer
// than three feet (the trot: a diagonal pair for the whole of each swing) spends at most
// acosh(1.5) sqrt(z / g) on them, z the standing centre of mass's height, and its stride
// shortens with the cycle; the crawl (gait.wave on four legs, three feet down throughout)
// and a cycle or stride the config gives keep theirs.
TEST(Config, AGaitOnALineOfFeetIsTimedByTheBodysFall) {
  const auto timing_of = [](const std::string& gait) {
    return fitted_timing("robots/quadruped.urdf", gait);
  };
  TempConfig c("robot: robots/quadruped.urdf\n");
  const PipelineConfig config = load_pipeline_config(c.path, {}, folders());
  const RobotModel& robot = *config.robot_model;
  const double z = stance_body_height(robot) + robot_centre_of_mass(robot, Eigen::Vector3d::Zero(),
                                                                    Eigen::Matrix3d::Identity(),
                                                                    robot.standing_q())
                                                   .z();
  const double fall = std::sqrt(z / kStandardGravity);
  // A pair carries the body for the whole of the other pair's swing, (1 - duty) of the cycle;
  // never longer than the gait's own 0.8 s. Its stride, 0.12 m, fits this robot's step room.
  for (const double duty : {0.5, 0.6, 0.75}) {
    const GaitTiming t =
        timing_of("{type: gait.trot, params: {duty_factor: " + std::to_string(duty) + "}}");
    EXPECT_NEAR(t.cycle, std::min(0.8, std::acosh(1.5) * fall / (1 - t.duty)), 3e-3 * t.cycle)
        << "duty " << duty;
    EXPECT_DOUBLE_EQ(t.stride, 0.12 * t.cycle / 0.8) << "duty " << duty;
  }
  const GaitTiming given_cycle = timing_of("{type: gait.trot, params: {cycle_time: 1.1}}");
  EXPECT_DOUBLE_EQ(given_cycle.cycle, 1.1);
  EXPECT_DOUBLE_EQ(given_cycle.stride, 0.12);
  const GaitTiming given_stride = timing_of("{type: gait.trot, params: {stride_length: 0.1}}");
  EXPECT_LT(given_stride.cycle, 0.8);
  EXPECT_DOUBLE_EQ(given_stride.stride, 0.1);
  EXPECT_DOUBLE_EQ(timing_of("{type: gait.wave}").cycle, 2.4);  // the crawl: its default
}

// A gait whose pattern keeps a support polygon is bounded by the legs alone: where the config
// leaves both its stride and its cycle, a robot with room for more than the default stride takes
// 1.5 x its step room, in a cycle grown as the square root of the stride's growth (the swing
// foot's acceleration, stride / cycle^2, the default's); a stride or cycle the config gives
// keeps the stride within the default.
TEST(Config, AGaitOnThreeFeetTakesTheStrideItsLegsAllow) {
  const auto timing_of = [](const std::string& gait) {
    return fitted_timing("robots/zoo_octopod.urdf", gait);
  };
  const GaitTiming wave = timing_of("{type: gait.wave}");
  ASSERT_GT(1.5 * wave.room, 0.06);  // more room than gait.wave's default stride
  EXPECT_DOUBLE_EQ(wave.stride, 1.5 * wave.room);
  EXPECT_NEAR(wave.stride / (wave.cycle * wave.cycle), 0.06 / (2.4 * 2.4), 1e-12);
  const GaitTiming ripple = timing_of("{type: gait.ripple}");
  EXPECT_DOUBLE_EQ(ripple.stride, 1.5 * ripple.room);
  EXPECT_NEAR(ripple.cycle, 1.2 * std::sqrt(ripple.stride / 0.06), 1e-12);
  const GaitTiming given_cycle = timing_of("{type: gait.wave, params: {cycle_time: 3}}");
  EXPECT_DOUBLE_EQ(given_cycle.cycle, 3.0);
  EXPECT_DOUBLE_EQ(given_cycle.stride, 0.06);
  const GaitTiming given_stride = timing_of("{type: gait.wave, params: {stride_length: 0.1}}");
  EXPECT_DOUBLE_EQ(given_stride.cycle, 2.4);
  EXPECT_DOUBLE_EQ(given_stride.stride, 0.1);
}

// The swing within the joints' speeds: with the sample quadruped's joints slowed to 1.5 rad/s
// (the URDF's 12), the crawl keeps its step and takes a longer cycle, the trot (its cycle
// bound by its fall) keeps its cycle and takes a shorter step, and either way the swing asks
// no joint for more than its speed (to the 2 % the fit's two passes leave of the rates'
// non-linearity in the step); at the URDF's own speeds neither is touched.
TEST(Config, ASwingAsksNoJointPastItsSpeed) {
  const auto fitted = [](const std::string& speed, const std::string& gait) {
    return fitted_timing(
        "{urdf: robots/quadruped.urdf, joint_defaults: {max_speed: " + speed + "}}",
        "{type: " + gait + "}");
  };
  for (const std::string gait : {"gait.wave", "gait.trot"}) {
    const GaitTiming own = fitted("12", gait);
    const GaitTiming slow = fitted("1.5", gait);
    EXPECT_LE(own.speed_ratio, 1.0) << gait;
    EXPECT_GT(own.speed_ratio * 12 / 1.5, 1.5) << gait << ": 1.5 rad/s is too slow for its swing";
    EXPECT_LE(slow.speed_ratio, 1.02) << gait;
    EXPECT_GT(slow.speed_ratio, 0.9) << gait << ": slowed no more than its joints need";
    if (gait == "gait.wave") {
      EXPECT_GT(slow.cycle, own.cycle);
      EXPECT_DOUBLE_EQ(slow.stride, own.stride);
      EXPECT_DOUBLE_EQ(slow.step_height, own.step_height);
    } else {
      EXPECT_DOUBLE_EQ(slow.cycle, own.cycle);
      EXPECT_LT(slow.stride, own.stride);
      EXPECT_NEAR(slow.step_height / own.step_height, slow.stride / own.stride, 1e-12);
    }
  }
}

// A swing the legs cannot reach throughout (a 0.5 m lift on a robot standing 0.4 m high) is
// timed by the rates of the clamped postures the planner will command there, not left untimed:
// the crawl's cycle still grows until they are within the joints' speed.
TEST(Config, ASwingOutOfReachIsStillTimedByItsJoints) {
  const std::string robot = "{urdf: robots/quadruped.urdf, joint_defaults: {max_speed: 1.5}}";
  const GaitTiming t = fitted_timing(robot, "{type: gait.wave, params: {step_height: 0.5}}");
  EXPECT_EQ(t.step_height, 0.5);  // the config's own
  EXPECT_GT(t.cycle, 2.4);        // gait.wave's default cycle, lengthened
  EXPECT_LE(t.speed_ratio, 1.02);
  EXPECT_GT(t.speed_ratio, 0.9);
}

// A build without the Python package says so for a `python:` type, at its place (with it,
// tests/python/test_plugins.py runs them).
TEST(Config, APythonTypeWithoutThePythonPackageSaysSo) {
  if (GAITLAB_HAS_PYTHON) GTEST_SKIP() << "this build has the Python package";
  TempConfig c("robot: robots/hexapod.yaml\ngait: {type: python:my_gaits.Crawl}\n");
  const auto errors = errors_of(c.path);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_NE(errors[0].find(":2:14: gait.type: this gaitlab was built without its Python package"),
            std::string::npos)
      << errors[0];
}

// Every pipeline config the repository ships validates (the README's overview among them).
TEST(Config, EveryShippedConfigValidates) {
  int found = 0, checked = 0;
  for (const char* folder : {"configs", "configs/examples", "configs/seed"}) {
    for (const auto& entry : fs::directory_iterator(test::source_path(folder))) {
      if (entry.path().extension() != ".yaml") continue;
      ++found;
      if (!test::needs_only_built_plugins(entry.path().string())) continue;
      EXPECT_NO_THROW(load_pipeline_config(entry.path().string(), {}, folders())) << entry.path();
      ++checked;
    }
  }
  EXPECT_GE(found, 13);
  if (checked < found)
    GTEST_SKIP() << found - checked << " of " << found << " need plugins not built";
}

TEST(Config, MalformedYamlGetsLineAndColumn) {
  TempConfig c("robot: robots/hexapod.yaml\ngait: {type: gait.wave\n");
  const auto errors = errors_of(c.path);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0].rfind(c.path + ":3:1: YAML syntax error", 0), 0u) << errors[0];
}

TEST(Config, WrongTypesAreNamed) {
  TempConfig c(R"(robot: robots/hexapod.yaml
gait: {type: gait.wave, params: {cycle_time: fast, offsets: 3}}
task: {seed: 1.5}
analysers: {type: x}
plugin_paths: [does/not/exist]
)");
  const auto errors = errors_of(c.path);
  ASSERT_EQ(errors.size(), 5u);
  EXPECT_NE(errors[0].find(":2:46: gait.params.cycle_time: expected a number"), std::string::npos)
      << errors[0];
  EXPECT_NE(errors[1].find(":2:61: gait.params.offsets: expected a list of numbers"),
            std::string::npos)
      << errors[1];
  EXPECT_NE(errors[2].find(":3:14: task.seed: expected a whole number"), std::string::npos)
      << errors[2];
  EXPECT_NE(errors[3].find(":4:12: analysers: expected a list"), std::string::npos) << errors[3];
  EXPECT_NE(errors[4].find(":5:16: plugin_paths[0]: folder not found"), std::string::npos)
      << errors[4];
}

}  // namespace
}  // namespace gaitlab
