// A RobotModel written as URDF: one link per joint's moving body (with its visuals), a fixed
// foot link with the foot's sphere, the body's collision shapes and visuals; and the overlay
// with what URDF cannot say.
#include "gaitlab/export/urdf_export.hpp"

#include <cmath>
#include <filesystem>
#include <sstream>

#include "../common/xml_text.hpp"
#include "gaitlab/robot/kinematics.hpp"

namespace gaitlab {
namespace {

using xml::num;
using xml::triple;

std::string origin(const Eigen::Vector3d& xyz, const Eigen::Matrix3d& rotation) {
  return "<origin xyz=\"" + triple(xyz) + "\" rpy=\"" + triple(matrix_to_rpy(rotation)) + "\"/>";
}

std::string inertial(const Inertial& in) {
  const Eigen::Matrix3d& i = in.inertia;
  return "    <inertial>\n      " + origin(in.com, Eigen::Matrix3d::Identity()) +
         "\n      <mass value=\"" + num(in.mass) + "\"/>\n      <inertia ixx=\"" + num(i(0, 0)) +
         "\" ixy=\"" + num(i(0, 1)) + "\" ixz=\"" + num(i(0, 2)) + "\" iyy=\"" + num(i(1, 1)) +
         "\" iyz=\"" + num(i(1, 2)) + "\" izz=\"" + num(i(2, 2)) + "\"/>\n    </inertial>\n";
}

// A <collision> or <visual> element: its placement in the link and its geometry.
std::string placed(const char* element, const Eigen::Vector3d& position,
                   const Eigen::Matrix3d& rotation, const std::string& geometry) {
  return std::string("    <") + element + ">\n      " + origin(position, rotation) +
         "\n      <geometry>" + geometry + "</geometry>\n    </" + element + ">\n";
}

std::string shape(const BodyShape& s) {
  std::string geometry;
  switch (s.kind) {
    case BodyShape::Kind::Box: geometry = "<box size=\"" + triple(s.size) + "\"/>"; break;
    case BodyShape::Kind::Sphere: geometry = "<sphere radius=\"" + num(s.size.x()) + "\"/>"; break;
    case BodyShape::Kind::Cylinder:
      geometry =
          "<cylinder radius=\"" + num(s.size.x()) + "\" length=\"" + num(s.size.y()) + "\"/>";
      break;
  }
  return placed("collision", s.position, s.rotation, geometry);
}

// How a link looks, as the robot file said (the replay page's, and a viewer's elsewhere).
std::string visual(const Visual& v) {
  std::string geometry;
  switch (v.kind) {
    case Visual::Kind::Box: geometry = "<box size=\"" + triple(v.size) + "\"/>"; break;
    case Visual::Kind::Sphere: geometry = "<sphere radius=\"" + num(v.size.x()) + "\"/>"; break;
    case Visual::Kind::Cylinder:
      geometry =
          "<cylinder radius=\"" + num(v.size.x()) + "\" length=\"" + num(v.size.y()) + "\"/>";
      break;
    case Visual::Kind::Mesh:
      geometry = "<mesh filename=\"" + v.mesh + "\" scale=\"" + triple(v.size) + "\"/>";
      break;
  }
  return placed("visual", v.position, v.rotation, geometry);
}

}  // namespace

std::string export_urdf(const RobotModel& robot) {
  std::ostringstream out;
  out << "<?xml version=\"1.0\"?>\n<!-- Written by gaitlab robot export from "
      << std::filesystem::path(robot.source_file()).filename().string()
      << "; the stance and servo gains are in the overlay beside it. -->\n"
      << "<robot name=\"" << robot.name() << "\">\n";
  out << "  <link name=\"body\">\n" << inertial(robot.body().inertial);
  for (const BodyShape& s : robot.body().shapes) out << shape(s);
  for (const Visual& v : robot.body().visuals) out << visual(v);
  out << "  </link>\n";
  for (const LegModel& leg : robot.legs()) {
    std::string parent = "body";
    for (std::size_t i = 0; i < leg.joints.size(); ++i) {
      const JointModel& j = leg.joints[i];
      const std::string link = j.name + "_link";
      const bool continuous = !std::isfinite(j.lower) || !std::isfinite(j.upper);
      out << "  <link name=\"" << link << "\">\n" << inertial(j.link);
      for (const Visual& v : j.visuals) out << visual(v);
      out << "  </link>\n";
      out << "  <joint name=\"" << j.name << "\" type=\""
          << (continuous ? "continuous" : "revolute") << "\">\n    <parent link=\"" << parent
          << "\"/>\n    <child link=\"" << link << "\"/>\n    "
          << (i == 0 ? origin(leg.mount, leg.mount_rotation) : origin(j.origin, j.origin_rotation))
          << "\n    <axis xyz=\"" << triple(j.axis) << "\"/>\n    <limit";
      if (!continuous) out << " lower=\"" << num(j.lower) << "\" upper=\"" << num(j.upper) << "\"";
      out << " effort=\"" << num(j.max_torque) << "\" velocity=\""
          << num(std::isfinite(j.max_speed) ? j.max_speed : 0.0) << "\"/>\n";
      if (j.damping > 0 || j.friction > 0) {
        out << "    <dynamics";
        if (j.damping > 0) out << " damping=\"" << num(j.damping) << "\"";
        if (j.friction > 0) out << " friction=\"" << num(j.friction) << "\"";
        out << "/>\n";
      }
      out << "  </joint>\n";
      parent = link;
    }
    const std::string foot = leg.name + "_foot";
    out << "  <link name=\"" << foot << "\">\n    <collision>\n      <geometry><sphere radius=\""
        << num(leg.foot_radius) << "\"/></geometry>\n    </collision>\n  </link>\n";
    out << "  <joint name=\"" << foot << "_fixed\" type=\"fixed\">\n    <parent link=\"" << parent
        << "\"/>\n    <child link=\"" << foot << "\"/>\n    "
        << origin(leg.foot, Eigen::Matrix3d::Identity()) << "\n  </joint>\n";
  }
  out << "</robot>\n";
  return out.str();
}

std::string export_overlay(const RobotModel& robot) {
  std::ostringstream out;
  out << "# gaitlab's overlay for the URDF beside it (written by gaitlab robot export): what\n"
         "# URDF has no element for. Units: rad, N m/rad, N m s/rad, kg m^2.\n"
      << "name: " << robot.name() << "\nlegs:\n";
  for (const LegModel& leg : robot.legs()) {
    out << "  - {joint: " << leg.joints.front().name << ", name: " << leg.name
        << ", foot_link: " << leg.name << "_foot";
    if (leg.foot_friction != 1) out << ", foot_friction: " << num(leg.foot_friction);
    out << "}\n";
  }
  out << "stance:\n";
  for (const LegModel& leg : robot.legs()) {
    for (int j = 0; j < leg.joint_count(); ++j) {
      out << "  " << leg.joints[static_cast<std::size_t>(j)].name << ": " << num(leg.stance[j])
          << "\n";
    }
  }
  out << "joints:\n";
  for (const LegModel& leg : robot.legs()) {
    for (const JointModel& j : leg.joints) {
      out << "  " << j.name << ": {servo_kp: " << num(j.servo_kp)
          << ", servo_kd: " << num(j.servo_kd);
      if (j.armature > 0) out << ", armature: " << num(j.armature);
      out << "}\n";
    }
  }
  return out.str();
}

}  // namespace gaitlab
