// A URDF's overlay (docs/robots.md, "The overlay"): what URDF has no element for, read from
// YAML with every error at its place.
#pragma once

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <map>
#include <optional>
#include <set>
#include <string>

#include "gaitlab/common/diagnostics.hpp"
#include "stance_search.hpp"

namespace gaitlab::urdf_detail {

struct JointSettings {
  std::optional<double> max_torque, max_speed, damping, friction, armature, servo_kp, servo_kd;
};

// A `knees:` setting and where it was given, for the error that names it.
struct KneeSetting {
  KneeBend bend = KneeBend::Any;
  SourceLocation where;
  std::string key = "knees";  // its key path: "knees", "legs[2].knees"
};

struct LegSettings {
  std::string name;
  std::string foot_link;
  std::optional<double> foot_radius;
  std::optional<double> foot_friction;
  std::optional<KneeSetting> knees;  // this leg's, over the overlay's `knees`
};

struct Overlay {
  std::string file;  // for messages
  std::string name;
  bool repair_inertia = true;  // `inertia: repair` (default) or `check`
  std::optional<double> foot_radius;
  std::optional<double> foot_friction;
  std::map<std::string, std::string> package_paths;  // absolute
  std::set<std::string> fixed_joints;
  std::map<std::string, LegSettings> legs;  // by the leg's first joint
  std::map<std::string, double> stance;     // rad, by joint
  // The root link's axis the robot walks along (`forward: +y`); gaitlab's body frame is the
  // root's turned about z so that its x is that axis.
  Eigen::Matrix3d forward = Eigen::Matrix3d::Identity();
  // Which way derived stances bend the knees (`knees: forward|backward|inward|outward`;
  // default any: the bend that leaves the most room).
  KneeSetting knees;
  JointSettings joint_defaults;
  std::map<std::string, JointSettings> joints;
  // Where the overlay's sections are, for errors found against the URDF.
  SourceLocation where, where_legs, where_stance, where_joints;
};

// The overlay in `node` (empty: none), its messages naming `file`; package paths relative to
// `base_dir`. Errors go to `d`.
Overlay read_overlay(const YAML::Node& node, const std::string& file, const std::string& base_dir,
                     Diagnostics& d);

}  // namespace gaitlab::urdf_detail
