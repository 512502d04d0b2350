// Robots from URDF (parsed by liburdfdom), and back to URDF.
//
// Import: fixed joints are merged (masses, centres of mass and inertias lumped into the
// parent by the parallel-axis theorem); the root's merged body is the floating base; every
// chain from it to a leaf with at least two revolute (or continuous) joints is a leg, whose
// foot is the sphere collision on its last link or a fixed leaf child of it. An overlay (a
// YAML file NAME.overlay.yaml beside NAME.urdf, or the mapping of a config's `robot:`) names
// legs and feet, sets foot radii, the standing posture, actuator limits and servo gains;
// without it a URDF stands on defaults (a stance derived from the geometry, see
// derive_stance). Every refusal names the file, the element (and its line) and what to do.
#pragma once

#include <yaml-cpp/yaml.h>

#include <memory>
#include <string>

#include "gaitlab/robot/robot_model.hpp"

namespace gaitlab {

// Where a robot comes from: a robot file and, for a URDF, an overlay (null for none; then a
// FILE.overlay.yaml beside FILE.urdf is read if there is one). `overlay_file` names the file
// the overlay's marks refer to, for error locations. (The node is held by pointer so that a
// RobotSource moves without throwing.)
struct RobotSource {
  std::string file;
  std::shared_ptr<const YAML::Node> overlay;
  std::string overlay_file;
};

// Loads a robot from gaitlab's YAML or a URDF. Throws InputError.
RobotModel load_robot(const RobotSource& source);

// A URDF held as text (no overlay; `source_name` names it in messages). Throws InputError.
RobotModel load_urdf_text(const std::string& text, const std::string& source_name);

// The overlay file that belongs beside a URDF: robots/quad.urdf -> robots/quad.overlay.yaml.
std::string overlay_path_for(const std::string& urdf_path);

// The standing posture of one leg from its workspace, with its foot 0.71 of its reach below
// its first joint: the foothold under or outward of the joint (away from the body's centre)
// that leaves the most room for a step within the joint limits (docs/robots.md, "Stance and
// stride"; a robot's stance chooses one height for all legs). Empty when none is reached.
LegVector derive_stance(const LegModel& leg, const Eigen::Vector3d& body_centre);

}  // namespace gaitlab
