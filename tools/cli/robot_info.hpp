// gaitlab robot info / export: what gaitlab makes of a robot file, and the robot as URDF or
// as MuJoCo's MJCF.
#pragma once

#include <string>

#include "gaitlab/plugin/params.hpp"
#include "gaitlab/robot/robot_model.hpp"

namespace gaitlab::cli {

// Legs, joints (axes, limits, servo gains), masses, foot radii, the stance and its body
// height, every warning of the import.
std::string robot_info(const RobotModel& robot);

// Writes OUT.urdf and OUT.overlay.yaml; returns the two paths, one per line.
std::string export_robot(const RobotModel& robot, const std::string& out_urdf);
// The robot as physics.mujoco builds it with `mujoco_params` (its defaults, read from the
// plugin's schema), standing on flat ground, with its servos as actuators: OUT.xml and the
// ground's OUT.hfield.bin beside it. Returns both paths, one per line.
std::string export_robot_mjcf(const RobotModel& robot, const std::string& out_xml,
                              const Params& mujoco_params);

}  // namespace gaitlab::cli
