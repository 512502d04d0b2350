// The two controllers on fixed states with hand-computed answers (every build, sanitizers
// included): computed torque's law (eq. 49-51) on a planar two-link leg whose M and G are
// written out by hand, its clamping and counts; the joint servo's targets and its count of
// targets beyond the limits.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

#include "gaitlab/plugin/controller.hpp"
#include "gaitlab/robot/dynamics.hpp"
#include "gaitlab/robot/robot_model.hpp"
#include "gaitlab/robot/robot_state.hpp"
#include "gaitlab/testing/plugin_test_kit.hpp"
#include "test_util.hpp"

namespace gaitlab {
namespace {

namespace kit = gaitlab::testing;

// Two legs, each a planar arm of two joints about z: link 1 (1 kg, centre 0.1 m out,
// Izz 0.01) to joint 2 at 0.2 m, link 2 (0.5 kg, centre 0.1 m out, Izz 0.002). At q = 0, with
// the links along x, by hand:
//   M11 = Izz1 + m1 c1^2 + Izz2 + m2 (l1 + c2)^2 = 0.01 + 0.01 + 0.002 + 0.045 = 0.067
//   M12 = Izz2 + m2 (c2^2 + l1 c2)               = 0.002 + 0.015             = 0.017
//   M22 = Izz2 + m2 c2^2                         = 0.002 + 0.005             = 0.007
// and with gravity along the arm's plane (-y), G = g (m1 c1 + m2 (l1 + c2), m2 c2).
RobotModel planar_arms(double max_torque_1 = 10, double servo_kp = 0) {
  std::vector<LegModel> legs;
  for (const char* name : {"left", "right"}) {
    LegModel leg;
    leg.name = name;
    leg.mount = {0, std::string(name) == "left" ? 0.1 : -0.1, 0};
    for (int j = 0; j < 2; ++j) {
      JointModel joint;
      joint.name = std::string(name) + (j == 0 ? "_shoulder" : "_elbow");
      joint.origin = j == 0 ? Eigen::Vector3d::Zero() : Eigen::Vector3d(0.2, 0, 0);
      joint.axis = Eigen::Vector3d::UnitZ();
      joint.lower = -1;
      joint.upper = 1;
      joint.max_torque = j == 0 ? max_torque_1 : 10;
      joint.max_speed = 10;
      joint.servo_kp = servo_kp;  // 0: derived
      joint.link.mass = j == 0 ? 1.0 : 0.5;
      joint.link.com = {0.1, 0, 0};
      joint.link.inertia = Eigen::Vector3d(1e-4, 1e-4, j == 0 ? 0.01 : 0.002).asDiagonal();
      leg.joints.push_back(joint);
    }
    leg.foot = {0.2, 0, 0};
    leg.foot_radius = 0.01;
    leg.stance = LegVector::Zero(2);
    legs.push_back(leg);
  }
  BodyModel body;
  body.inertial.mass = 1;
  body.inertial.inertia = Eigen::Matrix3d::Identity() * 0.01;
  return RobotModel("planar_arms", body, legs, "controller_test");
}

std::shared_ptr<const PluginModule> controller_module(const std::string& name) {
  return kit::load_module(std::string(GAITLAB_BUILD_PLUGIN_DIR) + "/gaitlab-controller-" + name +
                          ".so");
}

JointTargets targets(const Eigen::Vector4d& q, const Eigen::Vector4d& qd,
                     const Eigen::Vector4d& qdd) {
  return {q, qd, qdd};
}

TEST(ComputedTorque, IsMassMatrixTimesTheCorrectedAccelerationByHand) {
  const RobotModel robot = planar_arms();
  auto c = kit::create<Controller>(controller_module("computed_torque"), "{kp: 100, kd: 10}");
  c->prepare(robot);
  RobotState s(robot);  // q = 0, qd = 0, body level: gravity along z, normal to the arms
  // e = q - q_d = (-0.1, 0.2), e' = (-0.5, 0), qdd_d = (1, 2):
  // qdd_d - kd e' - kp e = (1 + 5 + 10, 2 - 0 - 20) = (16, -18);
  // tau = M (16, -18) = (0.067 * 16 - 0.017 * 18, 0.017 * 16 - 0.007 * 18) = (0.766, 0.146).
  const JointCommand out =
      kit::command_for(*c, s, targets({0.1, -0.2, 0.1, -0.2}, {0.5, 0, 0.5, 0}, {1, 2, 1, 2}));
  ASSERT_EQ(out.mode, JointCommand::Mode::Torque);
  ASSERT_EQ(out.torque.size(), 4);
  for (int leg = 0; leg < 2; ++leg) {
    EXPECT_NEAR(out.torque[2 * leg], 0.766, 1e-12) << leg;
    EXPECT_NEAR(out.torque[2 * leg + 1], 0.146, 1e-12) << leg;
  }
  EXPECT_EQ(test::summary_number(c->summary(), "clamped_total"), 0);
  EXPECT_EQ(test::summary_number(c->summary(), "commands"), 1);
}

// Moving, at an elbow bend of 1 rad, on its targets: the law leaves only the Coriolis and
// centrifugal torques H(q, qd), by hand for the planar arm with h = m2 l1 c2 sin(q2):
//   H1 = -h q2' (2 q1' + q2'),   H2 = h q1'^2
// (gravity normal to the arms' plane: G = 0).
TEST(ComputedTorque, AddsTheCoriolisTorquesOfTheMeasuredRates) {
  const RobotModel robot = planar_arms();
  auto c = kit::create<Controller>(controller_module("computed_torque"), "{kp: 100, kd: 10}");
  c->prepare(robot);
  RobotState s(robot);
  s.q << 0, 1, 0, 1;
  s.qd << 1, 2, 1, 2;
  const JointCommand out = kit::command_for(*c, s, targets(s.q, s.qd, Eigen::Vector4d::Zero()));
  const double h = 0.5 * 0.2 * 0.1 * std::sin(1.0);
  for (int leg = 0; leg < 2; ++leg) {
    EXPECT_NEAR(out.torque[2 * leg], -h * 2 * (2 * 1 + 2), 1e-12) << leg;
    EXPECT_NEAR(out.torque[2 * leg + 1], h * 1 * 1, 1e-12) << leg;
  }
}

// With contact_forces, the ground's measured force on a foot is taken off: tau = ... - J^T F.
// The arm straight along x (foot 0.4 m out), F = (0, 2, 5) N: the normal part, along the
// joints' axes, needs no torque; the sideways 2 N needs (0.4, 0.2) x 2 N m, against it.
// Without the option the force is ignored.
TEST(ComputedTorque, TakesTheMeasuredFootForceOffWithContactForces) {
  const RobotModel robot = planar_arms();
  RobotState s(robot);
  for (auto& foot : s.feet) {
    foot.in_contact = true;
    foot.normal_force = {0, 0, 5};
    foot.friction_force = {0, 2, 0};
  }
  const auto zero = Eigen::Vector4d::Zero();
  for (const bool with : {true, false}) {
    auto c = kit::create<Controller>(
        controller_module("computed_torque"),
        std::string("{kp: 100, kd: 10, contact_forces: ") + (with ? "true}" : "false}"));
    c->prepare(robot);
    const JointCommand out = kit::command_for(*c, s, targets(zero, zero, zero));
    for (int leg = 0; leg < 2; ++leg) {
      EXPECT_NEAR(out.torque[2 * leg], with ? -0.8 : 0.0, 1e-12) << leg << " " << with;
      EXPECT_NEAR(out.torque[2 * leg + 1], with ? -0.4 : 0.0, 1e-12) << leg << " " << with;
    }
  }
}

TEST(ComputedTorque, HoldsTheWeightAlongTheMeasuredAttitude) {
  const RobotModel robot = planar_arms();
  auto c = kit::create<Controller>(controller_module("computed_torque"), "{kp: 100, kd: 10}");
  c->prepare(robot);
  RobotState s(robot);
  // Rolled a quarter turn about x: the body's y axis points up, so gravity pulls along -y,
  // in the arms' plane. At the target, at rest: tau = G = g (0.1 + 0.15, 0.05).
  s.body.orientation =
      Eigen::Quaterniond(Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitX()));
  const JointCommand out = kit::command_for(
      *c, s, targets(Eigen::Vector4d::Zero(), Eigen::Vector4d::Zero(), Eigen::Vector4d::Zero()));
  const double g = kStandardGravity;
  for (int leg = 0; leg < 2; ++leg) {
    EXPECT_NEAR(out.torque[2 * leg], g * 0.25, 1e-12) << leg;
    EXPECT_NEAR(out.torque[2 * leg + 1], g * 0.05, 1e-12) << leg;
  }
}

TEST(ComputedTorque, ClampsToThePeakTorqueAndCountsEachClamping) {
  const RobotModel robot = planar_arms(/*max_torque_1=*/0.5);
  auto c = kit::create<Controller>(controller_module("computed_torque"), "{kp: 100, kd: 10}");
  c->prepare(robot);
  const RobotState s(robot);
  const JointTargets t = targets({0.1, -0.2, -0.1, 0.2}, {0.5, 0, -0.5, 0}, {1, 2, -1, -2});
  JointCommand out;
  for (int k = 0; k < 3; ++k) out = kit::command_for(*c, s, t);
  // The shoulders want +-0.766 N m of their 0.5; the elbows' +-0.146 pass.
  EXPECT_EQ(out.torque[0], 0.5);
  EXPECT_EQ(out.torque[2], -0.5);
  EXPECT_NEAR(out.torque[1], 0.146, 1e-12);
  EXPECT_NEAR(out.torque[3], -0.146, 1e-12);
  const SummarySection sum = c->summary();
  EXPECT_EQ(test::summary_number(sum, "clamped.left_shoulder"), 3);
  EXPECT_EQ(test::summary_number(sum, "clamped.right_shoulder"), 3);
  EXPECT_EQ(test::summary_number(sum, "clamped.left_elbow"), 0);
  EXPECT_EQ(test::summary_number(sum, "clamped_total"), 6);
  EXPECT_EQ(test::summary_number(sum, "commands"), 3);
  EXPECT_NEAR(test::summary_number(sum, "clamped_share"), 6.0 / 12.0, 1e-15);
}

TEST(JointServo, SendsTheTargetsAndCountsThoseBeyondTheLimits) {
  const RobotModel robot = planar_arms();  // limits -1..1 rad
  auto c = kit::create<Controller>(controller_module("joint_servo"));
  c->prepare(robot);
  const RobotState s(robot);
  const JointTargets t = targets({0.3, -1.5, 0.9, 1.2}, {0.1, 0.2, 0.3, 0.4}, {9, 9, 9, 9});
  const JointCommand out = kit::command_for(*c, s, t);
  ASSERT_EQ(out.mode, JointCommand::Mode::PositionServo);
  EXPECT_EQ(out.target_position, t.q);
  EXPECT_EQ(out.target_velocity, t.qd);
  kit::command_for(*c, s, t);
  // -1.5 and 1.2 lie beyond +-1: two joints, in each of two commands.
  EXPECT_EQ(test::summary_number(c->summary(), "outside_limits"), 4);
  EXPECT_EQ(test::summary_number(c->summary(), "commands"), 2);
  // Without the rate fed forward, the servo's target rate is zero.
  auto no_rate = kit::create<Controller>(controller_module("joint_servo"), "{feed_rate: false}");
  no_rate->prepare(robot);
  EXPECT_EQ(kit::command_for(*no_rate, s, t).target_velocity, Eigen::Vector4d::Zero().eval());
}

// The planned torques are fed forward where the servo's gains are derived (auto, the default),
// on every joint (on) or none (off): a robot file's own gains (the chapter's) hold by
// stiffness alone.
TEST(JointServo, FeedsThePlannedTorquesForwardWhereTheGainsAreDerived) {
  JointTargets t = targets({0.3, -0.2, 0.1, 0}, {0, 0, 0, 0}, {0, 0, 0, 0});
  t.tau = Eigen::Vector4d(1.5, -0.25, 0.5, 2);
  const Eigen::VectorXd none = Eigen::Vector4d::Zero();
  const auto fed = [&](const RobotModel& robot, const std::string& params) {
    auto c = kit::create<Controller>(controller_module("joint_servo"), params);
    c->prepare(robot);
    return kit::command_for(*c, RobotState(robot), t).feed_forward;
  };
  const RobotModel derived = planar_arms(), given = planar_arms(10, 40);
  EXPECT_EQ(fed(derived, "{}"), t.tau);
  EXPECT_EQ(fed(derived, "{feed_load: off}"), none);
  EXPECT_EQ(fed(given, "{}"), none);
  EXPECT_EQ(fed(given, "{feed_load: on}"), t.tau);
  // No torques planned (a controller test's targets, an old gait): nothing fed forward.
  t.tau.resize(0);
  EXPECT_EQ(fed(derived, "{feed_load: on}"), none);
}

}  // namespace
}  // namespace gaitlab
