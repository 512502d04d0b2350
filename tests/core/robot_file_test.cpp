// The robot file: the reference hexapod's numbers, and clear errors for broken files.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "gaitlab/common/diagnostics.hpp"
#include "gaitlab/robot/robot_model.hpp"
#include "test_util.hpp"

namespace gaitlab {
namespace {

std::string write_temp(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / ("gaitlab_test_" + name);
  std::ofstream(path) << text;
  return path.string();
}

TEST(RobotFile, ReferenceHexapodHoldsTheChaptersNumbers) {
  const RobotModel& r = test::reference_hexapod();
  EXPECT_EQ(r.leg_count(), 6u);
  EXPECT_NEAR(r.total_mass(), 2.64, 1e-12);
  const char* names[] = {"L1", "L2", "L3", "R1", "R2", "R3"};
  const double yaws[] = {45, 90, 135, -45, -90, -135};
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(r.leg(i).name, names[i]);
    const Eigen::Vector3d neutral = r.leg(i).mount_rotation.col(0);
    EXPECT_NEAR(std::atan2(neutral.y(), neutral.x()), yaws[i] * M_PI / 180, 1e-15);
    EXPECT_NEAR(r.leg(i).foot_radius, 0.012, 1e-15);
  }
  // The file's inertias are those of solid rods and a uniform box: check them.
  // Rod radii of the file: coxa and femur 0.01 m, tibia 0.008 m.
  const double radii[3] = {0.01, 0.01, 0.008};
  for (const LegModel& leg : r.legs()) {
    ASSERT_TRUE(leg.yaw_pitch_pitch.has_value()) << leg.name;
    const double lengths[3] = {leg.yaw_pitch_pitch->coxa, leg.yaw_pitch_pitch->femur,
                               leg.yaw_pitch_pitch->tibia};
    for (int i = 0; i < 3; ++i) {
      const Inertial& l = leg.joints[static_cast<std::size_t>(i)].link;
      EXPECT_NEAR(l.inertia(0, 0), l.mass * radii[i] * radii[i] / 2, 1e-12);
      EXPECT_NEAR(l.inertia(1, 1),
                  l.mass * (3 * radii[i] * radii[i] + lengths[i] * lengths[i]) / 12, 1e-12);
      EXPECT_NEAR(l.com.x(), lengths[i] / 2, 1e-15);
    }
  }
  const Inertial& b = r.body().inertial;
  const Eigen::Vector3d size = r.body().shapes.at(0).size;
  EXPECT_NEAR(b.inertia(0, 0), b.mass * (size.y() * size.y() + size.z() * size.z()) / 12, 1e-12);
  EXPECT_NEAR(b.inertia(2, 2), b.mass * (size.x() * size.x() + size.y() * size.y()) / 12, 1e-12);
  EXPECT_NEAR(r.leg(0).joints[2].lower, -160 * M_PI / 180, 1e-15);
  EXPECT_NEAR(r.leg(0).joints[0].max_torque, 4.0, 0);
}

TEST(RobotFile, EveryErrorIsReportedWithItsPlace) {
  const std::string path = write_temp("bad_robot.yaml", R"(name: broken
body: {size: [0.2, 0.1], mass: -1, inertia: [1, 1, 5]}
leg_defaults:
  links:
    coxa:  {length: 0.05, mass: 0.05, com: [0.025, 0, 0], radius: 0.01, inertia: [1e-6, 1e-5, 1e-5]}
    femur: {length: 0.08, mass: 0.08, com: [0.04, 0, 0], radius: 0.01, inertia: [1e-6, 1e-5, 1e-5]}
  joints:
    coxa:  {lower_deg: 60, upper_deg: -60, max_torque: 4, max_speed: 6}
    femur: {lower_deg: -90, upper_deg: 90, max_torque: 4, max_speed: 6}
    tibia: {lower_deg: -160, upper_deg: 0, max_torque: 4, max_speed: 6, damper: 1}
  foot_radius: 0.012
legs:
  - {name: L1, mount: [0.1, 0.1, 0], yaw_deg: 45}
  - {name: L1, mount: [0.1, -0.1, 0], yaw_deg: -45}
nominal_stance: {coxa: 0, femur: 0.3, tibia: -1.7}
)");
  try {
    load_robot_file(path);
    FAIL() << "a broken robot file was accepted";
  } catch (const InputError& e) {
    const std::string all = e.what();
    EXPECT_NE(all.find(path + ":2:14: body.size: expected a list of 3 numbers"), std::string::npos)
        << all;
    EXPECT_NE(all.find(path + ":2:32: body.mass: -1 is below the minimum"), std::string::npos)
        << all;
    EXPECT_NE(all.find("body.inertia: moments break the triangle inequality"), std::string::npos)
        << all;
    EXPECT_NE(all.find("leg_defaults.links.tibia: is required but missing"), std::string::npos)
        << all;
    EXPECT_NE(all.find("leg_defaults.joints.coxa.lower_deg: must be below upper_deg"),
              std::string::npos)
        << all;
    EXPECT_NE(all.find(":10:73: leg_defaults.joints.tibia.damper: unknown key"), std::string::npos)
        << all;
    EXPECT_NE(all.find("legs[1].name: leg name 'L1' is used twice"), std::string::npos) << all;
    // Shared defaults are read once: each of their errors appears once, not once per leg.
    EXPECT_EQ(e.diagnostics().size(), 8u) << all;
    // The swapped coxa limits also leave the nominal coxa angle outside them.
    EXPECT_NE(all.find(":15:24: nominal_stance.coxa: is outside leg L1's joint limits"),
              std::string::npos)
        << all;
  }
}

TEST(RobotFile, MissingAndMalformedFilesNameTheFile) {
  EXPECT_THROW(
      {
        try {
          load_robot_file("/nonexistent/robot.yaml");
        } catch (const InputError& e) {
          EXPECT_STREQ(e.what(), "/nonexistent/robot.yaml: file not found");
          throw;
        }
      },
      InputError);
  const std::string path = write_temp("syntax.yaml", "name: [unclosed\nbody: {");
  try {
    load_robot_file(path);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(path + ":", 0), 0u) << e.what();
    EXPECT_NE(std::string(e.what()).find("YAML syntax error"), std::string::npos) << e.what();
  }
  std::string deep;
  for (int i = 0; i < 200; ++i) deep += "[";
  const std::string deep_path = write_temp("deep.yaml", deep);
  EXPECT_THROW(load_robot_file(deep_path), InputError);
}

// foot_friction: 1 unless given, in leg_defaults for every leg or in a leg for its own foot.
TEST(RobotFile, FootFrictionFromLegDefaultsOrTheLeg) {
  std::string text = test::read_file(test::source_path("configs/robots/hexapod.yaml"));
  const RobotModel plain = load_robot_file(test::source_path("configs/robots/hexapod.yaml"));
  for (const LegModel& leg : plain.legs()) EXPECT_EQ(leg.foot_friction, 1.0);
  const std::string radius = "  foot_radius: 0.012\n";
  ASSERT_NE(text.find(radius), std::string::npos);
  text.replace(text.find(radius), radius.size(), radius + "  foot_friction: 0.7\n");
  const std::string l1 = "name: L1,";
  ASSERT_NE(text.find(l1), std::string::npos);
  text.replace(text.find(l1), l1.size(), l1 + " foot_friction: 0.3,");
  const RobotModel r = load_robot_file(write_temp("friction.yaml", text));
  for (const LegModel& leg : r.legs()) EXPECT_EQ(leg.foot_friction, leg.name == "L1" ? 0.3 : 0.7);
}

}  // namespace
}  // namespace gaitlab
