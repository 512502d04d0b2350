#include "gaitlab/robot/robot_model.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <optional>
#include <set>
#include <stdexcept>

#include "gaitlab/common/format.hpp"
#include "gaitlab/common/yaml_source.hpp"
#include "gaitlab/robot/dynamics.hpp"
#include "gaitlab/robot/kinematics.hpp"
#include "gaitlab/robot/robot_state.hpp"
#include "gaitlab/robot/urdf_import.hpp"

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

// A link of the chapter's leg: its length along x and its mass properties. (`radius` is
// the rod the inertia was computed for; it is read for the record and not used.)
struct ChapterLink {
  double length = 1;
  Inertial inertial;
};

ChapterLink read_link(YamlMap map) {
  ChapterLink link;
  link.length = map.real("length", std::nullopt, 1e-6, 100).value_or(1.0);
  link.inertial.mass = map.real("mass", std::nullopt, 1e-9, 1e6).value_or(1.0);
  link.inertial.com = map.vector3("com", std::nullopt).value_or(Eigen::Vector3d::Zero());
  map.real("radius", std::nullopt, 0, 100);
  if (auto inertia = map.vector3("inertia", std::nullopt)) {
    check_inertia(map, "inertia", *inertia);
    link.inertial.inertia = inertia->asDiagonal();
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
  joint.friction = map.real("friction", 0.0, 0, kInf).value_or(0.0);
  joint.armature = map.real("armature", 0.0, 0, kInf).value_or(0.0);
  joint.servo_kp = map.real("servo_kp", 0.0, 0, kInf).value_or(0.0);
  joint.servo_kd = map.real("servo_kd", 0.0, 0, kInf).value_or(0.0);
  map.reject_unknown_keys();
  return joint;
}

// The parts a leg may take from leg_defaults: read once there, once per leg that has its own.
struct LegParts {
  std::optional<std::array<ChapterLink, 3>> links;
  std::optional<std::array<JointModel, 3>> joints;
  std::optional<double> foot_radius;
  std::optional<double> foot_friction;
};

LegParts read_leg_parts(YamlMap& map) {
  LegParts parts;
  if (map.has("links")) {
    YamlMap links = map.map("links", true);
    std::array<ChapterLink, 3> l;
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
  if (map.has("foot_friction")) {
    parts.foot_friction = map.real("foot_friction", std::nullopt, 0, kMaxFootFriction);
  }
  return parts;
}

// The chapter's leg as a chain: the coxa turns about the leg frame's z; femur and tibia about
// -y of the coxa's frame (positive lifts the distal link), each link along its x.
void chapter_chain(LegModel& leg, const std::array<ChapterLink, 3>& links,
                   const std::array<JointModel, 3>& limits) {
  leg.joints.clear();
  for (int i = 0; i < 3; ++i) {
    JointModel joint = limits[static_cast<std::size_t>(i)];
    joint.name = leg.name + "_" + kPartNames[i];
    joint.origin = i == 0 ? Eigen::Vector3d::Zero()
                          : Eigen::Vector3d(links[static_cast<std::size_t>(i) - 1].length, 0, 0);
    joint.axis = i == 0 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d(-Eigen::Vector3d::UnitY());
    joint.link = links[static_cast<std::size_t>(i)].inertial;
    leg.joints.push_back(joint);
  }
  leg.foot = Eigen::Vector3d(links[2].length, 0, 0);
  leg.stance = LegVector::Zero(3);
}

}  // namespace

RobotModel robot_from_yaml(const YAML::Node& root, const std::string& path);

namespace {

// Servo gains for the joints the robot file leaves without (docs/robots.md, "Servo gains").
// The servo is a PD law on the joint's angle, applied as a torque at every physics step h.
// For the integration to follow it, its natural frequency sqrt(kp / I) must stay well inside
// 1 / h on the least inertia I the joint ever moves: its leg in the air, the other joints
// free, the body free to turn back (1 / ((M^-1)_jj + n a^T J_body^-1 a), J_body the body's
// inertia about the joint, n the legs), plus armature (kServoStepBandwidth). Stiffer than the
// actuator's peak torque at 0.1 rad of error it need not be: past that the servo saturates (a
// servo's saturation band; the reference hexapod's hand-tuned 40 N m/rad is 4 N m at 0.1 rad). The
// damping is critical for the most it moves, the leg carrying its share of the body about
// the planted foot, within what an explicit step can damp on the least (kServoStepDamping).
// The URDF's effort stays the torque's saturation. The share: the robot's weight on half its
// legs (the fewest a trot or tripod stands on).
//
// The joint's own viscous damping (URDF <dynamics damping>) is applied as explicitly as the
// servo in ODE and Bullet, and adds to its kd: the two together are held to that bound,
// kServoStepDamping I_swing / h, the joint's damping first (a damping of 0.06 N m s/rad on a
// link of 6e-6 kg m^2 would make every step overshoot tenfold; clamped, with a warning), the
// derived kd getting what it leaves.
// Dry joint friction is read and exported, not yet simulated (docs/robots.md): a run says so.
void warn_of_joint_friction(const std::vector<LegModel>& legs, std::vector<std::string>& warnings) {
  std::string first;
  int count = 0;
  for (const LegModel& leg : legs) {
    for (const JointModel& joint : leg.joints) {
      if (!(joint.friction > 0)) continue;
      if (first.empty()) first = "'" + joint.name + "' " + format_number(joint.friction) + " N m";
      ++count;
    }
  }
  if (count > 0) {
    warnings.push_back(std::to_string(count) + " joint(s) have dry friction (" + first +
                       "): kept by the exports, not simulated by the physics backends");
  }
}

void derive_servo_gains(std::vector<LegModel>& legs, const Inertial& body, double total_mass,
                        std::vector<std::string>& warnings) {
  const double share = total_mass / std::max(1.0, static_cast<double>(legs.size()) / 2);
  const double omega_max = kServoStepBandwidth / kServoReferenceStep;
  std::string clamped;  // the first joint whose damping was clamped
  int clamped_count = 0;
  for (LegModel& leg : legs) {
    const LegFrames frames = leg_frames(leg, leg.stance);
    const LegMatrix m = mass_matrix(leg, frames);
    const LegMatrix m_inverse = m.inverse();  // a mass matrix is positive definite
    const Eigen::Matrix3d to_body = leg_rotation(leg);
    for (int j = 0; j < leg.joint_count(); ++j) {
      JointModel& joint = leg.joints[static_cast<std::size_t>(j)];
      ServoDerivation& d = joint.servo;
      const Eigen::Vector3d axis = to_body * frames.joint_axis[static_cast<std::size_t>(j)];
      // The body turns back as the leg turns (a floating base), and every leg's like joint
      // pushes on it at once: its compliance about the joint, times the legs, adds to the
      // leg's. On a small robot, whose body is light, it is what bounds the hip's gains.
      const Eigen::Vector3d r =
          leg.mount + to_body * frames.joint_position[static_cast<std::size_t>(j)] - body.com;
      const Eigen::Matrix3d body_about_joint =
          body.inertia +
          body.mass * (r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose());
      const double body_compliance =
          static_cast<double>(legs.size()) * axis.dot(body_about_joint.ldlt().solve(axis));
      d.swing_inertia = 1 / (m_inverse(j, j) + body_compliance) + joint.armature;
      const Eigen::Vector3d lever =
          to_body * (frames.foot - frames.joint_position[static_cast<std::size_t>(j)]);
      const double arm = axis.cross(lever).norm();
      d.stance_inertia = d.swing_inertia + share * arm * arm;
      d.stance_load =
          std::abs(axis.dot(lever.cross(Eigen::Vector3d(0, 0, share * kStandardGravity))));
      const double damping_bound = kServoStepDamping * d.swing_inertia / kServoReferenceStep;
      if (joint.damping > damping_bound) {
        if (clamped.empty()) {
          clamped = "joint '" + joint.name + "': damping " + std::to_string(joint.damping) +
                    " N m s/rad, applied as " + std::to_string(damping_bound);
        }
        ++clamped_count;
        joint.damping = damping_bound;
      }
      if (joint.servo_kp <= 0) {
        d.kp_derived = true;
        joint.servo_kp = std::min(joint.max_torque / kServoSaturationBand,
                                  d.swing_inertia * omega_max * omega_max);
      }
      if (joint.servo_kd <= 0) {
        d.kd_derived = true;
        joint.servo_kd = std::min(2 * std::sqrt(joint.servo_kp * d.stance_inertia),
                                  damping_bound - joint.damping);
      }
    }
  }
  if (clamped_count > 0) {
    warnings.push_back("the damping of " + std::to_string(clamped_count) +
                       " joint(s) is more than a 1 ms step can integrate on what they move "
                       "(0.5 I_swing / h), and is applied clamped to it: " +
                       clamped + (clamped_count > 1 ? ", ..." : ""));
  }
}

}  // namespace

RobotModel::RobotModel(std::string name, BodyModel body, std::vector<LegModel> legs,
                       std::string source_file)
    : name_(std::move(name)),
      body_(std::move(body)),
      legs_(std::move(legs)),
      source_file_(std::move(source_file)) {
  total_mass_ = body_.inertial.mass;
  for (std::size_t l = 0; l < legs_.size(); ++l) {
    LegModel& leg = legs_[l];
    const int n = leg.joint_count();
    if (n < 2 || n > kMaxLegJoints) {
      throw std::invalid_argument("leg " + leg.name + " has " + std::to_string(n) +
                                  " joints; a leg has 2 to " + std::to_string(kMaxLegJoints));
    }
    if (leg.stance.size() != n) leg.stance = LegVector::Zero(n);
    leg.first_joint = static_cast<Eigen::Index>(joint_count_);
    for (int j = 0; j < n; ++j) {
      const JointModel& joint = leg.joints[static_cast<std::size_t>(j)];
      if (std::abs(joint.axis.norm() - 1) > 1e-9) {
        throw std::invalid_argument("joint " + joint.name + ": the axis is not a unit vector");
      }
      if (leg.stance[j] < joint.lower || leg.stance[j] > joint.upper) {
        throw std::invalid_argument("leg " + leg.name + ": the stance puts joint " + joint.name +
                                    " outside its limits");
      }
      joint_index_.emplace_back(l, static_cast<std::size_t>(j));
      total_mass_ += joint.link.mass;
    }
    joint_count_ += static_cast<std::size_t>(n);
    leg.yaw_pitch_pitch = yaw_pitch_pitch_topology(leg);
    // The chapter's closed form solves for one knee bend (the tibia up) with the coxa facing
    // the foot; a stance in the other (continuous joints allow either) keeps the iterative
    // kernels, which stay on the stance's branch: the closed form would flip every knee at
    // the first plan.
    if (leg.yaw_pitch_pitch) {
      const Eigen::Vector3d foot = yaw_pitch_pitch::forward_kinematics(leg, leg.stance.head<3>());
      const IkResult ik = yaw_pitch_pitch::inverse_kinematics(leg, foot);
      if (!ik.ok() || (ik.q - leg.stance).cwiseAbs().maxCoeff() > 1e-6) {
        leg.yaw_pitch_pitch.reset();
      }
    }
    leg.parallel_pair = parallel_pair_topology(leg);
  }
  derive_servo_gains(legs_, body_.inertial, total_mass_, warnings_);
  warn_of_joint_friction(legs_, warnings_);
  standing_q_ = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(joint_count_));
  for (const LegModel& leg : legs_)
    standing_q_.segment(leg.first_joint, leg.joint_count()) = leg.stance;
}

