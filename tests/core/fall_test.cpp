// The fall check: a body shape's lowest points against the ground, and the body's tilt.
#include <gtest/gtest.h>

#include <string>

#include "gaitlab/pipeline/fall.hpp"
#include "gaitlab/robot/kinematics.hpp"
#include "test_util.hpp"

namespace gaitlab {
namespace {

const Heightfield& flat_ground() {
  static const Heightfield ground = Heightfield::flat(4.0, 0.05, 0.0, 1.0);
  return ground;
}

RobotState posed(const RobotModel& robot, double z, double roll = 0, double yaw = 0) {
  RobotState s(robot);
  s.body.position = {0.1, -0.2, z};
  s.body.orientation = Eigen::Quaterniond(rpy_to_matrix(roll, 0, yaw));
  return s;
}

// The reference hexapod's body is a box 0.24 x 0.16 x 0.05 m about its frame: its lowest
// corners are 25 mm below the body frame, whatever its yaw.
TEST(FallCheck, ABoxBodyTouchesTheGroundAtItsLowestCorner) {
  const RobotModel& robot = test::reference_hexapod();
  const FallCheck check(robot, flat_ground());
  EXPECT_FALSE(check.find(posed(robot, 0.10)).has_value());
  EXPECT_FALSE(check.find(posed(robot, 0.026, 0, 0.7)).has_value());
  const auto fall = check.find(posed(robot, 0.02, 0, 0.7));
  ASSERT_TRUE(fall.has_value());
  EXPECT_EQ(fall->what, "the body touched the ground (corner (-0.120, -0.080, -0.025) 5.0 mm low)");
  // Rolled 0.3 rad, one long edge dips by 0.08 sin 0.3 + 0.025 cos 0.3 = 47.5 mm.
  EXPECT_FALSE(check.find(posed(robot, 0.048, 0.3)).has_value());
  EXPECT_TRUE(check.find(posed(robot, 0.046, 0.3)).has_value());
}

TEST(FallCheck, ABodyTiltedPastTheLimitHasTippedOver) {
  const RobotModel& robot = test::reference_hexapod();
  const FallCheck check(robot, flat_ground(), FallLimits{0.5, 0.0});
  EXPECT_FALSE(check.find(posed(robot, 0.5, 0.45)).has_value());
  const auto fall = check.find(posed(robot, 0.5, 0.55));
  ASSERT_TRUE(fall.has_value());
  EXPECT_EQ(fall->what, "the body tipped over (tilt 31.5 deg)");
}

// A sphere's lowest point is straight below its centre however the body turns: rolled, it is
// still 60 mm below a centre at the body frame.
TEST(FallCheck, ASphereBodysLowestPointIsBelowItsCentreAtAnyRoll) {
  const RobotModel& hexapod = test::reference_hexapod();
  BodyModel body = hexapod.body();
  BodyShape sphere;
  sphere.kind = BodyShape::Kind::Sphere;
  sphere.size = {0.06, 0, 0};
  body.shapes = {sphere};
  const RobotModel robot("ball", body, hexapod.legs(), "ball.yaml");
  const FallCheck check(robot, flat_ground());
  EXPECT_FALSE(check.find(posed(robot, 0.061, 0.5)).has_value());
  const auto fall = check.find(posed(robot, 0.05, 0.5));
  ASSERT_TRUE(fall.has_value());
  EXPECT_NE(fall->what.find("10.0 mm low"), std::string::npos) << fall->what;
}

}  // namespace
}  // namespace gaitlab
