#include "gaitlab/robot/urdf_import.hpp"

#include <console_bridge/console.h>
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <numbers>
#include <set>
#include <sstream>
#include <variant>

#include "gaitlab/common/diagnostics.hpp"
#include "gaitlab/common/yaml_source.hpp"
#include "gaitlab/robot/kinematics.hpp"
#include "mesh_bounds.hpp"

namespace gaitlab {

RobotModel robot_from_yaml(const YAML::Node& root, const std::string& path);

namespace {

namespace fs = std::filesystem;
using Eigen::Isometry3d;
using Eigen::Matrix3d;
using Eigen::Vector3d;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kDefaultFootRadius = 0.02;  // m, for a foot the URDF gives no sphere

bool ends_with(const std::string& s, const std::string& suffix) {
  if (s.size() < suffix.size()) return false;
  return std::equal(suffix.rbegin(), suffix.rend(), s.rbegin(),
                    [](char a, char b) { return std::tolower(a) == std::tolower(b); });
}

std::string read_whole_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(SourceLocation{path, 0, 0}, "", "cannot read the robot file");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// urdfdom reports through console_bridge; while it parses, its errors are kept here.
class CapturedLog : public console_bridge::OutputHandler {
 public:
  CapturedLog() { console_bridge::useOutputHandler(this); }
  ~CapturedLog() override { console_bridge::restorePreviousOutputHandler(); }
  CapturedLog(const CapturedLog&) = delete;
  CapturedLog& operator=(const CapturedLog&) = delete;
  void log(const std::string& text, console_bridge::LogLevel level, const char* /*file*/,
           int /*line*/) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) errors.push_back(text);
  }
  std::vector<std::string> errors;
};

// ---- the checks on the XML itself, before urdfdom reads it -----------------------------

// Lines of every <link> and <joint> by name, for messages about them.
struct ElementLines {
  std::map<std::string, int> link, joint;
};

bool is_number_attribute(const std::string& element, const std::string& attribute) {
  static const std::set<std::string> numeric = {
      "xyz",    "rpy",      "ixx",     "ixy",      "ixz",  "iyy",   "iyz",
      "izz",    "value",    "radius",  "length",   "size", "lower", "upper",
      "effort", "velocity", "damping", "friction", "scale"};
  return numeric.count(attribute) > 0 && element != "robot";
}

// No number of a robot needs more than this magnitude (m, kg, kg m^2, rad, N m, rad/s); past
// it their products overflow in the dynamics.
constexpr double kLargestNumber = 1e9;

// Whether an attribute's numbers include a NaN, an infinity or a magnitude past
// kLargestNumber.
bool holds_non_finite(const std::string& value) {
  std::istringstream in(value);
  std::string word;
  while (in >> word) {
    char* end = nullptr;
    const double v = std::strtod(word.c_str(), &end);
    if (end != word.c_str() && !(std::abs(v) <= kLargestNumber)) return true;
  }
  return false;
}

void check_element(const TiXmlElement* e, const std::string& path, ElementLines& lines,
                   Diagnostics& d, int depth) {
  const std::string& tag = e->ValueStr();
  const SourceLocation where{path, e->Row(), e->Column()};
  if (tag.rfind("xacro:", 0) == 0) {
    d.error(where, "<" + tag + ">",
            "is a xacro element: this file is a xacro template, not a URDF; run "
            "`xacro in.urdf.xacro > out.urdf` first and load out.urdf");
    return;  // one message per template is enough
  }
  const char* name = e->Attribute("name");
  if (depth == 1 && tag == "link" && name != nullptr) lines.link[name] = e->Row();
  if (depth == 1 && tag == "joint" && name != nullptr) lines.joint[name] = e->Row();
  if (tag == "mimic") {
    const TiXmlElement* parent = e->Parent() ? e->Parent()->ToElement() : nullptr;
    const char* joint = parent ? parent->Attribute("name") : nullptr;
    d.error(where, std::string("joint '") + (joint ? joint : "?") + "' <mimic>",
            "mimic joints are not supported: a leg's joints are each driven on their own; "
            "remove the <mimic> element (the joint then moves freely) or make it fixed");
  }
  for (const TiXmlAttribute* a = e->FirstAttribute(); a != nullptr; a = a->Next()) {
    if (is_number_attribute(tag, a->Name()) && holds_non_finite(a->ValueStr())) {
      d.error(where,
              "<" + tag + (name ? " name='" + std::string(name) + "'" : std::string()) + "> " +
                  a->Name(),
              "'" + a->ValueStr() + "' is not a finite number of at most 1e9");
    }
  }
  for (const TiXmlElement* c = e->FirstChildElement(); c != nullptr; c = c->NextSiblingElement()) {
    check_element(c, path, lines, d, depth + 1);
  }
}

// urdfdom hangs every joint's child link under its parent by shared pointers: a joint whose
// parent is its own child, or joints that close a loop, make a cycle of them that urdfdom
// never frees (and no loop is a URDF: links form a tree). Found here, named at the joint
// that closes the loop, before urdfdom reads the file.
void check_links_form_no_loop(const TiXmlElement* robot, const std::string& path, Diagnostics& d) {
  struct Joint {
    std::string name, parent, child;
    SourceLocation where;
  };
  std::vector<Joint> joints;
  for (const TiXmlElement* j = robot->FirstChildElement("joint"); j != nullptr;
       j = j->NextSiblingElement("joint")) {
    const TiXmlElement* parent = j->FirstChildElement("parent");
    const TiXmlElement* child = j->FirstChildElement("child");
    const char* parent_link = parent ? parent->Attribute("link") : nullptr;
    const char* child_link = child ? child->Attribute("link") : nullptr;
    if (parent_link == nullptr || child_link == nullptr) continue;  // urdfdom names what is missing
    const char* name = j->Attribute("name");
    joints.push_back(
        {name ? name : "?", parent_link, child_link, SourceLocation{path, j->Row(), j->Column()}});
  }
  // Kahn's pruning: drop links no remaining joint leads into, with their joints, until none
  // is left; whatever remains has a parent among the remaining links, so walking up parents
  // from any of them comes back round a loop.
  std::map<std::string, int> parents;  // remaining joints into each link
  for (const Joint& j : joints) {
    parents[j.parent];
    ++parents[j.child];
  }
  std::vector<std::string> free_links;
  for (const auto& [link, count] : parents) {
    if (count == 0) free_links.push_back(link);
  }
  std::multimap<std::string, const Joint*> joints_from;
  for (const Joint& j : joints) joints_from.emplace(j.parent, &j);
  while (!free_links.empty()) {
    const std::string link = free_links.back();
    free_links.pop_back();
    parents.erase(link);
    const auto [first, last] = joints_from.equal_range(link);
    for (auto it = first; it != last; ++it) {
      if (--parents[it->second->child] == 0) free_links.push_back(it->second->child);
    }
  }
  if (parents.empty()) return;
  std::map<std::string, const Joint*> joint_into;  // a remaining parent joint of each link
  for (const Joint& j : joints) {
    if (parents.count(j.parent) && parents.count(j.child)) joint_into[j.child] = &j;
  }
  std::set<std::string> seen;
  std::string start = parents.begin()->first;
  while (seen.insert(start).second) start = joint_into.at(start)->parent;  // ends on the loop
  const Joint& closing = *joint_into.at(start);
  if (closing.parent == closing.child) {
    d.error(closing.where, "joint '" + closing.name + "'",
            "its parent and child are the same link '" + start + "'; a joint connects two links");
    return;
  }
  // The loop parent to child, from the closing joint's child round to it again.
  std::vector<std::string> ancestors;  // start's parent, its parent, ... round to start
  for (std::string at = closing.parent; at != start; at = joint_into.at(at)->parent) {
    ancestors.push_back(at);
  }
  std::string chain = start;
  for (auto it = ancestors.rbegin(); it != ancestors.rend(); ++it) chain += " -> " + *it;
  d.error(closing.where, "joint '" + closing.name + "'",
          "closes a loop of links (" + chain + " -> " + start +
              "); a URDF's links form a tree: each link has one parent joint, and a closed chain "
              "cannot be built; break the loop or remove the joint");
}

