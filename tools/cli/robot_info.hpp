// gaitlab robot info / export: what gaitlab makes of a robot file, and the robot as URDF.
#pragma once

#include <string>

#include "gaitlab/robot/robot_model.hpp"

namespace gaitlab::cli {

// Legs, joints (axes, limits, servo gains), masses, foot radii, the stance and its body
// height, every warning of the import.
std::string robot_info(const RobotModel& robot);

// Writes OUT.urdf and OUT.overlay.yaml; returns the two paths, one per line.
std::string export_robot(const RobotModel& robot, const std::string& out_urdf);

}  // namespace gaitlab::cli
