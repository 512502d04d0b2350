// The walking planner: from the task's waypoints, the gait's phases and the measured state
// to every joint's q_d, q̇_d and q̈_d.
//
//  - A waypoint follower turns the measured position and yaw into a body velocity and turn
//    rate (rate-limited); a reference body pose integrates them. The plan lives in that
//    reference's frame; where the robot has slipped away from it (measured pose vs
//    reference), map lookups go through the measured drift, so footholds get the height of
//    the ground the foot will really land on.
//  - Stance feet stay where they touched down. A swing foot goes from its lift-off point to
//    its foothold (the nominal stance point plus half the stance's travel along the
//    commanded motion, at the body pose predicted for touchdown) on a quintic blend with a
//    64 p³(1-p)³ lift: zero velocity and acceleration at both ends, continuous acceleration.
//  - Foothold heights come from the terrain map when it is known; otherwise from touchdown
//    detection: a descending swing foot stops where its normal force passes a threshold, and
//    a foot that finds no ground by the end of its swing keeps descending (to a limit).
//  - The body is kept at a set height above the ground under its feet, and level: the
//    measured roll, pitch and height feed integral corrections of the planned body pose.
//  - Where the gait alone does not keep the robot statically stable (a quadruped's crawl),
//    the body sways to keep its centre of mass a margin inside the feet that carry it through
//    each swing, moving between swings along quintics planned over the footstep sequence
//    (planner.sway); a foot lifts only once the body is over the others.
//  - Where the gait carries each swing on three feet or more, the feet down share the weight so
//    that their centre of pressure is under the planned centre of mass, each foot's share
//    faded in after touchdown and out before lift-off; the joint torques that hold it are
//    planned too (a servo's feed-forward).
//  - Inverse kinematics per leg gives q_d; q̇_d and q̈_d come analytically from the foot's
//    and body's planned velocities and accelerations through the leg Jacobian, so sensor
//    noise is never differentiated. An unreachable target is clamped to the nearest posture
//    within limits (its IkResult says so) and its rates set to zero, never NaN.
#pragma once

#include <Eigen/Core>
#include <limits>
#include <optional>
#include <span>
#include <stdexcept>
#include <vector>

#include "gaitlab/plan/waypoint_follower.hpp"
#include "gaitlab/plugin/abi.hpp"
#include "gaitlab/plugin/controller.hpp"
#include "gaitlab/plugin/gait.hpp"
#include "gaitlab/plugin/params.hpp"
#include "gaitlab/plugin/stage_error.hpp"
#include "gaitlab/robot/kinematics.hpp"
#include "gaitlab/robot/robot_model.hpp"
#include "gaitlab/robot/robot_state.hpp"
#include "gaitlab/terrain/heightfield.hpp"