// TinyXML parses (and check_element walks) recursively, one call per nesting level: a file
// nested absurdly deep would overflow the stack. A URDF nests a handful of levels; refuse
// anything past kMaxDepth before either sees it. Counts tags the cheap way: "<x" opens
// (unless it ends "/>"), "</" closes; comments, declarations and CDATA are skipped.
constexpr int kMaxDepth = 100;

void check_depth(const std::string& text, const std::string& path) {
  int depth = 0, line = 1;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '\n') ++line;
    if (text[i] != '<' || i + 1 >= text.size()) continue;
    const char next = text[i + 1];
    if (text.compare(i, 4, "<!--") == 0 || text.compare(i, 9, "<![CDATA[") == 0) {
      const std::size_t end = text.find(next == '!' && text[i + 2] == '-' ? "-->" : "]]>", i);
      if (end == std::string::npos) return;  // unterminated: the parser says so
      line += static_cast<int>(std::count(text.begin() + static_cast<std::ptrdiff_t>(i),
                                          text.begin() + static_cast<std::ptrdiff_t>(end), '\n'));
      i = end;
      continue;
    }
    if (next == '!' || next == '?') continue;
    if (next == '/') {
      --depth;
      continue;
    }
    const std::size_t end = text.find('>', i);
    if (end == std::string::npos) return;  // truncated: the parser says so, with its place
    if (text[end - 1] == '/') continue;    // <empty/>
    if (++depth > kMaxDepth) {
      throw InputError(
          SourceLocation{path, line, 0}, "",
          "not a URDF: elements nested deeper than " + std::to_string(kMaxDepth) + " levels");
    }
  }
}

ElementLines check_xml(const std::string& text, const std::string& path) {
  check_depth(text, path);
  TiXmlDocument doc;
  doc.Parse(text.c_str(), nullptr, TIXML_ENCODING_UTF8);
  if (doc.Error()) {
    throw InputError(SourceLocation{path, doc.ErrorRow(), doc.ErrorCol()}, "",
                     std::string("not a URDF: the XML does not parse (") + doc.ErrorDesc() +
                         "); is the file cut short, or not XML at all?");
  }
  const TiXmlElement* root = doc.RootElement();
  if (root == nullptr || root->ValueStr() != "robot") {
    throw InputError(SourceLocation{path, root ? root->Row() : 1, root ? root->Column() : 1}, "",
                     "not a URDF: the top element must be <robot>");
  }
  Diagnostics d;
  ElementLines lines;
  check_element(root, path, lines, d, 0);
  check_links_form_no_loop(root, path, d);
  if (!d.empty()) throw InputError(std::move(d));
  return lines;
}

// ---- the overlay ------------------------------------------------------------------------

struct JointSettings {
  std::optional<double> max_torque, max_speed, damping, armature, servo_kp, servo_kd;
};

struct LegSettings {
  std::string name;
  std::string foot_link;
  std::optional<double> foot_radius;
  std::optional<double> foot_friction;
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
  Matrix3d forward = Matrix3d::Identity();
  JointSettings joint_defaults;
  std::map<std::string, JointSettings> joints;
  // Where the overlay's sections are, for errors found against the URDF.
  SourceLocation where, where_legs, where_stance, where_joints;
};

// An optional real: absent is no error.
std::optional<double> optional_real(YamlMap& map, const std::string& key, double min, double max) {
  if (!map.has(key)) return std::nullopt;
  return map.real(key, std::nullopt, min, max);
}

JointSettings read_joint_settings(YamlMap map) {
  JointSettings s;
  s.max_torque = optional_real(map, "max_torque", 1e-9, kInf);
  s.max_speed = optional_real(map, "max_speed", 1e-9, kInf);
  s.damping = optional_real(map, "damping", 0, kInf);
  s.armature = optional_real(map, "armature", 0, kInf);
  s.servo_kp = optional_real(map, "servo_kp", 0, kInf);
  s.servo_kd = optional_real(map, "servo_kd", 0, kInf);
  map.reject_unknown_keys();
  return s;
}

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

// ---- frames, merged bodies ----------------------------------------------------------------

Isometry3d to_isometry(const urdf::Pose& p) {
  Isometry3d t = Isometry3d::Identity();
  t.translation() = Vector3d(p.position.x, p.position.y, p.position.z);
  t.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z)
                   .normalized()
                   .toRotationMatrix();
  return t;
}

// A link's inertial in its own frame.
Inertial link_inertial(const urdf::Link& link) {
  Inertial in;
  if (!link.inertial) return in;
  const urdf::Inertial& u = *link.inertial;
  const Isometry3d frame = to_isometry(u.origin);
  Matrix3d i;
  i << u.ixx, u.ixy, u.ixz, u.ixy, u.iyy, u.iyz, u.ixz, u.iyz, u.izz;
  in.mass = u.mass;
  in.com = frame.translation();
  in.inertia = frame.linear() * i * frame.linear().transpose();
  return in;
}

// Adds `part` (in a frame placed at `where` in the sum's frame) to `sum`: masses add, the
// centre of mass is their mean, the inertias move to it by the parallel-axis theorem.
void lump(Inertial& sum, const Inertial& part, const Isometry3d& where) {
  const double mass = sum.mass + part.mass;
  if (mass <= 0) return;
  const Vector3d com_part = where * part.com;
  const Vector3d com = (sum.mass * sum.com + part.mass * com_part) / mass;
  const auto shift = [](double m, const Vector3d& d) {
    return Matrix3d(m * (d.squaredNorm() * Matrix3d::Identity() - d * d.transpose()));
  };
  sum.inertia = sum.inertia + shift(sum.mass, sum.com - com) +
                where.linear() * part.inertia * where.linear().transpose() +
                shift(part.mass, com_part - com);
  sum.mass = mass;
  sum.com = com;
}

