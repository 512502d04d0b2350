// A robot model written back as URDF, for tools that read URDF: what `gaitlab robot export`
// writes.
#pragma once

#include <string>

#include "gaitlab/robot/robot_model.hpp"

namespace gaitlab {

// The robot as URDF text (17 significant digits, so importing it gives the same numbers) and
// the overlay that carries what URDF has no element for (stance, servo gains, armature).
std::string export_urdf(const RobotModel& robot);
std::string export_overlay(const RobotModel& robot);

}  // namespace gaitlab
