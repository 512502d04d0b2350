// The built-in gaits: their patterns as the chapter gives them, and the contract every gait keeps.
#include <gtest/gtest.h>

#include <vector>

#include "gaitlab/testing/plugin_test_kit.hpp"

namespace gaitlab {
namespace {

namespace kit = gaitlab::testing;

PluginPtr<Gait> make_gait(const std::string& name, const std::string& params = "{}") {
  auto gait = kit::create<Gait>(
      kit::load_module(std::string(GAITLAB_BUILD_PLUGIN_DIR) + "/gaitlab-gait-" + name + ".so"),
      params);
  gait->prepare(kit::reference_hexapod());
  return gait;
}

// Legs in the air at t, by name.
std::string swinging(Gait& gait, double t) {
  std::string out;
  const auto& robot = kit::reference_hexapod();
  const auto phases = kit::phases_at(gait, robot, t);
  for (std::size_t i = 0; i < phases.size(); ++i) {
    if (phases[i].swing) out += (out.empty() ? "" : " ") + robot.leg(i).name;
  }
  return out;
}

TEST(Gaits, WaveLiftsOneLegAtATimeRearToFront) {
  auto gait = make_gait("wave");
  const double T = gait->cycle_time();
  const char* order[] = {"L3", "L2", "L1", "R3", "R2", "R1"};
  for (int k = 0; k < 6; ++k) EXPECT_EQ(swinging(*gait, (k + 0.5) * T / 6), order[k]) << k;
  EXPECT_NEAR(gait->duty_factor(), 5.0 / 6, 1e-15);
}

TEST(Gaits, RippleSwingsTwoLegsOnOppositeSides) {
  auto gait = make_gait("ripple");
  const double T = gait->cycle_time();
  // Offsets L3 0, L2 1/3, L1 2/3, R3 1/2, R2 5/6, R1 1/6 with a swing of 1/3 cycle.
  EXPECT_EQ(swinging(*gait, 0.05 * T), "L3 R2");
  EXPECT_EQ(swinging(*gait, 0.25 * T), "L3 R1");
  EXPECT_EQ(swinging(*gait, 0.40 * T), "L2 R1");
  EXPECT_EQ(swinging(*gait, 0.60 * T), "L2 R3");
  EXPECT_EQ(swinging(*gait, 0.75 * T), "L1 R3");
  EXPECT_EQ(swinging(*gait, 0.90 * T), "L1 R2");
}

TEST(Gaits, TripodAlternatesItsTwoTripods) {
  auto gait = make_gait("tripod");
  EXPECT_EQ(swinging(*gait, 0.1), "L1 L3 R2");
  EXPECT_EQ(swinging(*gait, 0.6), "L2 R1 R3");
}

TEST(Gaits, EveryBuiltInGaitKeepsTheContract) {
  for (const char* name : {"wave", "ripple", "tripod"}) {
    auto gait = make_gait(name);
    EXPECT_TRUE(kit::check_gait_contract(*gait, kit::reference_hexapod())) << name;
  }
}

// On the sample quadruped: a diagonal pair in the air, the other pair half a cycle later,
// and the contract kept.
TEST(Gaits, TrotSwingsDiagonalPairsInTurn) {
  const RobotModel& robot = kit::sample_quadruped();
  auto gait = kit::create<Gait>(
      kit::load_module(std::string(GAITLAB_BUILD_PLUGIN_DIR) + "/gaitlab-gait-trot.so"));
  gait->prepare(robot);
  EXPECT_TRUE(kit::check_gait_contract(*gait, robot));
  const auto pair_at = [&](double t) {
    std::vector<Eigen::Vector3d> mounts;
    const auto phases = kit::phases_at(*gait, robot, t);
    for (std::size_t i = 0; i < phases.size(); ++i)
      if (phases[i].swing) mounts.push_back(robot.leg(i).mount);
    return mounts;
  };
  const double T = gait->cycle_time();
  for (const double t : {0.05 * T, 0.55 * T}) {
    const auto pair = pair_at(t);
    ASSERT_EQ(pair.size(), 2u) << "t = " << t;
    EXPECT_LT(pair[0].x() * pair[1].x(), 0) << "one fore and one hind leg, t = " << t;
    EXPECT_LT(pair[0].y() * pair[1].y(), 0) << "one left and one right leg, t = " << t;
  }
  // The second pair is the other diagonal: no leg of the first.
  const auto first = pair_at(0.05 * T), second = pair_at(0.55 * T);
  for (const auto& m : first) {
    for (const auto& n : second) EXPECT_GT((m - n).norm(), 1e-6);
  }
}

TEST(Gaits, TheContractCatchesAFalseClaimOfStability) {
  // Every leg of one side in the air together: not statically stable, and the check says so.
  auto gait = make_gait("wave", "{duty_factor: 0.5, offsets: [0, 0, 0, 0.5, 0.5, 0.5]}");
  const auto result = kit::check_gait_contract(*gait, kit::reference_hexapod());
  EXPECT_FALSE(result);
  EXPECT_NE(std::string(result.message()).find("outside the support polygon"), std::string::npos)
      << result.message();
}

TEST(Gaits, OffsetsMustCoverEveryLeg) {
  auto module = kit::load_module(std::string(GAITLAB_BUILD_PLUGIN_DIR) + "/gaitlab-gait-wave.so");
  auto gait = kit::create<Gait>(module, "{offsets: [0, 0.5]}");
  EXPECT_THROW(gait->prepare(kit::reference_hexapod()), std::invalid_argument);
  EXPECT_EQ(kit::validation_errors(*module, "{duty_factor: 1.4}"),
            std::vector<std::string>{
                "<params>:1:15: params.duty_factor: 1.4 is above the maximum 0.999"});
}

}  // namespace
}  // namespace gaitlab
