// Leg and body kinematics of ../shared/MODEL.md (the chapter's eq. 1-26).
//
// Conventions: REP-103 frames (x forward, y left, z up). A leg frame sits at the BodyCoxa
// joint, x along the leg's neutral direction, z up. The coxa turns about leg z; femur and
// tibia turn about the horizontal axis normal to the leg plane, positive lifting the distal
// link; the tibia angle is relative to the femur. Body orientation is roll, pitch, yaw
// composed as R = Rz(yaw) * Ry(pitch) * Rx(roll) (URDF rpy), not the chapter's Rx*Ry*Rz.
//
// All functions work on fixed-size Eigen types and never allocate.
#pragma once

#include <Eigen/Core>
#include <array>

#include "gaitlab/robot/robot_model.hpp"

namespace gaitlab {

// R = Rz(yaw) * Ry(pitch) * Rx(roll).
Eigen::Matrix3d rpy_to_matrix(double roll, double pitch, double yaw);
// The inverse of rpy_to_matrix, pitch in [-pi/2, pi/2]: (roll, pitch, yaw).
Eigen::Vector3d matrix_to_rpy(const Eigen::Matrix3d& rotation);

// Foot centre in the leg frame (eq. 1-3).
Eigen::Vector3d leg_forward_kinematics(const LegModel& leg, const Eigen::Vector3d& q);
// Leg frame to body frame and back (mount point and yaw).
Eigen::Vector3d leg_to_body(const LegModel& leg, const Eigen::Vector3d& p_leg);
Eigen::Vector3d body_to_leg(const LegModel& leg, const Eigen::Vector3d& p_body);
// Rotation from the leg frame to the body frame.
Eigen::Matrix3d leg_rotation(const LegModel& leg);

enum class IkStatus {
  Ok,
  NotFinite,   // the target holds a NaN or an infinity
  OnCoxaAxis,  // the target lies on the coxa axis: the coxa angle is undefined
  OutOfReach,  // femur and tibia cannot span the distance
  JointLimit,  // a solution exists but joint `joint` is outside its limits
};

struct IkResult {
  Eigen::Vector3d q{0, 0, 0};  // rad; for a failure, the nearest posture within limits
  IkStatus status = IkStatus::Ok;
  int joint = -1;  // for JointLimit: 0 coxa, 1 femur, 2 tibia
  bool ok() const { return status == IkStatus::Ok; }
};

// Inverse kinematics (eq. 12, 20, 22), knee-up branch (tibia angle < 0). Never returns NaN:
// an unreachable target or a limit violation is reported in `status`, with `q` clamped.
IkResult leg_inverse_kinematics(const LegModel& leg, const Eigen::Vector3d& foot_leg);
const char* to_string(IkStatus status);

// Foot Jacobian d(foot_leg)/dq (eq. 24-26) and its time derivative along qd.
Eigen::Matrix3d leg_jacobian(const LegModel& leg, const Eigen::Vector3d& q);
Eigen::Matrix3d leg_jacobian_dot(const LegModel& leg, const Eigen::Vector3d& q,
                                 const Eigen::Vector3d& qd);

// Every joint and link frame of a leg at q, in the leg frame: what dynamics and the
// reaction-torque analysis need.
struct LegFrames {
  std::array<Eigen::Vector3d, 3> joint_position;  // m, joint i's point
  std::array<Eigen::Vector3d, 3> joint_axis;      // unit, joint i's axis
  std::array<Eigen::Matrix3d, 3> link_rotation;   // link i's frame to the leg frame
  std::array<Eigen::Vector3d, 3> link_com;        // m, link i's centre of mass
  Eigen::Vector3d foot{0, 0, 0};                  // m, foot centre
};
LegFrames leg_frames(const LegModel& leg, const Eigen::Vector3d& q);

// The whole robot's centre of mass (body and every link) in the world, m.
Eigen::Vector3d robot_centre_of_mass(const RobotModel& robot, const Eigen::Vector3d& body_position,
                                     const Eigen::Matrix3d& body_to_world,
                                     const Eigen::VectorXd& q);

}  // namespace gaitlab
