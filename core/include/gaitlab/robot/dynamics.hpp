// Leg dynamics with the body held fixed, as the chapter's model does:
//   tau = M(q) qdd + H(q, qd) + G(q) - J(q)^T F,
// F the ground's reaction force on the foot, in the leg frame. No heap allocation.
//
// Two sets of kernels give the same answers:
//  - the unqualified ones, for any chain: the composite-rigid-body algorithm for M, one
//    recursive Newton-Euler pass for H + G and the inverse dynamics, on a leg's frames
//    (leg_frames: the chapter's closed forms for a leg of its topology, else the chain's);
//  - yaw_pitch_pitch:: Lagrange-Euler as the chapter writes it (eq. 37-48, with the analytic
//  dM/dq),
//    for a leg with the chapter's topology: the reference the others are tested against,
//    1.3 (M) to 6 (inverse dynamics) times their cost.
#pragma once

#include <Eigen/Core>

#include "gaitlab/robot/kinematics.hpp"
#include "gaitlab/robot/robot_model.hpp"

namespace gaitlab {

// Standard gravity, m/s^2.
inline constexpr double kStandardGravity = 9.80665;

// Gravity expressed in a leg's frame for a body at orientation `body_to_world`.
Eigen::Vector3d gravity_in_leg_frame(const LegModel& leg, const Eigen::Matrix3d& body_to_world,
                                     const Eigen::Vector3d& gravity_world);

// M(q): symmetric positive definite, kg m^2.
LegMatrix mass_matrix(const LegModel& leg, const LegVector& q);
// H(q, qd): Coriolis and centrifugal torques, N m.
LegVector coriolis_torque(const LegModel& leg, const LegVector& q, const LegVector& qd);
// G(q): gravity torques for gravity `gravity_leg` (leg frame), N m.
LegVector gravity_torque(const LegModel& leg, const LegVector& q,
                         const Eigen::Vector3d& gravity_leg);
// tau = M qdd + H + G - J^T F, N m.
LegVector inverse_dynamics(const LegModel& leg, const LegVector& q, const LegVector& qd,
                           const LegVector& qdd, const Eigen::Vector3d& gravity_leg,
                           const Eigen::Vector3d& foot_force_leg);

// The same on frames computed once (leg_frames(leg, q)), for a step that needs several.
LegMatrix mass_matrix(const LegModel& leg, const LegFrames& frames);
// H + G in one Newton-Euler pass.
LegVector bias_torque(const LegModel& leg, const LegFrames& frames, const LegVector& qd,
                      const Eigen::Vector3d& gravity_leg);
LegVector inverse_dynamics(const LegModel& leg, const LegFrames& frames, const LegVector& qd,
                           const LegVector& qdd, const Eigen::Vector3d& gravity_leg,
                           const Eigen::Vector3d& foot_force_leg);
// M and H + G together, the links' inertias turned into the leg frame once for both (what a
// computed-torque law needs of a leg per step).
struct LegDynamicsTerms {
  LegMatrix mass;  // M(q), kg m^2
  LegVector bias;  // H(q, qd) + G(q), N m
};
LegDynamicsTerms dynamics_terms(const LegModel& leg, const LegFrames& frames, const LegVector& qd,
                                const Eigen::Vector3d& gravity_leg);

// Potential and kinetic energy of the leg (for energy checks), J.
double leg_kinetic_energy(const LegModel& leg, const LegVector& q, const LegVector& qd);
double leg_potential_energy(const LegModel& leg, const LegVector& q,
                            const Eigen::Vector3d& gravity_leg);

namespace yaw_pitch_pitch {
// The leg must have LegModel::yaw_pitch_pitch set.
Eigen::Matrix3d mass_matrix(const LegModel& leg, const Eigen::Vector3d& q);
Eigen::Vector3d coriolis_torque(const LegModel& leg, const Eigen::Vector3d& q,
                                const Eigen::Vector3d& qd);
Eigen::Vector3d gravity_torque(const LegModel& leg, const Eigen::Vector3d& q,
                               const Eigen::Vector3d& gravity_leg);
Eigen::Vector3d inverse_dynamics(const LegModel& leg, const Eigen::Vector3d& q,
                                 const Eigen::Vector3d& qd, const Eigen::Vector3d& qdd,
                                 const Eigen::Vector3d& gravity_leg,
                                 const Eigen::Vector3d& foot_force_leg);
}  // namespace yaw_pitch_pitch

}  // namespace gaitlab
