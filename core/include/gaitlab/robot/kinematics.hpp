// Leg and body kinematics for any leg of RobotModel: a serial chain of revolute joints.
//
// Two sets of kernels give the same answers:
//  - chain::  for any chain (joint frames composed from the model's origins and axes,
//    damped-least-squares IK within the joint limits);
//  - yaw_pitch_pitch:: the analytic forms of the chapter's eq. 1-26 for a leg with the chapter's
//    topology (LegModel::yaw_pitch_pitch set): coxa about leg z, femur and tibia about the
//    horizontal axis normal to the leg plane, positive lifting the distal link, tibia relative to
//    femur.
// The unqualified functions take the analytic path where a leg allows it, else the chain's.
//
// Conventions: REP-103 frames (x forward, y left, z up). Body orientation is roll, pitch, yaw
// composed as R = Rz(yaw) * Ry(pitch) * Rx(roll) (URDF rpy), not the chapter's Rx*Ry*Rz.
// All functions work on fixed-size (or fixed-maximum-size) Eigen types and never allocate
// (robot_leg_frames sizes its output once).
#pragma once

#include <Eigen/Core>
#include <array>
#include <optional>
#include <span>
#include <vector>

#include "gaitlab/robot/robot_model.hpp"

namespace gaitlab {

// R = Rz(yaw) * Ry(pitch) * Rx(roll).
Eigen::Matrix3d rpy_to_matrix(double roll, double pitch, double yaw);
// The inverse of rpy_to_matrix, pitch in [-pi/2, pi/2]: (roll, pitch, yaw).
Eigen::Vector3d matrix_to_rpy(const Eigen::Matrix3d& rotation);

// Leg frame to body frame and back (the leg's mount).
Eigen::Vector3d leg_to_body(const LegModel& leg, const Eigen::Vector3d& p_leg);
Eigen::Vector3d body_to_leg(const LegModel& leg, const Eigen::Vector3d& p_body);
// Rotation from the leg frame to the body frame.
inline const Eigen::Matrix3d& leg_rotation(const LegModel& leg) {
  return leg.mount_rotation;
}

enum class IkStatus {
  Ok,
  NotFinite,     // the target holds a NaN or an infinity
  OnCoxaAxis,    // chapter legs: the target lies on the coxa axis, the coxa angle undefined
  OutOfReach,    // the chain cannot span the distance
  JointLimit,    // the target needs joint `joint` outside its limits
  NotConverged,  // chain legs: the iterative solve ended away from the target
};

struct IkResult {
  LegVector q;  // rad; for a failure, the nearest posture found within limits
  IkStatus status = IkStatus::Ok;
  int joint = -1;  // for JointLimit: the joint's index in the leg
  bool ok() const { return status == IkStatus::Ok; }
};
const char* to_string(IkStatus status);

// Every joint and link frame of a leg at q, in the leg frame: what dynamics, the backends
// and the reaction-torque analysis need.
struct LegFrames {
  int count = 0;                                              // joints
  std::array<Eigen::Vector3d, kMaxLegJoints> joint_position;  // m, joint i's point
  std::array<Eigen::Vector3d, kMaxLegJoints> joint_axis;      // unit, joint i's axis
  std::array<Eigen::Matrix3d, kMaxLegJoints> link_rotation;   // link i's frame to the leg frame
  std::array<Eigen::Vector3d, kMaxLegJoints> link_com;        // m, link i's centre of mass
  Eigen::Vector3d foot{0, 0, 0};                              // m, foot centre
};

// Foot centre in the leg frame.
Eigen::Vector3d leg_forward_kinematics(const LegModel& leg, const LegVector& q);
LegFrames leg_frames(const LegModel& leg, const LegVector& q);
// The foot centre in the body frame with the leg at its stance: where the leg stands.
Eigen::Vector3d standing_foot(const LegModel& leg);
// Foot Jacobian d(foot_leg)/dq (3 x joints) and its time derivative along qd.
LegJacobian leg_jacobian(const LegModel& leg, const LegVector& q);
LegJacobian leg_jacobian_dot(const LegModel& leg, const LegVector& q, const LegVector& qd);
// A leg solved again and again from its last solution, as a walk does: what the solve keeps
// for the next one. Filled by leg_inverse_kinematics only (start with q the seed, frames
// empty).
struct IkWarmStart {
  LegVector q;       // the last solution: where the next solve starts (empty: the stance)
  LegFrames frames;  // chain legs: the leg's frames at q (count 0: not known)
  // Chapter legs: sin and cos of q's coxa angle, then of its femur angle, as the closed form
  // computed them (none where a limit moved q off the angles it found).
  std::optional<std::array<double, 4>> chapter_trig = std::nullopt;
};
// The foot Jacobian at a posture and its derivative along joint rates found from it (the
// planner solves J qd = v, then needs J-dot qd): the leg's sines and cosines (chapter legs)
// or its frames (other chains) computed once for both, or taken from a solve's warm start
// at its solution, where the solve found them already (a chain's frames, a chapter leg's
// coxa and femur sines and cosines); the warm start must outlive this. The same answers as
// leg_jacobian and leg_jacobian_dot.
class LegJacobianAt {
 public:
  LegJacobianAt(const LegModel& leg, const LegVector& q);
  LegJacobianAt(const LegModel& leg, const IkWarmStart& solved);
  LegJacobianAt(const LegJacobianAt&) = delete;  // may point at its own frames
  LegJacobianAt& operator=(const LegJacobianAt&) = delete;
  const LegJacobian& jacobian() const { return jacobian_; }
  LegJacobian derivative(const LegVector& qd) const;