// A body of links joined by fixed joints: its frame is its first link's.
struct MergedBody {
  std::string root;                                       // the link whose frame is the body's
  std::vector<std::pair<std::string, Isometry3d>> links;  // each link's frame in the body's
  std::vector<urdf::JointConstSharedPtr> movable;         // joints out of the body
  Inertial inertial;
};

class Importer {
 public:
  Importer(const std::string& path, const urdf::ModelInterface& model, ElementLines lines,
           Overlay overlay)
      : path_(path), model_(model), lines_(std::move(lines)), overlay_(std::move(overlay)) {}

  RobotModel build() {
    const urdf::LinkConstSharedPtr root = model_.getRoot();
    if (!root) fail_at(1, "robot", "the URDF has no root link");
    MergedBody base = merge(root);
    merge_inertials(base);
    if (base.inertial.mass <= 0) {
      error(link_line(base.root), "link '" + base.root + "'",
            "the body (the root link and the links fixed to it) has no mass; give its "
            "<inertial> a mass");
    }
    BodyModel body;
    body.inertial = base.inertial;
    body.shapes = body_shapes(base);
    body.visuals = visuals_of(base);

    std::vector<LegModel> legs;
    for (const urdf::JointConstSharedPtr& first : base.movable) {
      if (auto leg = build_leg(base, first)) legs.push_back(std::move(*leg));
    }
    if (legs.empty() && diagnostics_.empty()) {
      error(link_line(base.root), "link '" + base.root + "'",
            "no legs: no chain of two or more revolute joints leads from the root link to a leaf");
    } else if (legs.size() == 1 && diagnostics_.empty()) {
      error(joint_line(legs[0].joints[0].name), "robot",
            "one leg found; a legged robot needs at least 2");
    }
    for (const auto& [joint, settings] : overlay_.legs) {
      if (seen_first_joints_.count(joint) == 0) {
        error(overlay_.where_legs, "legs", "joint '" + joint + "' is not the first joint of a leg");
      }
    }
    for (const auto& [joint, angle] : overlay_.stance) {
      if (seen_joints_.count(joint) == 0) {
        error(overlay_.where_stance, "stance." + joint, "no leg joint of this name");
      }
    }
    for (const auto& [joint, settings] : overlay_.joints) {
      if (seen_joints_.count(joint) == 0) {
        error(overlay_.where_joints, "joints." + joint, "no leg joint of this name");
      }
    }
    if (!diagnostics_.empty()) throw InputError(std::move(diagnostics_));

    face_forward(body, legs);
    // The stance: the overlay's, or derived from the geometry (all feet at one height).
    set_stances(legs, body.inertial.com);
    if (!diagnostics_.empty()) throw InputError(std::move(diagnostics_));
    const std::string name = !overlay_.name.empty() ? overlay_.name : model_.getName();
    try {
      RobotModel robot(name, std::move(body), std::move(legs), path_);
      for (std::string& w : warnings_) robot.add_warning(std::move(w));
      robot.set_step_room(step_room_);
      return robot;
    } catch (const std::invalid_argument& e) {
      throw InputError(SourceLocation{path_, 0, 0}, "", e.what());
    }
  }

 private:
  SourceLocation link_line(const std::string& link) const {
    auto it = lines_.link.find(link);
    return {path_, it == lines_.link.end() ? 0 : it->second, 0};
  }
  SourceLocation joint_line(const std::string& joint) const {
    auto it = lines_.joint.find(joint);
    return {path_, it == lines_.joint.end() ? 0 : it->second, 0};
  }
  void error(SourceLocation where, std::string element, std::string message) {
    diagnostics_.error(std::move(where), std::move(element), std::move(message));
  }
  [[noreturn]] void fail_at(int line, const std::string& element, const std::string& message) {
    throw InputError(SourceLocation{path_, line, 0}, element, message);
  }
  void warn(const std::string& text) { warnings_.push_back(text); }

  // Turns the body frame about z so that its x is the overlay's forward axis: the body's
  // inertial, shapes and visuals and the legs' mounts are expressed in the turned frame, and
  // everything downstream (gaits ordering legs front to back, the planner heading along x)
  // sees a robot facing +x.
  void face_forward(BodyModel& body, std::vector<LegModel>& legs) const {
    const Matrix3d& r = overlay_.forward;
    if (r.isIdentity(0)) return;
    body.inertial.com = r * body.inertial.com;
    body.inertial.inertia = r * body.inertial.inertia * r.transpose();
    for (BodyShape& shape : body.shapes) {
      shape.position = r * shape.position;
      shape.rotation = r * shape.rotation;
    }
    for (Visual& visual : body.visuals) {
      visual.position = r * visual.position;
      visual.rotation = r * visual.rotation;
    }
    for (LegModel& leg : legs) {
      leg.mount = r * leg.mount;
      leg.mount_rotation = r * leg.mount_rotation;
    }
  }

  bool is_fixed(const urdf::Joint& j) const {
    return j.type == urdf::Joint::FIXED || overlay_.fixed_joints.count(j.name) > 0;
  }

  // The link and everything fixed to it, in its frame. The merged inertial is lumped by
  // merge_inertials, which every merged body goes through.
  MergedBody merge(const urdf::LinkConstSharedPtr& root) const {
    MergedBody body;
    body.root = root->name;
    std::vector<std::pair<urdf::LinkConstSharedPtr, Isometry3d>> todo{
        {root, Isometry3d::Identity()}};
    while (!todo.empty()) {
      auto [link, frame] = todo.back();
      todo.pop_back();
      body.links.emplace_back(link->name, frame);
      // Sorted by name, so the legs come in one order whatever the file's.
      std::vector<urdf::JointConstSharedPtr> children(link->child_joints.begin(),
                                                      link->child_joints.end());
      std::sort(children.begin(), children.end(),
                [](const auto& a, const auto& b) { return a->name < b->name; });
      for (const urdf::JointConstSharedPtr& j : children) {
        if (is_fixed(*j)) {
          todo.emplace_back(model_.getLink(j->child_link_name),
                            frame * to_isometry(j->parent_to_joint_origin_transform));
        } else {
          body.movable.push_back(j);
        }
      }
    }
    std::sort(body.movable.begin(), body.movable.end(),
              [](const auto& a, const auto& b) { return a->name < b->name; });
    return body;
  }

  // A body's inertial: its links lumped first (fixed children merged, whatever each
  // carries: a massless end cap, a sensor's placeholder tensor only count once merged, as in
  // MuJoCo and Pinocchio), then the sum checked as one rigid body (check_inertia). A negative
  // mass is an error wherever it is.
  void merge_inertials(MergedBody& body) {
    Inertial merged;
    for (const auto& [name, frame] : body.links) {
      const urdf::LinkConstSharedPtr link = model_.getLink(name);
      const Inertial in = link_inertial(*link);
      if (link->inertial && in.mass < 0) {
        error(link_line(name), "link '" + name + "' <inertial>",
              "mass " + std::to_string(in.mass) + " is negative");
        continue;
      }
      lump(merged, in, frame);
    }
    if (merged.mass > 0) check_inertia(body, merged);
    body.inertial = merged;
  }

