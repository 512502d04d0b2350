#include "gaitlab/plan/walking_planner.hpp"

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

#include "gaitlab/pipeline/interrupt.hpp"
#include "gaitlab/plan/swing_profile.hpp"
#include "gaitlab/plugin/export.hpp"
#include "gaitlab/robot/dynamics.hpp"
#include "gaitlab/robot/stability.hpp"

namespace gaitlab {
namespace {

constexpr ParamSpec kPlannerSchema[] = {
    real_param("speed", "0", 0.0, 10.0, "m/s",
               "walking speed; 0: the gait's own, stride_length / (duty_factor * cycle_time)"),
    real_param("arrival_tolerance", "0.05", 0.001, 10.0, "m",
               "closer than this to the last waypoint is arrived"),
    real_param("lateral_gain", "1.0", 0.0, 100.0, "1/s", "sideways speed per metre off the line"),
    real_param("heading_gain", "1.5", 0.0, 100.0, "1/s", "turn rate per radian of heading error"),
    real_param("max_yaw_rate", "0.3", 0.0, 10.0, "rad/s", "turn rate limit"),
    real_param("slow_down_distance", "0.1", 0.0, 100.0, "m",
               "the speed falls over this last stretch before the goal"),
    bool_param("terrain_known", "true",
               "foothold heights from the terrain map; false: found by touchdown detection"),
    real_param("touchdown_force", "3.0", 0.01, 1e4, "N", "normal force that says a foot landed"),
    real_param("search_depth", "0.06", 0.0, 1.0, "m",
               "unknown terrain: how far below the expected ground a foot searches"),
    real_param("search_speed", "0.1", 0.001, 10.0, "m/s",
               "unknown terrain: descent while searching"),
    real_param("body_height", "0", 0.0, 10.0, "m",
               "body frame above the ground under the feet; 0: the nominal stance's"),
    real_param("level_gain", "2.0", 0.0, 100.0, "1/s",
               "integral gain keeping the measured roll and pitch at zero"),
    real_param("height_gain", "2.0", 0.0, 100.0, "1/s",
               "integral gain keeping the measured body height at its set value"),
    real_param("max_acceleration", "0.2", 1e-3, 100.0, "m/s^2", "velocity command rate limit"),
    real_param("max_yaw_acceleration", "0.5", 1e-3, 100.0, "rad/s^2", "turn rate command limit"),
    choice_param("sway", "auto", "auto|on|off",
                 "shift the body toward the feet that carry it; auto: where the gait alone does "
                 "not keep the robot statically stable (the crawl of a quadruped)"),
    bool_param("foot_placement", "false",
               "while the body is carried on a line of feet (a trot's diagonal pair), land each "
               "swing foot further along the body's velocity error, sqrt(h / g) times it (the "
               "capture point)"),
    real_param("sway_margin", "0", 0.0, 1.0, "m",
               "how far inside the carrying feet's support polygon the body is swayed; 0: 2 cm, "
               "or a third of the deepest any point stands inside the robot's stance feet with "
               "one lifted where that is less"),
    real_param("sway_time", "0", 0.0, 100.0, "s",
               "the shortest move of the body from one sway to the next; 0: sqrt(5.77 h d / (g "
               "m)) for a move of d, h the body's height and m the sway margin, which keeps the "
               "centre of pressure within the margin of the move's ends"),
};

// The limits of the planner's integral corrections: the body's roll and pitch (rad) and its
// height (m), bounded so that a robot held tilted (on a slope, by a leg out of reach) is not
// driven to its joint limits.
constexpr double kMaxLevelCorrection = 0.2;
constexpr double kMaxHeightCorrection = 0.03;
// The time constant (s) with which the body's height follows the ground under its feet.
constexpr double kHeightFollowTime = 0.5;
// A swing foot loaded after this share of its swing has touched down early (unknown terrain):
// before it, a load is the lift-off's own.
constexpr double kEarliestTouchdown = 0.5;
// The share of a swing over which a softly landed foot's targets return to the plan's: the
// time its lift's descent took, so the foot takes up its load about as gradually as the lift
// let it go.
constexpr double kLandingShareOfSwing = 0.5;
// The least share of the robot's weight planned for a foot down (support_loads' share), while
// its load fades in after touchdown or out before lift-off: where no other foot carries (a
// trot's pair lands as the other lifts), the weight is all its pair's at once.
constexpr double kLeastLoadShare = 1e-3;
// The joint acceleration targets' bound (rad/s^2): near a singular posture the inverse of the
// Jacobian grows without bound.
constexpr double kMaxJointAcceleration = 500.0;
// The share of the sway margin the planned centre of mass must be inside the feet that will
// carry a swing before its foot lifts (see lift_waits_for_sway).
constexpr double kLiftSwayShare = 0.5;
// The halvings that find how much of a sway the stance legs' joints allow: the share to
// 2^-10 (a millimetre of a metre's sway).
constexpr int kSwayReachBisections = 10;
// The passes that find the sway hold for the centre of mass the legs move with it: each
// leaves the error times the legs' share of the motion (a quarter on a robot whose legs are
// half its mass), so four leave a fraction of a millimetre.
constexpr int kSwayCentreOfMassPasses = 4;

// The margin a crawl's sway keeps (m; crawl_sway_margin), and the share of the deepest its
// supports allow that it never passes.
constexpr double kSwayMargin = 0.02;
constexpr double kSwayMarginShare = 1.0 / 3;

// A singular value of a leg's Jacobian below this share of its largest spans nothing (a
// micron against a metre of reach).
constexpr double kSpanTolerance = 1e-6;

// Moves `value` toward `target` by at most `step`.
double approach(double value, double target, double step) {
  return value + std::clamp(target - value, -step, step);
}

Eigen::Matrix2d rot2(double a) {
  return (Eigen::Matrix2d() << std::cos(a), -std::sin(a), std::sin(a), std::cos(a)).finished();
}

}  // namespace

std::span<const ParamSpec> planner_schema() {
  return kPlannerSchema;
}

PlannerSettings planner_settings(const Params& p) {
  PlannerSettings s;
  s.follower.speed = p.real("speed");
  s.follower.arrival_tolerance = p.real("arrival_tolerance");
  s.follower.lateral_gain = p.real("lateral_gain");
  s.follower.heading_gain = p.real("heading_gain");
  s.follower.max_yaw_rate = p.real("max_yaw_rate");
  s.follower.slow_down_distance = p.real("slow_down_distance");
  s.terrain_known = p.boolean("terrain_known");
  s.touchdown_force = p.real("touchdown_force");
  s.search_depth = p.real("search_depth");
  s.search_speed = p.real("search_speed");
  s.body_height = p.real("body_height");
  s.level_gain = p.real("level_gain");
  s.height_gain = p.real("height_gain");
  s.max_acceleration = p.real("max_acceleration");
  s.max_yaw_acceleration = p.real("max_yaw_acceleration");
  s.sway = p.text("sway") == "on"    ? PlannerSettings::Sway::On
           : p.text("sway") == "off" ? PlannerSettings::Sway::Off
                                     : PlannerSettings::Sway::Auto;
  s.foot_placement = p.boolean("foot_placement");
  s.sway_margin = p.real("sway_margin");
  s.sway_time = p.real("sway_time");
  return s;
}

namespace {
PlannerSettings with_gait_speed(PlannerSettings s, const Gait* gait) {
  if (s.follower.speed <= 0 && gait != nullptr) {
    s.follower.speed =
        gait->step_shape().stride_length / (gait->duty_factor() * gait->cycle_time());
  }
  if (gait == nullptr) s.follower.speed = 0;  // standing
  return s;
}

// The follower steers a body that moves along one line only (see body_directions).
PlannerSettings with_body_steering(PlannerSettings s, const BodyDirections& directions) {
  if (directions.dimensions == 1) {
    s.follower.moves_only_along = std::atan2(directions.line.y(), directions.line.x());
  }
  return s;
}
}  // namespace

// The horizontal directions the body can move in over feet that stand still (to sway, and
// to walk: a stance foot moves back under the body as it goes): as the body moves by d, each
// standing foot moves by -d in the body frame, which its leg's joints make only within the
// span of the leg's Jacobian. A leg of three independent joints spans every direction; a leg
// of two about parallel axes (no hip abduction) moves its foot only in its own plane, so a
// body on such legs moves only along the line their planes share, or not at all where they
// share none.
BodyDirections body_directions(const RobotModel& robot) {
  std::vector<Eigen::Vector2d> held;  // horizontal directions some foot cannot be moved in
  for (std::size_t i = 0; i < robot.leg_count(); ++i) {
    const LegModel& leg = robot.leg(i);
    const Eigen::Matrix3Xd j = leg.mount_rotation * leg_jacobian(leg, leg.stance);
    const Eigen::JacobiSVD<Eigen::Matrix3Xd> svd(j, Eigen::ComputeFullU);
    const Eigen::VectorXd& sigma = svd.singularValues();
    const double largest = sigma.size() > 0 ? sigma[0] : 0.0;
    for (int k = 0; k < 3; ++k) {
      if (k < sigma.size() && sigma[k] > kSpanTolerance * largest) continue;
      // A direction the leg cannot move its foot in: the horizontal part of it holds the sway
      // (a vertical one only says the foot cannot rise, which a sway does not ask).
      const Eigen::Vector2d across = svd.matrixU().col(k).head<2>();
      if (across.norm() > kSpanTolerance) held.push_back(across.normalized());
    }
  }
  BodyDirections freedom;
  if (held.empty()) return freedom;
  Eigen::MatrixX2d rows(static_cast<Eigen::Index>(held.size()), 2);
  for (std::size_t k = 0; k < held.size(); ++k) {
    rows.row(static_cast<Eigen::Index>(k)) = held[k].transpose();
  }
  const Eigen::JacobiSVD<Eigen::MatrixX2d> svd(rows, Eigen::ComputeFullV);
  const Eigen::VectorXd& sigma = svd.singularValues();
  freedom.dimensions = sigma.size() > 1 && sigma[1] > kSpanTolerance * sigma[0] ? 0 : 1;
  freedom.line = svd.matrixV().col(1);
  if (freedom.line.x() < 0 || (freedom.line.x() == 0 && freedom.line.y() < 0)) {
    freedom.line = -freedom.line;  // one of the line's two senses, the same every time
  }
  return freedom;
}

// A crawl's sway keeps the centre of mass a margin inside the feet that carry each swing: 2
// cm, where the robot's triangles of feet are deep enough. On a small robot they are not:
// 2 cm is a fifth of the way in from the edge to the deepest point of a 12 kg quadruped's
// triangles, and the whole way on a 0.8 kg one's (feet on a 6 by 9 cm rectangle), whose
// every sway then runs from one triangle's middle to the next's, in moves long against its
// support. So the margin is at most a third of the least deepest margin (inradius) of the
// supports the stance feet leave with one foot lifted: the hold is never past a third of the
// way in.
double crawl_sway_margin(const RobotModel& robot) {
  std::vector<Eigen::Vector2d> feet;
  for (const LegModel& leg : robot.legs()) {
    feet.push_back(standing_foot(leg).head<2>());
  }
  double least = std::numeric_limits<double>::infinity();
  for (std::size_t lifted = 0; lifted < feet.size(); ++lifted) {
    std::vector<Eigen::Vector2d> others = feet;
    others.erase(others.begin() + static_cast<std::ptrdiff_t>(lifted));
    if (const double depth = deepest_margin(others); depth > 0) least = std::min(least, depth);
  }
  // Feet that leave no polygon with one lifted (three, or all in a line): the whole support's.
  if (!std::isfinite(least)) least = deepest_margin(feet);
  return least > 0 ? std::min(kSwayMargin, kSwayMarginShare * least) : kSwayMargin;
}

WalkingPlanner::WalkingPlanner(const RobotModel& robot, Gait* gait,
                               std::vector<Eigen::Vector2d> waypoints, const Heightfield& terrain,
                               PlannerSettings settings)
    : robot_(robot),
      gait_(gait),
      terrain_(terrain),
      directions_(body_directions(robot)),
      settings_(with_body_steering(with_gait_speed(settings, gait), directions_)),
      follower_(waypoints, settings_.follower),
      legs_(robot.leg_count()) {
  for (std::size_t i = 0; i < legs_.size(); ++i) {
    const LegModel& leg = robot_.leg(i);
    legs_[i].nominal = standing_foot(leg).head<2>();
    legs_[i].ik.q = leg.stance;
    legs_[i].footprint = SphereFootprint(leg.foot_radius);
  }
  body_height_ = settings_.body_height > 0 ? settings_.body_height : stance_body_height(robot_);
  swaying_ = gait_ != nullptr &&
             (settings_.sway == PlannerSettings::Sway::On ||
              (settings_.sway == PlannerSettings::Sway::Auto && !gait_->statically_stable()));
  if (swaying_) {
    sway_move_scale_ = 5.77 * std::max(body_height_, 0.01) / kStandardGravity;
    sway_margin_ = settings_.sway_margin > 0 ? settings_.sway_margin : crawl_sway_margin(robot_);
  }
  placing_feet_ = gait_ != nullptr && settings_.foot_placement;
  capture_time_ = std::sqrt(std::max(body_height_, 0.01) / kStandardGravity);
  foot_velocity_.resize(legs_.size());
  foot_acceleration_.resize(legs_.size());
  ref_xy_ = waypoints.empty() ? Eigen::Vector2d::Zero() : waypoints.front();
  ref_yaw_ = follower_.segment_heading();
}

double WalkingPlanner::initial_yaw() const {
  return follower_.segment_heading();
}

// The foot centre's height where the sensed contact is: the contact point lifted by the
// foot's radius along the contact normal. Not the planned height: the body sags under its
// weight, so a swing foot touches down while its plan is still a few mm above the ground,
// and taking the plan would ratchet the stance up step by step (it did: 2.7 cm in 25 s).
double WalkingPlanner::contact_height(const FootContact& foot, std::size_t leg) const {
  return foot.point.z() + robot_.leg(leg).foot_radius * foot.normal.z();
}

double WalkingPlanner::foot_height(const Eigen::Vector2d& plan_xy,
                                   const SphereFootprint& footprint) const {
  const Eigen::Vector2d world = map_rotation_ * plan_xy + map_offset_;
  return terrain_.sphere_rest_height(world.x(), world.y(), footprint);
}

// Where leg `leg` should land at t_touchdown: its nominal stance point, shifted by half the
// travel of the coming stance along the commanded motion, at the reference pose predicted
// for touchdown.
Eigen::Vector3d WalkingPlanner::foothold(std::size_t leg, double t_touchdown, double t) const {
  const double ahead = std::max(0.0, t_touchdown - t);
  const Eigen::Vector2d body_xy = ref_xy_ + command_.velocity * ahead;
  const double yaw = ref_yaw_ + command_.yaw_rate * ahead;
  const double stance_time = gait_ ? gait_->duty_factor() * gait_->cycle_time() : 0.0;
  const Eigen::Vector2d v_body = rot2(-yaw) * command_.velocity;
  const Eigen::Vector2d offset =
      rot2(0.5 * command_.yaw_rate * stance_time) * legs_[leg].nominal + 0.5 * stance_time * v_body;
  const Eigen::Vector2d xy = body_xy + rot2(yaw) * offset + capture_offset_;
  const double z =
      settings_.terrain_known ? foot_height(xy, legs_[leg].footprint) : legs_[leg].liftoff.z();
  return {xy.x(), xy.y(), z};
}

// The sway plan (a static crawl's centre-of-mass plan over its footstep sequence). The feet
// that carry the body through a swing are those that stay down from its lift-off to its
// touchdown; while no leg swings, the next swing's. When they change (a foot has landed), the
// sway moves from where it is to the hold point for them along a quintic (zero rate and
// acceleration at its end) that arrives by the next lift-off, or takes the shortest move of
// its length (shortest_sway_move) if that is longer, the lift-off waiting until the body is
// over its feet (lift_waits_for_sway). With fewer than three carrying feet (a trot's diagonal
// pair) there is no polygon to stand in: no sway.
WalkingPlanner::ComingSwing WalkingPlanner::coming_swing(std::span<const LegPhase> phases,
                                                         double lead,
                                                         std::vector<bool>& carrying) const {
  const double cycle = gait_->cycle_time();
  const double swing_time = (1 - gait_->duty_factor()) * cycle;
  double begin = std::numeric_limits<double>::infinity(), end = 0;
  bool swinging = false;
  for (const LegPhase& p : phases) {
    if (p.swing) {
      swinging = true;
      end = std::max(end, lead + std::max(0.0, swing_time - p.cycle * cycle));
    }
  }
  if (swinging) {
    begin = lead;
  } else {
    for (const LegPhase& p : phases) begin = std::min(begin, lead + (1 - p.cycle) * cycle);
    end = begin + swing_time;
  }
  carrying.resize(phases.size());
  for (std::size_t i = 0; i < phases.size(); ++i) {
    const double to_liftoff = lead + (1 - phases[i].cycle) * cycle;
    carrying[i] = !phases[i].swing && to_liftoff > end - 1e-9 * cycle;
  }
  return {begin, end};
}

void WalkingPlanner::plan_sway(double t, std::span<const LegPhase> phases, double lead) {
  const ComingSwing swing = coming_swing(phases, lead, carrying_now_);
  if (carrying_now_ != carrying_) {
    carrying_ = carrying_now_;
    move_from_ = sway_;
    move_from_rate_ = sway_rate_;
    move_from_acceleration_ = sway_acceleration_;
    move_target_ = sway_hold(carrying_, phases, swing.begin, swing.end, move_from_);
    move_start_ = t;
    move_time_ = std::max(swing.begin, shortest_sway_move((move_target_ - move_from_).norm()));
  }
  // The quintic in s = elapsed / move_time_ from the start state to move_target_ at rest.
  const double D = move_time_;
  const double s = std::clamp((t - move_start_) / D, 0.0, 1.0);
  const Eigen::Vector2d x0 = move_from_, v0 = move_from_rate_ * D,
                        a0 = move_from_acceleration_ * D * D;
  const Eigen::Vector2d delta = move_target_ - x0 - v0 - 0.5 * a0;
  const Eigen::Vector2d e = -v0 - a0, f = -a0;
  const Eigen::Vector2d c3 = 10 * delta - 4 * e + 0.5 * f, c4 = -15 * delta + 7 * e - f,
                        c5 = 6 * delta - 3 * e + 0.5 * f;
  sway_ = x0 + s * (v0 + s * (0.5 * a0 + s * (c3 + s * (c4 + s * c5))));
  sway_rate_ = (v0 + s * (a0 + s * (3 * c3 + s * (4 * c4 + s * 5 * c5)))) / D;
  sway_acceleration_ = (a0 + s * (6 * c3 + s * (12 * c4 + s * 20 * c5))) / (D * D);
}

// A minimum-jerk move of d in a time D peaks at an acceleration of 5.77 d / D^2, and the
// centre of pressure runs h/g times that behind the move's start and past its end. In
// D >= sqrt(5.77 (h / g) d / margin) it stays within the sway margin of them, and so inside
// the feet each end is held over (sway_hold keeps the ends the margin inside); never shorter
// than a move of the margin itself. `sway_time`, where given, stands for the rule.
double WalkingPlanner::shortest_sway_move(double distance) const {
  if (settings_.sway_time > 0) return settings_.sway_time;
  const double margin = sway_margin_;
  return std::sqrt(sway_move_scale_ * std::max(distance, margin) / margin);
}

// A lift-off due while the sway is still on its way waits for it: the gait's clock and the
// body's reference stand still, every foot down, until the planned centre of mass is
// kLiftSwayShare of the sway margin inside the feet that will carry the swing (the move makes
// the rest of its way as the foot lifts). A crawl whose four-feet windows are shorter than its
// sway moves so walks slower than its cycle, rather than lift a foot before the body is over
// the other three. A move that has ended holds nothing (a hold the legs' joints or a small
// support keep short of the margin). The lift is due when a standing leg's cycle phase
// reaches its end (its swing begins as the phase wraps) by the step after this one; a swing
// is never held in the air.
bool WalkingPlanner::lift_waits_for_sway(double t, double dt) const {
  if (!swaying_ || !started_gait_ || t < start_delay_ || t + dt >= move_start_ + move_time_) {
    return false;
  }
  bool lift_due = false;
  for (const Leg& leg : legs_) {
    if (leg.gait_swing) return false;
    lift_due = lift_due || (1 - leg.last_cycle) * gait_->cycle_time() <= 1.5 * dt;
  }
  if (!lift_due) return false;
  const std::vector<Eigen::Vector2d> hull = convex_hull(carrying_feet(carrying_));
  if (hull.size() < 3) return false;  // a line of feet (a trot's pair): nothing to be over
  std::vector<Eigen::Vector2d> feet(legs_.size());
  for (std::size_t i = 0; i < legs_.size(); ++i) feet[i] = stance_foot_in_body(i);
  return static_stability_margin(hull, centre_of_mass_over(sway_, feet)) <
         kLiftSwayShare * sway_margin_;
}

// Leg `leg`'s stance foot in the body frame of the reference now.
Eigen::Vector2d WalkingPlanner::stance_foot_in_body(std::size_t leg) const {
  return rot2(-ref_yaw_) * (legs_[leg].stance.head<2>() - ref_xy_);
}

std::vector<Eigen::Vector2d> WalkingPlanner::carrying_feet(
    const std::vector<bool>& carrying_legs) const {
  std::vector<Eigen::Vector2d> feet;
  for (std::size_t i = 0; i < legs_.size(); ++i) {
    if (carrying_legs[i]) feet.push_back(stance_foot_in_body(i));
  }
  return feet;
}

// The whole robot's centre of mass (in the body frame of the reference now) with the body
// swayed by `body` and each foot at `feet` (the same frame; at its stance height): the legs'
// postures by IK. The legs' links do not move with the body as its own mass does (a foot
// down holds its leg), and a swinging leg carries its mass from the back of its step to the
// front: on robots with heavy legs each is a sizeable share of the sway margin.
Eigen::Vector2d WalkingPlanner::centre_of_mass_over(const Eigen::Vector2d& body,
                                                    std::span<const Eigen::Vector2d> feet) const {
  const double body_z = ref_z_ + height_correction_;
  Eigen::VectorXd q = robot_.standing_q();
  for (std::size_t i = 0; i < legs_.size(); ++i) {
    const LegModel& model = robot_.leg(i);
    const Eigen::Vector2d r = feet[i] - body;
    IkWarmStart warm = legs_[i].ik;
    const IkResult ik = leg_inverse_kinematics(
        model, body_to_leg(model, Eigen::Vector3d(r.x(), r.y(), legs_[i].stance.z() - body_z)),
        warm);
    if (ik.q.size() == model.joint_count())
      q.segment(model.first_joint, model.joint_count()) = ik.q;
  }
  return body +
         robot_centre_of_mass(robot_, Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity(), q)
             .head<2>();
}

// The hold of a body that sways along one line only (body_directions): of the line's points
// inside every moved-in edge (normal . p >= offset), the one nearest `from`; where the line
// misses the shrunk polygon, the point of it deepest inside the edges (the greatest least
// slack, which is where two edges' slacks along the line cross).
Eigen::Vector2d WalkingPlanner::hold_on_line(std::span<const Eigen::Vector2d> normal,
                                             std::span<const double> offset,
                                             const Eigen::Vector2d& from) const {
  const Eigen::Vector2d& u = directions_.line;
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool parallel_edge_holds = true;  // false: an edge along the line, the line outside it
  for (std::size_t i = 0; i < normal.size(); ++i) {
    const double a = normal[i].dot(u);
    if (std::abs(a) < kSpanTolerance) {
      if (offset[i] > 1e-9) parallel_edge_holds = false;
    } else if (a > 0) {
      lo = std::max(lo, offset[i] / a);
    } else {
      hi = std::min(hi, offset[i] / a);
    }
  }
  if (parallel_edge_holds && lo <= hi) return std::clamp(from.dot(u), lo, hi) * u;
  const auto least_slack = [&](double x) {
    double least = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < normal.size(); ++i) {
      least = std::min(least, normal[i].dot(u) * x - offset[i]);
    }
    return least;
  };
  double best = from.dot(u), best_slack = least_slack(best);
  for (std::size_t i = 0; i < normal.size(); ++i) {
    for (std::size_t j = i + 1; j < normal.size(); ++j) {
      const double da = normal[i].dot(u) - normal[j].dot(u);
      if (std::abs(da) < kSpanTolerance) continue;
      const double x = (offset[i] - offset[j]) / da;
      if (const double slack = least_slack(x); slack > best_slack) {
        best = x;
        best_slack = slack;
      }
    }
  }
  return best * u;
}