const JointModel& RobotModel::joint(std::size_t j) const {
  const auto& [leg, index] = joint_index_.at(j);
  return legs_[leg].joints[index];
}

int RobotModel::leg_index(const std::string& name) const {
  for (std::size_t i = 0; i < legs_.size(); ++i) {
    if (legs_[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

std::optional<YawPitchPitchLeg> yaw_pitch_pitch_topology(const LegModel& leg) {
  if (leg.joints.size() != 3) return std::nullopt;
  // Exact up to rounding of numbers written in decimal (a URDF of the same leg).
  constexpr double kTolerance = 1e-12;
  const auto near = [](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    return (a - b).cwiseAbs().maxCoeff() <= kTolerance;
  };
  const auto along_x = [&](const Eigen::Vector3d& v) {
    return v.x() > 0 && near(Eigen::Vector3d(0, v.y(), v.z()), Eigen::Vector3d::Zero());
  };
  const JointModel& coxa = leg.joints[0];
  const JointModel& femur = leg.joints[1];
  const JointModel& tibia = leg.joints[2];
  const Eigen::Vector3d pitch = -Eigen::Vector3d::UnitY();
  const bool fits = near(coxa.origin, Eigen::Vector3d::Zero()) &&
                    coxa.origin_rotation.isIdentity(kTolerance) &&
                    near(coxa.axis, Eigen::Vector3d::UnitZ()) && along_x(femur.origin) &&
                    femur.origin_rotation.isIdentity(kTolerance) && near(femur.axis, pitch) &&
                    along_x(tibia.origin) && tibia.origin_rotation.isIdentity(kTolerance) &&
                    near(tibia.axis, pitch) && along_x(leg.foot);
  if (!fits) return std::nullopt;
  return YawPitchPitchLeg{femur.origin.x(), tibia.origin.x(), leg.foot.x()};
}

std::optional<ParallelPairLeg> parallel_pair_topology(const LegModel& leg) {
  if (leg.joints.size() != 3) return std::nullopt;
  const JointModel& hip = leg.joints[0];
  const JointModel& thigh = leg.joints[1];
  const JointModel& knee = leg.joints[2];
  ParallelPairLeg pair;
  pair.axis = thigh.origin_rotation * thigh.axis;
  // The knee's axis in the thigh's link frame is the thigh's axis there (a turn about an axis
  // keeps it): parallel up to the rounding of a URDF's decimals.
  const Eigen::Vector3d knee_axis = knee.origin_rotation * knee.axis;
  if (knee_axis.cross(thigh.axis).norm() > 1e-12) return std::nullopt;
  pair.knee_sign = knee_axis.dot(thigh.axis) > 0 ? 1 : -1;
  // A hip turning about the thigh's axis would leave the plane where it is: no closed form.
  if (hip.axis.cross(pair.axis).norm() < 1e-6) return std::nullopt;
  pair.thigh = thigh.origin;
  const Eigen::Vector3d to_knee = thigh.origin_rotation * knee.origin;
  const Eigen::Vector3d to_foot = thigh.origin_rotation * knee.origin_rotation * leg.foot;
  const auto across = [&](const Eigen::Vector3d& v) {
    return Eigen::Vector3d(v - pair.axis.dot(v) * pair.axis);
  };
  pair.plane_offset = pair.axis.dot(thigh.origin + to_knee + to_foot);
  pair.to_knee = across(to_knee);
  pair.to_foot = across(to_foot);
  // Links along the axis (the knee on the thigh's axis, or the foot on the knee's) leave a
  // joint without effect on the foot: not a leg the closed form solves.
  const double reach = to_knee.norm() + to_foot.norm();
  if (pair.to_knee.norm() <= 1e-9 * reach || pair.to_foot.norm() <= 1e-9 * reach) {
    return std::nullopt;
  }
  return pair;
}

RobotModel load_robot_file(const std::string& path) {
  return load_robot(RobotSource{path, nullptr, ""});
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
    BodyShape box;  // the body's collision box, centred on the body frame
    if (auto size = b.vector3("size", std::nullopt)) {
      if ((size->array() <= 0).any()) {
        diagnostics.error(b.where("size"), b.path_of("size"), "extents must be positive");
      }
      box.size = *size;
    }
    body.shapes.push_back(box);
    body.inertial.mass = b.real("mass", std::nullopt, 1e-9, 1e6).value_or(1.0);
    body.inertial.com = b.vector3("com", Eigen::Vector3d::Zero()).value_or(Eigen::Vector3d::Zero());
    if (auto inertia = b.vector3("inertia", std::nullopt)) {
      check_inertia(b, "inertia", *inertia);
      body.inertial.inertia = inertia->asDiagonal();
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
      const double yaw = leg_map.real("yaw_deg", std::nullopt, -360, 360).value_or(0) * kDeg;
      leg.mount_rotation = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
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
      if (links && joints) chapter_chain(leg, *links, *joints);
      if (foot) leg.foot_radius = *foot;
      leg.foot_friction = own.foot_friction.value_or(default_parts.foot_friction.value_or(1.0));
      leg_map.reject_unknown_keys();
      legs.push_back(std::move(leg));
    }
  }
  defaults.reject_unknown_keys();

  {
    YamlMap s = top.map("nominal_stance", true);
    for (int j = 0; j < 3; ++j) {
      const double angle =
          s.real(kPartNames[j], std::nullopt, -2 * std::numbers::pi, 2 * std::numbers::pi)
              .value_or(0);
      for (LegModel& leg : legs) {
        if (leg.joints.size() != 3) continue;
        leg.stance[j] = angle;
        if (s.has(kPartNames[j]) && (angle < leg.joints[j].lower || angle > leg.joints[j].upper)) {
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
  return RobotModel(name, body, std::move(legs), path);
}

RobotState::RobotState(const RobotModel& model)
    : q(Eigen::VectorXd::Zero(static_cast<Eigen::Index>(model.joint_count()))),
      qd(Eigen::VectorXd::Zero(static_cast<Eigen::Index>(model.joint_count()))),
      qdd(Eigen::VectorXd::Zero(static_cast<Eigen::Index>(model.joint_count()))),
      torque(Eigen::VectorXd::Zero(static_cast<Eigen::Index>(model.joint_count()))),
      feet(model.leg_count()) {
  for (const LegModel& leg : model.legs())
    leg_ranges_.emplace_back(leg.first_joint, leg.joint_count());
}

}  // namespace gaitlab
