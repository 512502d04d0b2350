// A physics engine behind one interface (Bullet, ODE, ...).
#pragma once

#include <Eigen/Core>
#include <cstdint>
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
};
std::vector<std::string> capability_names(std::uint32_t capabilities);

struct JointCommand {
  using Mode = CommandMode;  // Torque or PositionServo (plugin/abi.hpp)
  Mode mode = Mode::Torque;
  Eigen::VectorXd torque;           // N m, per joint (Torque mode)
  Eigen::VectorXd target_position;  // rad (PositionServo mode)
  Eigen::VectorXd target_velocity;  // rad/s (PositionServo mode)
};

// The actuator torque joint `i` exerts for `command`: the commanded torque, or the position
// servo's PD at the physics rate (kp, kd) on the joint's angle q and rate; clamped to the
// actuator's peak torque. Missing entries count as zero. Shared by the backends so they
// differ only in their physics.
inline double actuator_torque(const JointCommand& command, Eigen::Index i, double q, double rate,
                              double kp, double kd, double max_torque) {
  double tau = 0;
  if (command.mode == JointCommand::Mode::Torque) {
    tau = command.torque.size() > i ? command.torque[i] : 0.0;
  } else if (command.target_position.size() > i) {
    const double target_rate =
        command.target_velocity.size() > i ? command.target_velocity[i] : 0.0;
    tau = kp * (command.target_position[i] - q) + kd * (target_rate - rate);
  }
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