Eigen::Vector2d WalkingPlanner::sway_hold(const std::vector<bool>& carrying_legs,
                                          std::span<const LegPhase> phases, double begin,
                                          double end, const Eigen::Vector2d& from) const {
  // The carrying feet where they stand, in the body frame of the reference now; the body
  // moves on by the commanded velocity, so over [begin, end] the feet move back past it.
  const std::vector<Eigen::Vector2d> hull = convex_hull(carrying_feet(carrying_legs));
  if (hull.size() < 3 || directions_.dimensions == 0) return Eigen::Vector2d::Zero();
  const Eigen::Vector2d v = rot2(-ref_yaw_) * command_.velocity;
  const Eigen::Vector2d moved_begin = v * begin, moved_end = v * end;
  const std::size_t n = hull.size();
  // Where every foot is at the swing's two ends (this frame): a standing foot where it
  // stands; the legs that do not carry, at the swing's start where they stand (about to
  // lift) or land (swinging now), at its end where they land.
  const double stance_time = gait_->duty_factor() * gait_->cycle_time();
  std::vector<Eigen::Vector2d> feet_begin(legs_.size()), feet_end(legs_.size());
  std::vector<Eigen::Vector2d> landing(legs_.size());  // where each foot lands, off the body
  for (std::size_t i = 0; i < legs_.size(); ++i) {
    landing[i] = legs_[i].nominal + 0.5 * stance_time * v;
    feet_begin[i] =
        phases[i].swing ? Eigen::Vector2d(landing[i] + moved_begin) : stance_foot_in_body(i);
    feet_end[i] =
        carrying_legs[i] ? stance_foot_in_body(i) : Eigen::Vector2d(landing[i] + moved_end);
  }
  // The centre of mass at each end with the sway x: com(x) = x + d(x), d the robot's centre
  // of mass in the moved body's frame, which changes with x only through the legs (by a
  // fraction of it). The hold keeps both ends the margin inside; found by fixed-point
  // iteration on d, each pass a linear problem (edge i from hull[i] to hull[i+1],
  // counter-clockwise, its left normal pointing inside: normal . x >= offset).
  const std::vector<Eigen::Vector2d> normal = inward_normals(hull);
  const double margin = sway_margin_;
  const auto hold_for = [&](const Eigen::Vector2d& d_begin, const Eigen::Vector2d& d_end) {
    std::vector<double> offset(n);
    for (std::size_t i = 0; i < n; ++i) {
      offset[i] =
          normal[i].dot(hull[i]) + margin - std::min(normal[i].dot(d_begin), normal[i].dot(d_end));
    }
    const auto feasible = [&](const Eigen::Vector2d& p) {
      for (std::size_t i = 0; i < n; ++i) {
        if (normal[i].dot(p) < offset[i] - 1e-9) return false;
      }
      return true;
    };
    if (feasible(from)) return from;  // already over these feet: the body stays where it is
    if (directions_.dimensions == 1) return hold_on_line(normal, offset, from);
    // The shrunk polygon's corners: where consecutive moved-in edges meet.
    std::vector<Eigen::Vector2d> corner(n);
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t j = (i + 1) % n;
      Eigen::Matrix2d lines;
      lines << normal[i].transpose(), normal[j].transpose();
      corner[j] = lines.fullPivLu().solve(Eigen::Vector2d(offset[i], offset[j]));
    }
    // The nearest point of the shrunk polygon to where the sway is: on one of its edges (or a
    // corner). The shortest move that serves the swing: a move's acceleration, and with it how
    // far the centre of pressure runs past its ends and the load it shifts between the feet,
    // grows with its length in a given time.
    Eigen::Vector2d nearest = from;
    double nearest_distance = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Vector2d a = corner[i], b = corner[(i + 1) % n];
      const Eigen::Vector2d ab = b - a;
      const double t =
          ab.squaredNorm() > 0 ? std::clamp((from - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
      const Eigen::Vector2d p = a + t * ab;
      if (feasible(p) && (p - from).norm() < nearest_distance) {
        nearest_distance = (p - from).norm();
        nearest = p;
      }
    }
    // A support too small for the margin: the centre of mass over its centroid is the best
    // there is.
    if (!std::isfinite(nearest_distance)) {
      nearest = -0.5 * (d_begin + d_end);
      for (const Eigen::Vector2d& h : hull) nearest += h / static_cast<double>(n);
    }
    return nearest;
  };
  Eigen::Vector2d best = from;
  for (int k = 0; k < kSwayCentreOfMassPasses; ++k) {
    best = hold_for(centre_of_mass_over(best + moved_begin, feet_begin) - best,
                    centre_of_mass_over(best + moved_end, feet_end) - best);
  }
  // Within the stance legs' joints: a sway that needs a stance joint past its limits (by the
  // planned margin) would drive that joint into its stop, which then halts the body's motion
  // through the leg at once. Every leg standing now must reach its foot at the swing's start
  // (a leg that lifts then is at the far end of its stance) and every carrying leg at its end
  // too, and every leg that lands by its end its foothold (off the body as swayed then: a
  // foot set down beyond its reach would drive its joint into the stop as it lands); the
  // hold is taken back toward no sway to the largest share of it they all reach.
  const double body_z = ref_z_ + height_correction_;
  const auto reaches = [&](std::size_t i, const Eigen::Vector2d& at) {
    const LegModel& model = robot_.leg(i);
    const Eigen::Vector3d r(at.x(), at.y(), legs_[i].stance.z() - body_z);
    IkWarmStart warm = legs_[i].ik;
    const IkResult ik = leg_inverse_kinematics(model, body_to_leg(model, r), warm);
    return ik.ok() && within_planned_margin(model, ik.q);
  };
  const auto reached_by_legs = [&](const Eigen::Vector2d& sway) {
    for (std::size_t i = 0; i < legs_.size(); ++i) {
      if (!carrying_legs[i] && !reaches(i, landing[i] - sway)) return false;
      if (phases[i].swing) continue;
      const Eigen::Vector2d foot = stance_foot_in_body(i) - sway;
      if (!reaches(i, foot - moved_begin)) return false;
      if (carrying_legs[i] && !reaches(i, foot - moved_end)) return false;
    }
    return true;
  };
  if (reached_by_legs(best)) return best;
  // Where no sway at all is within them, the legs' limits are not the sway's to keep.
  if (!reached_by_legs(Eigen::Vector2d::Zero())) return best;
  double lo = 0, hi = 1;
  for (int k = 0; k < kSwayReachBisections; ++k) {
    const double mid = 0.5 * (lo + hi);
    (reached_by_legs(mid * best) ? lo : hi) = mid;
  }
  return lo * best;
}

