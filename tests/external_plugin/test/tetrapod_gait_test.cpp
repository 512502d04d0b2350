// The third party's unit test, written with gaitlab::testing only.
#include <gtest/gtest.h>

#include "gaitlab/testing/plugin_test_kit.hpp"

namespace kit = gaitlab::testing;

TEST(TetrapodGait, KeepsTheGaitContract) {
  auto module = kit::load_module(TETRAPOD_MODULE);
  EXPECT_EQ(module->type_name(), "gait.tetrapod");
  auto gait = kit::create<gaitlab::Gait>(module, "{cycle_time: 2.0}");
  gait->prepare(kit::reference_hexapod());
  EXPECT_TRUE(kit::check_gait_contract(*gait, kit::reference_hexapod()));
}

TEST(TetrapodGait, SwingsOppositePairs) {
  auto gait = kit::create<gaitlab::Gait>(kit::load_module(TETRAPOD_MODULE));
  const auto& robot = kit::reference_hexapod();
  gait->prepare(robot);
  const auto phases = kit::phases_at(*gait, robot, 0.1);
  int swinging = 0;
  for (std::size_t i = 0; i < phases.size(); ++i) swinging += phases[i].swing ? 1 : 0;
  EXPECT_EQ(swinging, 2);
  EXPECT_TRUE(phases[static_cast<std::size_t>(robot.leg_index("L3"))].swing);
  EXPECT_TRUE(phases[static_cast<std::size_t>(robot.leg_index("R2"))].swing);
}

TEST(TetrapodGait, RejectsBadParams) {
  auto module = kit::load_module(TETRAPOD_MODULE);
  const auto errors = kit::validation_errors(*module, "{cycle_time: 0, stride: 1}");
  ASSERT_EQ(errors.size(), 2u);
  EXPECT_NE(errors[0].find("params.cycle_time: 0 is below the minimum 0.1"), std::string::npos)
      << errors[0];
  EXPECT_NE(errors[1].find("params.stride: unknown parameter"), std::string::npos) << errors[1];
}
