// Detecting a simulation that has blown up, before a NaN reaches a result file.
#pragma once

#include <optional>
#include <string>

#include "gaitlab/robot/robot_state.hpp"

namespace gaitlab {

// Bounds far beyond anything a walking robot reaches; past them the integration has failed.
struct DivergenceLimits {
  double position = 1e4;          // m
  double linear_velocity = 1e3;   // m/s
  double angular_velocity = 1e4;  // rad/s
  double joint_rate = 1e4;        // rad/s
  double torque = 1e6;            // N m
  double force = 1e7;             // N
};

// The first quantity of `state` that is not finite or is beyond `limits`, named with its
// value ("L1 femur rate = nan"), or nothing when the state is sound.
std::optional<std::string> find_divergence(const RobotModel& robot, const RobotState& state,
                                           const DivergenceLimits& limits = {});

}  // namespace gaitlab