void WalkingPlanner::plan(double t, double dt, const RobotState* measured, MotionPlan& out) {
  start(out);
  lift_waits_ = lift_waits_for_sway(t, dt);
  if (lift_waits_) held_time_ += dt;
  const Eigen::Vector3d position = follow_path(dt, measured);
  gait_phases(t, measured, out.phases);
  const auto down = std::count_if(out.phases.begin(), out.phases.end(),
                                  [](const LegPhase& p) { return !p.swing; });
  const FootStep step{
      t,
      dt,
      gait_ ? (1 - gait_->duty_factor()) * gait_->cycle_time() : 0.0,
      measured,
      measured != nullptr && !settings_.terrain_known,
      measured != nullptr && settings_.terrain_known && gait_ != nullptr && down < 3};
  decide_landings(step, out.phases);
  double ground_sum = 0;
  for (std::size_t i = 0; i < robot_.leg_count(); ++i) {
    plan_foot(i, step, out.phases[i], out.feet[i]);
    ground_sum += legs_[i].stance.z() - robot_.leg(i).foot_radius;
  }
  const BodyPlan body =
      plan_body(t, dt, ground_sum / static_cast<double>(robot_.leg_count()), out.phases);
  const double sag = measured != nullptr ? measured->body.position.z() - body.position.z() : 0.0;
  for (std::size_t i = 0; i < robot_.leg_count(); ++i) {
    joint_targets(i, leg_body(i, body, sag, t, step.swing_time), out);
  }
  planned_torques(step, body, out);
  out.body_position = body.position;
  out.body_yaw = ref_yaw_;
  out.command = command_;
  out.arrived = follower_.arrived();
  out.lateral_error = follower_.lateral_error(position.head<2>());
  out.distance_to_goal = follower_.distance_to_goal(position.head<2>());
}

