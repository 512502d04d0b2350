#include "gaitlab/robot/dynamics.hpp"

#include <Eigen/Geometry>
#include <array>

#include "gaitlab/robot/kinematics.hpp"

namespace gaitlab {
namespace {

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d s;
  s << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return s;
}

// Per-link Jacobians at the centre of mass (eq. 44-46) and world-frame inertias.
struct LinkJacobians {
  std::array<Eigen::Matrix3d, 3> linear;   // J_v,i: com velocity = J_v,i qd
  std::array<Eigen::Matrix3d, 3> angular;  // J_w,i: link angular velocity = J_w,i qd
  std::array<Eigen::Matrix3d, 3> inertia;  // R_i I_i R_i^T, about the com, leg frame
};

LinkJacobians link_jacobians(const LegModel& leg, const LegFrames& f) {
  LinkJacobians lj;
  for (int i = 0; i < 3; ++i) {
    lj.linear[i].setZero();
    lj.angular[i].setZero();
    for (int j = 0; j <= i; ++j) {
      lj.linear[i].col(j) = f.joint_axis[j].cross(f.link_com[i] - f.joint_position[j]);
      lj.angular[i].col(j) = f.joint_axis[j];
    }
    lj.inertia[i] =
        f.link_rotation[i] * leg.links[i].inertia.asDiagonal() * f.link_rotation[i].transpose();
  }
  return lj;
}

Eigen::Matrix3d mass_matrix_from(const LegModel& leg, const LinkJacobians& lj) {
  Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
  for (int i = 0; i < 3; ++i) {
    m += leg.links[i].mass * lj.linear[i].transpose() * lj.linear[i] +
         lj.angular[i].transpose() * lj.inertia[i] * lj.angular[i];  // eq. 40
  }
  return m;
}

// dM/dq_k, analytically: every joint point, axis and com is carried by the joints
// proximal to it, and d(x)/dq_k = z_k x (x - p_k) for a point, z_k x x for a direction.
std::array<Eigen::Matrix3d, 3> mass_matrix_derivatives(const LegModel& leg, const LegFrames& f,
                                                       const LinkJacobians& lj) {
  std::array<Eigen::Matrix3d, 3> dm;
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d& zk = f.joint_axis[k];
    const Eigen::Vector3d& pk = f.joint_position[k];
    dm[k].setZero();
    for (int i = k; i < 3; ++i) {  // links proximal to joint k do not depend on q_k
      Eigen::Matrix3d d_linear = Eigen::Matrix3d::Zero();
      Eigen::Matrix3d d_angular = Eigen::Matrix3d::Zero();
      const Eigen::Vector3d d_com = zk.cross(f.link_com[i] - pk);
      for (int j = 0; j <= i; ++j) {
        const bool moves = k < j;  // joint j's axis and point move with q_k only if k < j
        const Eigen::Vector3d d_axis = moves ? zk.cross(f.joint_axis[j]) : Eigen::Vector3d::Zero();
        const Eigen::Vector3d d_point =
            moves ? zk.cross(f.joint_position[j] - pk) : Eigen::Vector3d::Zero();
        d_linear.col(j) = d_axis.cross(f.link_com[i] - f.joint_position[j]) +
                          f.joint_axis[j].cross(d_com - d_point);
        d_angular.col(j) = d_axis;
      }
      const Eigen::Matrix3d d_inertia = skew(zk) * lj.inertia[i] - lj.inertia[i] * skew(zk);
      const Eigen::Matrix3d lin = lj.linear[i].transpose() * d_linear;
      const Eigen::Matrix3d ang = lj.angular[i].transpose() * lj.inertia[i] * d_angular;
      dm[k] += leg.links[i].mass * (lin + lin.transpose()) + ang + ang.transpose() +
               lj.angular[i].transpose() * d_inertia * lj.angular[i];
    }
  }
  return dm;
}

// eq. 47: H_i = sum_j sum_k (dM_ij/dq_k - 1/2 dM_jk/dq_i) qd_j qd_k
Eigen::Vector3d coriolis_from(const std::array<Eigen::Matrix3d, 3>& dm, const Eigen::Vector3d& qd) {
  Eigen::Vector3d h = Eigen::Vector3d::Zero();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      for (int k = 0; k < 3; ++k) {
        h[i] += (dm[k](i, j) - 0.5 * dm[i](j, k)) * qd[j] * qd[k];
      }
    }
  }
  return h;
}

// eq. 48: G_j = -sum_i m_i g^T J_v,i(:, j)
Eigen::Vector3d gravity_from(const LegModel& leg, const LinkJacobians& lj,
                             const Eigen::Vector3d& gravity_leg) {
  Eigen::Vector3d g = Eigen::Vector3d::Zero();
  for (int i = 0; i < 3; ++i) g -= leg.links[i].mass * lj.linear[i].transpose() * gravity_leg;
  return g;
}

}  // namespace

Eigen::Vector3d gravity_in_leg_frame(const LegModel& leg, const Eigen::Matrix3d& body_to_world,
                                     const Eigen::Vector3d& gravity_world) {
  return leg_rotation(leg).transpose() * body_to_world.transpose() * gravity_world;
}

Eigen::Matrix3d mass_matrix(const LegModel& leg, const Eigen::Vector3d& q) {
  const LegFrames f = leg_frames(leg, q);
  return mass_matrix_from(leg, link_jacobians(leg, f));
}

Eigen::Vector3d coriolis_torque(const LegModel& leg, const Eigen::Vector3d& q,
                                const Eigen::Vector3d& qd) {
  const LegFrames f = leg_frames(leg, q);
  return coriolis_from(mass_matrix_derivatives(leg, f, link_jacobians(leg, f)), qd);
}

Eigen::Vector3d gravity_torque(const LegModel& leg, const Eigen::Vector3d& q,
                               const Eigen::Vector3d& gravity_leg) {
  return gravity_from(leg, link_jacobians(leg, leg_frames(leg, q)), gravity_leg);
}

Eigen::Vector3d inverse_dynamics(const LegModel& leg, const Eigen::Vector3d& q,
                                 const Eigen::Vector3d& qd, const Eigen::Vector3d& qdd,
                                 const Eigen::Vector3d& gravity_leg,
                                 const Eigen::Vector3d& foot_force_leg) {
  const LegFrames f = leg_frames(leg, q);
  const LinkJacobians lj = link_jacobians(leg, f);
  return mass_matrix_from(leg, lj) * qdd + coriolis_from(mass_matrix_derivatives(leg, f, lj), qd) +
         gravity_from(leg, lj, gravity_leg) - leg_jacobian(leg, q).transpose() * foot_force_leg;
}

double leg_kinetic_energy(const LegModel& leg, const Eigen::Vector3d& q,
                          const Eigen::Vector3d& qd) {
  return 0.5 * qd.dot(mass_matrix(leg, q) * qd);
}

double leg_potential_energy(const LegModel& leg, const Eigen::Vector3d& q,
                            const Eigen::Vector3d& gravity_leg) {
  const LegFrames f = leg_frames(leg, q);
  double v = 0;
  for (int i = 0; i < 3; ++i) v -= leg.links[i].mass * gravity_leg.dot(f.link_com[i]);
  return v;
}

}  // namespace gaitlab
