// A physics engine behind one interface (Bullet, ODE, ...).
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "gaitlab/plugin/abi.hpp"
#include "gaitlab/robot/robot_model.hpp"
#include "gaitlab/robot/robot_state.hpp"
#include "gaitlab/terrain/heightfield.hpp"

namespace gaitlab {

// What a backend can do, named so the validator can say which one a config needs.
enum Capability : std::uint32_t {
  kCapHeightfield = 1u << 0,         // collides feet with a Heightfield
  kCapTorqueMode = 1u << 1,          // JointCommand::Mode::Torque
  kCapPositionServo = 1u << 2,       // JointCommand::Mode::PositionServo
  kCapContactForceSplit = 1u << 3,   // normal and friction force reported separately
  kCapJointTorqueSensing = 1u << 4,  // RobotState::torque is what the joint transmits
  kCapFixedBase = 1u << 5,           // WorldSetup::fixed_base
  // Every contact point's friction force stays within its coefficient times its normal
  // force (sqrt(2) times that for a friction pyramid), as Coulomb's law bounds it.
  kCapFrictionBound = 1u << 6,
  // No command drives a joint past its max_speed (speed_limited_torque).
  kCapSpeedLimit = 1u << 7,
};
std::vector<std::string> capability_names(std::uint32_t capabilities);

struct JointCommand {
  using Mode = CommandMode;  // Torque or PositionServo (plugin/abi.hpp)
  Mode mode = Mode::Torque;
  Eigen::VectorXd torque;           // N m, per joint (Torque mode)
  Eigen::VectorXd target_position;  // rad (PositionServo mode)
  Eigen::VectorXd target_velocity;  // rad/s (PositionServo mode)
  Eigen::VectorXd feed_forward{};   // N m added to the servo's PD (PositionServo mode)
};

// The actuator's limits, as a URDF states them, independently: its torque within its peak
// (`effort`, JointModel::max_torque), and its speed within `velocity` (max_speed): the whole
// torque up to the speed, and no drive past it, as a servo whose velocity loop saturates.
//
// The torque a joint is given for the torque `tau` asked of it: tau within the peak, and in
// the direction tau drives, no more than brings the joint to its speed by the step's end.
// Where the joint would be then is predicted from the last step: its `rate` plus h times its
// acceleration `accel` over that step, `last_torque` having been applied. That holds whatever
// else acts on it (gravity, contacts, the other joints), so a loaded joint far from its speed
// keeps the torque that holds its load. The torque that moves it from the prediction to its
// speed is taken on the least inertia the joint moves (simulated_least_inertia): no joint
// passes its speed by its own drive, and one that moves more comes up to it over a few steps
// (the shortfall shrinks each step by the ratio of the two inertias). A joint knocked past
// its speed (by a contact, a falling leg) gets no drive in the direction it moves and no
// brake beyond what is asked: the torque is cut, never reversed. A joint without a speed
// limit, or whose least inertia is unknown, gets tau within the peak.
inline double speed_limited_torque(double tau, double rate, double accel, double last_torque,
                                   double max_torque, double max_speed, double h,
                                   double least_inertia) {
  if (tau == 0) return 0;
  const double bound = std::min(std::abs(tau), max_torque);
  const double sign = tau > 0 ? 1.0 : -1.0;
  if (!(max_speed < std::numeric_limits<double>::infinity()) || !(least_inertia > 0)) {
    return sign * bound;
  }
  const double predicted = sign * (rate + h * accel);
  const double allowed = sign * last_torque + (max_speed - predicted) * least_inertia / h;
  return sign * std::max(0.0, std::min(bound, allowed));
}
// The least inertia a joint moves as the backends simulate it: ServoDerivation's without the
// armature, which no backend simulates.
inline double simulated_least_inertia(const JointModel& joint) {
  return joint.servo.swing_inertia - joint.armature;
}

// Joint `i`'s feed-forward torque under a PositionServo command (N m; 0 where it has none).
inline double feed_forward(const JointCommand& command, Eigen::Index i) {
  return command.feed_forward.size() > i ? command.feed_forward[i] : 0.0;
}

// The torque joint `i` asks for under `command`: the commanded torque, or the position
// servo's PD at the physics rate (kp, kd) on the joint's angle q and rate, plus its feed-forward.
// Missing entries count as zero.
inline double commanded_torque(const JointCommand& command, Eigen::Index i, double q, double rate,
                               double kp, double kd) {
  if (command.mode == JointCommand::Mode::Torque) {
    return command.torque.size() > i ? command.torque[i] : 0.0;
  }
  if (command.target_position.size() <= i) return 0.0;
  const double target_rate = command.target_velocity.size() > i ? command.target_velocity[i] : 0.0;
  return kp * (command.target_position[i] - q) + kd * (target_rate - rate) +
         feed_forward(command, i);
}

// commanded_torque clamped to the actuator's peak torque, without the speed limit (which needs
// the last step): the servo law bare, as the physics benchmark's bare-MuJoCo baseline applies
// it. The backends apply speed_limited_torque.
inline double actuator_torque(const JointCommand& command, Eigen::Index i, double q, double rate,
                              double kp, double kd, double max_torque) {
  const double tau = commanded_torque(command, i, q, rate, kp, kd);
  return tau < -max_torque ? -max_torque : (tau > max_torque ? max_torque : tau);
}

struct WorldSetup {
  Eigen::Vector3d gravity{0, 0, -9.80665};  // m/s^2, world
  bool fixed_base = false;                  // body welded to the world (single-leg tests)
  BodyState initial_body;                   // body pose and twist at t = 0
  Eigen::VectorXd initial_q;                // rad, per joint; empty for the nominal stance
  std::uint64_t seed = 0;                   // for engines with internal randomness
};

// Thrown by step() when the engine itself finds the simulation blown up before gaitlab's own
// check could (MuJoCo refuses an acceleration beyond 1e10 and would restart the world): the
// run ends as a divergence, not as a plugin failure. what() is "QUANTITY = VALUE", the
// quantity named as find_divergence names them ("joint L1_tibia acceleration = 2.4e+10").
class DivergenceError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A backend class declares what it can do as descriptor data, read without creating one:
//   static constexpr std::uint32_t kCapabilities = kCapHeightfield | kCapTorqueMode | ...;
class PhysicsBackend {
 public:
  virtual ~PhysicsBackend() = default;
  // Builds a fresh world. May be called once per object.
  virtual void build(const RobotModel& robot, const Heightfield& terrain,
                     const WorldSetup& setup) = 0;
  virtual double timestep() const = 0;                  // s
  virtual void apply(const JointCommand& command) = 0;  // holds until the next apply
  virtual void step() = 0;                              // advances one timestep
  virtual void read(RobotState& state) const = 0;       // fills every sensed field
};

}  // namespace gaitlab
