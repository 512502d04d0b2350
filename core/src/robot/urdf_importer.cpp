#include "urdf_importer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>

#include "gaitlab/robot/dynamics.hpp"
#include "gaitlab/robot/kinematics.hpp"
#include "stance_search.hpp"

namespace gaitlab::urdf_detail {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kDefaultFootRadius = 0.02;  // m, for a foot the URDF gives no sphere

}  // namespace

RobotModel Importer::build() {
  urdf::LinkConstSharedPtr root = model_.getRoot();
  if (!root) fail_at(1, "robot", "the URDF has no root link");
  // A massless root whose one joint is floating (a `world` link, as files written for a
  // fixed-base tool mark a free base) says what gaitlab's base always is: the body is that
  // joint's child.
  if (root->child_joints.size() == 1 && root->child_joints.front()->type == urdf::Joint::FLOATING &&
      !(link_inertial(*root).mass > 0)) {
    root = model_.getLink(root->child_joints.front()->child_link_name);
  }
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
  set_stances(legs, body.inertial.com, body.inertial.mass);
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

SourceLocation Importer::link_line(const std::string& link) const {
  auto it = lines_.link.find(link);
  return {path_, it == lines_.link.end() ? 0 : it->second, 0};
}

SourceLocation Importer::joint_line(const std::string& joint) const {
  auto it = lines_.joint.find(joint);
  return {path_, it == lines_.joint.end() ? 0 : it->second, 0};
}

void Importer::error(SourceLocation where, std::string element, std::string message) {
  diagnostics_.error(std::move(where), std::move(element), std::move(message));
}

void Importer::fail_at(int line, const std::string& element, const std::string& message) {
  throw InputError(SourceLocation{path_, line, 0}, element, message);
}

void Importer::face_forward(BodyModel& body, std::vector<LegModel>& legs) const {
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

std::optional<LegModel> Importer::build_leg(const MergedBody& base,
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
    if (uj.dynamics) {
      joint.damping = uj.dynamics->damping;
      joint.friction = uj.dynamics->friction;
    }
    apply(overlay_.joint_defaults, joint);
    if (auto it = overlay_.joints.find(uj.name); it != overlay_.joints.end())
      apply(it->second, joint);
    if (joint.lower == 0 && joint.upper == 0) {
      error(joint_line(uj.name), "joint '" + uj.name + "' <limit>",
            "has no range: lower and upper are both 0 (what a <limit> that gives neither "
            "reads as); give its range, <limit lower=\"...\" upper=\"...\">, or make it "
            "continuous");
    } else if (!(joint.lower < joint.upper)) {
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
            "has no mass, but joint '" + uj.name +
                "' moves it; give its <inertial> a mass (without `inertia: check`, a link "
                "with a collision is given the mass of water filling it)");
    }
    leg.joints.push_back(joint);
  }
  const std::string foot_link = find_foot(leg, bodies.back(), settings);
  leg.name = !settings.name.empty() ? settings.name : foot_link;
  return leg;
}

void Importer::apply(const JointSettings& s, JointModel& j) {
  if (s.max_torque) j.max_torque = *s.max_torque;
  if (s.max_speed) j.max_speed = *s.max_speed;
  if (s.damping) j.damping = *s.damping;
  if (s.friction) j.friction = *s.friction;
  if (s.armature) j.armature = *s.armature;
  if (s.servo_kp) j.servo_kp = *s.servo_kp;
  if (s.servo_kd) j.servo_kd = *s.servo_kd;
}

Isometry3d Importer::frame_in(const MergedBody& body, const std::string& link) {
  for (const auto& [name, frame] : body.links) {
    if (name == link) return frame;
  }
  return Isometry3d::Identity();
}

std::pair<std::string, Isometry3d> Importer::deepest_link(const MergedBody& tip) {
  std::pair<std::string, Isometry3d> best = tip.links.front();
  for (const auto& link : tip.links) {
    if (link.second.translation().norm() > best.second.translation().norm()) best = link;
  }
  return best;
}

