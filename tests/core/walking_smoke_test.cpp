// The walking planner and follower on short runs (every build, sanitizers included): the
// follower steers back to the line, the planner's analytic joint rates agree with the
// differences of its joint angles, an unreachable foothold is clamped and raised, a crawl
// sways within its joints and lifts a foot only once the body is over the others, and a
// short simulated walk arrives.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <sstream>

#include "gaitlab/common/format.hpp"
#include "gaitlab/config/pipeline_config.hpp"
#include "gaitlab/pipeline/run.hpp"
#include "gaitlab/plan/walking_planner.hpp"
#include "gaitlab/robot/dynamics.hpp"
#include "gaitlab/robot/kinematics.hpp"
#include "gaitlab/robot/stability.hpp"
#include "gaitlab/robot/urdf_import.hpp"
#include "gaitlab/testing/plugin_test_kit.hpp"
#include "summary_checks.hpp"
#include "test_util.hpp"

namespace gaitlab {
namespace {

namespace kit = gaitlab::testing;
namespace fs = std::filesystem;

TEST(WaypointFollower, SteersBackToTheLineAndTurnsToFaceIt) {
  FollowerSettings s;
  s.speed = 0.1;
  WaypointFollower f({{0, 0}, {2, 0}}, s);
  // 5 cm left of the line, facing 0.2 rad to the left: sideways to the right, turn right.
  const VelocityCommand c = f.update({0.5, 0.05}, 0.2);
  EXPECT_GT(c.velocity.x(), 0);
  EXPECT_LT(c.velocity.y(), 0);
  EXPECT_LT(c.yaw_rate, 0);
  EXPECT_LE(c.velocity.norm(), s.speed + 1e-12);
  EXPECT_NEAR(f.lateral_error({0.5, 0.05}), 0.05, 1e-12);
  // Within the arrival tolerance of the goal: stop, and stay stopped.
  EXPECT_TRUE(f.update({1.97, 0.0}, 0).arrived);
  EXPECT_EQ(f.update({1.5, 0.0}, 0).velocity.norm(), 0.0);
}

// A body that moves along its own x only (legs without hip abduction) driven as a unicycle
// from 10 cm left of the line, facing along it: the follower steers it back onto the line,
// every command along its heading, and it arrives. Given the commands of a follower
// that may step sideways, the same body (taking only their share along its heading) never
// leaves the 10 cm and stops short of the goal, as zoo_1_3 did (`tools/zoo_walk.py`).
double unicycle_lateral_error_after(const FollowerSettings& s, double seconds, bool* arrived) {
  WaypointFollower f({{0, 0}, {1, 0}}, s);
  Eigen::Vector2d p(0, 0.1);
  double yaw = 0, largest_sideways = 0;
  const double dt = 0.01;
  for (int i = 0; i * dt < seconds && !f.arrived(); ++i) {
    const VelocityCommand c = f.update(p, yaw);
    const Eigen::Vector2d heading(std::cos(yaw), std::sin(yaw));
    const Eigen::Vector2d along = c.velocity.dot(heading) * heading;
    largest_sideways = std::max(largest_sideways, (c.velocity - along).norm());
    p += along * dt;
    yaw += c.yaw_rate * dt;
  }
  if (s.moves_only_along) {
    EXPECT_LT(largest_sideways, 1e-12);
  }
  *arrived = f.arrived();
  return f.lateral_error(p);
}

TEST(WaypointFollower, SteersABodyThatCannotStepSidewaysBackOntoTheLine) {
  FollowerSettings s;
  s.speed = 0.1;
  bool holonomic_arrived = true;
  const double holonomic = unicycle_lateral_error_after(s, 60, &holonomic_arrived);
  s.moves_only_along = 0.0;
  bool arrived = false;
  const double steered = unicycle_lateral_error_after(s, 60, &arrived);
  std::cout << "lateral error at the end: holonomic commands " << holonomic << " m, steered "
            << steered << " m\n";
  EXPECT_TRUE(arrived);
  EXPECT_LT(std::abs(steered), s.arrival_tolerance);
  EXPECT_FALSE(holonomic_arrived);
  EXPECT_NEAR(holonomic, 0.1, 1e-9);
}

TEST(WaypointFollower, TurnsTheCornerOfAPolyline) {
  WaypointFollower f({{0, 0}, {1, 0}, {1, 1}}, {});
  f.update({0.5, 0}, 0);
  EXPECT_EQ(f.segment(), 0u);
  f.update({1.01, 0}, 0);  // past the first segment's end
  EXPECT_EQ(f.segment(), 1u);
  EXPECT_NEAR(f.segment_heading(), M_PI / 2, 1e-12);
}

// Arrival is the last waypoint reached after the others, in order: a closed path starts at
// its goal without having arrived.
TEST(WaypointFollower, AClosedPathArrivesOnlyAfterItsLastSegment) {
  WaypointFollower f({{0, 0}, {1, 0}, {1, 1}, {0, 1}, {0, 0}}, {});
  EXPECT_FALSE(f.update({0, 0}, 0).arrived);
  EXPECT_FALSE(f.update({0.02, 0}, 0).arrived);
  for (const Eigen::Vector2d& p : {Eigen::Vector2d(1.01, 0), Eigen::Vector2d(1, 1.01),
                                   Eigen::Vector2d(-0.01, 1), Eigen::Vector2d(0, 0.2)}) {
    EXPECT_FALSE(f.update(p, 0).arrived) << p.transpose();
  }
  EXPECT_EQ(f.segment(), 3u);
  EXPECT_TRUE(f.update({0, 0.04}, 0).arrived);
}

// The closed square walked home, kinematically: 4 m, arrived, and the run's arrival is the
// trajectory analyser's, at one time.
TEST(Walking, AClosedSquareIsWalkedHome) {
  const fs::path dir = test::fresh_temp_folder("closed_square");
  std::ofstream(dir / "square.yaml")
      << "robot: " << test::source_path("configs/robots/hexapod.yaml")
      << "\ngait: {type: gait.tripod}\nanalysers: [{type: analyser.trajectory}]\n"
         "task: {waypoints: [[0, 0], [1, 0], [1, 1], [0, 1], [0, 0]], duration: 200, "
         "control_rate: 100}\noutput: {record_rate: 10}\n";
  const PipelineConfig c =
      load_pipeline_config((dir / "square.yaml").string(), {}, default_plugin_folders());
  ASSERT_TRUE(run_pipeline(c, {(dir / "run").string(), {}}).completed);
  const auto s = test::read_summary(dir / "run");
  const auto& t = s["analyser.trajectory"];
  EXPECT_TRUE(s["run"]["arrived"].get<bool>()) << s.dump(2);
  EXPECT_TRUE(t["arrived"].get<bool>());
  EXPECT_GT(s["run"]["sim_time"].get<double>(), 30.0);
  EXPECT_LT(s["run"]["sim_time"].get<double>(), 200.0);
  // A kinematic run stops at arrival: the trajectory's arrival is its last step.
  EXPECT_DOUBLE_EQ(t["arrival_time"].get<double>(), s["run"]["sim_time"].get<double>());
  EXPECT_NEAR(t["distance_travelled"].get<double>(), 4.0, 0.15);
  EXPECT_LT(s["run"]["distance_to_goal"].get<double>(), 0.05);
  fs::remove_all(dir);
}

// Kinematic planning (no sensing): q̇_d from the Jacobian matches the central difference of
// q_d between calls 1 ms apart, in swing and stance, while walking at a steady speed.
TEST(WalkingPlanner, AnalyticJointRatesMatchTheDifferencesOfTheAngles) {
  const RobotModel& robot = kit::reference_hexapod();
  auto module = kit::load_module(std::string(GAITLAB_BUILD_PLUGIN_DIR) + "/gaitlab-gait-tripod.so");
  auto gait = kit::create<Gait>(module);
  gait->prepare(robot);
  const Heightfield flat = Heightfield::flat(10, 0.1, 0, 0.8);
  WalkingPlanner planner(robot, gait.get(), {{0, 0}, {3, 0}}, flat, {});
  const double dt = 1e-3;
  std::vector<MotionPlan> plans(3);
  double worst = 0, largest = 0;
  for (int i = 0; i <= 4000; ++i) {
    MotionPlan& p = plans[i % 3];
    planner.plan(i * dt, i == 0 ? 0.0 : dt, nullptr, p);
    ASSERT_TRUE(p.targets.q.allFinite() && p.targets.qd.allFinite() && p.targets.qdd.allFinite());
    if (i < 2002) continue;  // past the speed ramp
    const MotionPlan& before = plans[(i - 2) % 3];
    const MotionPlan& middle = plans[(i - 1) % 3];
    const Eigen::VectorXd difference = (p.targets.q - before.targets.q) / (2 * dt);
    worst = std::max(worst, (difference - middle.targets.qd).cwiseAbs().maxCoeff());
    largest = std::max(largest, middle.targets.qd.cwiseAbs().maxCoeff());
  }
  EXPECT_GT(largest, 0.5);  // the legs do move (rad/s)
  EXPECT_LT(worst, 1e-3 * largest) << "largest rate " << largest;
}

// The vertical load (N) on leg `leg`'s foot that its planned torques hold in plan `p` (the
// torques are linear in it: inverse dynamics at rest, the leg's weight and the load).
double planned_foot_load(const RobotModel& robot, const MotionPlan& p, std::size_t leg) {
  const LegModel& model = robot.leg(leg);
  const LegVector q = p.targets.q.segment(model.first_joint, model.joint_count());
  const LegVector rest = LegVector::Zero(model.joint_count());
  const Eigen::Matrix3d yaw =
      Eigen::AngleAxisd(p.body_yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d gravity = gravity_in_leg_frame(model, yaw, {0, 0, -kStandardGravity});
  const Eigen::Vector3d up = (yaw * leg_rotation(model)).transpose() * Eigen::Vector3d::UnitZ();
  const LegVector unloaded =
      inverse_dynamics(model, q, rest, rest, gravity, Eigen::Vector3d::Zero());
  const LegVector per_newton = inverse_dynamics(model, q, rest, rest, gravity, up) - unloaded;
  const LegVector tau = p.targets.tau.segment(model.first_joint, model.joint_count());
  return per_newton.dot(tau - unloaded) / per_newton.squaredNorm();
}

// Where the feet hold the body statically (the tripod's three feet, all six standing), the
// planned torques carry the robot's weight on the feet down and nothing on a swinging foot;
// on a trot's line of feet none is planned.
TEST(WalkingPlanner, PlansTheLoadsWhereTheFeetHoldTheBodyStatically) {
  const RobotModel& hexapod = kit::reference_hexapod();
  const double weight = hexapod.total_mass() * kStandardGravity;
  auto tripod = kit::create<Gait>(
      kit::load_module(std::string(GAITLAB_BUILD_PLUGIN_DIR) + "/gaitlab-gait-tripod.so"));
  tripod->prepare(hexapod);
  for (Gait* gait : {static_cast<Gait*>(nullptr), tripod.get()}) {
    WalkingPlanner planner(hexapod, gait, {{0, 0}, {3, 0}}, kit::flat_ground(), {});
    MotionPlan p;
    std::size_t swings = 0;
    for (int i = 0; i <= 3000; ++i) {
      planner.plan(i * 1e-3, i == 0 ? 0.0 : 1e-3, nullptr, p);
      ASSERT_TRUE(p.targets.tau.allFinite());
      if (i % 100 != 0) continue;
      double carried = 0;
      for (std::size_t leg = 0; leg < hexapod.leg_count(); ++leg) {
        const double load = planned_foot_load(hexapod, p, leg);
        if (p.phases[leg].swing) {
          EXPECT_NEAR(load, 0, 1e-9 * weight) << "a swinging foot at " << i;
          ++swings;
        }
        EXPECT_GE(load, -1e-9 * weight);
        carried += load;
      }
      EXPECT_NEAR(carried, weight, 1e-6 * weight) << (gait ? "tripod" : "standing") << " at " << i;
    }
    EXPECT_EQ(swings > 0, gait != nullptr);
  }
  const RobotModel quadruped = load_robot_file(test::source_path("configs/robots/quadruped.urdf"));
  auto trot = kit::create<Gait>(
      kit::load_module(std::string(GAITLAB_BUILD_PLUGIN_DIR) + "/gaitlab-gait-trot.so"));
  trot->prepare(quadruped);
  WalkingPlanner planner(quadruped, trot.get(), {{0, 0}, {3, 0}}, kit::flat_ground(), {});
  MotionPlan p;
  for (int i = 0; i <= 2000; ++i) {
    planner.plan(i * 1e-3, i == 0 ? 0.0 : 1e-3, nullptr, p);
    ASSERT_EQ(p.targets.tau, Eigen::VectorXd::Zero(p.targets.q.size()).eval()) << i;
  }
}

// How far (m) the planned swing feet moved along the ground after each met it (its measured
// normal force `load` N from the start) past half its swing, the most over every swing of a
// planned 2 s walk of `gait` on `robot`, the body measured where the plan puts it, level; and
// the most any such foot was planned above its landing height at the swing's last step.
struct LateSwing {
  double along_ground = 0, above_landing = 0;
};
LateSwing late_swing_motion(const RobotModel& robot, const char* gait_module, double load) {
  auto gait = kit::create<Gait>(
      kit::load_module(std::string(GAITLAB_BUILD_PLUGIN_DIR) + "/" + gait_module));
  gait->prepare(robot);
  WalkingPlanner planner(robot, gait.get(), {{0, 0}, {3, 0}}, kit::flat_ground(), {});
  RobotState measured = kit::standing_state(robot);
  for (FootContact& foot : measured.feet) foot.normal_force = {0, 0, load};
  std::vector<std::optional<Eigen::Vector3d>> held(robot.leg_count());
  std::vector<Eigen::Vector3d> last(robot.leg_count());
  LateSwing most;
  MotionPlan p;
  for (int i = 0; i <= 2000; ++i) {
    measured.time = i * 1e-3;
    planner.plan(measured.time, i == 0 ? 0.0 : 1e-3, &measured, p);
    // The body measured where the plan puts it: the plan's frame stays the world's.
    measured.body.position.head<2>() = p.body_position.head<2>();
    for (std::size_t leg = 0; leg < robot.leg_count(); ++leg) {
      const Eigen::Vector3d foot = p.feet[leg];
      // (Past 0.55 of the gait's phase: the planner's clock of the swing may cross a half one
      // step after the gait's.)
      if (p.phases[leg].swing && p.phases[leg].progress > 0.55) {
        if (!held[leg]) held[leg] = foot;
        most.along_ground = std::max(most.along_ground, (foot - *held[leg]).head<2>().norm());
      } else if (!p.phases[leg].swing && held[leg]) {
        // The swing's end: the stance foot stays where it touched, at its landing height.
        most.along_ground = std::max(most.along_ground, (foot - *held[leg]).head<2>().norm());
        most.above_landing = std::max(most.above_landing, last[leg].z() - foot.z());
        held[leg].reset();
      }
      last[leg] = foot;
    }
  }
  return most;
}

// A swing foot that meets the ground early while the body stands on a line of feet (a trot's
// pair) stays where it touched along the ground and is still driven down to its landing
// height (docs/walking.md, "Landing"): the sample quadruped's trot with every foot reporting
// 50 N holds each foot to the micron once past half its swing, and its last
// planned height is within a millimetre of the landing's. Unloaded, its feet go on (by more
// than a centimetre); on three feet down (the reference hexapod's tripod) too, loaded.
TEST(WalkingPlanner, ASwingFootThatTouchesEarlyOnALineOfFeetStaysWhereItTouched) {
  const RobotModel quadruped = load_robot_file(test::source_path("configs/robots/quadruped.urdf"));
  const LateSwing touched = late_swing_motion(quadruped, "gaitlab-gait-trot.so", 50);
  EXPECT_LT(touched.along_ground, 1e-6);
  EXPECT_LT(touched.above_landing, 1e-3);
  EXPECT_GT(late_swing_motion(quadruped, "gaitlab-gait-trot.so", 0).along_ground, 0.01);
  EXPECT_GT(late_swing_motion(kit::reference_hexapod(), "gaitlab-gait-tripod.so", 50).along_ground,
            0.01);
}

// The follower steers in the world; the plan walks in its own frame, which the measured pose
// turns by the body's yaw off the plan's. A body held turned 2 rad off its plan (more than a
// right angle: its feet slipped in yaw) is still sent toward the goal, not away from it.
TEST(WalkingPlanner, AskedVelocityIsTheWorldsTurnedIntoThePlansFrame) {
  const RobotModel& robot = kit::reference_hexapod();
  auto module = kit::load_module(std::string(GAITLAB_BUILD_PLUGIN_DIR) + "/gaitlab-gait-tripod.so");
  auto gait = kit::create<Gait>(module);
  gait->prepare(robot);
  WalkingPlanner planner(robot, gait.get(), {{0, 0}, {3, 0}}, kit::flat_ground(), {});
  RobotState measured = kit::standing_state(robot);
  const double measured_yaw = 2.0;
  measured.body.orientation = Eigen::AngleAxisd(measured_yaw, Eigen::Vector3d::UnitZ());
  MotionPlan p;
  for (int i = 0; i <= 2000; ++i) {
    measured.time = i * 1e-3;
    planner.plan(measured.time, i == 0 ? 0.0 : 1e-3, &measured, p);
  }
  // The plan's velocity, turned into the world by the measured yaw off the plan's.
  const double off = measured_yaw - p.body_yaw;
  const Eigen::Vector2d world = Eigen::Rotation2Dd(off) * p.command.velocity;
  const double speed = FollowerSettings{}.speed;  // the planner's settings are the defaults
  EXPECT_NEAR(world.norm(), speed, 1e-3 * speed) << "m/s: full speed, after 2 s of ramp";
  EXPECT_GT(world.x(), 0.99 * world.norm())
      << "world velocity " << world.transpose() << " (the goal lies along +x)";
}

// A foothold the leg cannot reach (a 40 cm pit under the body's path) is clamped, not NaN.
TEST(WalkingPlanner, AnUnreachableFootholdIsClampedAndReported) {
  const RobotModel& robot = kit::reference_hexapod();
  auto module = kit::load_module(std::string(GAITLAB_BUILD_PLUGIN_DIR) + "/gaitlab-gait-tripod.so");
  auto gait = kit::create<Gait>(module);
  gait->prepare(robot);
  const int n = 101;
  std::vector<double> h(static_cast<std::size_t>(n) * n, 0.0);
  for (int iy = 0; iy < n; ++iy)
    for (int ix = 60; ix < n; ++ix) h[static_cast<std::size_t>(iy) * n + ix] = -0.4;
  const Heightfield pit(n, n, 0.02, {-1, -1}, h, 0.8);
  WalkingPlanner planner(robot, gait.get(), {{0, 0}, {0.9, 0}}, pit, {});
  MotionPlan p;
  int unreachable_steps = 0;
  double worst_excess = 0;  // rad beyond a joint limit, over every target
  for (int i = 0; i <= 8000; ++i) {
    planner.plan(i * 1e-3, i == 0 ? 0.0 : 1e-3, nullptr, p);
    ASSERT_TRUE(p.targets.q.allFinite() && p.targets.qd.allFinite() && p.targets.qdd.allFinite());
    bool unreachable = false;
    for (const IkResult& ik : p.ik) unreachable |= !ik.ok();
    unreachable_steps += unreachable ? 1 : 0;
    for (std::size_t j = 0; j < robot.joint_count(); ++j) {
      const JointModel& jm = robot.joint(j);
      const double q = p.targets.q[static_cast<Eigen::Index>(j)];
      worst_excess = std::max({worst_excess, q - jm.upper, jm.lower - q});
    }
  }
  // Clamped: the pit is out of reach for the legs over it, and no target leaves the limits.
  EXPECT_GT(unreachable_steps, 100);
  EXPECT_LE(worst_excess, 0.0) << "rad beyond a joint limit";
}

// The crawl's sway within the stance legs' joints (docs/robots.md, "The crawl's sway"): a
// quadruped (gait.wave on four legs: the body sways into each next triangle of feet) whose hip
// yaw joints turn +-22 degrees sways less than the same robot with +-60, and keeps every stance
// joint's target at least half the planned margin (0.1 rad) from its limits, a landing leg's
// as its foot comes down too: the hold keeps the whole margin at the swing's ends, the foot's
// travel and the sway's move between holds take up to half of it. Unbounded, the +-22 degree
// robot sways as far as the +-60 degree one (2.98 cm off the line once the walk is under way)
// and a stance hip's target reaches its limit. The crawl test robot: its hips turn
// +-hip_limit_deg, its parts weigh `masses`.
RobotModel crawl_test_robot(double hip_limit_deg, const kit::SmallRobotMasses& masses = {}) {
  const std::string hip = std::to_string(hip_limit_deg);
  return kit::small_legged_robot(
      "crawl_test",
      "{coxa: {lower_deg: -" + hip + ", upper_deg: " + hip +
          ", max_torque: 4, max_speed: 6}, femur: {lower_deg: -90, upper_deg: 90, max_torque: 4, "
          "max_speed: 6}, tibia: {lower_deg: -160, upper_deg: 0, max_torque: 4, max_speed: 6}}",
      "[{name: FL, mount: [0.12, 0.08, 0], yaw_deg: 45}, {name: HL, mount: [-0.12, 0.08, 0], "
      "yaw_deg: 135}, {name: HR, mount: [-0.12, -0.08, 0], yaw_deg: -135}, {name: FR, mount: "
      "[0.12, -0.08, 0], yaw_deg: -45}]",
      masses);
}

// The crawl test robot's crawl (gait.wave with `gait_params`) planned from 0 to 20 s in steps
// of 2 ms toward 3 m ahead, no state measured; `visit(t, plan)` sees every plan.
template <typename Visit>
void plan_crawl(const RobotModel& robot, const std::string& gait_params, Visit visit) {
  auto module = kit::load_module(std::string(GAITLAB_BUILD_PLUGIN_DIR) + "/gaitlab-gait-wave.so");
  auto gait = kit::create<Gait>(module, gait_params);
  gait->prepare(robot);
  WalkingPlanner planner(robot, gait.get(), {{0, 0}, {3, 0}}, kit::flat_ground(), {});
  MotionPlan p;
  const double dt = 2e-3;
  for (int i = 0; i * dt <= 20.0; ++i) {
    planner.plan(i * dt, i == 0 ? 0.0 : dt, nullptr, p);
    visit(i * dt, p);
  }
}

// The static margin (m) of the robot's centre of mass over `feet` (world, xy) as plan `p`
// puts it: the body where the plan has it, the legs at their joint targets.
double planned_margin(const RobotModel& robot, const MotionPlan& p,
                      std::span<const Eigen::Vector2d> feet) {
  const Eigen::Matrix3d yaw =
      Eigen::AngleAxisd(p.body_yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d com = robot_centre_of_mass(robot, p.body_position, yaw, p.targets.q);
  return static_stability_margin(feet, com.head<2>());
}

struct CrawlSway {
  double largest = 0;      // m, the body's largest planned sway off the line
  double clearance = 1e9;  // rad, the least distance of a stance joint's target from a limit
  double landing_clearance = 1e9;  // rad, the same for a leg's targets as its foot lands
};
// The planned crawl over 20 s; measured once the 2 s speed ramp is over (the holds are planned
// for the commanded speed, which the ramp is still raising).
CrawlSway crawl_sway(double hip_limit_deg) {
  const RobotModel robot = crawl_test_robot(hip_limit_deg);
  CrawlSway out;
  std::vector<bool> swinging(robot.leg_count(), false);
  plan_crawl(robot, "{}", [&](double t, const MotionPlan& p) {
    for (std::size_t leg = 0; leg < robot.leg_count(); ++leg) {
      const bool lands = swinging[leg] && !p.phases[leg].swing;
      swinging[leg] = p.phases[leg].swing;
      if (t < 3.0 || p.phases[leg].swing) continue;
      const LegModel& model = robot.leg(leg);
      for (int j = 0; j < model.joint_count(); ++j) {
        const JointModel& joint = model.joints[static_cast<std::size_t>(j)];
        const double q = p.ik[leg].q[j];
        out.clearance = std::min({out.clearance, q - joint.lower, joint.upper - q});
        if (lands) {
          out.landing_clearance =
              std::min({out.landing_clearance, q - joint.lower, joint.upper - q});
        }
      }
    }
    if (t >= 3.0) out.largest = std::max(out.largest, std::abs(p.body_position.y()));
  });
  return out;
}

TEST(WalkingPlanner, TheCrawlsSwayKeepsTheStanceLegsWithinTheirJoints) {
  const CrawlSway wide = crawl_sway(60);
  const CrawlSway narrow = crawl_sway(22);
  std::cout << "sway off the line: hips +-60 deg " << wide.largest << " m, +-22 deg "
            << narrow.largest << " m; least stance joint clearance " << wide.clearance << ", "
            << narrow.clearance << " rad, as a foot lands " << wide.landing_clearance << ", "
            << narrow.landing_clearance << " rad\n";
  EXPECT_GT(wide.largest, 0.01);  // the crawl does sway
  EXPECT_LT(narrow.largest, 0.8 * wide.largest);
  EXPECT_GT(narrow.largest, 0.0);
  EXPECT_GE(narrow.clearance, 0.05);
  EXPECT_GE(narrow.landing_clearance, 0.05);
}

// A crawl lifts a foot only once the body is over the three that stay down (docs/robots.md,
// "The crawl's sway"): here the crawl leaves all four feet down for 0.024 s before each
// lift-off (duty 0.76 of a 2.4 s cycle), a tenth of the shortest sway move of the crawl test
// robot (sqrt(5.77 h / g) = 0.24 s), and the lift waits for the body. At every lift-off of a
// planned 20 s walk, the robot's centre of mass (the body where the plan puts it, the legs at
// their joint targets: what the lift waits for) stands at least half the sway margin inside
// the other three feet. With the build before, whose lifts did not wait, it stood 1.6 cm
// outside them.
TEST(WalkingPlanner, TheCrawlLiftsAFootOnlyOnceTheBodyIsOverTheOthers) {
  const RobotModel robot = crawl_test_robot(60);
  std::vector<bool> swinging(robot.leg_count(), false);
  int lifts = 0;
  double least = std::numeric_limits<double>::infinity();
  plan_crawl(robot, "{duty_factor: 0.76}", [&](double, const MotionPlan& p) {
    for (std::size_t leg = 0; leg < robot.leg_count(); ++leg) {
      const bool lifts_now = p.phases[leg].swing && !swinging[leg];
      swinging[leg] = p.phases[leg].swing;
      if (!lifts_now) continue;
      std::vector<Eigen::Vector2d> down;
      for (std::size_t other = 0; other < robot.leg_count(); ++other) {
        if (other != leg) down.push_back(p.feet[other].head<2>());
      }
      least = std::min(least, planned_margin(robot, p, down));
      ++lifts;
    }
  });
  std::cout << lifts << " lift-offs; the least margin at one " << least << " m\n";
  EXPECT_GT(lifts, 20);
  EXPECT_GE(least, 0.5 * crawl_sway_margin(robot));
}

// The crawl's holds are for the whole robot's centre of mass, the legs where the plan puts
// them (docs/robots.md, "The crawl's sway"): a foot down holds its leg, so a sway moves the
// legs' mass less than the body's, and a swinging leg carries its mass a stride forward. On
// the crawl test robot with legs of three quarters of its mass (the body 0.8 kg, each leg
// 0.6 kg), at every step of every swing of a planned
// 20 s crawl (once the 2 s speed ramp is over), the centre of mass of the body and every link
// at the planned joint targets stands at least half the sway margin inside the feet down.
// With the build before, whose holds were for the standing posture's centre of mass carried
// with the body, it came to 0.75 cm of them (the bound 1 cm; 1.08 cm now).
TEST(WalkingPlanner, TheCrawlHoldsTheWholeRobotsCentreOfMassOverItsFeet) {
  const RobotModel robot =
      crawl_test_robot(60, {.body = 0.8, .coxa = 0.1, .femur = 0.3, .tibia = 0.2});
  double least = std::numeric_limits<double>::infinity();
  int samples = 0;
  plan_crawl(robot, "{}", [&](double t, const MotionPlan& p) {
    if (t < 3.0) return;
    std::vector<Eigen::Vector2d> down;
    for (std::size_t leg = 0; leg < robot.leg_count(); ++leg) {
      if (!p.phases[leg].swing) down.push_back(p.feet[leg].head<2>());
    }
    if (down.size() == robot.leg_count()) return;
    least = std::min(least, planned_margin(robot, p, down));
    ++samples;
  });
  std::cout << samples << " samples in swing; the least margin " << least << " m\n";
  EXPECT_GT(samples, 1000);
  EXPECT_GE(least, 0.5 * crawl_sway_margin(robot));
}

// A quadruped whose legs have two joints each, thigh and knee about the body's y (no hip
// abduction, as hobby quadrupeds have): its feet move only in their legs' planes, so its body
// can sway only along x (docs/robots.md, "The crawl's sway"). The inertias are about those
// of rods and a box of uniform density.
RobotModel planar_legged_quadruped(double scale = 1) {
  std::string text = R"(<robot name="planar_legs">
  <link name="body"><inertial><mass value="2"/><inertia ixx="0.005" ixy="0" ixz="0" iyy="0.015" iyz="0" izz="0.019"/></inertial>
    <collision><geometry><box size="0.3 0.16 0.05"/></geometry></collision></link>
)";
  const char* names[] = {"fl", "hl", "hr", "fr"};
  const double xs[] = {0.12, -0.12, -0.12, 0.12}, ys[] = {0.09, 0.09, -0.09, -0.09};
  const auto length = [&](double l) { return std::to_string(scale * l); };
  for (int i = 0; i < 4; ++i) {
    const std::string n = names[i];
    text += "  <link name=\"" + n + "_thigh\"><inertial><origin xyz=\"0 0 -" + length(0.06) +
            "\"/><mass value=\"0.1\"/>"
            "<inertia ixx=\"1.2e-4\" ixy=\"0\" ixz=\"0\" iyy=\"1.2e-4\" iyz=\"0\" "
            "izz=\"1e-6\"/></inertial></link>\n"
            "  <joint name=\"" +
            n + "_thigh_joint\" type=\"revolute\"><parent link=\"body\"/><child link=\"" + n +
            "_thigh\"/><origin xyz=\"" + length(xs[i]) + " " + length(ys[i]) +
            " 0\"/><axis xyz=\"0 1 0\"/><limit lower=\"-1.5\" upper=\"1.5\" effort=\"6\" "
            "velocity=\"12\"/></joint>\n"
            "  <link name=\"" +
            n + "_shank\"><inertial><origin xyz=\"0 0 -" + length(0.06) +
            "\"/><mass value=\"0.08\"/>"
            "<inertia ixx=\"1e-4\" ixy=\"0\" ixz=\"0\" iyy=\"1e-4\" iyz=\"0\" "
            "izz=\"1e-6\"/></inertial></link>\n"
            "  <joint name=\"" +
            n + "_knee_joint\" type=\"revolute\"><parent link=\"" + n + "_thigh\"/><child link=\"" +
            n + "_shank\"/><origin xyz=\"0 0 -" + length(0.12) +
            "\"/><axis xyz=\"0 1 0\"/><limit lower=\"-2.6\" "
            "upper=\"-0.3\" "
            "effort=\"6\" velocity=\"12\"/></joint>\n"
            "  <link name=\"" +
            n + "_foot\"><collision><geometry><sphere radius=\"" + length(0.015) +
            "\"/></geometry></collision></link>\n"
            "  <joint name=\"" +
            n + "_foot_fixed\" type=\"fixed\"><parent link=\"" + n + "_shank\"/><child link=\"" +
            n + "_foot\"/><origin xyz=\"0 0 -" + length(0.12) + "\"/></joint>\n";
  }
  return load_urdf_text(text + "</robot>\n", "planar_legs.urdf");
}

// Its crawl sways along x alone, and so far that at every lift-off of a planned 20 s walk
// its centre of mass stands at least half the sway margin inside the three feet that stay:
// each triangle of a rectangle's feet holds a stretch of the body's centre line. With the build
// before, whose holds were found in the plane and then taken back toward no sway as far as
// the legs could not reach them, it did not sway at all and lifted feet with the centre of
// mass 4.4 cm outside the others.
TEST(WalkingPlanner, ABodyOnLegsOfTwoJointsSwaysAlongTheLineItCan) {
  const RobotModel robot = planar_legged_quadruped();
  std::vector<bool> swinging(robot.leg_count(), false);
  int lifts = 0;
  double least = std::numeric_limits<double>::infinity(), largest_lateral = 0;
  plan_crawl(robot, "{}", [&](double t, const MotionPlan& p) {
    if (t >= 3.0) largest_lateral = std::max(largest_lateral, std::abs(p.body_position.y()));
    for (std::size_t leg = 0; leg < robot.leg_count(); ++leg) {
      const bool lifts_now = p.phases[leg].swing && !swinging[leg];
      swinging[leg] = p.phases[leg].swing;
      if (!lifts_now || t < 3.0) continue;
      std::vector<Eigen::Vector2d> down;
      for (std::size_t other = 0; other < robot.leg_count(); ++other) {
        if (other != leg) down.push_back(p.feet[other].head<2>());
      }
      least = std::min(least, planned_margin(robot, p, down));
      ++lifts;
    }
  });
  std::cout << lifts << " lift-offs; the least margin at one " << least
            << " m; the body's largest lateral offset " << largest_lateral << " m\n";
  EXPECT_GT(lifts, 10);
  EXPECT_LT(largest_lateral, 1e-6);
  EXPECT_GE(least, 0.5 * crawl_sway_margin(robot));
}

// The crawl's sway margin, where the config gives none, is 2 cm, or a third of the least
// inradius (twice the area over the perimeter) of the triangles the stance feet leave with one
// foot lifted where that is less (docs/robots.md, "The crawl's sway"): 2 cm on the quadruped
// of two-joint legs, whose feet stand on a 24 by 18 cm rectangle (inradius 6 cm), and on the
// crawl test robot; 5 mm, a third of the inradius, on the same quadruped at a quarter of
// its size.
TEST(WalkingPlanner, TheCrawlsSwayMarginIsAtMostAThirdOfItsTrianglesInradius) {
  const auto least_inradius = [](const RobotModel& robot) {
    std::vector<Eigen::Vector2d> feet;
    for (const LegModel& leg : robot.legs()) {
      feet.push_back(leg_to_body(leg, leg_forward_kinematics(leg, leg.stance)).head<2>());
    }
    double least = std::numeric_limits<double>::infinity();
    for (std::size_t lifted = 0; lifted < feet.size(); ++lifted) {
      std::vector<Eigen::Vector2d> t;
      for (std::size_t k = 0; k < feet.size(); ++k) {
        if (k != lifted) t.push_back(feet[k]);
      }
      const Eigen::Vector2d ab = t[1] - t[0], ac = t[2] - t[0];
      const double area = 0.5 * std::abs(ab.x() * ac.y() - ab.y() * ac.x());
      const double perimeter = ab.norm() + ac.norm() + (t[2] - t[1]).norm();
      least = std::min(least, 2 * area / perimeter);
    }
    return least;
  };
  const RobotModel planar = planar_legged_quadruped(), small = planar_legged_quadruped(0.25);
  const RobotModel crawler = crawl_test_robot(60);
  for (const RobotModel* robot : {&planar, &small, &crawler}) {
    std::cout << robot->name() << ": least inradius " << least_inradius(*robot)
              << " m, sway margin " << crawl_sway_margin(*robot) << " m\n";
  }
  EXPECT_NEAR(least_inradius(planar), (0.24 + 0.18 - 0.3) / 2, 2e-3);
  for (const RobotModel* robot : {&planar, &small, &crawler}) {
    EXPECT_NEAR(crawl_sway_margin(*robot), std::min(0.02, least_inradius(*robot) / 3), 1e-12);
  }
  EXPECT_EQ(crawl_sway_margin(crawler), 0.02);
  EXPECT_LT(least_inradius(small), 0.06);  // a third of it is less than 2 cm
}

// End to end, the same pit in a kinematic run: each leg's loss of reach is an `unreachable`
// event in events.csv, and the recorded joint angles stay within the limits.
TEST(WalkingPlanner, AnUnreachableFootholdIsAnEventOfTheRun) {
  const fs::path dir = test::fresh_temp_folder("pit_walk");
  test::write_drop_heightmap(dir / "pit.asc", 110, 0.4);  // the pit from x = 0.2 m
  std::ofstream(dir / "pit.yaml") << "robot: " << test::source_path("configs/robots/hexapod.yaml")
                                  << "\nterrain: {type: terrain.heightmap, params: {file: "
                                  << (dir / "pit.asc").string() << "}}\n"
                                  << "gait: {type: gait.tripod}\n"
                                     "task: {waypoints: [[0, 0], [0.9, 0]], duration: 8}\n";
  const PipelineConfig c =
      load_pipeline_config((dir / "pit.yaml").string(), {}, default_plugin_folders());
  ASSERT_FALSE(c.physics);
  const fs::path out = dir / "run";
  const RunResult r = run_pipeline(c, {out.string(), {}});
  EXPECT_TRUE(r.completed) << r.error;  // reaching for the pit is no failure of the run
  const std::string events = test::read_file(out / "events.csv");
  EXPECT_NE(events.find(",unreachable,"), std::string::npos) << events;
  // The angles as recorded, against each joint's limits.
  const RobotModel& robot = kit::reference_hexapod();
  const auto rows = test::csv_rows(test::read_file(out / "timeseries.csv"));
  double worst_excess = 0;
  for (const auto& row : rows) {
    for (std::size_t j = 0; j < robot.joint_count(); ++j) {
      const double q = row.at(robot.joint(j).name + "_q_desired[rad]");
      worst_excess = std::max({worst_excess, q - robot.joint(j).upper, robot.joint(j).lower - q});
    }
  }
  EXPECT_GT(rows.size(), 100u);
  EXPECT_LE(worst_excess, 0.0) << "rad beyond a joint limit in timeseries.csv";
  fs::remove_all(dir);
}

TEST(Walking, AShortSimulatedWalkArrives) {
  GAITLAB_SKIP_UNLESS_BUILT(GAITLAB_WITH_ODE);
  const fs::path out = test::fresh_temp_folder("smoke_walk");
  const PipelineConfig c = load_pipeline_config(
      std::string(GAITLAB_SOURCE_DIR) + "/configs/seed/test1_flat_motion.yaml",
      {parse_override("gait.type=gait.tripod"), parse_override("task.waypoints=[[0, 0], [0.3, 0]]"),
       parse_override("task.duration=4")},
      default_plugin_folders());
  ASSERT_TRUE(run_pipeline(c, {out.string(), {}}).completed);
  const auto s = test::read_summary(out);
  EXPECT_TRUE(s["analyser.trajectory"]["arrived"].get<bool>()) << s.dump(2);
  EXPECT_EQ(s["run"]["arrived"], s["analyser.trajectory"]["arrived"]);
  EXPECT_FALSE(s["run"]["fell"].get<bool>());
  EXPECT_LT(s["analyser.trajectory"]["max_lateral_deviation"].get<double>(), 0.02);
  // The time column is the step index over the rate (row k is step 10 k of 1000 a second),
  // in the shortest form that reads back exactly.
  const std::string csv = test::read_file(out / "timeseries.csv");
  std::istringstream lines(csv);
  std::string line;
  std::getline(lines, line);
  int rows = 0;
  for (int k = 0; std::getline(lines, line); ++k, ++rows) {
    const std::string cell = line.substr(0, line.find(','));
    const double t = static_cast<double>(10 * k) / 1000.0;
    ASSERT_EQ(cell, format_number(t)) << "row " << k;
    ASSERT_EQ(std::stod(cell), t) << "row " << k;
  }
  // Every row of the walk, at 100 Hz from t = 0 to the time it reached.
  EXPECT_EQ(rows, static_cast<int>(std::lround(s["run"]["sim_time"].get<double>() * 100)) + 1);
  fs::remove_all(out);
}

}  // namespace
}  // namespace gaitlab
