#include "gaitlab/robot/robot_model.hpp"

#include <numbers>
#include <optional>
#include <set>

#include "gaitlab/config/yaml_source.hpp"
#include "gaitlab/robot/robot_state.hpp"

namespace gaitlab {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kDeg = std::numbers::pi / 180.0;
constexpr const char* kPartNames[3] = {"coxa", "femur", "tibia"};

// Principal moments must be positive and obey the triangle inequality to be a rigid body's.
void check_inertia(YamlMap& map, const std::string& key, const Eigen::Vector3d& i) {
  if ((i.array() <= 0).any()) {
    map.diagnostics().error(map.where(key), map.path_of(key), "moments must be positive");
  } else if (i.x() > i.y() + i.z() || i.y() > i.x() + i.z() || i.z() > i.x() + i.y()) {
    map.diagnostics().error(map.where(key), map.path_of(key),
                            "moments break the triangle inequality (no rigid body has them)");
  }
}

LinkModel read_link(YamlMap map) {
  LinkModel link;
  link.length = map.real("length", std::nullopt, 1e-6, 100).value_or(1.0);
  link.mass = map.real("mass", std::nullopt, 1e-9, 1e6).value_or(1.0);
  link.com = map.vector3("com", std::nullopt).value_or(Eigen::Vector3d::Zero());
  link.radius = map.real("radius", std::nullopt, 0, 100).value_or(0.0);
  if (auto inertia = map.vector3("inertia", std::nullopt)) {
    check_inertia(map, "inertia", *inertia);
    link.inertia = *inertia;
  }
  map.reject_unknown_keys();
  return link;
}

JointModel read_joint(YamlMap map) {
  JointModel joint;
  joint.lower = map.real("lower_deg", std::nullopt, -360, 360).value_or(-180) * kDeg;
  joint.upper = map.real("upper_deg", std::nullopt, -360, 360).value_or(180) * kDeg;
  if (joint.lower >= joint.upper && map.has("lower_deg") && map.has("upper_deg")) {
    map.diagnostics().error(map.where("lower_deg"), map.path_of("lower_deg"),
                            "must be below upper_deg");
  }
  joint.max_torque = map.real("max_torque", std::nullopt, 1e-9, kInf).value_or(1.0);
  joint.max_speed = map.real("max_speed", std::nullopt, 1e-9, kInf).value_or(1.0);
  joint.damping = map.real("damping", 0.0, 0, kInf).value_or(0.0);
  map.reject_unknown_keys();
  return joint;
}

// The parts a leg may take from leg_defaults: read once there, once per leg that has its own.
struct LegParts {
  std::optional<std::array<LinkModel, 3>> links;
  std::optional<std::array<JointModel, 3>> joints;
  std::optional<double> foot_radius;
};

LegParts read_leg_parts(YamlMap& map) {
  LegParts parts;
  if (map.has("links")) {
    YamlMap links = map.map("links", true);
    std::array<LinkModel, 3> l;
    for (int i = 0; i < 3; ++i) l[i] = read_link(links.map(kPartNames[i], true));
    links.reject_unknown_keys();
    parts.links = l;
  }
  if (map.has("joints")) {
    YamlMap joints = map.map("joints", true);
    std::array<JointModel, 3> j;
    for (int i = 0; i < 3; ++i) j[i] = read_joint(joints.map(kPartNames[i], true));
    joints.reject_unknown_keys();
    parts.joints = j;
  }
  if (map.has("foot_radius")) parts.foot_radius = map.real("foot_radius", std::nullopt, 1e-6, 100);
  return parts;
}

}  // namespace

RobotModel robot_from_yaml(const YAML::Node& root, const std::string& path);

RobotModel::RobotModel(std::string name, BodyModel body, std::vector<LegModel> legs,
                       const Eigen::Vector3d& nominal_stance, std::string source_file)
    : name_(std::move(name)),
      body_(std::move(body)),
      legs_(std::move(legs)),
      nominal_stance_(nominal_stance),
      source_file_(std::move(source_file)) {
  total_mass_ = body_.mass;
  for (const LegModel& leg : legs_) {
    for (const LinkModel& link : leg.links) total_mass_ += link.mass;
  }
}

