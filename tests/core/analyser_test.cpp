// The analysers on cases with a known answer: a static stance (reaction torques equal the
// sensed ones), a forced slide (a slip event of the right length), a body held tilted (the
// attitude it was held at), a centre of mass over and off its support (the margin), a joint
// held off its target (the tracking error); and the Butterworth filter against its analytic
// frequency response.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <numbers>

#include "gaitlab/analysis/butterworth.hpp"
#include "gaitlab/config/pipeline_config.hpp"
#include "gaitlab/pipeline/run.hpp"
#include "gaitlab/robot/kinematics.hpp"
#include "gaitlab/robot/stability.hpp"
#include "gaitlab/testing/plugin_test_kit.hpp"
#include "summary_checks.hpp"
#include "test_util.hpp"

namespace gaitlab {
namespace {

namespace kit = gaitlab::testing;
namespace fs = std::filesystem;

PluginPtr<Analyser> analyser(const std::string& name, const std::string& params = "{}") {
  static std::map<std::string, std::shared_ptr<const PluginModule>> modules;
  auto& m = modules[name];
  if (!m)
    m = kit::load_module(std::string(GAITLAB_BUILD_PLUGIN_DIR) + "/gaitlab-analyser-" + name +
                         ".so");
  return kit::create<Analyser>(m, params);
}

// 1 s at 1 kHz of the robot standing, every foot in contact under its nominal point.
std::vector<RobotState> standing(int steps = 1000) {
  std::vector<RobotState> states;
  for (int i = 0; i < steps; ++i)
    states.push_back(kit::standing_state(kit::reference_hexapod(), i * 1e-3));
  return states;
}

TEST(AttitudeAnalyser, ReportsTheAttitudeTheBodyIsHeldAt) {
  auto states = standing(200);
  for (auto& s : states) {
    s.body.orientation = Eigen::Quaterniond(rpy_to_matrix(0.1, -0.05, 0.3));
  }
  auto a = analyser("attitude", "{tilt_event: 0.08}");
  const auto out = kit::run_analyser(*a, kit::reference_hexapod(), states);
  EXPECT_NEAR(test::summary_number(out.summary, "roll_rms"), 0.1, 1e-12);
  EXPECT_NEAR(test::summary_number(out.summary, "pitch_peak"), 0.05, 1e-12);
  EXPECT_NEAR(test::summary_number(out.summary, "roll_rate_rms"), 0.0, 1e-12);
  ASSERT_EQ(out.events.size(), 1u);  // one tilt past 0.08 rad, held: one event
  EXPECT_EQ(out.events[0].type, "tilt");
}

// Rolling to and fro, roll(t) = A sin(w t), on a body turned 0.3 rad in yaw: the rates are
// the body frame's, so the roll rate's RMS is A w / sqrt(2) and the pitch and yaw rates stay
// zero (taken in the world frame, a part of the roll rate would show as pitch rate).
TEST(AttitudeAnalyser, RatesAreTheBodyFramesRollRateWhileItRolls) {
  const double A = 0.08, w = 2 * std::acos(-1.0);  // two whole periods in 2 s
  auto states = standing(2000);
  const Eigen::Matrix3d yaw = rpy_to_matrix(0, 0, 0.3);
  for (auto& s : states) {
    const double roll = A * std::sin(w * s.time), rate = A * w * std::cos(w * s.time);
    s.body.orientation = Eigen::Quaterniond(yaw * rpy_to_matrix(roll, 0, 0));
    s.body.angular_velocity = yaw * Eigen::Vector3d(rate, 0, 0);
  }
  auto a = analyser("attitude");
  const auto out = kit::run_analyser(*a, kit::reference_hexapod(), states);
  EXPECT_NEAR(test::summary_number(out.summary, "roll_rate_rms"), A * w / std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(test::summary_number(out.summary, "pitch_rate_rms"), 0.0, 1e-12);
  EXPECT_NEAR(test::summary_number(out.summary, "yaw_rate_rms"), 0.0, 1e-12);
  EXPECT_NEAR(test::summary_number(out.summary, "roll_rms"), A / std::sqrt(2.0), 1e-9);
}

TEST(SlipAnalyser, AForcedSlideIsOneSlipEventOfTheDistanceSlid) {
  auto states = standing(1000);
  // L1 slides at 0.05 m/s with its friction at the cone's edge from 0.3 s to 0.5 s.
  for (auto& s : states) {
    FootContact& f = s.feet[0];
    f.normal_force = {0, 0, 5};
    f.normal_load = 5;
    if (s.time >= 0.3 - 1e-9 && s.time < 0.5 - 1e-9) {
      f.friction_force = {0.8 * 5, 0, 0};
      f.friction_load = 0.8 * 5;
      f.slip_velocity = {0.05, 0, 0};
    }
  }
  auto a = analyser("slip", "{friction: 0.8}");
  const auto out = kit::run_analyser(*a, kit::reference_hexapod(), states);
  ASSERT_EQ(out.events.size(), 1u);
  EXPECT_EQ(out.events[0].subject, "L1");
  EXPECT_NEAR(out.events[0].time, 0.5, 1e-6);
  EXPECT_NEAR(test::summary_number(out.summary, "legs.L1.slip_distance"), 0.05 * 0.2, 2e-4);
  EXPECT_NEAR(test::summary_number(out.summary, "legs.L1.slip_time"), 0.2, 2e-3);
  EXPECT_NEAR(test::summary_number(out.summary, "legs.L1.cone_edge_time"), 0.2,
              2e-3);  // at the edge throughout
  EXPECT_EQ(test::summary_number(out.summary, "legs.R1.slips"), 0);
}

// A foot still loaded and sliding while its plan has it in swing is dragged, not slipping
// in stance: the two are told apart.
TEST(SlipAnalyser, AFootDraggedInItsPlannedSwingIsNotAStanceSlip) {
  auto states = standing(1000);
  std::vector<std::vector<LegPhase>> phases(states.size(), std::vector<LegPhase>(6));
  for (std::size_t i = 0; i < states.size(); ++i) {
    FootContact& f = states[i].feet[0];
    f.normal_force = {0, 0, 5};
    f.normal_load = 5;
    // L1 planned in swing from 0.5 s; it slides from 0.4 s to 0.6 s: 0.1 s of each kind.
    phases[i][0].swing = states[i].time >= 0.5 - 1e-9;
    if (states[i].time >= 0.4 - 1e-9 && states[i].time < 0.6 - 1e-9) f.slip_velocity = {0.02, 0, 0};
  }
  auto a = analyser("slip", "{friction: 0.8}");
  const auto out = kit::run_analyser(*a, kit::reference_hexapod(), states, {{0, 0}, {2, 0}},
                                     kit::flat_ground(), phases);
  EXPECT_NEAR(test::summary_number(out.summary, "legs.L1.slip_time"), 0.2, 2e-3);
  EXPECT_NEAR(test::summary_number(out.summary, "legs.L1.drag_time"), 0.1, 2e-3);
  EXPECT_NEAR(test::summary_number(out.summary, "legs.L1.cone_edge_time"), 0.0,
              1e-12);  // slid, no force
  // Planned stance 0 to 0.5 s, loaded throughout: 0.1 s of 0.5 s slipping.
  EXPECT_NEAR(test::summary_number(out.summary, "legs.L1.stance_slip_share"), 0.1 / 0.5, 5e-3);
  EXPECT_NEAR(test::summary_number(out.summary, "legs.R1.stance_slip_share"), 0.0, 1e-12);
}

// A prescribed track with figures worked out by hand: the body (so the centre of gravity,
// the standing hexapod's being over its body origin) moves along x at 0.1 m/s for 20 s,
// sampled every 10 ms, and stands 4 cm to the left of the line from 5 s to 10 s.
TEST(TrajectoryAnalyser, APrescribedTrackHasItsFiguresByHand) {
  const RobotModel& robot = kit::reference_hexapod();
  const Eigen::Vector3d offset = robot_centre_of_mass(
      robot, Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity(), kit::standing_state(robot).q);
  ASSERT_LT(offset.head<2>().norm(), 1e-12);  // symmetric: the track is the body's
  std::vector<RobotState> states;
  for (int i = 0; i <= 2000; ++i) {
    RobotState s = kit::standing_state(robot, i * 0.01);
    s.body.position.x() = 0.1 * s.time + 0.0005;  // half a millimetre ahead
    s.body.position.y() = (i >= 500 && i < 1000) ? 0.04 : 0.0;
    states.push_back(s);
  }
  auto a = analyser("trajectory");
  // The run arrives (by the planner's definition) at step 1900, t = 19 s.
  const auto out =
      kit::run_analyser(*a, robot, states, {{0, 0}, {2, 0}}, kit::flat_ground(), {}, 1900);
  // Each 10 ms step is 1 mm along x; the two steps onto and off the side line are
  // sqrt(1 mm^2 + 40 mm^2) instead.
  const double jump = std::hypot(0.001, 0.04);
  EXPECT_NEAR(test::summary_number(out.summary, "distance_travelled"), 2.0 - 2 * 0.001 + 2 * jump,
              1e-9);
  EXPECT_TRUE(std::get<bool>(out.summary.at("arrived")));
  EXPECT_NEAR(test::summary_number(out.summary, "arrival_time"), 19.0, 1e-9);
  // Mean speed up to arrival: (1.9 m along x, with the two jumps) over 19 s.
  EXPECT_NEAR(test::summary_number(out.summary, "mean_speed"), (1.9 - 2 * 0.001 + 2 * jump) / 19.0,
              1e-9);
  EXPECT_NEAR(test::summary_number(out.summary, "max_lateral_deviation"), 0.04, 1e-12);
  // 500 samples 4 cm off, and the last (x = 2.0005 m) 0.5 mm past the line's end: the
  // deviation is the distance from the polyline, so from its end point there.
  EXPECT_NEAR(test::summary_number(out.summary, "rms_lateral_deviation"),
              std::sqrt((500 * 0.04 * 0.04 + 0.0005 * 0.0005) / 2001.0), 1e-12);
  EXPECT_NEAR(test::summary_number(out.summary, "distance_to_goal"), 0.0005, 1e-9);
  // Left of the line is positive: the recorded deviation at 7 s.
  const auto column = std::find(out.channels.begin(), out.channels.end(), "lateral_deviation[m]");
  ASSERT_NE(column, out.channels.end());
  EXPECT_NEAR(out.rows[700][static_cast<std::size_t>(column - out.channels.begin())], 0.04, 1e-12);
}

// The margin by hand: distances to the edges of triangles, squares, segments and points,
// on and off the support (the analyser below uses this function).
TEST(StabilityMargin, IsTheDistanceToTheSupportPolygonsNearestEdge) {
  using V = Eigen::Vector2d;
  const auto margin = [](std::vector<V> support, V com) {
    return static_stability_margin(support, com);
  };
  const std::vector<V> triangle = {{0, 0}, {2, 0}, {0, 2}};
  EXPECT_NEAR(margin(triangle, {0.5, 0.5}), 0.5, 1e-15);  // legs 0.5, hypotenuse 1/sqrt(2)
  EXPECT_NEAR(margin(triangle, {0.2, 0.5}), 0.2, 1e-15);
  EXPECT_NEAR(margin(triangle, {0.8, 0.8}), 0.4 / std::sqrt(2.0), 1e-15);  // (2 - 1.6) / sqrt 2
  EXPECT_NEAR(margin(triangle, {1, 0}), 0.0, 1e-15);                       // on an edge
  EXPECT_NEAR(margin(triangle, {1, -0.3}), -0.3, 1e-15);                   // below the base
  EXPECT_NEAR(margin(triangle, {3, 0}), -1.0, 1e-15);                      // past a corner
  EXPECT_NEAR(margin(triangle, {-1, -1}), -std::sqrt(2.0), 1e-15);         // diagonal to (0, 0)
  // Four feet in any order, one repeated: the square's hull.
  const std::vector<V> square = {{2, 2}, {0, 0}, {2, 0}, {0, 2}, {2, 0}};
  EXPECT_NEAR(margin(square, {1, 1}), 1.0, 1e-15);
  EXPECT_NEAR(margin(square, {1.5, 1}), 0.5, 1e-15);
  EXPECT_NEAR(margin(square, {1, 2.25}), -0.25, 1e-15);
  // A foot inside the others' triangle does not count.
  EXPECT_NEAR(margin({{0, 0}, {2, 0}, {0, 2}, {0.4, 0.4}}, {0.5, 0.5}), 0.5, 1e-15);
  // No polygon: minus the distance to the segment or the point.
  EXPECT_NEAR(margin({{0, 0}, {2, 0}}, {1, 3}), -3.0, 1e-15);
  EXPECT_NEAR(margin({{0, 0}, {2, 0}}, {3, 0}), -1.0, 1e-15);
  EXPECT_NEAR(margin({{0, 0}, {2, 0}}, {1, 0}), 0.0, 1e-15);
  EXPECT_NEAR(margin({{0, 0}, {1, 0}, {2, 0}}, {1, 1}), -1.0, 1e-15);  // collinear feet
  EXPECT_NEAR(margin({{1, 1}}, {4, 5}), -5.0, 1e-15);
}

// The deepest margin of a polygon is its largest inscribed circle's radius, wherever its
// corners are listed from: a triangle's inradius, (a + b - c) / 2 for a right one, half a
// rectangle's shorter side, a regular hexagon's apothem; no polygon, none.
TEST(StabilityMargin, TheDeepestIsTheRadiusOfTheLargestCircleInside) {
  using V = Eigen::Vector2d;
  EXPECT_NEAR(deepest_margin(std::vector<V>{{0, 0}, {4, 0}, {0, 3}}), 1.0, 1e-12);  // 3-4-5
  EXPECT_NEAR(deepest_margin(std::vector<V>{{0, 3}, {0, 0}, {4, 0}}), 1.0, 1e-12);
  EXPECT_NEAR(deepest_margin(std::vector<V>{{0, 0}, {2, 0}, {2, 1}, {0, 1}, {1, 0.5}}), 0.5, 1e-12);
  std::vector<V> hexagon;
  for (int k = 0; k < 6; ++k)
    hexagon.push_back(V(std::cos(k * std::numbers::pi / 3), std::sin(k * std::numbers::pi / 3)));
  EXPECT_NEAR(deepest_margin(hexagon), std::sqrt(3.0) / 2, 1e-12);
  // The 3-4-5 triangle's incentre, (1, 1), stands that deep.
  EXPECT_NEAR(static_stability_margin(std::vector<V>{{0, 0}, {4, 0}, {0, 3}}, V(1, 1)), 1.0, 1e-12);
  EXPECT_EQ(deepest_margin(std::vector<V>{{0, 0}, {1, 0}, {2, 0}}), 0.0);
  EXPECT_EQ(deepest_margin(std::vector<V>{{0, 0}, {1, 1}}), 0.0);
}

// The loads sum to the weight, and where the feet surround the centre of mass their centre
// of pressure is it: with three feet the loads are the statics' one answer.
TEST(SupportLoads, PutTheCentreOfPressureUnderTheCentreOfMass) {
  using V = Eigen::Vector2d;
  const auto loads = [](std::vector<V> feet, std::vector<double> shares, V com) {
    return support_loads(feet, shares, com, 100.0);
  };
  const auto pressure = [](const std::vector<V>& feet, const std::vector<double>& f) {
    V sum = V::Zero();
    for (std::size_t i = 0; i < feet.size(); ++i) sum += f[i] * feet[i];
    return V(sum / 100.0);
  };
  const std::vector<V> triangle = {{0, 0}, {2, 0}, {0, 2}};
  // The centre of mass at (0.5, 0.5): f1 = 100 x / 2, f2 = 100 y / 2, the rest on the first.
  std::vector<double> f = loads(triangle, {1, 1, 1}, {0.5, 0.5});
  EXPECT_NEAR(f[0], 50, 1e-6);
  EXPECT_NEAR(f[1], 25, 1e-6);
  EXPECT_NEAR(f[2], 25, 1e-6);
  // A foot's share weighs only against the others': a triangle's loads do not depend on it.
  f = loads(triangle, {1, 0.01, 1}, {0.5, 0.5});
  EXPECT_NEAR(f[1], 25, 1e-4);
  // Four feet of a square: the least-squares loads of the ones that balance it.
  const std::vector<V> square = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
  f = loads(square, {1, 1, 1, 1}, {0, 0});
  for (double load : f) EXPECT_NEAR(load, 25, 1e-6);
  f = loads(square, {1, 1, 1, 1}, {0.5, 0.2});
  EXPECT_NEAR(f[0] + f[1] + f[2] + f[3], 100, 1e-9);
  EXPECT_NEAR((pressure(square, f) - V(0.5, 0.2)).norm(), 0, 1e-6);
  // A foot without a share carries nothing; the other three hold the weight.
  f = loads(square, {1, 1, 1, 0}, {0.5, -0.2});
  EXPECT_EQ(f[3], 0);
  EXPECT_NEAR((pressure(square, f) - V(0.5, -0.2)).norm(), 0, 1e-6);
  // Two feet (a trot's pair): the lever rule along their line, the centre of mass off it.
  f = loads({{0, 0}, {4, 0}}, {1, 1}, {1, 0.3});
  EXPECT_NEAR(f[0], 75, 1e-6);
  EXPECT_NEAR(f[1], 25, 1e-6);
  // The centre of mass outside the feet: no foot pulls, the nearest carries it all.
  f = loads(triangle, {1, 1, 1}, {3, -0.5});
  EXPECT_EQ(f[0], 0);
  EXPECT_NEAR(f[1], 100, 1e-6);
  EXPECT_EQ(f[2], 0);
  // One foot carries the weight; none: nothing.
  EXPECT_NEAR(loads({{1, 1}}, {0.5}, {0, 0})[0], 100, 1e-12);
  for (double load : loads(triangle, {0, 0, 0}, {0.5, 0.5})) EXPECT_EQ(load, 0);
}

TEST(StabilityAnalyser, MarginOverAndOffTheSupport) {
  const RobotModel& robot = kit::reference_hexapod();
  auto states = standing(10);
  // Three feet (L1, L3, R2: a tripod) and the body shifted until its centre of mass leaves it.
  for (std::size_t i = 0; i < states.size(); ++i) {
    for (int leg : {1, 3, 5}) states[i].feet[static_cast<std::size_t>(leg)].in_contact = false;
    states[i].body.position.x() = i < 5 ? 0.0 : 0.3;
  }
  auto a = analyser("stability", "{skip: 0, min_duration: 0}");
  const auto out = kit::run_analyser(*a, robot, states);
  std::vector<Eigen::Vector2d> support;
  for (int leg : {0, 2, 4})
    support.push_back(states[0].feet[static_cast<std::size_t>(leg)].point.head<2>());
  const Eigen::Vector3d com = robot_centre_of_mass(robot, states[0].body.position,
                                                   Eigen::Matrix3d::Identity(), states[0].q);
  EXPECT_NEAR(out.rows[0][0], static_stability_margin(support, com.head<2>()), 1e-12);
  EXPECT_GT(out.rows[0][0], 0.02);
  EXPECT_LT(out.rows[9][0], 0);
  ASSERT_EQ(out.events.size(), 1u);
  EXPECT_EQ(out.events[0].type, "unstable");
  EXPECT_LT(test::summary_number(out.summary, "min_margin"), 0);
}

// Spells below zero shorter than min_duration (a foot landing a step late) raise no event,
// but their time counts.
TEST(StabilityAnalyser, ShortSpellsOffTheSupportRaiseNoEvent) {
  auto states = standing(200);
  // From 0.05 s: 5 ms off a tripod's support, then 40 ms off it.
  for (auto& s : states) {
    const bool off = (s.time >= 0.05 - 1e-9 && s.time < 0.055 - 1e-9) ||
                     (s.time >= 0.1 - 1e-9 && s.time < 0.14 - 1e-9);
    if (!off) continue;
    for (int leg : {1, 3, 5}) s.feet[static_cast<std::size_t>(leg)].in_contact = false;
    s.body.position.x() = 0.3;
  }
  auto a = analyser("stability", "{skip: 0}");
  const auto out = kit::run_analyser(*a, kit::reference_hexapod(), states);
  ASSERT_EQ(out.events.size(), 1u);
  EXPECT_NEAR(out.events[0].time, 0.14, 1e-9);
  EXPECT_EQ(test::summary_number(out.summary, "unstable_events"), 1);
  EXPECT_NEAR(test::summary_number(out.summary, "time_unstable"), 0.045, 1.5e-3);
}

// Creep that grips and lets go from step to step is one slip, not one per step.
TEST(SlipAnalyser, SlipsCloserThanTheMergeGapAreOneEvent) {
  auto states = standing(1000);
  // L1 creeps at 0.01 m/s on every other step from 0.2 s to 0.4 s, then once more at 0.7 s.
  for (auto& s : states) {
    FootContact& f = s.feet[0];
    f.normal_force = {0, 0, 5};
    f.normal_load = 5;
    const auto step = static_cast<int>(std::lround(s.time * 1000));
    if ((step >= 200 && step < 400 && step % 2 == 0) || (step >= 700 && step < 710)) {
      f.slip_velocity = {0.01, 0, 0};
    }
  }
  auto a = analyser("slip", "{friction: 0.8}");
  const auto out = kit::run_analyser(*a, kit::reference_hexapod(), states);
  ASSERT_EQ(out.events.size(), 2u);
  EXPECT_NEAR(out.events[0].time, 0.399, 1e-6);
  EXPECT_NEAR(out.events[1].time, 0.71, 1e-6);
  EXPECT_EQ(test::summary_number(out.summary, "legs.L1.slips"), 2);
  EXPECT_NEAR(test::summary_number(out.summary, "legs.L1.slip_time"), 0.11, 2e-3);
  EXPECT_NEAR(test::summary_number(out.summary, "legs.L1.slip_share"), 0.11 / 0.999, 3e-3);

  auto unmerged = analyser("slip", "{friction: 0.8, merge_gap: 0}");
  EXPECT_EQ(kit::run_analyser(*unmerged, kit::reference_hexapod(), states).events.size(), 101u);
}

TEST(TrackingAnalyser, ReportsAJointHeldOffItsTarget) {
  auto states = standing(1000);
  for (auto& s : states) {
    s.q.setZero();
    s.q[4] = 0.02;  // L2 femur 0.02 rad off (the kit's desired motion is all zero)
  }
  auto a = analyser("tracking", "{skip: 0}");
  const auto out = kit::run_analyser(*a, kit::reference_hexapod(), states);
  EXPECT_NEAR(test::summary_number(out.summary, "rms_angle_error.L2_femur"), 0.02, 1e-12);
  EXPECT_NEAR(test::summary_number(out.summary, "rms_angle_error.L1_coxa"), 0.0, 1e-12);
  EXPECT_NEAR(test::summary_number(out.summary, "peak_angle_error_all"), 0.02, 1e-12);
}

// A static stance simulated in ODE: the joints' sensed torques are the static balance of
// the sensed foot forces and link weights, so the two agree closely (the model's torque,
// with the finite-differenced joint accelerations, less so).
TEST(ReactionTorques, EqualTheSensedTorquesInAStaticStance) {
  GAITLAB_SKIP_UNLESS_BUILT(GAITLAB_WITH_ODE);
  const fs::path out = test::fresh_temp_folder("reaction");
  const PipelineConfig c =
      load_pipeline_config(std::string(GAITLAB_SOURCE_DIR) + "/configs/examples/stand_ode.yaml",
                           {parse_override("analysers=[{type: analyser.reaction_torques}, {type: "
                                           "analyser.reaction_torques, params: {form: chapter}}]"),
                            parse_override("task.duration=2")},
                           default_plugin_folders());
  ASSERT_TRUE(run_pipeline(c, {out.string(), {}}).completed);
  const auto s = test::read_summary(out);
  const auto& full = s["analyser.reaction_torques"];
  EXPECT_LT(full["reaction_vs_sensed"]["stance"]["rms_all"].get<double>(), 1e-4);
  // The model adds M q̈ + H with the engine's finite-differenced accelerations.
  EXPECT_LT(full["model_vs_sensed"]["stance"]["rms_all"].get<double>(), 0.01);
  // A leg's figure is its three joints' together (the same sample count each).
  const auto& rms = full["model_vs_sensed"]["stance"]["rms"];
  double sum2 = 0;
  for (const char* j : {"L2_coxa", "L2_femur", "L2_tibia"})
    sum2 += std::pow(rms[j].get<double>(), 2);
  EXPECT_NEAR(full["model_vs_sensed"]["stance"]["rms_leg"]["L2"].get<double>(), std::sqrt(sum2 / 3),
              1e-12);
  // The chapter's form leaves out the weight of the links beyond each joint's own.
  const auto& chapter = s["analyser.reaction_torques#2"];
  EXPECT_EQ(chapter["form"], "chapter");
  EXPECT_GT(chapter["reaction_vs_sensed"]["stance"]["rms"]["L1_femur"].get<double>(), 0.02);
  EXPECT_LT(chapter["reaction_vs_sensed"]["stance"]["rms"]["L1_tibia"].get<double>(), 1e-4);
  fs::remove_all(out);
}

// Steady-state gain of a sinusoid through the filter vs |H| from the analytic response.
double measured_gain(const Butterworth& f, double frequency, double fs, bool zero_phase) {
  const int n = static_cast<int>(20 * fs);
  std::vector<double> x(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i)
    x[static_cast<std::size_t>(i)] = std::sin(2 * std::numbers::pi * frequency * i / fs);
  const std::vector<double> y = zero_phase ? f.filter_zero_phase(x) : f.filter(x);
  // Least-squares fit of a sin + b cos over the middle half (transients gone).
  double ss = 0, sc = 0, cc = 0, ys = 0, yc = 0;
  for (int i = n / 4; i < 3 * n / 4; ++i) {
    const double a = 2 * std::numbers::pi * frequency * i / fs;
    const double si = std::sin(a), co = std::cos(a), v = y[static_cast<std::size_t>(i)];
    ss += si * si;
    sc += si * co;
    cc += co * co;
    ys += v * si;
    yc += v * co;
  }
  const double det = ss * cc - sc * sc;
  const double a = (ys * cc - yc * sc) / det, b = (yc * ss - ys * sc) / det;
  if (zero_phase) {
    EXPECT_NEAR(b, 0.0, 1e-6) << "a zero-phase filter shifts no phase";
  }
  return std::hypot(a, b);
}

TEST(Butterworth, MatchesItsAnalyticFrequencyResponse) {
  const double fs = 200;
  for (const ButterworthSpec spec : {ButterworthSpec{6, FilterBand::LowPass, 10, 0, fs},
                                     ButterworthSpec{3, FilterBand::LowPass, 25, 0, fs},
                                     ButterworthSpec{6, FilterBand::HighPass, 5, 0, fs},
                                     ButterworthSpec{4, FilterBand::BandPass, 5, 20, fs}}) {
    const Butterworth f(spec);
    for (double frequency : {1.0, 4.0, 8.0, 10.0, 12.0, 20.0, 40.0}) {
      const double expected = f.magnitude(frequency);
      EXPECT_NEAR(measured_gain(f, frequency, fs, false), expected, 1e-4 + 1e-3 * expected)
          << "order " << spec.order << " at " << frequency << " Hz";
      EXPECT_NEAR(measured_gain(f, frequency, fs, true), expected * expected,
                  1e-4 + 1e-3 * expected)
          << "zero phase, order " << spec.order << " at " << frequency << " Hz";
    }
  }
  // The -3 dB point of a low-pass is its cutoff, whatever the order.
  EXPECT_NEAR(Butterworth({6, FilterBand::LowPass, 10, 0, fs}).magnitude(10), std::sqrt(0.5),
              1e-12);
  EXPECT_THROW(Butterworth({6, FilterBand::LowPass, 120, 0, fs}), std::invalid_argument);
}

}  // namespace
}  // namespace gaitlab
