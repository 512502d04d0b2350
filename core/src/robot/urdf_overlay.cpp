#include "urdf_overlay.hpp"

#include <Eigen/Geometry>
#include <filesystem>
#include <limits>

#include "gaitlab/common/yaml_source.hpp"
#include "gaitlab/robot/robot_model.hpp"

namespace gaitlab::urdf_detail {
namespace {

namespace fs = std::filesystem;
using Eigen::Matrix3d;
using Eigen::Vector3d;

constexpr double kInf = std::numeric_limits<double>::infinity();

// An optional real: absent is no error.
std::optional<double> optional_real(YamlMap& map, const std::string& key, double min, double max) {
  if (!map.has(key)) return std::nullopt;
  return map.real(key, std::nullopt, min, max);
}

// `knees:` of the overlay or of one of its legs: absent is no error.
std::optional<KneeBend> read_knee_bend(YamlMap& map, Diagnostics& d) {
  if (!map.has("knees")) return std::nullopt;
  static const std::map<std::string, KneeBend> bends{{"any", KneeBend::Any},
                                                     {"forward", KneeBend::Forward},
                                                     {"backward", KneeBend::Backward},
                                                     {"inward", KneeBend::Inward},
                                                     {"outward", KneeBend::Outward}};
  const std::string knees = map.text("knees", std::nullopt).value_or("");
  if (auto it = bends.find(knees); it != bends.end()) return it->second;
  d.error(map.where("knees"), map.path_of("knees"),
          "must be any, forward, backward, inward or outward");
  return std::nullopt;
}

JointSettings read_joint_settings(YamlMap map) {
  JointSettings s;
  s.max_torque = optional_real(map, "max_torque", 1e-9, kInf);
  s.max_speed = optional_real(map, "max_speed", 1e-9, kInf);
  s.damping = optional_real(map, "damping", 0, kInf);
  s.friction = optional_real(map, "friction", 0, kInf);
  s.armature = optional_real(map, "armature", 0, kInf);
  s.servo_kp = optional_real(map, "servo_kp", 0, kInf);
  s.servo_kd = optional_real(map, "servo_kd", 0, kInf);
  map.reject_unknown_keys();
  return s;
}

}  // namespace

Overlay read_overlay(const YAML::Node& node, const std::string& file, const std::string& base_dir,
                     Diagnostics& d) {
  Overlay o;
  o.file = file;
  if (!node || node.IsNull()) return o;
  YamlMap top(node, file, "", d);
  if (!top.is_map()) {
    d.error(location_of(file, node), "", "a robot overlay must be a map of keys");
    return o;
  }
  top.mark_used("urdf");  // the config's robot: mapping names the URDF itself
  o.where = location_of(file, node);
  o.where_legs = top.where("legs");
  o.where_stance = top.where("stance");
  o.where_joints = top.where("joints");
  o.name = top.text("name", std::string()).value_or("");
  const std::string inertia = top.text("inertia", std::string("repair")).value_or("repair");
  if (inertia != "check" && inertia != "repair") {
    d.error(top.where("inertia"), top.path_of("inertia"), "must be repair or check");
  }
  o.repair_inertia = inertia == "repair";
  o.foot_radius = optional_real(top, "foot_radius", 1e-6, 10);
  o.foot_friction = optional_real(top, "foot_friction", 0, kMaxFootFriction);
  {
    const std::string forward = top.text("forward", std::string("+x")).value_or("+x");
    const std::map<std::string, double> yaw{{"+x", 0.0},
                                            {"+y", -std::numbers::pi / 2},
                                            {"-x", std::numbers::pi},
                                            {"-y", std::numbers::pi / 2}};
    if (auto it = yaw.find(forward); it != yaw.end()) {
      o.forward = Eigen::AngleAxisd(it->second, Vector3d::UnitZ()).toRotationMatrix();
    } else {
      d.error(top.where("forward"), top.path_of("forward"), "must be +x, -x, +y or -y");
    }
  }
  o.knees = {read_knee_bend(top, d).value_or(KneeBend::Any), top.where("knees"), "knees"};
  {
    YamlMap paths = top.map("package_paths", false);
    if (paths.is_map()) {
      for (const auto& kv : top.node("package_paths")) {
        const std::string key = kv.first.as<std::string>();
        const auto value = paths.text(key, std::nullopt);
        if (value) o.package_paths[key] = (fs::path(base_dir) / *value).lexically_normal().string();
      }
    }
    paths.reject_unknown_keys();
  }
  if (const YAML::Node fixed = top.node("fixed_joints"); fixed.IsDefined()) {
    top.mark_used("fixed_joints");
    if (!fixed.IsSequence()) {
      d.error(location_of(file, fixed), "fixed_joints", "expected a list of joint names");
    } else {
      for (const YAML::Node& j : fixed) o.fixed_joints.insert(j.as<std::string>());
    }
  }
  if (const YAML::Node legs = top.node("legs"); legs.IsDefined()) {
    top.mark_used("legs");
    if (!legs.IsSequence()) {
      d.error(location_of(file, legs), "legs", "expected a list of {joint, name, ...}");
    } else {
      for (std::size_t i = 0; i < legs.size(); ++i) {
        YamlMap leg(legs[i], file, "legs[" + std::to_string(i) + "]", d);
        if (!leg.is_map()) {
          d.error(location_of(file, legs[i]), leg.path_of(""), "expected a map of keys");
          continue;
        }
        const std::string joint = leg.text("joint", std::nullopt).value_or("");
        LegSettings s;
        s.name = leg.text("name", std::string()).value_or("");
        s.foot_link = leg.text("foot_link", std::string()).value_or("");
        s.foot_radius = optional_real(leg, "foot_radius", 1e-6, 10);
        s.foot_friction = optional_real(leg, "foot_friction", 0, kMaxFootFriction);
        if (const auto bend = read_knee_bend(leg, d)) {
          s.knees = KneeSetting{*bend, leg.where("knees"), leg.path_of("knees")};
        }
        leg.reject_unknown_keys();
        o.legs[joint] = s;
      }
    }
  }
  {
    YamlMap stance = top.map("stance", false);
    if (stance.is_map()) {
      for (const auto& kv : top.node("stance")) {
        const std::string joint = kv.first.as<std::string>();
        if (auto v = stance.real(joint, std::nullopt, -100, 100)) o.stance[joint] = *v;
      }
    }
    stance.reject_unknown_keys();
  }
  if (top.has("joint_defaults"))
    o.joint_defaults = read_joint_settings(top.map("joint_defaults", false));
  {
    YamlMap joints = top.map("joints", false);
    if (joints.is_map()) {
      for (const auto& kv : top.node("joints")) {
        const std::string joint = kv.first.as<std::string>();
        o.joints[joint] = read_joint_settings(joints.map(joint, false));
      }
    }
    joints.reject_unknown_keys();
  }
  top.reject_unknown_keys();
  return o;
}

}  // namespace gaitlab::urdf_detail
