// Leg dynamics by Lagrange-Euler (MODEL.md, the chapter's eq. 37-48), with the body held
// fixed as the chapter's model does:  tau = M(q) qdd + H(q, qd) + G(q) - J(q)^T F,
// F the ground's reaction force on the foot, in the leg frame. No heap allocation.
#pragma once

#include <Eigen/Core>

#include "gaitlab/robot/robot_model.hpp"

namespace gaitlab {

// Standard gravity, m/s^2.
inline constexpr double kStandardGravity = 9.80665;

// Gravity expressed in a leg's frame for a body at orientation `body_to_world`.
Eigen::Vector3d gravity_in_leg_frame(const LegModel& leg, const Eigen::Matrix3d& body_to_world,
                                     const Eigen::Vector3d& gravity_world);

// M(q), eq. 40: symmetric positive definite, kg m^2.
Eigen::Matrix3d mass_matrix(const LegModel& leg, const Eigen::Vector3d& q);
// H(q, qd), eq. 47: Coriolis and centrifugal torques, N m.
Eigen::Vector3d coriolis_torque(const LegModel& leg, const Eigen::Vector3d& q,
                                const Eigen::Vector3d& qd);
// G(q), eq. 48: gravity torques for gravity `gravity_leg` (leg frame), N m.
Eigen::Vector3d gravity_torque(const LegModel& leg, const Eigen::Vector3d& q,
                               const Eigen::Vector3d& gravity_leg);
// tau = M qdd + H + G - J^T F (eq. 23), N m.
Eigen::Vector3d inverse_dynamics(const LegModel& leg, const Eigen::Vector3d& q,
                                 const Eigen::Vector3d& qd, const Eigen::Vector3d& qdd,
                                 const Eigen::Vector3d& gravity_leg,
                                 const Eigen::Vector3d& foot_force_leg);

// Potential and kinetic energy of the leg (for energy checks), J.
double leg_kinetic_energy(const LegModel& leg, const Eigen::Vector3d& q, const Eigen::Vector3d& qd);
double leg_potential_energy(const LegModel& leg, const Eigen::Vector3d& q,
                            const Eigen::Vector3d& gravity_leg);

}  // namespace gaitlab