int RobotModel::leg_index(const std::string& name) const {
  for (std::size_t i = 0; i < legs_.size(); ++i) {
    if (legs_[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

RobotModel load_robot_file(const std::string& path) {
  return robot_from_yaml(load_yaml_file(path), path);
}

RobotModel load_robot_text(const std::string& text, const std::string& source_name) {
  return robot_from_yaml(load_yaml_text(text, source_name), source_name);
}

RobotModel robot_from_yaml(const YAML::Node& root, const std::string& path) {
  Diagnostics diagnostics;
  YamlMap top(root, path, "", diagnostics);
  if (!top.is_map()) {
    throw InputError(location_of(path, root), "", "a robot file must be a map of keys");
  }
  const std::string name = top.text("name", std::nullopt).value_or("");

  BodyModel body;
  {
    YamlMap b = top.map("body", true);
    if (auto size = b.vector3("size", std::nullopt)) {
      if ((size->array() <= 0).any()) {
        diagnostics.error(b.where("size"), b.path_of("size"), "extents must be positive");
      }
      body.size = *size;
    }
    body.mass = b.real("mass", std::nullopt, 1e-9, 1e6).value_or(1.0);
    body.com = b.vector3("com", Eigen::Vector3d::Zero()).value_or(Eigen::Vector3d::Zero());
    if (auto inertia = b.vector3("inertia", std::nullopt)) {
      check_inertia(b, "inertia", *inertia);
      body.inertia = *inertia;
    }
    b.reject_unknown_keys();
  }

  YamlMap defaults = top.map("leg_defaults", false);
  const LegParts default_parts = read_leg_parts(defaults);
  std::vector<LegModel> legs;
  const YAML::Node legs_node = top.node("legs");
  top.mark_used("legs");
  if (!legs_node.IsDefined()) {
    diagnostics.error(location_of(path, root), "legs", "is required but missing");
  } else if (!legs_node.IsSequence() || legs_node.size() == 0) {
    diagnostics.error(location_of(path, legs_node), "legs", "expected a non-empty list of legs");
  } else {
    std::set<std::string> names;
    for (std::size_t i = 0; i < legs_node.size(); ++i) {
      YamlMap leg_map(legs_node[i], path, "legs[" + std::to_string(i) + "]", diagnostics);
      if (!leg_map.is_map()) {
        diagnostics.error(location_of(path, legs_node[i]), leg_map.path_of(""),
                          "expected a map of keys");
        continue;
      }
      LegModel leg;
      leg.name = leg_map.text("name", std::nullopt).value_or("");
      if (!leg.name.empty() && !names.insert(leg.name).second) {
        diagnostics.error(leg_map.where("name"), leg_map.path_of("name"),
                          "leg name '" + leg.name + "' is used twice");
      }
      leg.mount = leg_map.vector3("mount", std::nullopt).value_or(Eigen::Vector3d::Zero());
      leg.mount_yaw = leg_map.real("yaw_deg", std::nullopt, -360, 360).value_or(0) * kDeg;
      const LegParts own = read_leg_parts(leg_map);
      const auto& links = own.links ? own.links : default_parts.links;
      const auto& joints = own.joints ? own.joints : default_parts.joints;
      const auto& foot = own.foot_radius ? own.foot_radius : default_parts.foot_radius;
      for (const char* key : {"links", "joints", "foot_radius"}) {
        if (!leg_map.has(key) && !defaults.has(key)) {
          diagnostics.error(leg_map.where("name"), leg_map.path_of(key),
                            "is missing, and leg_defaults does not give it");
        }
      }
      if (links) leg.links = *links;
      if (joints) leg.joints = *joints;
      if (foot) leg.foot_radius = *foot;
      leg_map.reject_unknown_keys();
      legs.push_back(std::move(leg));
    }
  }
  defaults.reject_unknown_keys();

  Eigen::Vector3d stance = Eigen::Vector3d::Zero();
  {
    YamlMap s = top.map("nominal_stance", true);
    for (int j = 0; j < 3; ++j) {
      stance[j] = s.real(kPartNames[j], std::nullopt, -2 * std::numbers::pi, 2 * std::numbers::pi)
                      .value_or(0);
      for (const LegModel& leg : legs) {
        if (s.has(kPartNames[j]) &&
            (stance[j] < leg.joints[j].lower || stance[j] > leg.joints[j].upper)) {
          diagnostics.error(s.where(kPartNames[j]), s.path_of(kPartNames[j]),
                            "is outside leg " + leg.name + "'s joint limits");
          break;
        }
      }
    }
    s.reject_unknown_keys();
  }
  top.reject_unknown_keys();
  if (!diagnostics.empty()) throw InputError(std::move(diagnostics));
  return RobotModel(name, body, std::move(legs), stance, path);
}

RobotState::RobotState(const RobotModel& model)
    : q(Eigen::VectorXd::Zero(static_cast<Eigen::Index>(model.joint_count()))),
      qd(Eigen::VectorXd::Zero(static_cast<Eigen::Index>(model.joint_count()))),
      qdd(Eigen::VectorXd::Zero(static_cast<Eigen::Index>(model.joint_count()))),
      torque(Eigen::VectorXd::Zero(static_cast<Eigen::Index>(model.joint_count()))),
      feet(model.leg_count()) {}

}  // namespace gaitlab