std::string Importer::find_foot(LegModel& leg, const MergedBody& tip, const LegSettings& settings) {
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
  // A sphere is the foot unless the leg's other shapes end farther out than its far side by
  // more than its radius (a bumper at the knee, the shank going on past it).
  std::optional<FarEnd> end = far_end(tip, settings.foot_link, best >= 0);
  if (best >= 0) {
    const double sphere_reach = best + leg.foot_radius;
    if (!end || end->point.norm() <= sphere_reach + leg.foot_radius) return foot_link;
    std::ostringstream text;
    text.precision(4);
    text << "leg at link '" << foot_link << "': its sphere reaches " << sphere_reach
         << " m from joint '" << leg.joints.back().name << "', its " << end->shape << " "
         << end->point.norm() << " m: the sphere is not the foot";
    warn(text.str());
  }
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
  // No sphere: the foot is where the leg's shapes reach farthest, when they reach beyond
  // every leaf link's origin; a sphere inside that point, as wide as the shape allows (half
  // its smallest extent), at most the default and within the far quarter of the distance.
  if (end && end->point.norm() > at.second.translation().norm()) {
    const double given = settings.foot_radius.value_or(overlay_.foot_radius.value_or(0));
    double radius = std::min(kDefaultFootRadius, end->point.norm() / 4);
    if (end->thinnest > 0) radius = std::min(radius, end->thinnest / 2);
    if (given > 0) radius = given;
    leg.foot = end->point - radius * end->point.normalized();
    leg.foot_radius = radius;
    std::ostringstream where;
    where << std::fixed;
    where.precision(4);
    where << "[" << end->point.x() << ", " << end->point.y() << ", " << end->point.z() << "]";
    warn("leg at link '" + end->link +
         "': no sphere collision, so the foot is a sphere of radius " + std::to_string(radius) +
         " m inside the far end of its " + end->shape + ", " + where.str() + " m from joint '" +
         leg.joints.back().name + "'; set foot_link or foot_radius in the overlay to change it");
    return end->link;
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

void Importer::set_stances(std::vector<LegModel>& legs, const Vector3d& centre, double body_mass) {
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
  // Each leg's knee bend: its own `knees`, else the overlay's.
  std::vector<KneeSetting> knees(legs.size(), overlay_.knees);
  std::vector<KneeBend> bends;
  for (std::size_t l = 0; l < legs.size(); ++l) {
    const auto it = overlay_.legs.find(legs[l].joints.front().name);
    if (it != overlay_.legs.end() && it->second.knees) knees[l] = *it->second.knees;
    bends.push_back(knees[l].bend);
  }
  // Each foot is asked to hold the weight shared by half the legs (a trot's pair, a crawl's
  // lone foot on one side of its triangle, a tripod's feet on average); where no posture with
  // room to step holds it, the stance leaves the load out (and says so): a robot too weak to
  // carry that is still given the stance with the most room.
  double mass = body_mass;
  for (const LegModel& leg : legs)
    for (const JointModel& joint : leg.joints) mass += joint.link.mass;
  const double foot_load = 2 * mass * kStandardGravity / static_cast<double>(legs.size());
  StanceChoice choice = choose_stance(legs, derive, centre, bends, foot_load);
  if (!(choice.step_room > 0)) {
    StanceChoice any = choose_stance(legs, derive, centre, bends, 0.0);
    if (any.step_room > 0) {
      std::ostringstream text;
      text << "no standing posture with room to step holds " << foot_load
           << " N on a foot (the weight shared by half the legs) within the joints' effort: "
              "the stance is chosen by its room alone, and the legs may not carry the robot "
              "as it walks; give the joints more effort (joints: {...: {max_torque: ...}}) or "
              "the overlay's stance";
      warn(text.str());
      choice = std::move(any);
    }
  }
  for (std::size_t l = 0; l < legs.size(); ++l) {
    if (!derive[l]) continue;
    LegModel& leg = legs[l];
    leg.stance = choice.postures[l];
    if (leg.stance.size() > 0) continue;
    // A leg that stands at some height lost its stance to another leg: the error is theirs.
    const bool stands_alone = !choice.stands_somewhere.empty() && choice.stands_somewhere[l];
    if (!stands_alone && knees[l].bend != KneeBend::Any) {
      error(knees[l].where, knees[l].key,
            "no standing posture of leg " + leg.name +
                " within its joint limits bends its knee that way; set another, or the "
                "overlay's stance");
    } else if (!stands_alone) {
      error(joint_line(leg.joints.front().name), "leg " + leg.name,
            "no standing posture within the joint limits puts the foot under the leg; set "
            "one in the overlay's stance");
    }
    leg.stance = LegVector::Zero(leg.joint_count());
  }
  const auto& stands = choice.stands_somewhere;
  if (!stands.empty() && std::all_of(stands.begin(), stands.end(), [](bool b) { return b; })) {
    error(overlay_.where_stance, "stance",
          "every leg has a standing posture within its limits, but not at one body height; "
          "set the stance in the overlay");
  }
  step_room_ = choice.step_room;
}

}  // namespace gaitlab::urdf_detail
