// How a run ends, each ending made to happen for real: a signal (SIGINT, SIGTERM, SIGHUP) to
// `gaitlab run`, a fall, a walk off the terrain, a waypoint off it refused at its line; the
// summary's status never contradicting its fall, arrival or simulated time; the time column
// exact decimals.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "file_checks.hpp"
#include "gaitlab/config/pipeline_config.hpp"
#include "gaitlab/pipeline/fall.hpp"
#include "gaitlab/pipeline/run.hpp"
#include "gaitlab/plugin/loader.hpp"
#include "summary_checks.hpp"
#include "test_util.hpp"

namespace gaitlab {
namespace {

namespace fs = std::filesystem;

const std::string kDefault = test::source_path("configs/default.yaml");

// Every summary read here is checked for contradictions (summary_checks.hpp).
nlohmann::json summary_of(const fs::path& folder) {
  return test::read_summary(folder);
}

std::size_t rows_of(const fs::path& csv) {
  std::ifstream in(csv);
  std::size_t lines = 0;
  for (std::string line; std::getline(in, line);) ++lines;
  return lines - 1;  // the header
}

// SIGINT, SIGTERM and SIGHUP stop the run at its next step: the time series, events and
// summary are written (status interrupted, the time reached), every file whole, and the
// process exits 128 + the signal, as a shell expects.
TEST(RunEnding, ASignalStopsTheRunAndItsRecordIsKept) {
  GAITLAB_SKIP_UNLESS_BUILT(GAITLAB_WITH_ODE);
  const fs::path base = test::fresh_temp_folder("ending_signal");
  for (const int signal : {SIGINT, SIGTERM, SIGHUP}) {
    const fs::path out = base / std::to_string(signal);
    const pid_t pid = test::start_in_own_group(
        {"run", kDefault, "--set", "gait.type=gait.wave", "--set", "task.duration=600", "--set",
         "task.waypoints=[[0, 0], [4, 0]]", "--out", out.string(), "--no-plots", "--no-replay"});
    // The resolved config is written once the run is built and its handlers are in place.
    int status = 0;
    std::error_code ec;
    while (!fs::exists(out / "config.resolved.yaml", ec) && waitpid(pid, &status, WNOHANG) == 0)
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    ::kill(pid, signal);
    waitpid(pid, &status, 0);
    ASSERT_TRUE(WIFEXITED(status)) << "killed by the signal instead of stopping";
    EXPECT_EQ(WEXITSTATUS(status), 128 + signal);
    test::expect_only_complete_files(out);
    const auto s = summary_of(out);
    EXPECT_EQ(s["run"]["status"], "interrupted");
    const double reached = s["run"]["sim_time"];
    EXPECT_GT(reached, 0.0);
    EXPECT_LT(reached, 600.0);
    // Every recorded row is there: one every 20 steps of 1 ms before the step the signal
    // stopped at (that step was sensed, not recorded).
    const auto stopped_at = static_cast<std::size_t>(std::lround(reached * 1000));
    EXPECT_EQ(rows_of(out / "timeseries.csv"), (stopped_at + 19) / 20);
    EXPECT_NE(test::read_file(out / "events.csv").find(",interrupted,"), std::string::npos);
  }
}

PipelineConfig default_config(const std::vector<Override>& overrides) {
  return load_pipeline_config(kDefault, overrides, default_plugin_folders());
}

// A walk off the ground's grid ends there, as left_terrain with the position, not as a
// divergence 10 km down (the config's own check refuses such a waypoint; the run's holds
// for one that gets past it, here set after validation).
TEST(RunEnding, LeavingTheTerrainEndsTheRun) {
  GAITLAB_SKIP_UNLESS_BUILT(GAITLAB_WITH_ODE);
  const fs::path out = test::fresh_temp_folder("ending_left");
  PipelineConfig config = default_config({{"task.duration", "120"}});
  config.task.waypoints = {{0, 0}, {30, 0}};
  const RunResult r = run_pipeline(config, {(out / "run").string(), {}});
  EXPECT_TRUE(r.completed) << r.error;  // no error: the robot, not the run, failed
  EXPECT_EQ(r.status, "left_terrain");
  const auto s = summary_of(out / "run");
  EXPECT_NE(s["run"]["status_detail"].get<std::string>().find("left the terrain at (5.000"),
            std::string::npos)
      << s["run"];
  EXPECT_LT(s["analyser.trajectory"]["distance_travelled"].get<double>(), 6.0);
}

// A waypoint off the terrain (less the robot's footprint) is refused at its line and column.
TEST(RunEnding, AWaypointOffTheTerrainIsRefusedAtItsPlace) {
  GAITLAB_SKIP_UNLESS_BUILT(GAITLAB_WITH_ODE);
  const fs::path dir = test::fresh_temp_folder("ending_waypoint");
  const fs::path config = dir / "c.yaml";
  std::ofstream(config) << "robot: " << test::source_path("configs/robots/hexapod.yaml") << "\n"
                        << "terrain: {type: terrain.flat, params: {size: 4}}\n"
                        << "physics: {type: physics.ode}\n"
                        << "gait: {type: gait.ripple}\n"
                        << "task:\n  waypoints: [[0, 0],\n              [1.9, 0]]\n";
  std::string out;
  EXPECT_EQ(test::run_cli("validate " + config.string(), &out), 2) << out;
  EXPECT_NE(out.find("c.yaml:7:15: task.waypoints[1]: (1.9, 0) is off the terrain terrain.flat"),
            std::string::npos)
      << out;
  // Inside it, the same walk arrives.
  EXPECT_EQ(test::run_cli("validate " + config.string() + " --set 'task.waypoints=[[0,0],[1.5,0]]'",
                          &out),
            0)
      << out;
}

// A robot whose servos cannot hold it falls: the fall ends the run once it has held for the
// settling time, and nothing after it is walked; with on_fall: continue the run goes on, and
// still ends as fell, not as arrived.
TEST(RunEnding, AFallEndsTheRunUnlessToldToContinue) {
  GAITLAB_SKIP_UNLESS_BUILT(GAITLAB_WITH_ODE);
  const fs::path out = test::fresh_temp_folder("ending_fall");
  const std::vector<Override> weak = {{"physics.params", "{servo_kp: 0.05, servo_kd: 0.001}"},
                                      {"task.duration", "8"}};
  const RunResult stopped = run_pipeline(default_config(weak), {(out / "stop").string(), {}});
  EXPECT_EQ(stopped.status, "fell") << stopped.status_detail;
  const auto s = summary_of(out / "stop");
  EXPECT_TRUE(s["run"]["fell"].get<bool>());
  // Ended 0.25 s after the fall's first step, long before the duration.
  EXPECT_NEAR(s["run"]["sim_time"].get<double>() - s["run"]["status_time"].get<double>(), 0.25,
              1e-9);
  EXPECT_LT(s["run"]["sim_time"].get<double>(), 4.0);

  std::vector<Override> go_on = weak;
  go_on.push_back({"task.on_fall", "continue"});
  const RunResult continued =
      run_pipeline(default_config(go_on), {(out / "continue").string(), {}});
  EXPECT_EQ(continued.status, "fell");
  const auto c = summary_of(out / "continue");
  EXPECT_DOUBLE_EQ(c["run"]["sim_time"].get<double>(), 8.0);
}

// A robot driven off a cliff in a height map (the ground drops 0.6 m at x = 0.8 m) falls, and
// the fall ends the run there: fell, not arrived, 0.25 s after the fall's first step and
// before the duration. (How long the hexapod teeters at the edge before it goes over is the
// physics': in ODE it fell at 46 s of the 60 with the actuators' speed line, at 14 s with the
// hexapod's max_speed raised to 1e6 rad/s.)
TEST(RunEnding, ARobotDrivenOffACliffFalls) {
  GAITLAB_SKIP_UNLESS_BUILT(GAITLAB_WITH_ODE);
  const fs::path dir = test::fresh_temp_folder("ending_cliff");
  test::write_drop_heightmap(dir / "cliff.asc", 140, 0.6);  // from x = 0.8 m
  std::ofstream(dir / "cliff.yaml")
      << "robot: " << test::source_path("configs/robots/hexapod.yaml") << "\n"
      << "terrain: {type: terrain.heightmap, params: {file: " << (dir / "cliff.asc").string()
      << "}}\nphysics: {type: physics.ode}\ngait: {type: gait.ripple}\n"
      << "analysers: [{type: analyser.trajectory}]\n"
      << "task: {waypoints: [[0, 0], [1.5, 0]], duration: 60}\n";
  const PipelineConfig config =
      load_pipeline_config((dir / "cliff.yaml").string(), {}, default_plugin_folders());
  const RunResult r = run_pipeline(config, {(dir / "run").string(), {}});
  EXPECT_EQ(r.status, "fell") << r.status_detail;
  const auto s = summary_of(dir / "run");
  EXPECT_TRUE(s["run"]["fell"].get<bool>());
  EXPECT_NEAR(s["run"]["sim_time"].get<double>() - s["run"]["status_time"].get<double>(), 0.25,
              1e-9);
  EXPECT_LT(s["run"]["sim_time"].get<double>(), 60.0);
  EXPECT_GT(s["run"]["status_time"].get<double>(), 5.0);  // it walked to the edge first
}

// Deeper than any contact allows: a body sunk 10 cm into the ground, or a foot; off the
// terrain's grid, where the ground is not known, not sunk but off the terrain.
TEST(RunEnding, TheGroundCheckSeesSinkingAndLeavingTheTerrain) {
  const RobotModel& robot = test::reference_hexapod();
  const Heightfield ground = Heightfield::flat(4.0, 0.05, 0.0, 1.0);
  FallCheck check(robot, ground);
  const auto sunk = [](const std::optional<GroundReport>& g) {
    return g.has_value() && g->kind == GroundReport::Kind::Sank;
  };
  RobotState s(robot);
  s.q = robot.standing_q();
  s.body.position = {0, 0, 0.12};
  EXPECT_FALSE(sunk(check.check(s)));
  s.body.position.z() = -0.1;
  const auto body = check.check(s);
  ASSERT_TRUE(sunk(body));
  EXPECT_NE(body->what.find("the body sank"), std::string::npos) << body->what;
  // Legs stretched straight down far below a body still above the ground: the feet sink.
  s.body.position.z() = 0.12;
  s.q.setZero();
  for (const LegModel& leg : robot.legs()) s.q[leg.first_joint + 1] = -1.4;
  const auto foot = check.check(s);
  ASSERT_TRUE(sunk(foot));
  EXPECT_NE(foot->what.find("foot"), std::string::npos) << foot->what;
  s.q = robot.standing_q();
  s.body.position = {2.5, 0, -0.5};
  const auto off = check.check(s);
  ASSERT_TRUE(off.has_value());
  EXPECT_EQ(off->kind, GroundReport::Kind::LeftTerrain);
  EXPECT_EQ(off->where, s.body.position);
}

// Times are the step over the rate: row 36 of the default walk at 50 Hz is 0.7 s, not
// 0.7000000000000001.
TEST(RunEnding, TimesAreTheStepOverTheRate) {
  GAITLAB_SKIP_UNLESS_BUILT(GAITLAB_WITH_ODE);
  const fs::path out = test::fresh_temp_folder("ending_times");
  const RunResult r =
      run_pipeline(default_config({{"task.duration", "1"}}), {(out / "r").string(), {}});
  ASSERT_TRUE(r.completed) << r.error;
  std::ifstream in(out / "r" / "timeseries.csv");
  std::string line;
  for (int i = 0; i <= 36; ++i) std::getline(in, line);
  EXPECT_EQ(line.substr(0, line.find(',')), "0.7");
  summary_of(out / "r");  // its ending checked
}

}  // namespace
}  // namespace gaitlab