void WalkingPlanner::start(MotionPlan& out) {
  const std::size_t n = robot_.leg_count();
  if (out.phases.size() != n) {
    out.phases.resize(n);
    out.feet.resize(n);
    out.ik.resize(n);
  }
  out.targets.q.resize(static_cast<Eigen::Index>(robot_.joint_count()));
  out.targets.qd.resize(out.targets.q.size());
  out.targets.qdd.resize(out.targets.q.size());
  out.targets.tau.resize(out.targets.q.size());
  if (started_) return;
  // Every foot at its nominal point around the start pose, on the ground.
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d xy = ref_xy_ + rot2(ref_yaw_) * legs_[i].nominal;
    legs_[i].stance = {xy.x(), xy.y(), foot_height(xy, legs_[i].footprint)};
  }
  ref_z_ = foot_height(ref_xy_, SphereFootprint(0.0)) + body_height_;
  started_ = true;
}

Eigen::Vector3d WalkingPlanner::follow_path(double dt, const RobotState* measured) {
  // Measured pose ("GPS and compass"), or the reference itself without sensing.
  Eigen::Vector3d position(ref_xy_.x(), ref_xy_.y(), ref_z_ + height_correction_);
  Eigen::Vector3d rpy(0, 0, ref_yaw_);
  if (measured != nullptr) {
    position = measured->body.position;
    rpy = matrix_to_rpy(measured->body.orientation.toRotationMatrix());
    // The follower and the drift estimate see where the body would be without its sway.
    const Eigen::Vector2d sway_world = rot2(rpy.z()) * sway_;
    position.x() -= sway_world.x();
    position.y() -= sway_world.y();
  }
  const VelocityCommand wanted =
      gait_ != nullptr ? follower_.update(position.head<2>(), rpy.z()) : VelocityCommand{};
  // The follower asks for a velocity in the world; the plan moves in its own frame, which the
  // measured pose turns by the body's yaw off the plan's (feet slipping in yaw turn the body
  // without the plan). Taken untransformed, a plan turned by more than a right angle walks
  // away from the goal it is steered to.
  const Eigen::Vector2d wanted_velocity =
      measured != nullptr ? rot2(wrap_angle(ref_yaw_ - rpy.z())) * wanted.velocity
                          : wanted.velocity;
  command_.velocity.x() =
      approach(command_.velocity.x(), wanted_velocity.x(), settings_.max_acceleration * dt);
  command_.velocity.y() =
      approach(command_.velocity.y(), wanted_velocity.y(), settings_.max_acceleration * dt);
  command_.yaw_rate =
      approach(command_.yaw_rate, wanted.yaw_rate, settings_.max_yaw_acceleration * dt);
  command_.arrived = follower_.arrived();
  if (!lift_waits_) ref_xy_ += command_.velocity * dt;  // the body waits with its feet
  ref_yaw_ += command_.yaw_rate * dt;
  if (measured == nullptr) return position;
  map_rotation_ = rot2(wrap_angle(rpy.z() - ref_yaw_));
  map_offset_ = position.head<2>() - map_rotation_ * ref_xy_;
  roll_correction_ = std::clamp(roll_correction_ - settings_.level_gain * rpy.x() * dt,
                                -kMaxLevelCorrection, kMaxLevelCorrection);
  pitch_correction_ = std::clamp(pitch_correction_ - settings_.level_gain * rpy.y() * dt,
                                 -kMaxLevelCorrection, kMaxLevelCorrection);
  height_correction_ =
      std::clamp(height_correction_ + settings_.height_gain * (ref_z_ - position.z()) * dt,
                 -kMaxHeightCorrection, kMaxHeightCorrection);
  // Carried on a line (a trot's diagonal pair), the body falls about it unless the feet
  // catch it: the body's velocity off its plan (the plan's own sway taken out), in the plan
  // frame; a swing foot lands that times sqrt(h / g) further along it, under the capture
  // point of the linear inverted pendulum, which brings the error to rest over the stance.
  if (placing_feet_ && std::count(carrying_.begin(), carrying_.end(), true) < 3) {
    const Eigen::Vector2d measured_v =
        map_rotation_.transpose() * measured->body.linear_velocity.head<2>();
    const Eigen::Vector2d planned_v = command_.velocity + rot2(ref_yaw_) * sway_rate_;
    capture_offset_ = capture_time_ * (measured_v - planned_v);
  }
  return position;
}

