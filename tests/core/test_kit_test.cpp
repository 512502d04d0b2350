// The test kit's drivers for analysers and controllers, on fixtures with known answers.
#include <gtest/gtest.h>

#include "gaitlab/testing/plugin_test_kit.hpp"

namespace gaitlab {
namespace {

namespace kit = gaitlab::testing;

std::string kit_fixture(const std::string& name) {
  return std::string(GAITLAB_FIXTURE_DIR) + "/kit/gaitlab-" + name + ".so";
}

TEST(TestKit, RunsAnAnalyserOverHandMadeStates) {
  auto analyser = kit::create<Analyser>(kit::load_module(kit_fixture("analyser-kitanalyser")));
  const RobotModel& robot = kit::reference_hexapod();
  std::vector<RobotState> states(3, kit::standing_state(robot));
  states[1].time = 0.1;
  states[1].feet[2].in_contact = false;  // L3 lifts off
  states[1].feet[0].normal_force = {0, 0, 7.5};
  states[2].time = 0.2;
  const kit::AnalyserOutput out = kit::run_analyser(*analyser, robot, states);
  ASSERT_EQ(out.channels, std::vector<std::string>{"max_normal_force[N]"});
  ASSERT_EQ(out.rows.size(), 3u);
  EXPECT_DOUBLE_EQ(out.rows[1][0], 7.5);
  ASSERT_EQ(out.events.size(), 1u);
  EXPECT_EQ(out.events[0].type, "lift_off");
  EXPECT_EQ(out.events[0].subject, "L3");
  EXPECT_DOUBLE_EQ(out.events[0].time, 0.1);
  EXPECT_EQ(std::get<std::int64_t>(out.summary.at("steps")), 3);
  // Read through the context the analyser kept from prepare(): it outlives finish().
  EXPECT_GT(std::get<double>(out.summary.at("terrain_width")), 0.0);
}

// The kit's robots besides the reference hexapod: the sample URDFs and a zoo robot, loaded
// as a run loads them (derived stance and gains), and a gait's contract checked on each.
TEST(TestKit, OffersTheSampleRobotsAndAZooRobot) {
  EXPECT_EQ(kit::sample_quadruped().leg_count(), 4u);
  EXPECT_EQ(kit::sideways_hexapod().leg_count(), 6u);
  const RobotModel& octopod = kit::zoo_octopod();
  EXPECT_EQ(octopod.leg_count(), 8u);
  EXPECT_GT(octopod.step_room(), 0.0);
  for (const RobotModel* robot : {&kit::sample_quadruped(), &kit::zoo_octopod()}) {
    auto wave = kit::create<Gait>(
        kit::load_module(std::string(GAITLAB_BUILD_PLUGIN_DIR) + "/gaitlab-gait-wave.so"));
    wave->prepare(*robot);
    EXPECT_TRUE(kit::check_gait_contract(*wave, *robot)) << robot->name();
  }
}

TEST(TestKit, RunsAControllerOnAGivenState) {
  auto controller =
      kit::create<Controller>(kit::load_module(kit_fixture("controller-kitcontroller")), "{kp: 3}");
  const RobotModel& robot = kit::reference_hexapod();
  const RobotState measured = kit::standing_state(robot);
  JointTargets desired{measured.q, measured.qd, measured.qdd};
  desired.q[4] += 0.1;  // L2 femur
  const JointCommand c = kit::command_for(*controller, measured, desired);
  EXPECT_EQ(c.mode, JointCommand::Mode::Torque);
  EXPECT_NEAR(c.torque[4], 0.3, 1e-12);
  EXPECT_NEAR(c.torque.cwiseAbs().sum(), 0.3, 1e-12);
}

}  // namespace
}  // namespace gaitlab