namespace gaitlab {

struct PlannerSettings {
  FollowerSettings follower;          // speed 0: the gait's own, stride / (duty * cycle)
  bool terrain_known = true;          // footholds from the map, or found by touchdown detection
  double touchdown_force = 3.0;       // N, normal force that says a foot has landed
  double search_depth = 0.06;         // m below the expected ground a foot searches at most
  double search_speed = 0.1;          // m/s, descent while searching
  double body_height = 0;             // m above the ground; 0: the nominal stance's
  double level_gain = 2.0;            // 1/s, integral gain on measured roll and pitch
  double height_gain = 2.0;           // 1/s, integral gain on measured body height
  double max_acceleration = 0.2;      // m/s^2, rate limit of the velocity command
  double max_yaw_acceleration = 0.5;  // rad/s^2
  // Body sway toward the feet that carry it; Auto: where the gait does not claim static
  // stability by itself.
  enum class Sway { Auto, On, Off };
  Sway sway = Sway::Auto;
  // Swing feet land further along the body's velocity error (the capture point) while the
  // body is carried on a line of feet.
  bool foot_placement = false;
  // m inside the carrying feet's support polygon; 0: the robot's (crawl_sway_margin)
  double sway_margin = 0;
  double sway_time = 0;  // s, the shortest sway move; 0: sqrt(5.77 h d / (g margin))
};

// The `planner:` section of a pipeline config: its schema and its reading.
std::span<const ParamSpec> planner_schema();
PlannerSettings planner_settings(const Params& params);

struct MotionPlan {
  Eigen::Vector3d body_position{0, 0, 0};  // m, world, the planned (reference) body
  double body_yaw = 0;                     // rad
  VelocityCommand command;                 // what the follower asked for, rate-limited, in
                                           // the plan's frame (body_yaw's)
  std::vector<LegPhase> phases;            // per leg, as planned (a held leg is in stance)
  std::vector<Eigen::Vector3d> feet;       // m, world, foot centres
  std::vector<IkResult> ik;                // per leg
  JointTargets targets;                    // q, qd, qdd and tau of every joint
  double lateral_error = 0;                // m, measured body off the current line
  double distance_to_goal = 0;             // m, measured
  bool arrived = false;
};

// The horizontal directions a robot's body can move in over feet that stand still (its body
// frame): every one (2), one line (1: legs of two joints in parallel planes, no hip
// abduction), or none (0). See body_directions in walking_planner.cpp.
struct BodyDirections {
  int dimensions = 2;
  Eigen::Vector2d line{1, 0};  // with one dimension, the line's direction
};
BodyDirections body_directions(const RobotModel& robot);

// The margin (m) a crawl's sway keeps the centre of mass inside its carrying feet, where the
// config gives none: 2 cm, or a third of the deepest any point stands inside the supports of
// the robot's stance feet with one foot lifted where that is less. See walking_planner.cpp.
double crawl_sway_margin(const RobotModel& robot);

class WalkingPlanner {
 public:
  // `gait` may be null (stand still); `terrain` may not. The robot starts at the first
  // waypoint facing the first segment.
  WalkingPlanner(const RobotModel& robot, Gait* gait, std::vector<Eigen::Vector2d> waypoints,
                 const Heightfield& terrain, PlannerSettings settings);

  // The plan at time t, dt after the previous call (0 on the first). `measured` is null
  // when there is no sensing (a kinematic run): the reference is then taken as reached.
  void plan(double t, double dt, const RobotState* measured, MotionPlan& out);

  double body_height() const { return body_height_; }  // m above the ground
  double initial_yaw() const;                          // rad
  double speed() const { return settings_.follower.speed; }
  const WaypointFollower& follower() const { return follower_; }

 private:
  // Where a foot is in its step. A swing begins at the gait's lift-off and ends at its
  // touchdown; on unknown terrain a foot may land early (Landed, for the rest of the gait's
  // swing) or find no ground where the swing ended (Searching, lowered until it does).
  enum class FootState { Stance, Swing, Landed, Searching };
  struct Leg {
    FootState state = FootState::Stance;
    bool gait_swing = false;  // the gait's phase at the previous call
    double last_cycle = 0;    // the gait's cycle phase at the previous call
    double wrapped_at = 0;    // s of the gait's clock: when the cycle phase last wrapped to 0
    double swing_start = 0;   // s
    // A soft landing (decide_landings): while the foot swings its leg's targets take the body
    // at its measured height, and once it is down they return to the plan's over the landing.
    bool soft_landing = false;
    double touchdown = -std::numeric_limits<double>::infinity();  // s, when the swing ended
    double landing_offset = 0;  // m, the measured body's height off the plan's, held from then
    // Where a swing foot met the ground before its swing's end while the body stood on a line
    // of feet (plan frame): it stays there along the ground for the rest of its swing.
    std::optional<Eigen::Vector2d> touched_at;
    Eigen::Vector3d liftoff{0, 0, 0};
    Eigen::Vector3d stance{0, 0, 0};  // where the foot is (stance) or will land (swing)
    Eigen::Vector2d nominal{0, 0};    // body frame, m
    IkWarmStart ik;                   // the last joint targets (and frames): where IK starts next
    SphereFootprint footprint{0.0};   // the foot's, for its footholds' heights
  };

