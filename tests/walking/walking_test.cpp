// The walking issue's outcomes, on the full 2 m runs of the seed configs (Release only:
// labelled no_asan, a minute of simulated walking per case):
//  - flat ground: every gait on the three engines, under both controllers (every pair of
//    engine, gait and controller), arrives within 0.10 m of the goal without falling, its
//    lateral deviation bounded;
//  - rough terrain (test 3): wave and ripple on the three engines, map known or found by
//    touchdown detection (every pair of engine, gait and terrain knowledge), arrive without
//    falling;
//  - ripple is faster than wave;
//  - robots from URDF: the sample quadruped crawls (gait.wave on four legs) and trots 2 m,
//    flat and on the chapter's rough terrain, on the three engines; the hexapod with legs along
//    +-y walks 2 m with ripple; the reference hexapod from its URDF walks as from its YAML.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>
#include <string>

#include "../core/summary_checks.hpp"
#include "../core/test_util.hpp"
#include "gaitlab/config/pipeline_config.hpp"
#include "gaitlab/pipeline/run.hpp"
#include "gaitlab/plugin/loader.hpp"

namespace gaitlab {
namespace {

namespace fs = std::filesystem;

using Rows = std::vector<std::map<std::string, double>>;

// Runs `config` with `sets` and returns its summary; `rows`, when given, receives every row of
// timeseries.csv by column name.
nlohmann::json walk(const std::string& config, const std::vector<std::string>& sets,
                    Rows* rows = nullptr) {
  std::vector<Override> overrides;
  for (const std::string& s : sets) overrides.push_back(parse_override(s));
  const PipelineConfig c = load_pipeline_config(std::string(GAITLAB_SOURCE_DIR) + "/" + config,
                                                overrides, default_plugin_folders());
  std::string name = config;
  for (const std::string& s : sets) name += "_" + s;
  for (char& ch : name)
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  const fs::path out = fs::temp_directory_path() / ("gaitlab_walk_" + name);
  fs::remove_all(out);
  const RunResult r = run_pipeline(c, {out.string(), {}});
  EXPECT_TRUE(r.completed) << r.error;
  std::ifstream in(out / "summary.json");
  std::stringstream text;
  text << in.rdbuf();
  if (rows != nullptr) *rows = test::csv_rows(test::read_file(out / "timeseries.csv"));
  fs::remove_all(out);
  const nlohmann::json summary = nlohmann::json::parse(text.str());
  test::expect_consistent_ending(summary);  // every walk's summary, whatever the test asks
  return summary;
}

struct FlatCase {
  std::string backend, gait, controller;
};
void PrintTo(const FlatCase& c, std::ostream* os) {
  *os << c.backend << " " << c.gait << " " << c.controller;
}

class FlatWalk : public ::testing::TestWithParam<FlatCase> {};

TEST_P(FlatWalk, ArrivesWithin10cmOf2mWithoutFalling) {
  const FlatCase& p = GetParam();
  const std::string config = p.controller == "computed_torque"
                                 ? "configs/seed/test2_flat_torque.yaml"
                                 : "configs/seed/test1_flat_motion.yaml";
  const auto s = walk(config, {"physics.type=physics." + p.backend, "gait.type=gait." + p.gait,
                               "task.duration=" + std::string(p.gait == "wave" ? "75" : "35")});
  const auto& t = s["analyser.trajectory"];
  EXPECT_FALSE(s["run"]["fell"].get<bool>());
  EXPECT_TRUE(t["arrived"].get<bool>()) << t.dump();
  EXPECT_LT(t["distance_to_goal"].get<double>(), 0.10) << t.dump();
  EXPECT_LT(t["max_lateral_deviation"].get<double>(), 0.05) << t.dump();
  EXPECT_GT(t["distance_travelled"].get<double>(), 1.85) << t.dump();
}

// Every pair of the three factors, each once at least: every engine walks every gait, every
// engine and every gait under both controllers (the controller alternating over the 3 x 3
// grid of engines and gaits). The nine walks the full 3 x 3 x 2 grid adds would test no pair
// these do not, and cost 146 of the Release tests' 1,050 s of CPU time (ctest -j2).
std::vector<FlatCase> flat_cases() {
  std::vector<FlatCase> cases;
  const char* backends[] = {"ode", "bullet", "mujoco"};
  const char* gaits[] = {"wave", "ripple", "tripod"};
  const char* controllers[] = {"joint_servo", "computed_torque"};
  for (int b = 0; b < 3; ++b)
    for (int g = 0; g < 3; ++g) cases.push_back({backends[b], gaits[g], controllers[(b + g) % 2]});
  return cases;
}

INSTANTIATE_TEST_SUITE_P(AllGaitsControllersBackends, FlatWalk, ::testing::ValuesIn(flat_cases()),
                         [](const auto& info) {
                           return info.param.backend + "_" + info.param.gait + "_" +
                                  info.param.controller;
                         });

struct RoughCase {
  std::string backend, gait;
  bool terrain_known;
};
void PrintTo(const RoughCase& c, std::ostream* os) {
  *os << c.backend << " " << c.gait << (c.terrain_known ? " map" : " touchdown");
}

class RoughWalk : public ::testing::TestWithParam<RoughCase> {};

TEST_P(RoughWalk, CrossesTheChaptersRoughTerrainWithoutFalling) {
  const RoughCase& p = GetParam();
  const auto s =
      walk("configs/seed/test3_rough_" + p.gait + ".yaml",
           {"physics.type=physics." + p.backend,
            std::string("planner.terrain_known=") + (p.terrain_known ? "true" : "false")});
  const auto& t = s["analyser.trajectory"];
  std::cout << "max lateral deviation " << t["max_lateral_deviation"] << " m\n";
  EXPECT_FALSE(s["run"]["fell"].get<bool>());
  EXPECT_TRUE(t["arrived"].get<bool>()) << t.dump();
  // Measured 2.1-3.9 mm (map or touchdown, all three engines): 2 cm is five times that, and a
  // heading that drifts (the yaw feedback lost) leaves the line by far more over 2 m.
  EXPECT_LT(t["max_lateral_deviation"].get<double>(), 0.02) << t.dump();
}

INSTANTIATE_TEST_SUITE_P(
    WaveAndRipple, RoughWalk,
    // Every engine walks both gaits and both ways of knowing the terrain, and each gait both
    // ways (all pairs of the three factors): ODE's walks on the map are GaitSpeed's below
    // (the same two runs, made once); Bullet's wave on the map, two minutes of the slowest
    // engine's slowest gait, adds no pair that Bullet's ripple on the map and wave by
    // touchdown do not already walk.
    ::testing::Values(RoughCase{"bullet", "ripple", true}, RoughCase{"bullet", "wave", false},
                      RoughCase{"mujoco", "wave", true}, RoughCase{"mujoco", "ripple", true},
                      RoughCase{"ode", "ripple", false}, RoughCase{"mujoco", "ripple", false}),
    [](const auto& info) {
      return info.param.backend + "_" + info.param.gait +
             (info.param.terrain_known ? "_map" : "_touchdown");
    });

// The chapter's first finding: the ripple gait is the faster one. These are also the rough
// walks of ODE on the map (RoughWalk's defaults), held to RoughWalk's checks.
TEST(GaitSpeed, RippleIsFasterThanWaveOnRoughTerrain) {
  double speed[2] = {0, 0};
  const char* gaits[2] = {"ripple", "wave"};
  for (int g = 0; g < 2; ++g) {
    const auto s = walk(std::string("configs/seed/test3_rough_") + gaits[g] + ".yaml", {});
    const auto& t = s["analyser.trajectory"];
    EXPECT_EQ(s["run"]["backend"], "physics.ode");
    EXPECT_FALSE(s["run"]["fell"].get<bool>()) << gaits[g];
    EXPECT_TRUE(t["arrived"].get<bool>()) << gaits[g] << " " << t.dump();
    EXPECT_LT(t["max_lateral_deviation"].get<double>(), 0.02) << gaits[g] << " " << t.dump();
    std::cout << gaits[g] << ": max lateral deviation " << t["max_lateral_deviation"] << " m\n";
    speed[g] = t["mean_speed"];
  }
  std::cout << "mean speed: ripple " << speed[0] << " m/s, wave " << speed[1] << " m/s\n";
  EXPECT_GT(speed[0], 1.5 * speed[1]);
}

// Turning paths, end to end: a 90 degree left turn, and a goal behind the robot (which
// starts facing +x). The robot arrives, and faces the last segment's way.
struct TurnCase {
  std::string name, waypoints;
  double heading;  // rad, of the last segment
};
void PrintTo(const TurnCase& c, std::ostream* os) {
  *os << c.name;
}

class TurningWalk : public ::testing::TestWithParam<TurnCase> {};

TEST_P(TurningWalk, ArrivesFacingTheLastSegment) {
  const TurnCase& p = GetParam();
  Rows rows;
  const auto s =
      walk("configs/seed/test1_flat_motion.yaml",
           {"gait.type=gait.ripple", "task.waypoints=" + p.waypoints, "task.duration=40"}, &rows);
  ASSERT_FALSE(rows.empty());
  const std::map<std::string, double>& last = rows.back();
  const auto& t = s["analyser.trajectory"];
  EXPECT_FALSE(s["run"]["fell"].get<bool>());
  EXPECT_TRUE(s["run"]["arrived"].get<bool>()) << s["run"].dump();
  EXPECT_TRUE(t["arrived"].get<bool>()) << t.dump();
  EXPECT_LT(t["distance_to_goal"].get<double>(), 0.10) << t.dump();
  ASSERT_TRUE(last.count("yaw[rad]"));
  std::cout << "final yaw " << last.at("yaw[rad]") << " rad, " << t.dump() << "\n";
  // The heading feedback settles on the segment's direction (measured within 0.5 mrad);
  // 0.02 rad is a degree.
  const double error = std::remainder(last.at("yaw[rad]") - p.heading, 2 * std::numbers::pi);
  EXPECT_LT(std::abs(error), 0.02) << "final yaw " << last.at("yaw[rad]") << " rad";
  // The corner is cut while the body turns (measured 1.7 cm at the left turn, 3.5 mm going
  // back), never by a stride.
  EXPECT_LT(t["max_lateral_deviation"].get<double>(), 0.05) << t.dump();
}

INSTANTIATE_TEST_SUITE_P(
    TurnsAndAbouts, TurningWalk,
    ::testing::Values(TurnCase{"left_turn", "[[0, 0], [1, 0], [1, 1]]", std::numbers::pi / 2},
                      TurnCase{"goal_behind", "[[0, 0], [-1, 0]]", std::numbers::pi}),
    [](const auto& info) { return info.param.name; });

struct RobotCase {
  std::string config, backend, gait, terrain;
};
void PrintTo(const RobotCase& c, std::ostream* os) {
  *os << c.config << " " << c.backend << " " << c.gait << " " << c.terrain;
}

class RobotWalk : public ::testing::TestWithParam<RobotCase> {};

TEST_P(RobotWalk, Walks2mWithoutFalling) {
  const RobotCase& p = GetParam();
  std::vector<std::string> sets = {"physics.type=physics." + p.backend, "gait.type=gait." + p.gait};
  if (p.gait == "trot") sets.push_back("gait.params={}");
  if (p.terrain == "flat") {
    sets.push_back("terrain.type=terrain.flat");
    sets.push_back("terrain.params={}");
  }
  const auto s = walk("configs/examples/" + p.config + ".yaml", sets);
  const auto& t = s["analyser.trajectory"];
  EXPECT_FALSE(s["run"]["fell"].get<bool>());
  EXPECT_TRUE(t["arrived"].get<bool>()) << t.dump();
  EXPECT_GT(t["distance_travelled"].get<double>(), 1.9) << t.dump();
  EXPECT_LT(t["max_lateral_deviation"].get<double>(), 0.15) << t.dump();
}

std::vector<RobotCase> robot_cases() {
  std::vector<RobotCase> cases;
  for (const char* b : {"ode", "bullet", "mujoco"}) {
    for (const char* g : {"wave", "trot"}) {
      for (const char* t : {"flat", "rough"}) cases.push_back({"quadruped_rough", b, g, t});
    }
    cases.push_back({"hexapod_sideways_ripple", b, "ripple", "flat"});
  }
  return cases;
}

INSTANTIATE_TEST_SUITE_P(SampleRobots, RobotWalk, ::testing::ValuesIn(robot_cases()),
                         [](const auto& info) {
                           std::string name =
                               info.param.config.substr(0, info.param.config.find('_')) + "_" +
                               info.param.backend + "_" + info.param.gait + "_" +
                               info.param.terrain;
                           return name;
                         });

// The crawl keeps the sample quadruped statically stable on the gait's own defaults (the
// config gives no gait params): the measured centre of mass inside the polygon of the feet in
// contact for 99 % of the walk at least, and the planned stance feet on the ground for 98 % of
// their samples. With no sway the same walk in ODE tipped over at 5.7 s; with the body
// following each new sway target as a critically damped lag, its margin was negative for
// 8.3 s of 33 s. And its feet land without a bounce (docs/walking.md, "Landing"): after at
// most one landing in ten does a foot the plan keeps down carry less than 1 N in the 0.1 s
// from the landing foot's first contact (tools/landings.py reads the same): here 0, 1 and 0
// of 62-70. With every swing solved against the planned body's height, after 35 of 71, 32 of
// 62 and 21 of 71 in ODE, Bullet and MuJoCo.
class Crawl : public ::testing::TestWithParam<std::string> {};

// The landings of a recorded walk after its first second, and how many of them unloaded a foot
// the plan keeps down through the 0.1 s around the landing foot's first contact (its normal
// force under 1 N in the 0.1 s after that contact).
struct Landings {
  std::size_t count = 0, unloading = 0;
};
Landings landings(const Rows& rows, const std::vector<std::string>& legs) {
  constexpr double kWindow = 0.1, kTouchdownForce = 3.0, kUnloaded = 1.0;
  const auto time = [&](std::size_t k) { return rows[k].at("time[s]"); };
  const auto swing = [&](std::size_t k, const std::string& leg) {
    return rows[k].at(leg + "_foot_swing[bool]") != 0;
  };
  const auto force = [&](std::size_t k, const std::string& leg) {
    return rows[k].at(leg + "_foot_normal_force[N]");
  };
  Landings out;
  for (std::size_t k = 1; k < rows.size(); ++k) {
    if (time(k) < 1.0) continue;
    for (const std::string& leg : legs) {
      if (!swing(k - 1, leg) || swing(k, leg)) continue;
      std::size_t first = k;  // the first sample of the contact that lasts to the swing's end
      while (first > 0 && swing(first - 1, leg) && force(first - 1, leg) > kTouchdownForce) --first;
      // The samples within kWindow of that contact: [begin, end).
      const double t0 = time(first);
      std::size_t begin = first, end = first;
      while (begin > 0 && time(begin - 1) >= t0 - kWindow) --begin;
      while (end < rows.size() && time(end) <= t0 + kWindow) ++end;
      bool unloads = false;
      for (const std::string& other : legs) {
        if (other == leg) continue;
        bool down = true, unloaded = false;
        for (std::size_t j = begin; j < end; ++j) {
          down = down && !swing(j, other);
          unloaded = unloaded || (j >= first && force(j, other) < kUnloaded);
        }
        unloads = unloads || (down && unloaded);
      }
      ++out.count;
      if (unloads) ++out.unloading;
    }
  }
  return out;
}

TEST_P(Crawl, KeepsTheSampleQuadrupedStaticallyStable) {
  Rows rows;
  const auto s =
      walk("configs/examples/quadruped_trot.yaml",
           {"physics.type=physics." + GetParam(), "gait.type=gait.wave", "gait.params={}",
            "task.duration=90", "task.waypoints=[[0,0],[1.5,0]]", "output.record_rate=200"},
           &rows);
  EXPECT_EQ(s["run"]["status"], "arrived") << s["run"].dump();
  // The first second: the robot drops onto its feet and settles (the analyser's own wait).
  std::size_t samples = 0, unstable = 0, stance = 0, loaded = 0;
  for (const auto& row : rows) {
    if (row.at("time[s]") < 1.0) continue;
    ++samples;
    if (row.at("stability_margin[m]") < 0) ++unstable;
    for (const std::string leg : {"FL", "FR", "HL", "HR"}) {
      if (row.at(leg + "_foot_swing[bool]") != 0) continue;
      ++stance;
      if (row.at(leg + "_foot_contact[bool]") != 0) ++loaded;
    }
  }
  ASSERT_GT(samples, 1000u);
  EXPECT_LE(static_cast<double>(unstable) / static_cast<double>(samples), 0.01)
      << unstable << " of " << samples << " samples with a negative margin";
  EXPECT_GE(static_cast<double>(loaded) / static_cast<double>(stance), 0.98)
      << loaded << " of " << stance << " stance samples with the foot in contact";
  const Landings landed = landings(rows, {"FL", "FR", "HL", "HR"});
  std::cout << landed.unloading << " of " << landed.count
            << " landings unloaded a foot the plan keeps down\n";
  EXPECT_GT(landed.count, 20u);
  EXPECT_LE(10 * landed.unloading, landed.count);
}

INSTANTIATE_TEST_SUITE_P(ThreeEngines, Crawl, ::testing::Values("ode", "bullet", "mujoco"));

// The reference hexapod from its URDF (gaitlab's own export) and from its YAML: the same run,
// every recorded number within 1e-9, in every backend.
TEST(UrdfRobot, TheHexapodFromUrdfRunsAsFromYaml) {
  for (const char* backend : {"ode", "bullet", "mujoco"}) {
    const auto series = [&](const std::string& robot) {
      std::vector<Override> o = {parse_override(std::string("physics.type=physics.") + backend),
                                 parse_override("task.duration=4"),
                                 parse_override("robot=" + robot)};
      const PipelineConfig c = load_pipeline_config(
          std::string(GAITLAB_SOURCE_DIR) + "/configs/default.yaml", o, default_plugin_folders());
      const fs::path out = fs::temp_directory_path() /
                           ("gaitlab_urdf_vs_yaml_" + robot.substr(robot.rfind('.')) + backend);
      fs::remove_all(out);
      EXPECT_TRUE(run_pipeline(c, {out.string(), {}}).completed);
      std::ifstream in(out / "timeseries.csv");
      std::vector<std::vector<double>> rows;
      std::string line;
      std::getline(in, line);  // header
      while (std::getline(in, line)) {
        std::vector<double> row;
        std::stringstream cells(line);
        std::string cell;
        while (std::getline(cells, cell, ',')) row.push_back(std::stod(cell));
        rows.push_back(row);
      }
      fs::remove_all(out);
      return rows;
    };
    const auto yaml = series(std::string(GAITLAB_SOURCE_DIR) + "/configs/robots/hexapod.yaml");
    const auto urdf = series(std::string(GAITLAB_SOURCE_DIR) + "/configs/robots/hexapod.urdf");
    ASSERT_EQ(yaml.size(), urdf.size()) << backend;
    ASSERT_GT(yaml.size(), 100u);
    double worst = 0;
    for (std::size_t r = 0; r < yaml.size(); ++r) {
      ASSERT_EQ(yaml[r].size(), urdf[r].size());
      for (std::size_t k = 0; k < yaml[r].size(); ++k) {
        worst = std::max(worst, std::abs(yaml[r][k] - urdf[r][k]));
      }
    }
    EXPECT_LE(worst, 1e-9) << backend << ": largest difference of any recorded number";
  }
}

}  // namespace
}  // namespace gaitlab