 private:
  LegJacobianAt(const LegModel& leg, const LegVector& q, const IkWarmStart* solved);
  const LegModel& leg_;
  std::array<double, 6> trig_{};       // chapter legs: sin, cos of coxa, femur, femur + tibia
  LegFrames own_frames_;               // other chains, where not given
  const LegFrames* frames_ = nullptr;  // other chains: the frames at q
  LegJacobian jacobian_;
};
// The margin a planned posture keeps from every joint limit: a tenth of a radian, or a tenth
// of a narrow range (a stance, a step, a sway of the body over its feet: a joint planned at
// its stop leaves no room for the servo's error or the next step).
double planned_limit_margin(const JointModel& joint);
// Whether every joint of q is inside its limits by planned_limit_margin.
bool within_planned_margin(const LegModel& leg, const LegVector& q);
// Inverse kinematics. Never returns NaN: an unreachable target or a limit violation is
// reported in `status`, with `q` clamped. `seed` (chain legs; empty: the leg's stance) is
// the last solution, so a walk stays on one branch: the closed form's choice among postures
// is the one nearest it, and the iterative solve starts there.
IkResult leg_inverse_kinematics(const LegModel& leg, const Eigen::Vector3d& foot_leg,
                                const LegVector& seed = LegVector());
// The same solve from `start.q`, leaving `start` at the returned q: a chain leg's solve keeps
// the solution's frames (the iterative solve also starts from the kept ones), so neither the
// solve's start nor a Jacobian at its end (LegJacobianAt) computes them again. The same answers as
// leg_inverse_kinematics(leg, foot_leg, start.q).
IkResult leg_inverse_kinematics(const LegModel& leg, const Eigen::Vector3d& foot_leg,
                                IkWarmStart& start);

// The foot Jacobian and its derivative from frames computed once: a control step computes a
// leg's sines, cosines and frames once (leg_frames) and every kernel it needs from them (as
// Pinocchio's Data holds a model's intermediate results); dynamics.hpp has M, H, G and the
// inverse dynamics on the same frames. The same answers as the functions of q.
LegJacobian jacobian(const LegFrames& frames);
LegJacobian jacobian_dot(const LegFrames& frames, const LegVector& qd);

namespace chain {
Eigen::Vector3d forward_kinematics(const LegModel& leg, const LegVector& q);
LegFrames frames(const LegModel& leg, const LegVector& q);
LegJacobian jacobian(const LegModel& leg, const LegVector& q);
LegJacobian jacobian_dot(const LegModel& leg, const LegVector& q, const LegVector& qd);
// A parallel-pair leg's closed form where it has an answer; otherwise (and for any other
// chain) damped least squares, joint limits enforced at every step, from `seed` (or from
// `start`, as leg_inverse_kinematics with an IkWarmStart).
IkResult inverse_kinematics(const LegModel& leg, const Eigen::Vector3d& target,
                            const LegVector& seed);
IkResult inverse_kinematics(const LegModel& leg, const Eigen::Vector3d& target, IkWarmStart& start);
// A parallel-pair leg's closed form (leg.parallel_pair set), which inverse_kinematics tries
// first: the hip angle nearest seed's within the limits, with it the knee bend nearest seed's.
// None where the target is out of reach, on the hip's axis or reachable only beyond a limit
// (inverse_kinematics then solves iteratively). `ruled_out`, where given, says whether the
// answer is none because no posture within the limits puts the foot on the target (all of
// them were looked at: not on the hip's axis).
std::optional<LegVector> parallel_pair_inverse_kinematics(const LegModel& leg,
                                                          const Eigen::Vector3d& target,
                                                          const LegVector& seed,
                                                          bool* ruled_out = nullptr);
}  // namespace chain

namespace yaw_pitch_pitch {
// The leg must have LegModel::yaw_pitch_pitch set.
Eigen::Vector3d forward_kinematics(const LegModel& leg, const Eigen::Vector3d& q);
LegFrames frames(const LegModel& leg, const Eigen::Vector3d& q);
Eigen::Matrix3d jacobian(const LegModel& leg, const Eigen::Vector3d& q);
Eigen::Matrix3d jacobian_dot(const LegModel& leg, const Eigen::Vector3d& q,
                             const Eigen::Vector3d& qd);
// Eq. 12, 20, 22, knee-up branch (tibia angle < 0).
IkResult inverse_kinematics(const LegModel& leg, const Eigen::Vector3d& foot_leg);
}  // namespace yaw_pitch_pitch

// The farthest a leg's foot can be from its first joint's axis point, m (links straight).
double leg_reach(const LegModel& leg);

// Every leg's frames at the robot's joint angles q, in leg order (`out` resized to fit).
void robot_leg_frames(const RobotModel& robot, const Eigen::VectorXd& q,
                      std::vector<LegFrames>& out);

// The whole robot's centre of mass (body and every link) in the world, m.
Eigen::Vector3d robot_centre_of_mass(const RobotModel& robot, const Eigen::Vector3d& body_position,
                                     const Eigen::Matrix3d& body_to_world,
                                     const Eigen::VectorXd& q);
// The same from the legs' frames at q (robot_leg_frames), computed once for several uses.
Eigen::Vector3d robot_centre_of_mass(const RobotModel& robot, const Eigen::Vector3d& body_position,
                                     const Eigen::Matrix3d& body_to_world,
                                     std::span<const LegFrames> frames);

// The body frame's height above flat ground in the standing posture: over its lowest foot
// (the feet of a level stance are all at one height), m.
double stance_body_height(const RobotModel& robot);

// Joint rates for a foot velocity v (leg frame): the least-squares, minimum-norm solution
// of J qd = v (exact where J has full row rank).
LegVector joint_rates_for(const LegJacobian& jacobian, const Eigen::Vector3d& foot_velocity);

}  // namespace gaitlab
