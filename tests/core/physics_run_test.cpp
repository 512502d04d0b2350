// Simulated runs end to end: one line switches the backend, the sensor streams are recorded,
// a run is reproducible, a diverging simulation stops cleanly, and a backend lacking a
// capability the config needs is refused before anything runs.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <yaml-cpp/yaml.h>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "gaitlab/robot/dynamics.hpp"
#include "gaitlab/robot/robot_model.hpp"
#include "summary_checks.hpp"
#include "test_util.hpp"

namespace gaitlab {
namespace {

namespace fs = std::filesystem;

using test::run_cli;

std::string read(const fs::path& p) {
  return test::read_file(p);
}

// A scratch folder per test, removed at the end.
struct Scratch {
  Scratch() {
    dir = fs::temp_directory_path() /
          ("gaitlab_physics_run_" + std::to_string(::getpid()) + "_" +
           ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  ~Scratch() { fs::remove_all(dir); }
  fs::path dir;
};

const std::string kStand = test::source_path("configs/examples/stand_ode.yaml");

// The last row of a time series as name -> value.
TEST(PhysicsRun, OneLineSwitchesTheBackendAndEveryStreamIsRecorded) {
  if (test::built_backends().empty()) GTEST_SKIP() << "no physics backend is built";
  Scratch s;
  for (const char* backend : test::built_backends()) {
    const fs::path out = s.dir / backend;
    std::string log;
    ASSERT_EQ(run_cli("run " + kStand + " --set physics.type=" + backend +
                          " --set task.duration=1.5 --out " + out.string(),
                      &log),
              0)
        << log;
    const auto summary = test::read_summary(out);
    EXPECT_EQ(summary["run"]["backend"], backend);
    EXPECT_EQ(summary["run"]["completed"], true);
    EXPECT_EQ(summary["plugins"]["physics"]["type"], backend);
    const std::string csv = read(out / "timeseries.csv");
    EXPECT_EQ(csv.find("nan"), std::string::npos);
    const auto rows = test::csv_rows(csv);
    ASSERT_FALSE(rows.empty()) << backend;
    const auto& row = rows.back();
    double normal = 0;
    for (const char* leg : {"L1", "L2", "L3", "R1", "R2", "R3"}) {
      normal += row.at(std::string(leg) + "_normal_force[N]");
      EXPECT_EQ(row.at(std::string(leg) + "_contact[bool]"), 1.0) << backend << " " << leg;
      EXPECT_TRUE(row.count(std::string(leg) + "_femur_torque[N m]")) << backend;
      EXPECT_TRUE(row.count(std::string(leg) + "_slip_speed[m/s]")) << backend;
    }
    // One instant of a standing robot: its weight, within the settling noise.
    const double weight =
        load_robot_file(test::source_path("configs/robots/hexapod.yaml")).total_mass() *
        kStandardGravity;
    EXPECT_NEAR(normal, weight, 0.05 * weight) << backend;
    EXPECT_NEAR(row.at("roll[rad]"), 0.0, 1e-3) << backend;
  }
}

// The sample quadruped's gains are derived (bounded by the step and by its peak torque at
// 0.1 rad), so by stiffness alone its stance gives under the load; with the planned torques
// fed forward (controller.joint_servo's feed_load: auto) each joint stands on its target.
TEST(PhysicsRun, TheLoadFedForwardHoldsAStandingRobotOnItsTargets) {
  if (test::built_backends().empty()) GTEST_SKIP() << "no physics backend is built";
  Scratch s;
  const auto largest_error = [&](const std::string& backend, const std::string& feed_load) {
    const fs::path config = s.dir / (backend + feed_load + ".yaml");
    std::ofstream(config) << "robot: " << test::source_path("configs/robots/quadruped.urdf")
                          << "\nterrain: {type: terrain.flat}\nphysics: {type: " << backend
                          << "}\ncontroller: {type: controller.joint_servo, params: {feed_load: "
                          << feed_load << "}}\ntask: {duration: 1.5, seed: 1}\n";
    const fs::path out = s.dir / (backend + feed_load);
    std::string log;
    EXPECT_EQ(
        run_cli("run " + config.string() + " --no-plots --no-replay --out " + out.string(), &log),
        0)
        << log;
    const auto rows = test::csv_rows(read(out / "timeseries.csv"));
    double largest = 0;
    if (rows.empty()) return largest;
    for (const auto& [name, desired] : rows.back()) {
      const std::size_t at = name.find("_q_desired[rad]");
      if (at == std::string::npos) continue;
      largest =
          std::max(largest, std::abs(rows.back().at(name.substr(0, at) + "_q[rad]") - desired));
    }
    return largest;
  };
  for (const char* backend : test::built_backends()) {
    const double held = largest_error(backend, "auto"), given = largest_error(backend, "off");
    EXPECT_GT(given, 0.005) << backend << ": without the load fed forward the stance gives";
    EXPECT_LT(held, 0.05 * given) << backend;
  }
}

TEST(PhysicsRun, TheSameConfigAndSeedGiveTheSameBytes) {
  if (test::built_backends().empty()) GTEST_SKIP() << "no physics backend is built";
  Scratch s;
  for (const char* backend : test::built_backends()) {
    const std::string args =
        "run " + kStand + " --set physics.type=" + backend + " --set task.duration=0.5 --out ";
    const fs::path a = s.dir / backend / "a", b = s.dir / backend / "b";
    ASSERT_EQ(run_cli(args + a.string()), 0);
    ASSERT_EQ(run_cli(args + b.string()), 0);
    EXPECT_EQ(read(a / "timeseries.csv"), read(b / "timeseries.csv")) << backend;
    EXPECT_EQ(read(a / "config.resolved.yaml"), read(b / "config.resolved.yaml"));
  }
}

// Each backend's divergence: found by gaitlab's check on the sensed state (ODE, Bullet) or by
// the engine's own (MuJoCo's bad accelerations, DivergenceError), the run stops the same way.
void expect_divergence_stops_the_run(const std::string& backend) {
  SCOPED_TRACE(backend);
  Scratch s;
  // Unlimited actuators (torque and speed: a speed limit alone keeps it bounded) and an
  // absurd servo gain at a coarse step: the explicit PD blows up.
  std::string robot = read(test::source_path("configs/robots/hexapod.yaml"));
  for (std::size_t at = robot.find("max_torque: 4.0"); at != std::string::npos;
       at = robot.find("max_torque: 4.0")) {
    robot.replace(at, 15, "max_torque: 1e12");
  }
  for (std::size_t at = robot.find("max_speed: 6.0"); at != std::string::npos;
       at = robot.find("max_speed: 6.0")) {
    robot.replace(at, 14, "max_speed: 1e12");
  }
  std::ofstream(s.dir / "unlimited.yaml") << robot;
  std::ofstream(s.dir / "unstable.yaml") << "robot: unlimited.yaml\n"
                                         << "physics: {type: " << backend
                                         << ", params: {servo_kp: 100000, timestep: 0.01}}\n"
                                            "task: {duration: 5, control_rate: 100}\n";
  std::string log;
  EXPECT_EQ(
      run_cli("run " + (s.dir / "unstable.yaml").string() + " --out " + (s.dir / "run").string(),
              &log),
      1);
  EXPECT_NE(log.find("the simulation diverged at step "), std::string::npos) << log;
  const auto summary = test::read_summary(s.dir / "run");
  EXPECT_EQ(summary["run"]["completed"], false);
  const std::string error = summary["run"]["error"];
  EXPECT_NE(error.find("(t = "), std::string::npos) << error;
  EXPECT_LT(summary["run"]["sim_time"].get<double>(), 5.0);
  const std::string csv = read(s.dir / "run" / "timeseries.csv");
  EXPECT_EQ(csv.find("nan"), std::string::npos);
  EXPECT_EQ(csv.find("inf"), std::string::npos);
  // The rows before the divergence are kept, whole and finite, up to the last recorded
  // moment before it: the last row's time is within one record interval of where it stopped.
  std::istringstream lines(csv);
  std::string header, line;
  std::getline(lines, header);
  const auto fields = std::count(header.begin(), header.end(), ',') + 1;
  int rows = 0;
  double last_time = -1;
  while (std::getline(lines, line)) {
    ASSERT_EQ(std::count(line.begin(), line.end(), ',') + 1, fields) << "row " << rows;
    std::istringstream cells(line);
    std::string cell;
    for (int k = 0; std::getline(cells, cell, ','); ++k) {
      const double v = std::stod(cell);
      ASSERT_TRUE(std::isfinite(v)) << "row " << rows << " column " << k;
      if (k == 0) last_time = v;
    }
    ++rows;
  }
  const double stopped = summary["run"]["sim_time"].get<double>();
  const double interval =
      1.0 /
      YAML::LoadFile((s.dir / "run" / "config.resolved.yaml").string())["output"]["record_rate"]
          .as<double>();
  EXPECT_GE(rows, 2) << "the rows before the divergence are kept";
  EXPECT_LE(last_time, stopped + 1e-9);
  const double timestep = summary["run"]["timestep"].get<double>();
  EXPECT_GT(last_time, stopped - interval - timestep - 1e-9) << "stopped at " << stopped;
  EXPECT_NE(read(s.dir / "run" / "events.csv").find("divergence"), std::string::npos);
}

// ODE and MuJoCo blow up on this config (MuJoCo: "body velocity.z = -39619" at step 3);
// Bullet's Featherstone stays bounded on it to the end, and its divergence is the
// conformance suite's.
TEST(PhysicsRun, ADivergingRunStopsWithTheStepTimeAndQuantityAndKeepsItsRecord) {
  GAITLAB_SKIP_UNLESS_BUILT(GAITLAB_WITH_ODE || GAITLAB_WITH_MUJOCO);
  if (GAITLAB_WITH_ODE) expect_divergence_stops_the_run("physics.ode");
  if (GAITLAB_WITH_MUJOCO) expect_divergence_stops_the_run("physics.mujoco");
}

TEST(PhysicsRun, ABackendWithoutACapabilityTheConfigNeedsIsRefused) {
  Scratch s;
  std::ofstream(s.dir / "limited.yaml")
      << "robot: " << test::source_path("configs/robots/hexapod.yaml") << "\n"
      << "plugin_paths: [" << GAITLAB_FIXTURE_DIR << "/limited]\n"
      << "physics: {type: physics.limited}\n";
  std::string log;
  EXPECT_EQ(run_cli("validate " + (s.dir / "limited.yaml").string(), &log), 2);
  EXPECT_NE(
      log.find(
          ":3:17: physics.type: physics.limited lacks the capability 'position_servo' this config "
          "needs (no controller: the joints follow the plan by position servo)"),
      std::string::npos)
      << log;
}

}  // namespace
}  // namespace gaitlab
