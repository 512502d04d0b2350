#include "stepper.hpp"

namespace gaitlab {
namespace {

class PhysicsStepper final : public Stepper {
 public:
  explicit PhysicsStepper(PhysicsBackend& physics) : physics_(physics) {}
  bool sensed() const override { return true; }
  void sense(RobotState& state) override { physics_.read(state); }
  void follow(const MotionPlan&, RobotState&) override {}
  void actuate(const JointCommand& command) override { physics_.apply(command); }
  void advance() override { physics_.step(); }

 private:
  PhysicsBackend& physics_;
};

// Kinematics only: the robot is where the plan puts it, its feet down unless they swing.
class KinematicStepper final : public Stepper {
 public:
  bool sensed() const override { return false; }
  void sense(RobotState&) override {}
  void follow(const MotionPlan& plan, RobotState& state) override {
    state.body.position = plan.body_position;
    state.body.orientation = Eigen::AngleAxisd(plan.body_yaw, Eigen::Vector3d::UnitZ());
    state.q = plan.targets.q;
    state.qd = plan.targets.qd;
    state.qdd = plan.targets.qdd;
    for (std::size_t leg = 0; leg < state.feet.size(); ++leg) {
      state.feet[leg].in_contact = !plan.phases[leg].swing;
      state.feet[leg].point = plan.feet[leg];
    }
  }
  void actuate(const JointCommand&) override {}
  void advance() override {}
};

}  // namespace

std::unique_ptr<Stepper> make_stepper(BuiltRun& run) {
  if (run.physics) return std::make_unique<PhysicsStepper>(*run.physics);
  return std::make_unique<KinematicStepper>();
}

}  // namespace gaitlab