void WalkingPlanner::gait_phases(double t, const RobotState* measured, std::span<LegPhase> phases) {
  if (gait_ == nullptr) {
    std::fill(phases.begin(), phases.end(), LegPhase{false, 0.5, 0.5});
    return;
  }
  const double gait_time = std::max(0.0, t - start_delay_ - held_time_);  // the gait's clock
  try {
    gait_->phases(gait_time,
                  measured != nullptr ? OptionalRef<const RobotState>(*measured) : std::nullopt,
                  phases);
  } catch (const PluginInterrupted&) {
    throw;  // a stop request, not the gait's failure
  } catch (const std::exception& e) {
    throw StageError("gait", e.what());
  }
  // The gait's contract, held at run time too: a phase outside [0, 1) (or not a number)
  // would put a foot anywhere along its path; the run ends as the gait's failure, named.
  for (std::size_t i = 0; i < phases.size(); ++i) {
    const LegPhase& p = phases[i];
    const auto outside = [](double v) { return !(v >= 0 && v < 1); };
    if (outside(p.cycle) || outside(p.progress)) {
      const bool cycle = outside(p.cycle);
      char text[200];
      std::snprintf(text, sizeof text,
                    "leg %s's %s phase is %.17g at t = %g s: a phase lies in [0, 1)",
                    robot_.leg(i).name.c_str(), cycle ? "cycle" : "progress",
                    cycle ? p.cycle : p.progress, t);
      throw StageError("gait", text);
    }
  }
  // ... and advancing: the cycle phase runs from 0 to 1 once a cycle. A leg whose phase has
  // not wrapped in two cycles of the gait's clock is stuck (a gait returning one phase for
  // ever leaves the robot standing until `duration`, reported as completed).
  for (std::size_t i = 0; i < phases.size(); ++i) {
    Leg& leg = legs_[i];
    if (phases[i].cycle < leg.last_cycle - 0.5) leg.wrapped_at = gait_time;
    leg.last_cycle = phases[i].cycle;
    if (gait_time - leg.wrapped_at > 2 * gait_->cycle_time()) {
      char text[240];
      std::snprintf(text, sizeof text,
                    "leg %s's cycle phase has not wrapped in %g s of the gait, two cycles of "
                    "%g s (it reads %.17g at t = %g s): a cycle phase advances by dt / "
                    "cycle_time and wraps to 0 once a cycle",
                    robot_.leg(i).name.c_str(), gait_time - leg.wrapped_at, gait_->cycle_time(),
                    phases[i].cycle, t);
      throw StageError("gait", text);
    }
  }
  // Where three feet or more carry the body through the gait's first swing, it starts once
  // the body has swayed over them: every leg stands until then, and the sway plans from
  // where the gait will begin.
  if (swaying_ && !started_gait_) {
    started_gait_ = true;
    coming_swing(phases, 0, carrying_now_);
    if (std::count(carrying_now_.begin(), carrying_now_.end(), true) >= 3) {
      start_delay_ = shortest_sway_move(0);
    }
  }
  if (t < start_delay_) {
    held_phases_.assign(phases.begin(), phases.end());
    for (LegPhase& p : phases) p.swing = false;
  }
}

