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

// What the ground check sees at a step, the gravest first: the robot off the terrain's grid,
// sunk deeper than any contact allows, or fallen (touching, tipped over).
struct GroundReport {
  enum class Kind { LeftTerrain, Sank, Fell };
  Kind kind = Kind::Fell;
  std::string what;                // a sentence
  Eigen::Vector3d where{0, 0, 0};  // LeftTerrain: the point off the grid (body or foot), m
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
  // Fallen: a body point touching the ground, or the body tilted past the limit.
  std::optional<FallReport> find(const RobotState& state) const;
  // Deeper than any contact lets a body sink: a point of the body's shapes, or a foot's
  // lowest point, more than kSinkDepth below the ground (an engine's soft contact
  // penetrates millimetres).
  static constexpr double kSinkDepth = 0.05;  // m
  // The step's one look at the ground, the body's pose and the feet found once: the body's
  // origin or a foot outside the terrain's grid (where the ground is not known), else
  // sunk, else fallen (find).
  std::optional<GroundReport> check(const RobotState& state);

 private:
  // A point of the body frame that can touch the ground first: a box's corner, a cylinder's
  // rim point, or (sphere_radius > 0) a sphere's centre, whose lowest point turns with the body.
  struct Candidate {
    Eigen::Vector3d point;
    double sphere_radius = 0;
  };
  std::optional<FallReport> find(const RobotState& state, const Eigen::Matrix3d& R) const;
  std::optional<FallReport> sunk(const RobotState& state, const Eigen::Matrix3d& R) const;
  bool over_terrain(const Eigen::Vector3d& p) const;
  std::vector<Candidate> candidates_;
  std::vector<Eigen::Vector3d> feet_;  // world, at the step check() looks at
  const RobotModel& robot_;
  const Heightfield& terrain_;
  FallLimits limits_;
};

}  // namespace gaitlab