  // The box (in the body's frame, centred on its centre of mass) that holds what a body's
  // links say of their size: their frames' origins, the joints out of it and their collision
  // shapes; each side at least a tenth of the longest. Zero when the body says nothing.
  Vector3d body_extent(const MergedBody& body, const Vector3d& com) const {
    Eigen::AlignedBox3d box;
    box.extend(com);
    for (const auto& [name, frame] : body.links) {
      box.extend(frame.translation());
      for (const urdf::CollisionSharedPtr& c : model_.getLink(name)->collision_array) {
        if (!c || !c->geometry) continue;
        const Isometry3d at = frame * to_isometry(c->origin);
        Vector3d half = Vector3d::Zero();
        if (c->geometry->type == urdf::Geometry::BOX) {
          const auto& b = static_cast<const urdf::Box&>(*c->geometry);
          half = Vector3d(b.dim.x, b.dim.y, b.dim.z) / 2;
        } else if (c->geometry->type == urdf::Geometry::SPHERE) {
          half.setConstant(static_cast<const urdf::Sphere&>(*c->geometry).radius);
        } else if (c->geometry->type == urdf::Geometry::CYLINDER) {
          const auto& cy = static_cast<const urdf::Cylinder&>(*c->geometry);
          half.setConstant(std::max(cy.radius, cy.length / 2));
        }
        for (int corner = 0; corner < 8; ++corner) {
          const Vector3d sign((corner & 1) ? 1 : -1, (corner & 2) ? 1 : -1, (corner & 4) ? 1 : -1);
          box.extend(at * Vector3d(half.cwiseProduct(sign)));
        }
      }
    }
    for (const urdf::JointConstSharedPtr& j : body.movable) {
      box.extend(frame_in(body, j->parent_link_name) *
                 to_isometry(j->parent_to_joint_origin_transform).translation());
    }
    // Centred on the centre of mass: the box reaches as far as the farthest point each way.
    const Vector3d half = (box.max() - com).cwiseMax(com - box.min());
    Vector3d size = 2 * half;
    const double longest = size.maxCoeff();
    return size.cwiseMax(Vector3d::Constant(0.1 * longest));
  }

  // A body's merged inertia must be a rigid body's: positive definite, its principal moments
  // obeying the triangle inequality, and not far smaller than any solid of its size could
  // have (largest moment below its mass times (size / 100)^2: a placeholder such as 1e-6 on
  // a 5 kg body). By default a bad one is repaired, as MuJoCo's compiler does, with a
  // warning naming the link and the values: moments that break the triangle inequality
  // become their mean (MuJoCo's balanceinertia); a tensor that is not positive definite or is
  // tiny becomes that of a uniform box of the body's mass over its extent (body_extent; as
  // MuJoCo's inertiafromgeom). `inertia: check` refuses it instead.
  void check_inertia(const MergedBody& body, Inertial& in) {
    const Eigen::SelfAdjointEigenSolver<Matrix3d> solver(in.inertia);
    const Vector3d& m = solver.eigenvalues();  // ascending
    const double scale = std::max(m.cwiseAbs().maxCoeff(), 1e-300);
    const Vector3d extent = body_extent(body, in.com);
    const double size = extent.maxCoeff();
    const bool positive = m[0] > 1e-12 * scale;
    const bool triangle = m[2] <= m[0] + m[1] + 1e-9 * scale;
    const bool tiny = m[2] < in.mass * (size / 100) * (size / 100);
    if (positive && triangle && !tiny) return;
    std::string link = "link '" + body.root + "'";
    if (body.links.size() > 1) {
      link += " (with";
      for (std::size_t i = 1; i < body.links.size(); ++i)
        link += (i > 1 ? ", '" : " '") + body.links[i].first + "'";
      link += " fixed to it)";
    }
    std::ostringstream values;
    values.precision(6);
    values << "mass " << in.mass << " kg, ixx " << in.inertia(0, 0) << ", iyy " << in.inertia(1, 1)
           << ", izz " << in.inertia(2, 2) << ", ixy " << in.inertia(0, 1) << ", ixz "
           << in.inertia(0, 2) << ", iyz " << in.inertia(1, 2) << " (principal moments " << m[0]
           << ", " << m[1] << ", " << m[2] << ")";
    const std::string what = !positive   ? "is not positive definite"
                             : !triangle ? "breaks the triangle inequality (no rigid body has it)"
                                         : "is far smaller than a solid of its size (" +
                                               std::to_string(size) + " m) could have";
    if (!overlay_.repair_inertia) {
      error(link_line(body.root), link + " <inertia>",
            "the inertia " + what + ": " + values.str() +
                "; fix the URDF, or leave out `inertia: check` to have it repaired");
      return;
    }
    std::ostringstream repaired;
    repaired.precision(6);
    if (positive && !tiny) {
      const double mean = m.sum() / 3;
      in.inertia = mean * Matrix3d::Identity();
      repaired << mean << " kg m^2 about every axis (the moments' mean)";
    } else if (size > 0) {
      const Vector3d sq = extent.cwiseProduct(extent);
      const Vector3d moments =
          in.mass / 12 * Vector3d(sq.y() + sq.z(), sq.x() + sq.z(), sq.x() + sq.y());
      in.inertia = moments.asDiagonal();
      repaired << "a uniform box's of " << extent.x() << " x " << extent.y() << " x " << extent.z()
               << " m (ixx " << moments.x() << ", iyy " << moments.y() << ", izz " << moments.z()
               << ")";
    } else {
      const double mean = std::max(m.sum() / 3, 1e-9 * in.mass);
      in.inertia = mean * Matrix3d::Identity();
      repaired << mean << " kg m^2 about every axis";
    }
    warn(link + ": the inertia " + what + " (" + values.str() + "); repaired to " + repaired.str() +
         "; `inertia: check` in the overlay refuses it instead");
  }

  std::vector<BodyShape> body_shapes(const MergedBody& body) {
    std::vector<BodyShape> shapes;
    for (const auto& [name, frame] : body.links) {
      const urdf::LinkConstSharedPtr link = model_.getLink(name);
      check_visual_meshes(*link);
      for (const urdf::CollisionSharedPtr& c : link->collision_array) {
        if (!c || !c->geometry) continue;
        const Isometry3d at = frame * to_isometry(c->origin);
        BodyShape s;
        s.position = at.translation();
        s.rotation = at.linear();
        switch (c->geometry->type) {
          case urdf::Geometry::BOX: {
            const auto& b = static_cast<const urdf::Box&>(*c->geometry);
            s.kind = BodyShape::Kind::Box;
            s.size = Vector3d(b.dim.x, b.dim.y, b.dim.z);
            break;
          }
          case urdf::Geometry::SPHERE:
            s.kind = BodyShape::Kind::Sphere;
            s.size = Vector3d(static_cast<const urdf::Sphere&>(*c->geometry).radius, 0, 0);
            break;
          case urdf::Geometry::CYLINDER: {
            const auto& cy = static_cast<const urdf::Cylinder&>(*c->geometry);
            s.kind = BodyShape::Kind::Cylinder;
            s.size = Vector3d(cy.radius, cy.length, 0);
            break;
          }
          case urdf::Geometry::MESH: {
            const auto bounds = mesh_box(name, static_cast<const urdf::Mesh&>(*c->geometry));
            if (!bounds) continue;
            s.kind = BodyShape::Kind::Box;
            s.size = bounds->size;
            s.position = at * bounds->centre;
            break;
          }
        }
        shapes.push_back(s);
      }
    }
    if (shapes.empty()) {
      warn(
          "the body has no box, cylinder or sphere collision: it cannot touch the ground, and "
          "a fall is seen only by its tilt");
    }
    return shapes;
  }