  // The ground under a point of the plan: the plan's frame is the reference body's, which
  // slips away from the world as the robot does; map_from_plan_ is that drift, measured.
  // The height of a foot sphere resting on the ground under a point of the plan.
  double foot_height(const Eigen::Vector2d& plan_xy, const SphereFootprint& footprint) const;
  // The body's sway: planned anew when the feet that carry it through the coming swing
  // change, as a quintic from the sway's state to the new hold point (see sway()).
  // The coming swing, from `begin` to `end` s from now, and the feet that carry the body
  // through it (while legs swing, the stance feet that stay down until they land; while none
  // does, every foot but those that lift next). `lead`: s until the gait starts (`phases`
  // its phases at its start); 0 once it runs.
  struct ComingSwing {
    double begin = 0, end = 0;
  };
  ComingSwing coming_swing(std::span<const LegPhase> phases, double lead,
                           std::vector<bool>& carrying) const;
  void plan_sway(double t, std::span<const LegPhase> phases, double lead);
  // The least time (s) a sway move over `distance` (m) takes.
  double shortest_sway_move(double distance) const;
  // Whether a lift-off due by the next plan waits for the sway to come over its feet.
  bool lift_waits_for_sway(double t, double dt) const;
  // A leg's stance foot, and the stance feet of the `carrying` legs, in the body frame of the
  // reference now (m).
  Eigen::Vector2d stance_foot_in_body(std::size_t leg) const;
  std::vector<Eigen::Vector2d> carrying_feet(const std::vector<bool>& carrying) const;
  // The robot's centre of mass with the body swayed by `body` and the feet at `feet` (that
  // frame, m).
  Eigen::Vector2d centre_of_mass_over(const Eigen::Vector2d& body,
                                      std::span<const Eigen::Vector2d> feet) const;
  // The body-frame sway (m) that puts the centre of mass the sway margin inside the support of
  // the `carrying` legs' stance feet from `begin` to `end` s from now, nearest the sway `from`
  // (where it is: a body already over them stays), as far as the legs standing (`phases`)
  // reach their feet within their joints.
  Eigen::Vector2d sway_hold(const std::vector<bool>& carrying, std::span<const LegPhase> phases,
                            double begin, double end, const Eigen::Vector2d& from) const;
  // sway_hold's answer for a body that sways along one line only (normal . p >= offset for
  // each of the support's moved-in edges).
  Eigen::Vector2d hold_on_line(std::span<const Eigen::Vector2d> normal,
                               std::span<const double> offset, const Eigen::Vector2d& from) const;
  double contact_height(const FootContact& foot, std::size_t leg) const;
  Eigen::Vector3d foothold(std::size_t leg, double t_touchdown, double t) const;

  // plan()'s parts, in the order it calls them.
  // The outputs sized for the robot; on the first call the feet set down around the start.
  void start(MotionPlan& out);
  // The reference body moved along the path (the follower, rate-limited), and the corrections
  // and drift from the measured pose. Returns the measured position without its sway (the
  // reference's own where nothing is measured).
  Eigen::Vector3d follow_path(double dt, const RobotState* measured);
  // The gait's phases at t, held to its contract; every leg stands until the gait starts.
  void gait_phases(double t, const RobotState* measured, std::span<LegPhase> phases);
  // What every foot's plan at one call shares: the time, the step since the last call, the
  // gait's swing time, the measured state, and whether the feet sense the ground (unknown
  // terrain, measured).
  struct FootStep {
    double t = 0, dt = 0, swing_time = 0;
    const RobotState* measured = nullptr;
    bool sensing = false;
    // Known terrain, measured, fewer than three feet down: the body falls toward the swing
    // feet, which meet the ground early (see plan_foot).
    bool on_a_line = false;
  };
  // One foot's motion: its step's state, where it is, its rate and acceleration
  // (foot_velocity_, foot_acceleration_), the phase it is planned in.
  void plan_foot(std::size_t i, const FootStep& step, LegPhase& phase, Eigen::Vector3d& foot);
  // The planned body: its pose in the world, its velocity and its turn rate in its frame.
  struct BodyPlan {
    Eigen::Matrix3d rotation;
    Eigen::Vector3d position, velocity, omega;
  };
  BodyPlan plan_body(double t, double dt, double ground_under_feet,
                     std::span<const LegPhase> phases);
  // At each lift-off on a gait that sways, whether its landing is soft: whether the gait
  // leaves the landing's time (kLandingShareOfSwing of a swing) between the foot's touchdown
  // and the next lift-off (docs/walking.md, "Landing").
  void decide_landings(const FootStep& step, std::span<const LegPhase> phases);
  // The body leg i's targets are solved against: the plan's, or for a soft landing the plan's
  // at the measured height (`sag`: the measured body's height off the plan's), which a landed
  // foot's targets give back over the landing.
  BodyPlan leg_body(std::size_t i, const BodyPlan& body, double sag, double t, double swing_time);
  // One leg's joint targets for its planned foot: IK, and the rates and accelerations through
  // its Jacobian, within the actuators' speed.
  void joint_targets(std::size_t i, const BodyPlan& body, MotionPlan& out);
  // Every joint's planned torque (targets.tau): its leg's weight and its foot's share of the
  // robot's, held in the planned posture; zero on a gait without static support.
  void planned_torques(const FootStep& step, const BodyPlan& body, MotionPlan& out);

