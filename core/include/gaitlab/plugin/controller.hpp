// Turns desired joint motion and the measured state into joint commands.
#pragma once

#include <Eigen/Core>

#include "gaitlab/plugin/physics_backend.hpp"
#include "gaitlab/plugin/summary.hpp"
#include "gaitlab/robot/robot_model.hpp"
#include "gaitlab/robot/robot_state.hpp"

namespace gaitlab {

struct JointTargets {
  Eigen::VectorXd q;    // rad
  Eigen::VectorXd qd;   // rad/s
  Eigen::VectorXd qdd;  // rad/s^2
  // N m: the torque each joint is planned to carry, its leg's weight and a foot down's share
  // of the robot's (a servo's feed-forward); empty or missing entries: none planned. Its
  // initialiser keeps JointTargets{q, qd, qdd} free of -Wmissing-field-initializers.
  Eigen::VectorXd tau{};
};

// A controller class declares the command mode compute() produces as descriptor data:
//   static constexpr gaitlab::CommandMode kCommandMode = gaitlab::CommandMode::Torque;
class Controller {
 public:
  virtual ~Controller() = default;
  virtual void prepare(const RobotModel& robot) = 0;
  virtual void compute(const RobotState& measured, const JointTargets& desired,
                       JointCommand& out) = 0;
  // The controller's section of summary.json at the end of a run (e.g. clamping counts).
  virtual SummarySection summary() const { return {}; }
};

}  // namespace gaitlab
