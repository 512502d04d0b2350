// Leg dynamics with the body held fixed, as the chapter's model does:
//   tau = M(q) qdd + H(q, qd) + G(q) - J(q)^T F,
// F the ground's reaction force on the foot, in the leg frame. No heap allocation.
//
// Two sets of kernels give the same answers:
//  - chain::   any chain: the composite-rigid-body algorithm for M, recursive Newton-Euler
//    for H, G and the inverse dynamics;
//  - chapter:: Lagrange-Euler as the chapter writes it (eq. 37-48, with the analytic dM/dq),
//    for a leg with the chapter's topology.
// The unqualified functions take the chapter's path where a leg allows it.
#pragma once

#include <Eigen/Core>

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

// Potential and kinetic energy of the leg (for energy checks), J.
double leg_kinetic_energy(const LegModel& leg, const LegVector& q, const LegVector& qd);
double leg_potential_energy(const LegModel& leg, const LegVector& q,
                            const Eigen::Vector3d& gravity_leg);

namespace chain {
LegMatrix mass_matrix(const LegModel& leg, const LegVector& q);
LegVector coriolis_torque(const LegModel& leg, const LegVector& q, const LegVector& qd);
LegVector gravity_torque(const LegModel& leg, const LegVector& q,
                         const Eigen::Vector3d& gravity_leg);
LegVector inverse_dynamics(const LegModel& leg, const LegVector& q, const LegVector& qd,
                           const LegVector& qdd, const Eigen::Vector3d& gravity_leg,
                           const Eigen::Vector3d& foot_force_leg);
}  // namespace chain

namespace chapter {
// The leg must have LegModel::chapter set.
Eigen::Matrix3d mass_matrix(const LegModel& leg, const Eigen::Vector3d& q);
Eigen::Vector3d coriolis_torque(const LegModel& leg, const Eigen::Vector3d& q,
                                const Eigen::Vector3d& qd);
Eigen::Vector3d gravity_torque(const LegModel& leg, const Eigen::Vector3d& q,
                               const Eigen::Vector3d& gravity_leg);
Eigen::Vector3d inverse_dynamics(const LegModel& leg, const Eigen::Vector3d& q,
                                 const Eigen::Vector3d& qd, const Eigen::Vector3d& qdd,
                                 const Eigen::Vector3d& gravity_leg,
                                 const Eigen::Vector3d& foot_force_leg);
}  // namespace chapter

}  // namespace gaitlab