  const RobotModel& robot_;
  Gait* gait_;
  const Heightfield& terrain_;
  const BodyDirections directions_;  // the robot's, found once (body_directions)
  PlannerSettings settings_;
  WaypointFollower follower_;
  std::vector<Leg> legs_;
  // Each foot's planned velocity and acceleration, world frame, between the two passes.
  std::vector<Eigen::Vector3d> foot_velocity_, foot_acceleration_;
  double body_height_ = 0;
  bool started_ = false;
  bool swaying_ = false;
  // Whether every swing so far is carried by three feet or more around the body (static
  // support; planned_torques).
  bool static_support_ = true;
  double sway_margin_ = 0;      // m: the settings' or the robot's (crawl_sway_margin)
  double sway_move_scale_ = 0;  // s^2, 5.77 h / g (see shortest_sway_move)
  // s the gait's clock has stood while lift-offs waited for the sway, and whether one waits
  // in this plan.
  double held_time_ = 0;
  bool lift_waits_ = false;
  // s: the gait's clock starts this late (a swaying gait: once the first sway is made); until
  // then every leg stands and held_phases_ are the gait's phases at its start.
  double start_delay_ = 0;
  bool placing_feet_ = false;             // foot placement on the body's velocity error
  double capture_time_ = 0;               // s, sqrt(h / g)
  Eigen::Vector2d capture_offset_{0, 0};  // m, plan frame: the footholds' shift
  std::vector<LegPhase> held_phases_;
  // The sway (body frame, m): its state at the last plan, and the move it follows, a quintic
  // from (from, from_rate, from_acceleration) at move_start_ to move_target_ at rest after
  // move_time_.
  Eigen::Vector2d sway_{0, 0}, sway_rate_{0, 0}, sway_acceleration_{0, 0};
  Eigen::Vector2d move_from_{0, 0}, move_from_rate_{0, 0}, move_from_acceleration_{0, 0};
  Eigen::Vector2d move_target_{0, 0};
  double move_start_ = 0, move_time_ = 0;
  std::vector<bool> carrying_;      // per leg: carrying through the swing move_target_ is for
  std::vector<bool> carrying_now_;  // the same for the latest plan (scratch)
  bool started_gait_ = false;       // the gait's start (and start_delay_) decided
  // The reference body: position, yaw, height above the ground, and the corrections.
  Eigen::Vector2d ref_xy_{0, 0};
  double ref_yaw_ = 0;
  double ref_z_ = 0;
  double roll_correction_ = 0, pitch_correction_ = 0, height_correction_ = 0;
  // World from plan frame (2D rigid transform): measured pose times reference pose inverse.
  Eigen::Matrix2d map_rotation_ = Eigen::Matrix2d::Identity();
  Eigen::Vector2d map_offset_{0, 0};
  VelocityCommand command_;
};

}  // namespace gaitlab
