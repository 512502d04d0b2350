// Whether the robot has fallen: its body touched the ground or tipped over.
#pragma once

#include <optional>
#include <string>

#include "gaitlab/robot/robot_model.hpp"
#include "gaitlab/robot/robot_state.hpp"
#include "gaitlab/terrain/heightfield.hpp"

namespace gaitlab {

struct FallReport {
  std::string what;  // "body corner (0.12, -0.08, -0.025) 1.3 mm into the ground", ...
};

struct FallLimits {
  double tilt = 1.0;           // rad: roll or pitch beyond this has tipped over (57 deg)
  double ground_margin = 0.0;  // m: a body corner lower than this above the ground touches it
};

// Checks the body's collision shapes (a box's corners, ...) against the terrain (geometry, so every
// backend gives the same answer) and its tilt.
std::optional<FallReport> find_fall(const RobotModel& robot, const RobotState& state,
                                    const Heightfield& terrain, const FallLimits& limits = {});

}  // namespace gaitlab
