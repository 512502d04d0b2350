// The servo gains a backend applies (servo_gains): derived for the backend's own physics step
// by the rule of docs/robots.md ("Servo gains"), as the robot file gives them otherwise, and
// the backend's servo_kp / servo_kd over both.
#include <gtest/gtest.h>

#include <cmath>

#include "gaitlab/plugin/backend_support.hpp"
#include "gaitlab/robot/robot_model.hpp"
#include "test_util.hpp"

namespace gaitlab {
namespace {

Params no_backend_gains() {
  Params p;
  p.set("servo_kp", 0.0);
  p.set("servo_kd", 0.0);
  return p;
}

// The sample robots whose gains are all derived: a 12.6 kg quadruped, a 2.7 kg hexapod and an
// 8-legged robot from the zoo generator.
std::vector<RobotModel> derived_robots() {
  std::vector<RobotModel> robots;
  for (const char* file : {"configs/robots/quadruped.urdf", "configs/robots/hexapod_sideways.urdf",
                           "configs/robots/zoo_octopod.urdf"}) {
    robots.push_back(load_robot_file(test::source_path(file)));
  }
  return robots;
}

TEST(ServoGains, AtTheReferenceStepAreTheRobotsOwnDerivedGains) {
  const Params none = no_backend_gains();
  for (const RobotModel& robot : derived_robots()) {
    for (std::size_t j = 0; j < robot.joint_count(); ++j) {
      const JointModel& joint = robot.joint(j);
      ASSERT_TRUE(joint.servo.kp_derived && joint.servo.kd_derived) << joint.name;
      const ServoGains g = servo_gains(joint, none, kServoReferenceStep);
      EXPECT_EQ(g.kp, joint.servo_kp) << robot.name() << " " << joint.name;
      EXPECT_EQ(g.kd, joint.servo_kd) << robot.name() << " " << joint.name;
    }
  }
}

// At every step the derived servo stays inside what an explicit step integrates on the least
// inertia the joint moves (sqrt(kp / I) h <= 0.2, kd h / I <= 0.5 with the joint's own
// damping), asks for the peak torque at no less than 0.1 rad, and is at most critically
// damped on the stance inertia; where the step bound is the one that binds, halving the step
// quadruples kp.
TEST(ServoGains, AreDerivedForTheBackendsStep) {
  const Params none = no_backend_gains();
  for (const RobotModel& robot : derived_robots()) {
    for (std::size_t j = 0; j < robot.joint_count(); ++j) {
      const JointModel& joint = robot.joint(j);
      const ServoDerivation& d = joint.servo;
      for (const double h : {0.00025, 0.0005, 0.001, 0.002, 0.005}) {
        const ServoGains g = servo_gains(joint, none, h);
        const std::string where = robot.name() + " " + joint.name + " at " + std::to_string(h);
        EXPECT_LE(std::sqrt(g.kp / d.swing_inertia) * h, 0.2 * (1 + 1e-12)) << where;
        EXPECT_LE((g.kd + joint.damping) * h / d.swing_inertia, 0.5 * (1 + 1e-12) + 1e-12) << where;
        EXPECT_LE(g.kp * 0.1, joint.max_torque * (1 + 1e-12)) << where;
        EXPECT_LE(g.kd, 2 * std::sqrt(g.kp * d.stance_inertia) * (1 + 1e-12)) << where;
        EXPECT_GE(g.kd, 0) << where;
      }
      const ServoGains at_1ms = servo_gains(joint, none, 0.001);
      const ServoGains at_half = servo_gains(joint, none, 0.0005);
      if (4 * at_1ms.kp * 0.1 < joint.max_torque) {
        EXPECT_NEAR(at_half.kp, 4 * at_1ms.kp, 1e-9 * at_half.kp) << joint.name;
      } else {
        EXPECT_GE(at_half.kp, at_1ms.kp) << joint.name;
      }
      EXPECT_LE(servo_gains(joint, none, 0.002).kp, at_1ms.kp) << joint.name;
    }
  }
}

// The reference hexapod's servos are the chapter's, given in its robot file: used as given at
// any step. The backend's own servo_kp and servo_kd override both.
TEST(ServoGains, GivenGainsAreKeptAndTheBackendsOverrideThem) {
  const RobotModel hexapod = load_robot_file(test::source_path("configs/robots/hexapod.yaml"));
  const Params none = no_backend_gains();
  Params backend;
  backend.set("servo_kp", 12.5);
  backend.set("servo_kd", 0.25);
  for (std::size_t j = 0; j < hexapod.joint_count(); ++j) {
    const JointModel& joint = hexapod.joint(j);
    ASSERT_FALSE(joint.servo.kp_derived) << joint.name;
    for (const double h : {0.0005, 0.001, 0.004}) {
      const ServoGains g = servo_gains(joint, none, h);
      EXPECT_EQ(g.kp, joint.servo_kp);
      EXPECT_EQ(g.kd, joint.servo_kd);
      const ServoGains o = servo_gains(joint, backend, h);
      EXPECT_EQ(o.kp, 12.5);
      EXPECT_EQ(o.kd, 0.25);
    }
  }
}

}  // namespace
}  // namespace gaitlab