  struct Box {
    Vector3d centre, size;  // in the collision's frame
  };
  static constexpr const char* kMeshNotUsed =
      "not used; the body collides through its other collisions";

  // A mesh collision on the body is taken as its bounding box (scaled as the URDF says),
  // with a warning that says so; one that cannot be read is left out, with a warning.
  std::optional<Box> mesh_box(const std::string& link, const urdf::Mesh& mesh) {
    const std::string what = "link '" + link + "': mesh collision '" + mesh.filename + "'";
    const std::string resolved = resolve_resource(mesh.filename);
    if (const std::string missing = why_missing(resolved); !missing.empty()) {
      warn(what + " " + missing + ": " + kMeshNotUsed);
      return std::nullopt;
    }
    const auto bounds = read_mesh_bounds(resolved);
    if (const auto* why = std::get_if<std::string>(&bounds)) {
      warn(what + " could not be read (" + *why + "): " + kMeshNotUsed);
      return std::nullopt;
    }
    const MeshBounds& b = std::get<MeshBounds>(bounds);
    const Vector3d scale(mesh.scale.x, mesh.scale.y, mesh.scale.z);
    const Box box{scale.cwiseProduct(b.min + b.max) / 2,
                  scale.cwiseProduct(b.max - b.min).cwiseAbs()};
    std::ostringstream size;
    size.precision(4);
    size << box.size.x() << " x " << box.size.y() << " x " << box.size.z() << " m";
    if (!(box.size.minCoeff() > 0)) {
      warn(what + " is flat (" + size.str() + "): " + kMeshNotUsed);
      return std::nullopt;
    }
    warn(what + " is taken as its bounding box, " + size.str() +
         " (a box, cylinder or sphere collision says the shape exactly)");
    return box;
  }

  // The <visual> elements of a body's links in the body's frame, for the replay page; a mesh
  // that cannot be found is left out (check_visual_meshes warns of it).
  std::vector<Visual> visuals_of(const MergedBody& body) const {
    std::vector<Visual> out;
    for (const auto& [name, frame] : body.links) {
      for (const urdf::VisualSharedPtr& v : model_.getLink(name)->visual_array) {
        if (!v || !v->geometry) continue;
        Visual visual;
        const Isometry3d where = frame * to_isometry(v->origin);
        visual.position = where.translation();
        visual.rotation = where.linear();
        const urdf::Geometry& g = *v->geometry;
        if (g.type == urdf::Geometry::BOX) {
          const auto& b = static_cast<const urdf::Box&>(g);
          visual.size = {b.dim.x, b.dim.y, b.dim.z};
        } else if (g.type == urdf::Geometry::SPHERE) {
          visual.kind = Visual::Kind::Sphere;
          visual.size = {static_cast<const urdf::Sphere&>(g).radius, 0, 0};
        } else if (g.type == urdf::Geometry::CYLINDER) {
          const auto& c = static_cast<const urdf::Cylinder&>(g);
          visual.kind = Visual::Kind::Cylinder;
          visual.size = {c.radius, c.length, 0};
        } else if (g.type == urdf::Geometry::MESH) {
          const auto& m = static_cast<const urdf::Mesh&>(g);
          visual.kind = Visual::Kind::Mesh;
          visual.mesh = resolve_resource(m.filename);
          visual.size = {m.scale.x, m.scale.y, m.scale.z};
          if (!why_missing(visual.mesh).empty()) continue;
          visual.mesh = fs::absolute(visual.mesh).lexically_normal().string();
        } else {
          continue;
        }
        out.push_back(std::move(visual));
      }
    }
    return out;
  }

  // A visual mesh is only ever for a later replay: a missing one is worth a warning.
  void check_visual_meshes(const urdf::Link& link) {
    for (const urdf::VisualSharedPtr& v : link.visual_array) {
      if (!v || !v->geometry || v->geometry->type != urdf::Geometry::MESH) continue;
      const std::string& file = static_cast<const urdf::Mesh&>(*v->geometry).filename;
      const std::string missing = why_missing(resolve_resource(file));
      if (!missing.empty()) {
        warn("link '" + link.name + "': visual mesh '" + file + "' " + missing +
             "; visuals are not simulated, so nothing else changes");
      }
    }
  }

  // Why a mesh at `resolved` (resolve_resource's answer) cannot be found; "" when it can.
  static std::string why_missing(const std::string& resolved) {
    if (resolved.empty()) {
      return "not found (no package path for it; set package_paths in the overlay or "
             "ROS_PACKAGE_PATH)";
    }
    std::error_code ec;
    return fs::exists(resolved, ec) ? "" : "not found at " + resolved;
  }

  std::string resolve_resource(const std::string& uri) const {
    const std::string package = "package://";
    if (uri.rfind(package, 0) == 0) {
      const std::string rest = uri.substr(package.size());
      const std::string name = rest.substr(0, rest.find('/'));
      const std::string inside = rest.size() > name.size() ? rest.substr(name.size() + 1) : "";
      if (auto it = overlay_.package_paths.find(name); it != overlay_.package_paths.end()) {
        return (fs::path(it->second) / inside).string();
      }
      if (const char* ros = std::getenv("ROS_PACKAGE_PATH")) {
        std::istringstream dirs(ros);
        std::string dir;
        while (std::getline(dirs, dir, ':')) {
          const fs::path candidate = fs::path(dir) / name / inside;
          std::error_code ec;
          if (!dir.empty() && fs::exists(candidate, ec)) return candidate.string();
        }
      }
      return "";
    }
    const std::string file = "file://";
    if (uri.rfind(file, 0) == 0) return uri.substr(file.size());
    return (fs::path(path_).parent_path() / uri).string();
  }