void WalkingPlanner::plan_foot(std::size_t i, const FootStep& step, LegPhase& phase,
                               Eigen::Vector3d& foot) {
  const double t = step.t, dt = step.dt, swing_time = step.swing_time;
  const RobotState* measured = step.measured;
  const bool sensing = step.sensing;
  Leg& leg = legs_[i];
  const bool lifting = phase.swing && !leg.gait_swing;
  leg.gait_swing = phase.swing;
  const bool loaded = (sensing || step.on_a_line) &&
                      measured->feet[i].normal_force.norm() >= settings_.touchdown_force;
  const bool in_swing = leg.state == FootState::Swing || leg.state == FootState::Landed;
  if (lifting && !follower_.arrived() && gait_ != nullptr) {
    leg.state = FootState::Swing;
    leg.liftoff = leg.stance;
    leg.swing_start = t - phase.progress * swing_time;
    leg.touched_at.reset();
  } else if (in_swing && !phase.swing) {
    // The swing's end: touchdown, or a search for the ground.
    if (leg.state == FootState::Swing) {
      leg.touchdown = t;
      leg.stance = foothold(i, t, t);
      if (leg.touched_at) leg.stance.head<2>() = *leg.touched_at;
      leg.state = sensing && !loaded ? FootState::Searching : FootState::Stance;
    } else {
      leg.state = FootState::Stance;
    }
  }
  foot = leg.stance;
  Eigen::Vector3d foot_v = Eigen::Vector3d::Zero(), foot_a = Eigen::Vector3d::Zero();
  if (leg.state == FootState::Swing) {
    const double p = std::clamp((t - leg.swing_start) / swing_time, 0.0, 1.0);
    const Eigen::Vector3d target = foothold(i, leg.swing_start + swing_time, t);
    const double height = gait_->step_shape().step_height;
    const Eigen::Vector3d span = target - leg.liftoff;
    foot = leg.liftoff + swing_blend(p) * span + Eigen::Vector3d(0, 0, height * swing_lift(p));
    foot_v =
        (swing_blend_d(p) * span + Eigen::Vector3d(0, 0, height * swing_lift_d(p))) / swing_time;
    foot_a = (swing_blend_dd(p) * span + Eigen::Vector3d(0, 0, height * swing_lift_dd(p))) /
             (swing_time * swing_time);
    leg.stance = target;
    if (step.on_a_line && p > kEarliestTouchdown && loaded && !leg.touched_at) {
      leg.touched_at = foot.head<2>();
    }
    if (leg.touched_at) {
      // Met the ground early: it stays where it touched along the ground (driven on, it would
      // slide and push the body back) and is still driven down to its planned height, which
      // rights the body that tipped toward it.
      foot.head<2>() = *leg.touched_at;
      foot_v.head<2>().setZero();
      foot_a.head<2>().setZero();
      leg.stance.head<2>() = *leg.touched_at;
    }
    if (sensing && p > kEarliestTouchdown && loaded) {
      leg.touchdown = t;
      leg.state = FootState::Landed;  // touched down early: stay here, at the height it touched
      leg.stance = {foot.x(), foot.y(), contact_height(measured->feet[i], i)};
      foot = leg.stance;
      foot_v.setZero();
      foot_a.setZero();
    }
  } else if (leg.state == FootState::Searching) {
    if (loaded) {
      leg.state = FootState::Stance;
      leg.stance.z() = contact_height(measured->feet[i], i);
      foot = leg.stance;
    } else {
      const double floor = foothold(i, t, t).z() - settings_.search_depth;
      leg.stance.z() = std::max(floor, leg.stance.z() - settings_.search_speed * dt);
      if (leg.stance.z() <= floor) leg.state = FootState::Stance;
      foot = leg.stance;
      if (leg.state == FootState::Searching) foot_v.z() = -settings_.search_speed;
    }
  }
  phase.swing = leg.state == FootState::Swing;
  // The foot's planned motion, for its joint targets.
  foot_velocity_[i] = foot_v;
  foot_acceleration_[i] = foot_a;
}

