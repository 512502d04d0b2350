// Whether the robot has fallen (its body touched the ground or tipped over), sunk into the
// ground, or left the terrain.
#pragma once

#include <optional>
#include <string>
#include <vector>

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

// Checks the body's collision shapes (a box's corners, ...) against the terrain (geometry, so
// every backend gives the same answer) and its tilt. Built once per run: the shapes' points
// that can touch the ground first are found once, in the body frame, not at every step.
class FallCheck {
 public:
  FallCheck(const RobotModel& robot, const Heightfield& terrain, FallLimits limits = {});
  std::optional<FallReport> find(const RobotState& state) const;
  // Deeper than any contact lets a body sink: a point of the body's shapes, or a foot's
  // lowest point, more than kSinkDepth below the ground (an engine's soft contact
  // penetrates millimetres).
  static constexpr double kSinkDepth = 0.05;  // m
  std::optional<FallReport> sunk(const RobotState& state) const;
  // The body's origin or a foot outside the terrain's grid (where the ground is not known),
  // if one is: where it is.
  std::optional<Eigen::Vector3d> off_terrain(const RobotState& state) const;

 private:
  // A point of the body frame that can touch the ground first: a box's corner, a cylinder's
  // rim point, or (sphere_radius > 0) a sphere's centre, whose lowest point turns with the body.
  struct Candidate {
    Eigen::Vector3d point;
    double sphere_radius = 0;
  };
  bool over_terrain(const Eigen::Vector3d& p) const;
  static Eigen::Vector3d foot_position(const LegModel& leg, const RobotState& state,
                                       const Eigen::Matrix3d& body_to_world);
  std::vector<Candidate> candidates_;
  const RobotModel& robot_;
  const Heightfield& terrain_;
  FallLimits limits_;
};

}  // namespace gaitlab