  std::optional<LegModel> build_leg(const MergedBody& base,
                                    const urdf::JointConstSharedPtr& first) {
    std::vector<urdf::JointConstSharedPtr> chain{first};
    MergedBody tip = merge(model_.getLink(first->child_link_name));
    std::vector<MergedBody> bodies;
    bool ok = true;
    while (true) {
      merge_inertials(tip);
      bodies.push_back(tip);
      if (tip.movable.empty()) break;
      if (tip.movable.size() > 1) {
        error(joint_line(tip.movable[1]->name), "joint '" + tip.movable[1]->name + "'",
              "the chain from joint '" + first->name + "' branches at link '" + tip.root +
                  "' (joints '" + tip.movable[0]->name + "' and '" + tip.movable[1]->name +
                  "'); a leg is a serial chain: list the extra branch in the overlay's "
                  "fixed_joints");
        return std::nullopt;
      }
      chain.push_back(tip.movable[0]);
      tip = merge(model_.getLink(tip.movable[0]->child_link_name));
    }
    for (const urdf::JointConstSharedPtr& j : chain) {
      if (j->type != urdf::Joint::REVOLUTE && j->type != urdf::Joint::CONTINUOUS) {
        const char* kind = j->type == urdf::Joint::PRISMATIC  ? "prismatic"
                           : j->type == urdf::Joint::PLANAR   ? "planar"
                           : j->type == urdf::Joint::FLOATING ? "floating"
                                                              : "unknown";
        error(joint_line(j->name), "joint '" + j->name + "'",
              std::string("is ") + kind +
                  ": a leg's joints must be revolute or continuous; make it fixed, or list "
                  "it in the overlay's fixed_joints");
        ok = false;
      }
    }
    if (chain.size() < 2) {
      error(joint_line(first->name), "joint '" + first->name + "'",
            "leads to a leaf after 1 joint: a leg needs at least 2 revolute joints; if it is "
            "not a leg, list it in the overlay's fixed_joints");
      return std::nullopt;
    }
    if (chain.size() > static_cast<std::size_t>(kMaxLegJoints)) {
      error(joint_line(first->name), "joint '" + first->name + "'",
            "starts a leg of " + std::to_string(chain.size()) + " joints; at most " +
                std::to_string(kMaxLegJoints) + " are supported");
      return std::nullopt;
    }
    if (!ok) return std::nullopt;

    LegModel leg;
    seen_first_joints_.insert(first->name);
    const auto settings_it = overlay_.legs.find(first->name);
    const LegSettings settings =
        settings_it != overlay_.legs.end() ? settings_it->second : LegSettings{};
    // The mount: the first joint's frame, in the body's.
    const Isometry3d mount = frame_in(base, first->parent_link_name) *
                             to_isometry(first->parent_to_joint_origin_transform);
    leg.mount = mount.translation();
    leg.mount_rotation = mount.linear();
    for (std::size_t i = 0; i < chain.size(); ++i) {
      const urdf::Joint& uj = *chain[i];
      seen_joints_.insert(uj.name);
      JointModel joint;
      joint.name = uj.name;
      if (i > 0) {
        const Isometry3d origin = frame_in(bodies[i - 1], uj.parent_link_name) *
                                  to_isometry(uj.parent_to_joint_origin_transform);
        joint.origin = origin.translation();
        joint.origin_rotation = origin.linear();
      }
      const Vector3d axis(uj.axis.x, uj.axis.y, uj.axis.z);
      if (axis.norm() < 1e-9) {
        error(joint_line(uj.name), "joint '" + uj.name + "' <axis>", "the axis is zero");
        return std::nullopt;
      }
      joint.axis = axis.normalized();
      joint.lower = -kInf;
      joint.upper = kInf;
      if (uj.limits) {
        if (uj.type == urdf::Joint::REVOLUTE) {
          joint.lower = uj.limits->lower;
          joint.upper = uj.limits->upper;
        }
        joint.max_torque = uj.limits->effort;
        joint.max_speed = uj.limits->velocity;
      }
      if (uj.dynamics) joint.damping = uj.dynamics->damping;
      apply(overlay_.joint_defaults, joint);
      if (auto it = overlay_.joints.find(uj.name); it != overlay_.joints.end())
        apply(it->second, joint);
      if (!(joint.lower < joint.upper)) {
        error(joint_line(uj.name), "joint '" + uj.name + "' <limit>",
              "lower " + std::to_string(joint.lower) + " is not below upper " +
                  std::to_string(joint.upper));
      }
      if (!(joint.max_torque > 0)) {
        error(joint_line(uj.name), "joint '" + uj.name + "' <limit>",
              "has no effort (peak torque) limit; give <limit effort=...> or set "
              "joints: {" +
                  uj.name + ": {max_torque: ...}} in the overlay");
      }
      if (!(joint.max_speed > 0)) joint.max_speed = kInf;
      joint.link = bodies[i].inertial;
      joint.visuals = visuals_of(bodies[i]);
      if (!(joint.link.mass > 0)) {
        error(link_line(bodies[i].root), "link '" + bodies[i].root + "'",
              "has no mass, but joint '" + uj.name + "' moves it; give its <inertial> a mass");
      }
      leg.joints.push_back(joint);
    }
    const std::string foot_link = find_foot(leg, bodies.back(), settings);
    leg.name = !settings.name.empty() ? settings.name : foot_link;
    return leg;
  }

  static void apply(const JointSettings& s, JointModel& j) {
    if (s.max_torque) j.max_torque = *s.max_torque;
    if (s.max_speed) j.max_speed = *s.max_speed;
    if (s.damping) j.damping = *s.damping;
    if (s.armature) j.armature = *s.armature;
    if (s.servo_kp) j.servo_kp = *s.servo_kp;
    if (s.servo_kd) j.servo_kd = *s.servo_kd;
  }

  static Isometry3d frame_in(const MergedBody& body, const std::string& link) {
    for (const auto& [name, frame] : body.links) {
      if (name == link) return frame;
    }
    return Isometry3d::Identity();
  }

  // The leaf link farthest from the last joint: where a foot without a sphere is put.
  static std::pair<std::string, Isometry3d> deepest_link(const MergedBody& tip) {
    std::pair<std::string, Isometry3d> best = tip.links.front();
    for (const auto& link : tip.links) {
      if (link.second.translation().norm() > best.second.translation().norm()) best = link;
    }
    return best;
  }