WalkingPlanner::BodyPlan WalkingPlanner::plan_body(double t, double dt, double ground_under_feet,
                                                   std::span<const LegPhase> phases) {
  // The body's height follows the ground under the feet (smoothly), with corrections.
  ref_z_ += (ground_under_feet + body_height_ - ref_z_) * std::min(1.0, dt / kHeightFollowTime);
  BodyPlan body;
  body.rotation = rpy_to_matrix(roll_correction_, pitch_correction_, ref_yaw_);
  body.position = {ref_xy_.x(), ref_xy_.y(), ref_z_ + height_correction_};
  body.velocity = {command_.velocity.x(), command_.velocity.y(), 0};
  if (lift_waits_) body.velocity.setZero();
  if (swaying_) {
    if (t < start_delay_) {
      plan_sway(t, held_phases_, start_delay_ - t);
    } else {
      plan_sway(t, phases, 0);
    }
    const Eigen::Matrix2d yaw = rot2(ref_yaw_);
    body.position.head<2>() += yaw * sway_;
    body.velocity.head<2>() += yaw * sway_rate_;
  }
  body.omega = body.rotation.transpose() * Eigen::Vector3d(0, 0, command_.yaw_rate);
  return body;
}

// A swing foot's targets are solved against the planned body, but the body stands lower than
// planned, and lower still while a foot is up: the stance legs' servos give under their load
// (the height correction makes up the standing part, slowly) and more under the share the
// lifted foot let go. Such a foot meets the ground before its swing ends and is driven the
// rest of the way down, which unloads the other feet for a moment. On a gait that sways (its
// pattern alone is not statically stable: between swings the robot stands on the three feet
// the sway put it over, and a foot unloaded there spends the margin), where the gait leaves
// the landing's time before the next lift-off, the swing leg takes the body at its measured
// height, so the foot comes down where the plan has it, and once it is down its targets return
// to the plan's over the landing. A trot's pair must take the body as the other pair lifts and
// lands at its planned height (where it touched the ground early, there: plan_foot). Only the
// height: a swing leg that also followed the measured tilt made the zoo's light robots' pitch grow
// each step until they rolled over (docs/notes/robot-zoo.md).
void WalkingPlanner::decide_landings(const FootStep& step, std::span<const LegPhase> phases) {
  if (!swaying_) return;
  const double cycle = gait_->cycle_time();
  for (std::size_t i = 0; i < legs_.size(); ++i) {
    if (!phases[i].swing || legs_[i].gait_swing) continue;  // only as the foot lifts
    const double lands_in = step.swing_time * (1 - phases[i].progress);
    double gap = std::numeric_limits<double>::infinity();  // s, touchdown to the next lift-off
    for (std::size_t j = 0; j < legs_.size(); ++j) {
      if (j == i) continue;
      double to_liftoff = (1 - phases[j].cycle) * cycle - lands_in;
      if (to_liftoff < 0) to_liftoff += cycle;
      gap = std::min(gap, to_liftoff);
    }
    // (A gap equal to the landing's time, to rounding, leaves it: the default crawl's do.)
    legs_[i].soft_landing = gap >= kLandingShareOfSwing * step.swing_time - 1e-9 * cycle;
  }
}

WalkingPlanner::BodyPlan WalkingPlanner::leg_body(std::size_t i, const BodyPlan& body, double sag,
                                                  double t, double swing_time) {
  Leg& leg = legs_[i];
  if (!leg.soft_landing) return body;
  double share = 1;  // of the landing offset
  if (leg.state == FootState::Swing) {
    leg.landing_offset = sag;
  } else {
    if (leg.touchdown == t) leg.landing_offset = sag;
    const double x = (t - leg.touchdown) / (kLandingShareOfSwing * swing_time);
    if (!(x < 1)) return body;
    share = 1 - swing_blend(std::max(0.0, x));
  }
  BodyPlan moved = body;
  moved.position.z() += share * leg.landing_offset;
  return moved;
}

