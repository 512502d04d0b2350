// How a run's world moves from one step to the next: a physics backend integrating the
// commanded torques, or (without physics) the robot put exactly where the plan says. The
// simulation's step loop is the same for both.
#pragma once

#include <memory>

#include "built_run.hpp"

namespace gaitlab {

class Stepper {
 public:
  virtual ~Stepper() = default;
  // Whether the state is measured (the planner, the checks and the channels see it).
  virtual bool sensed() const = 0;
  // Before planning: the state at this step (a sensed world's; the loop checks it).
  virtual void sense(RobotState& state) = 0;
  // After planning: where the plan puts the robot, for a world that is not simulated.
  virtual void follow(const MotionPlan& plan, RobotState& state) = 0;
  virtual void actuate(const JointCommand& command) = 0;
  virtual void advance() = 0;  // one timestep on
};

// The physics stepper when the run has a backend, else the kinematic one.
std::unique_ptr<Stepper> make_stepper(BuiltRun& run);

}  // namespace gaitlab