  // Sets the leg's foot from the leaf body `tip`; returns the link it is on.
  std::string find_foot(LegModel& leg, const MergedBody& tip, const LegSettings& settings) {
    leg.foot_friction = settings.foot_friction.value_or(overlay_.foot_friction.value_or(1.0));
    std::string foot_link;
    double best = -1;
    for (const auto& [name, frame] : tip.links) {
      if (!settings.foot_link.empty() && name != settings.foot_link) continue;
      const urdf::LinkConstSharedPtr link = model_.getLink(name);
      for (const urdf::CollisionSharedPtr& c : link->collision_array) {
        if (!c || !c->geometry || c->geometry->type != urdf::Geometry::SPHERE) continue;
        const Vector3d centre = frame * to_isometry(c->origin).translation();
        // Several spheres: the one farthest from the last joint is the foot.
        if (centre.norm() > best) {
          best = centre.norm();
          leg.foot = centre;
          leg.foot_radius = static_cast<const urdf::Sphere&>(*c->geometry).radius;
          foot_link = name;
        }
      }
    }
    if (settings.foot_radius) leg.foot_radius = *settings.foot_radius;
    if (best >= 0) return foot_link;
    std::pair<std::string, Isometry3d> at = deepest_link(tip);
    if (!settings.foot_link.empty()) {
      const auto named = std::find_if(tip.links.begin(), tip.links.end(), [&](const auto& link) {
        return link.first == settings.foot_link;
      });
      if (named != tip.links.end()) {
        at = *named;
      } else {
        error(overlay_.where_legs, "legs.foot_link",
              "link '" + settings.foot_link + "' is not at the end of the leg of joint '" +
                  leg.joints.front().name + "'");
      }
    }
    leg.foot = at.second.translation();
    if (!settings.foot_radius) {
      leg.foot_radius = overlay_.foot_radius.value_or(kDefaultFootRadius);
      warn("leg at link '" + at.first + "': no sphere collision, so the foot is the link's " +
           "origin with radius " + std::to_string(leg.foot_radius) +
           " m; set foot_radius in the overlay to change it");
    }
    return at.first;
  }

  void set_stances(std::vector<LegModel>& legs, const Vector3d& centre) {
    std::vector<bool> derive(legs.size(), false);
    for (std::size_t l = 0; l < legs.size(); ++l) {
      LegModel& leg = legs[l];
      leg.stance = LegVector::Zero(leg.joint_count());
      int given = 0;
      for (int j = 0; j < leg.joint_count(); ++j) {
        auto it = overlay_.stance.find(leg.joints[static_cast<std::size_t>(j)].name);
        if (it != overlay_.stance.end()) {
          leg.stance[j] = it->second;
          ++given;
          const JointModel& joint = leg.joints[static_cast<std::size_t>(j)];
          if (it->second < joint.lower || it->second > joint.upper) {
            error(overlay_.where_stance, "stance." + joint.name,
                  std::to_string(it->second) + " rad is outside the joint's limits [" +
                      std::to_string(joint.lower) + ", " + std::to_string(joint.upper) + "]");
          }
        }
      }
      if (given > 0 && given < leg.joint_count()) {
        error(overlay_.where_stance, "stance",
              "names some of leg " + leg.name + "'s joints but not all: give every one, or none");
      }
      derive[l] = given == 0;
    }
    if (std::none_of(derive.begin(), derive.end(), [](bool b) { return b; })) return;
    const StanceChoice choice = choose_stance(legs, derive, centre);
    for (std::size_t l = 0; l < legs.size(); ++l) {
      if (!derive[l]) continue;
      LegModel& leg = legs[l];
      leg.stance = choice.postures[l];
      if (leg.stance.size() == 0) {
        error(joint_line(leg.joints.front().name), "leg " + leg.name,
              "no standing posture within the joint limits puts the foot under the leg; set "
              "one in the overlay's stance");
        leg.stance = LegVector::Zero(leg.joint_count());
      }
    }
    step_room_ = choice.step_room;
  }

 public:
  // The standing posture from each leg's workspace (docs/robots.md, "Stance and stride").
  // For one foot height common to all legs (candidates from a third of the shortest reach
  // to all of it below the highest mount), each leg's foot is tried under its first joint
  // and outward of it (away from the body's centre, or along the leg's own direction at zero
  // angles) up to half its reach, in every knee bend IK finds within the limits; a
  // foothold's worth is the step it leaves (step_room_at), ties going to the posture farther
  // from its limits. The height whose worst leg has the most room wins.
  struct StanceChoice {
    std::vector<LegVector> postures;  // per leg; empty where none was found
    double step_room = 0;             // m, the least half stride over the legs
  };
  static StanceChoice choose_stance(const std::vector<LegModel>& legs,
                                    const std::vector<bool>& derive, const Vector3d& centre) {
    double top = -kInf, shortest = kInf;
    for (std::size_t l = 0; l < legs.size(); ++l) {
      if (!derive[l]) continue;
      top = std::max(top, legs[l].mount.z());
      shortest = std::min(shortest, leg_reach(legs[l]));
    }
    StanceChoice best;
    best.postures.resize(legs.size());  // empty postures: none found at any height
    double best_room = -1;
    // Heights from the middle outward: among heights of equal room the first wins, the
    // one nearest 0.7 of the reach (a leg spanning three quarters of its reach, a quarter of
    // it outward), which keeps the body clear of the ground. Last, the straight leg: no room
    // to step, but a stance for a leg that has no other (a knee on the foot's point).
    for (const double depth : {0.7, 0.6, 0.8, 0.5, 0.9, 0.4, 0.35, 1.0}) {
      const double foot_z = top - depth * shortest;
      StanceChoice here;
      here.postures.resize(legs.size());
      double room = kInf;
      for (std::size_t l = 0; l < legs.size() && room > best_room - 1e-12; ++l) {
        if (!derive[l]) continue;
        const Foothold f = best_foothold(legs[l], centre, foot_z);
        room = std::min(room, f.room);
        here.postures[l] = f.q;
      }
      if (room > best_room + 1e-9 && room >= 0) {
        best_room = room;
        here.step_room = std::max(room, 0.0);
        best = std::move(here);
      }
    }
    return best;
  }

  // The stance for a foot at height foot_z (body frame), as choose_stance finds it for one leg.
  static LegVector derive_stance_at(const LegModel& leg, const Vector3d& centre, double foot_z) {
    return best_foothold(leg, centre, foot_z).q;
  }

 private:
  struct Foothold {
    LegVector q;               // empty: no posture reaches a foothold at this height
    double room = -1;          // m, the half stride it leaves (step_room_at)
    double clearance = -kInf;  // rad, its least distance from a joint limit
  };

  static double clearance_of(const LegModel& leg, const LegVector& q) {
    double c = kInf;
    for (int j = 0; j < leg.joint_count(); ++j) {
      const JointModel& joint = leg.joints[static_cast<std::size_t>(j)];
      c = std::min({c, q[j] - joint.lower, joint.upper - q[j]});
    }
    return c;
  }

  // Whether IK reached the target (leg frame): exactly, or, for a chain that cannot move its
  // foot in every direction (a planar leg of two joints), to a thousandth of its reach.
  static bool reached(const LegModel& leg, const IkResult& ik, const Vector3d& target_leg) {
    if (ik.ok()) return true;
    if (ik.status != IkStatus::NotConverged || ik.q.size() == 0) return false;
    return (chain::forward_kinematics(leg, ik.q) - target_leg).norm() <= 1e-3 * leg_reach(leg);
  }

  // The margin a planned posture keeps from every joint limit: a tenth of a radian, or a
  // tenth of a narrow range.
  static double limit_margin(const JointModel& joint) {
    return std::min(0.1, 0.1 * (joint.upper - joint.lower));
  }