void WalkingPlanner::joint_targets(std::size_t i, const BodyPlan& body, MotionPlan& out) {
  const LegModel& model = robot_.leg(i);
  const Eigen::Index first = model.first_joint;
  const int joints = model.joint_count();
  const Eigen::Matrix3d& R = body.rotation;
  const Eigen::Vector3d& omega_b = body.omega;
  // The foot relative to the body, in the body frame, with its rate and acceleration
  // (the body's own acceleration is bounded by the command's rate limit and left out).
  const Eigen::Vector3d r = R.transpose() * (out.feet[i] - body.position);
  const Eigen::Vector3d r_v =
      R.transpose() * (foot_velocity_[i] - body.velocity) - omega_b.cross(r);
  const Eigen::Vector3d r_a = R.transpose() * foot_acceleration_[i] - 2 * omega_b.cross(r_v) -
                              omega_b.cross(omega_b.cross(r));
  IkWarmStart& warm = legs_[i].ik;
  const IkResult ik = leg_inverse_kinematics(model, body_to_leg(model, r), warm);
  out.ik[i] = ik;
  out.targets.q.segment(first, joints) = ik.q;
  LegVector qd = LegVector::Zero(joints), qdd = LegVector::Zero(joints);
  if (ik.ok()) {
    const Eigen::Matrix3d Rl = leg_rotation(model);
    const LegJacobianAt at(model, warm);
    const LegJacobian& J = at.jacobian();
    const Eigen::Vector3d v = Rl.transpose() * r_v;
    if (joints == 3) {
      // The closed-form inverse (this runs for every leg at every step); singular only
      // where the determinant vanishes to rounding against the Jacobian's scale (a leg
      // stretched straight), where the rates stay zero.
      const Eigen::Matrix3d J3 = J;
      const double scale = J3.cwiseAbs().maxCoeff();
      Eigen::Matrix3d inverse;
      bool invertible = false;
      J3.computeInverseWithCheck(inverse, invertible, 1e-12 * scale * scale * scale);
      if (invertible) {
        qd = inverse * v;
        qdd = inverse * (Rl.transpose() * r_a - at.derivative(qd) * qd);
      }
    } else {
      // A redundant or short chain: the least-squares, minimum-norm rates.
      qd = joint_rates_for(J, v);
      qdd = joint_rates_for(J, Rl.transpose() * r_a - at.derivative(qd) * qd);
    }
    // Near a singular posture the rates are bounded by what the actuators can do.
    for (int j = 0; j < joints; ++j) {
      const double max_speed = model.joints[static_cast<std::size_t>(j)].max_speed;
      if (max_speed > 0) qd[j] = std::clamp(qd[j], -max_speed, max_speed);
      qdd[j] = std::clamp(qdd[j], -kMaxJointAcceleration, kMaxJointAcceleration);
    }
  }
  out.targets.qd.segment(first, joints) = qd;
  out.targets.qdd.segment(first, joints) = qdd;
}

// Where the gait carries each swing on three feet or more around the body (static support: a
// crawl, a hexapod's gaits), each foot down carries a share of the robot's weight that puts the
// feet's centre of pressure under the planned centre of mass (support_loads), its share faded in
// over the landing's time after touchdown and out over as long before its lift-off, so a foot takes
// up and gives up its load as gradually as the gait lets it (each share weighs only against the
// other feet's: the weight is always carried). Each joint's planned torque is then what holds its
// leg's weight and its foot's load in the planned posture (inverse dynamics at rest), within the
// actuator's peak. A gait that carries a swing on a line of feet (a trot's pair) balances the
// body by its motion, not its statics: from the first such swing (known before the gait
// starts) its loads are left to the servos, every torque zero.
void WalkingPlanner::planned_torques(const FootStep& step, const BodyPlan& body, MotionPlan& out) {
  const std::size_t n = robot_.leg_count();
  if (static_support_ && gait_ != nullptr) {
    std::vector<bool> carrying;
    coming_swing(out.phases, 0.0, carrying);
    static_support_ = convex_hull(carrying_feet(carrying)).size() >= 3;
  }
  if (!static_support_) {
    out.targets.tau.setZero();
    return;
  }
  const Eigen::Vector3d com =
      robot_centre_of_mass(robot_, body.position, body.rotation, out.targets.q);
  std::vector<Eigen::Vector2d> feet(n);
  for (std::size_t i = 0; i < n; ++i) feet[i] = out.feet[i].head<2>();
  // Where the body sways over the feet that carry the coming swing (a polygon of them: the
  // crawl's), a foot that lifts then keeps its share until the centre of mass is over them by
  // the margin its lift waits for (lift_waits_for_sway): the share the statics keep on it.
  double kept_share = 0;
  if (swaying_ && carrying_.size() == n) {
    std::vector<Eigen::Vector2d> carrying;
    for (std::size_t i = 0; i < n; ++i) {
      if (carrying_[i]) carrying.push_back(feet[i]);
    }
    const std::vector<Eigen::Vector2d> hull = convex_hull(carrying);
    if (hull.size() >= 3) {
      const double over = static_stability_margin(hull, com.head<2>());
      kept_share = std::clamp(1 - over / (kLiftSwayShare * sway_margin_), 0.0, 1.0);
    }
  }
  std::vector<double> shares(n, 0.0);
  const double fade = kLandingShareOfSwing * step.swing_time;
  const bool lifting = gait_ != nullptr && !follower_.arrived();
  const double stance_time = gait_ != nullptr ? gait_->duty_factor() * gait_->cycle_time() : 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const Leg& leg = legs_[i];
    if (out.phases[i].swing || leg.state == FootState::Searching) continue;
    double share = 1;
    if (fade > 0) {
      share = std::min(share, (step.t - leg.touchdown) / fade);
      if (lifting && leg.state == FootState::Stance && !leg.gait_swing) {
        double giving_up = (1 - out.phases[i].progress) * stance_time / fade;
        if (kept_share > 0 && !carrying_[i]) giving_up = std::max(giving_up, kept_share);
        share = std::min(share, giving_up);
      }
    }
    shares[i] = std::max(kLeastLoadShare, swing_blend(std::clamp(share, 0.0, 1.0)));
  }
  const std::vector<double> loads =
      support_loads(feet, shares, com.head<2>(), robot_.total_mass() * kStandardGravity);
  const Eigen::Vector3d gravity(0, 0, -kStandardGravity);
  for (std::size_t i = 0; i < n; ++i) {
    const LegModel& model = robot_.leg(i);
    const Eigen::Index first = model.first_joint;
    const int joints = model.joint_count();
    const Eigen::Matrix3d leg_to_world = body.rotation * leg_rotation(model);
    const LegVector rest = LegVector::Zero(joints);
    const LegVector tau =
        inverse_dynamics(model, out.targets.q.segment(first, joints), rest, rest,
                         gravity_in_leg_frame(model, body.rotation, gravity),
                         leg_to_world.transpose() * Eigen::Vector3d(0, 0, loads[i]));
    for (int j = 0; j < joints; ++j) {
      const double peak = model.joints[static_cast<std::size_t>(j)].max_torque;
      out.targets.tau[first + j] = peak > 0 ? std::clamp(tau[j], -peak, peak) : tau[j];
    }
  }
}

}  // namespace gaitlab
