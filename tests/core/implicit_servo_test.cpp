// The implicit servo (`servo: implicit`) of physics.ode (the PD solved with the step as ODE's
// joint motor) and physics.mujoco (kd as MuJoCo's implicit joint damping): stable at a
// stiffness the explicit torque cannot integrate, and holding its target with the sag its kp
// gives under load.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <limits>

#include "gaitlab/plugin/physics_backend.hpp"
#include "gaitlab/testing/plugin_test_kit.hpp"
#include "test_util.hpp"

namespace gaitlab {
namespace {

namespace kit = gaitlab::testing;

// The reference hexapod hung by its body, every joint asked to move 0.1 rad from its stance
// and hold there for 0.3 s: the largest error over the last 0.1 s (infinite where the engine
// finds the simulation blown up).
double hold_error(const std::string& backend, const std::string& params) {
  const RobotModel& robot = kit::reference_hexapod();
  auto physics =
      kit::create<PhysicsBackend>(kit::load_module(std::string(GAITLAB_BUILD_PLUGIN_DIR) +
                                                   "/gaitlab-physics-" + backend + ".so"),
                                  params);
  WorldSetup setup;
  setup.fixed_base = true;
  setup.initial_body.position = {0, 0, 1.0};
  setup.initial_q = robot.standing_q();
  physics->build(robot, Heightfield::flat(4, 0.5, 0, 0.8), setup);
  JointCommand command;
  command.mode = JointCommand::Mode::PositionServo;
  command.target_position = robot.standing_q().array() + 0.1;
  command.target_velocity = Eigen::VectorXd::Zero(command.target_position.size());
  RobotState state(robot);
  double worst = 0;
  const int steps = static_cast<int>(std::lround(0.3 / physics->timestep()));
  for (int k = 1; k <= steps; ++k) {
    physics->apply(command);
    try {
      physics->step();
    } catch (const DivergenceError&) {
      return std::numeric_limits<double>::infinity();  // the engine found it blown up
    }
    physics->read(state);
    const double error = (state.q - command.target_position).cwiseAbs().maxCoeff();
    if (!std::isfinite(error)) return error;
    if (k * physics->timestep() > 0.2) worst = std::max(worst, error);
  }
  return worst;
}

class ImplicitServo : public ::testing::TestWithParam<std::string> {};

TEST_P(ImplicitServo, IsStableWhereTheExplicitStepIsNot) {
  if (GetParam() == "ode") GAITLAB_SKIP_UNLESS_BUILT(GAITLAB_WITH_ODE);
  if (GetParam() == "mujoco") GAITLAB_SKIP_UNLESS_BUILT(GAITLAB_WITH_MUJOCO);
  // kd 5 N m s/rad on links of 2e-4 to 1.5e-3 kg m^2: kd h / I is 3 to 25 at 1 ms, past the
  // 2 an explicit step damps (kp 200 keeps sqrt(kp / I) h at 1 or less, which MuJoCo, whose
  // stiffness stays explicit, needs).
  const double implicit = hold_error(GetParam(), "{servo: implicit, servo_kp: 200, servo_kd: 5}");
  const double explicit_error =
      hold_error(GetParam(), "{servo: explicit, servo_kp: 200, servo_kd: 5}");
  std::cout << "hold error: implicit " << implicit << " rad, explicit " << explicit_error
            << " rad\n";
  // The legs' weight (under 1 N m at any joint) sags a 200 N m/rad servo by < 0.005 rad.
  EXPECT_LT(implicit, 0.005);
  // The explicit damping overshoots each step: it diverges, or chatters far off its target.
  EXPECT_FALSE(explicit_error < 0.05) << explicit_error;
}

// At the reference hexapod's own gains (kp 40, kd 0.1) the two servos hold the same posture:
// the sag under the legs' weight is a property of kp, not of how the step integrates it.
TEST_P(ImplicitServo, AtTheChaptersGainsHoldsThePostureTheExplicitServoHolds) {
  if (GetParam() == "ode") GAITLAB_SKIP_UNLESS_BUILT(GAITLAB_WITH_ODE);
  if (GetParam() == "mujoco") GAITLAB_SKIP_UNLESS_BUILT(GAITLAB_WITH_MUJOCO);
  const double implicit = hold_error(GetParam(), "{servo: implicit}");
  const double explicit_error = hold_error(GetParam(), "{servo: explicit}");
  std::cout << "hold error at kp 40: implicit " << implicit << " rad, explicit " << explicit_error
            << " rad\n";
  EXPECT_GT(implicit, 0);
  EXPECT_NEAR(implicit, explicit_error, 0.1 * explicit_error);
}

INSTANTIATE_TEST_SUITE_P(OdeAndMujoco, ImplicitServo, ::testing::Values("ode", "mujoco"));

}  // namespace
}  // namespace gaitlab