  static bool within_margin(const LegModel& leg, const LegVector& q) {
    for (int j = 0; j < leg.joint_count(); ++j) {
      const JointModel& joint = leg.joints[static_cast<std::size_t>(j)];
      const double m = limit_margin(joint);
      if (q[j] < joint.lower + m || q[j] > joint.upper - m) return false;
    }
    return true;
  }

  // The step a leg can make about foot p (body frame) from posture q: the largest half
  // stride s (a growing share of the reach) such that the feet at p - s x, p + s x (front
  // and back of the stride) and p + s z / 2 (the lifted foot) are each reached by IK from q
  // (the same knee bend) with every joint inside its limits by limit_margin. 0 when even the
  // smallest step is not.
  static double step_room_at(const LegModel& leg, const Vector3d& p, const LegVector& q) {
    const double reach = leg_reach(leg);
    double room = 0;
    for (const double share : {0.03, 0.06, 0.1, 0.15, 0.2, 0.25, 0.3}) {
      const double s = share * reach;
      for (const Vector3d& d : {Vector3d(s, 0, 0), Vector3d(-s, 0, 0), Vector3d(0, 0, s / 2)}) {
        const Vector3d target = body_to_leg(leg, p + d);
        const IkResult ik = chain::inverse_kinematics(leg, target, q);
        if (!reached(leg, ik, target) || !within_margin(leg, ik.q)) return room;
      }
      room = s;
    }
    return room;
  }

  // The leg's best foothold at height foot_z: see choose_stance.
  static Foothold best_foothold(const LegModel& leg, const Vector3d& centre, double foot_z) {
    const double reach = leg_reach(leg);
    LegVector zero = LegVector::Zero(leg.joint_count());
    for (int j = 0; j < leg.joint_count(); ++j) {
      const JointModel& joint = leg.joints[static_cast<std::size_t>(j)];
      zero[j] = std::clamp(0.0, joint.lower, joint.upper);
    }
    const Vector3d neutral = leg_to_body(leg, chain::forward_kinematics(leg, zero)) - leg.mount;
    Foothold best;
    for (Vector3d out : {Vector3d(leg.mount - centre), neutral}) {
      out.z() = 0;
      const double length = out.norm();
      if (length > 1e-9) out /= length;
      for (const double share : {0.0, 0.1, 0.2, 0.3, 0.4, 0.5}) {
        if (share > 0 && length <= 1e-9) break;  // no outward direction to speak of
        Vector3d target = leg.mount + share * reach * out;
        target.z() = foot_z;
        for (const LegVector& q : postures_for(leg, body_to_leg(leg, target))) {
          if (!within_margin(leg, q)) continue;
          Foothold f{q, step_room_at(leg, target, q), clearance_of(leg, q)};
          if (f.room > best.room + 1e-9 ||
              (f.room > best.room - 1e-9 && f.clearance > best.clearance + 1e-9)) {
            best = std::move(f);
          }
        }
      }
    }
    return best;
  }

  // The postures IK finds for a foot target (leg frame) from seeds bending each joint after
  // the first either way: every knee bend within the limits, or none.
  static std::vector<LegVector> postures_for(const LegModel& leg, const Vector3d& target_leg) {
    const int n = leg.joint_count();
    std::vector<LegVector> found;
    for (int signs = 0; signs < (1 << (n - 1)); ++signs) {
      LegVector seed = LegVector::Zero(n);
      for (int j = 0; j < n; ++j) {
        const JointModel& joint = leg.joints[static_cast<std::size_t>(j)];
        const double want = j == 0 ? 0.0 : ((signs >> (j - 1)) & 1 ? -0.6 : 0.6);
        seed[j] = std::clamp(want, joint.lower, joint.upper);
      }
      const IkResult ik = chain::inverse_kinematics(leg, target_leg, seed);
      if (!reached(leg, ik, target_leg)) continue;
      const bool seen = std::any_of(found.begin(), found.end(), [&](const LegVector& q) {
        return (q - ik.q).cwiseAbs().maxCoeff() < 1e-6;
      });
      if (!seen) found.push_back(ik.q);
    }
    return found;
  }

 public:
 private:
  std::string path_;
  const urdf::ModelInterface& model_;
  ElementLines lines_;
  Overlay overlay_;
  Diagnostics diagnostics_;
  std::vector<std::string> warnings_;
  std::set<std::string> seen_first_joints_, seen_joints_;
  double step_room_ = 0;  // m, set by set_stances
};

// `path` names the text in messages and is where relative mesh paths start.
RobotModel urdf_from_text(const std::string& text, const std::string& path,
                          const YAML::Node& overlay_node, const std::string& overlay_file) {
  ElementLines lines = check_xml(text, path);
  Diagnostics d;
  const std::string base_dir = fs::path(overlay_file.empty() ? path : overlay_file).parent_path();
  Overlay overlay = read_overlay(overlay_node, overlay_file, base_dir, d);
  if (!d.empty()) throw InputError(std::move(d));
  urdf::ModelInterfaceSharedPtr model;
  {
    CapturedLog log;
    model = urdf::parseURDF(text);
    if (!model) {
      std::string why;
      for (const std::string& e : log.errors) why += (why.empty() ? "" : "; ") + e;
      throw InputError(SourceLocation{path, 0, 0}, "",
                       "liburdfdom refused the URDF: " + (why.empty() ? "no reason given" : why));
    }
  }
  return Importer(path, *model, std::move(lines), std::move(overlay)).build();
}

RobotModel load_urdf(const std::string& path, const YAML::Node& overlay_node,
                     const std::string& overlay_file) {
  return urdf_from_text(read_whole_file(path), path, overlay_node, overlay_file);
}

}  // namespace

RobotModel load_urdf_text(const std::string& text, const std::string& source_name) {
  return urdf_from_text(text, source_name, YAML::Node(), "");
}

std::string overlay_path_for(const std::string& urdf_path) {
  fs::path p(urdf_path);
  return (p.parent_path() / (p.stem().string() + ".overlay.yaml")).string();
}

RobotModel load_robot(const RobotSource& source) {
  if (!ends_with(source.file, ".urdf")) {
    if (source.overlay && !source.overlay->IsNull()) {
      throw InputError(location_of(source.overlay_file, *source.overlay), "robot",
                       "an overlay applies to a URDF; " + source.file + " is a gaitlab robot file");
    }
    return robot_from_yaml(load_yaml_file(source.file), source.file);
  }
  if (source.overlay && !source.overlay->IsNull()) {
    return load_urdf(source.file, *source.overlay, source.overlay_file);
  }
  const std::string beside = overlay_path_for(source.file);
  std::error_code ec;
  if (fs::is_regular_file(beside, ec))
    return load_urdf(source.file, load_yaml_file(beside), beside);
  return load_urdf(source.file, YAML::Node(), "");
}

LegVector derive_stance(const LegModel& leg, const Eigen::Vector3d& body_centre) {
  const double foot_z = leg.mount.z() - std::sqrt(0.75 * 0.75 - 0.25 * 0.25) * leg_reach(leg);
  return Importer::derive_stance_at(leg, body_centre, foot_z);
}

}  // namespace gaitlab
