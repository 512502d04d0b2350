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
        f.link_rotation[i] * leg.joints[i].link.inertia * f.link_rotation[i].transpose();
  }
  return lj;
}

Eigen::Matrix3d mass_matrix_from(const LegModel& leg, const LinkJacobians& lj) {
  Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
  for (int i = 0; i < 3; ++i) {
    m += leg.joints[i].link.mass * lj.linear[i].transpose() * lj.linear[i] +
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
      dm[k] += leg.joints[i].link.mass * (lin + lin.transpose()) + ang + ang.transpose() +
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
  for (int i = 0; i < 3; ++i) g -= leg.joints[i].link.mass * lj.linear[i].transpose() * gravity_leg;
  return g;
}

// ---- any chain: CRBA and RNEA in the leg frame ----------------------------------------------

// Each link's rotational inertia about its centre of mass, turned into the leg frame: what
// both passes below need, computed once when a step needs both.
using LinkInertias = std::array<Eigen::Matrix3d, kMaxLegJoints>;
LinkInertias link_inertias(const LegModel& leg, const LegFrames& f) {
  LinkInertias out;
  for (int i = 0; i < f.count; ++i) {
    out[i] = f.link_rotation[i] * leg.joints[static_cast<std::size_t>(i)].link.inertia *
             f.link_rotation[i].transpose();
  }
  return out;
}

// The recursive Newton-Euler pass: the joint torques that give accelerations qdd at rates qd
// under gravity g (leg frame), with no foot force. Gravity enters as the base accelerating
// upward at -g.
LegVector rnea(const LegModel& leg, const LegFrames& f, const LinkInertias& inertias,
               const LegVector& qd, const LegVector& qdd, const Eigen::Vector3d& gravity) {
  const int n = f.count;
  std::array<Eigen::Vector3d, kMaxLegJoints> omega, alpha, a_com;
  Eigen::Vector3d w = Eigen::Vector3d::Zero(), wd = Eigen::Vector3d::Zero();
  Eigen::Vector3d a_point = -gravity;  // acceleration of joint i's point
  for (int i = 0; i < n; ++i) {
    if (i > 0) {
      const Eigen::Vector3d d = f.joint_position[i] - f.joint_position[i - 1];
      a_point += wd.cross(d) + w.cross(w.cross(d));
    }
    const Eigen::Vector3d z = f.joint_axis[i];
    wd += z * qdd[i] + w.cross(z * qd[i]);
    w += z * qd[i];
    omega[i] = w;
    alpha[i] = wd;
    const Eigen::Vector3d c = f.link_com[i] - f.joint_position[i];
    a_com[i] = a_point + wd.cross(c) + w.cross(w.cross(c));
  }
  LegVector tau(n);
  Eigen::Vector3d force = Eigen::Vector3d::Zero(), moment = Eigen::Vector3d::Zero();
  for (int i = n - 1; i >= 0; --i) {
    const Inertial& link = leg.joints[static_cast<std::size_t>(i)].link;
    const Eigen::Matrix3d& inertia = inertias[i];
    const Eigen::Vector3d f_link = link.mass * a_com[i];
    // Moments about joint i's point: the distal links' (carried from joint i+1), this link's.
    if (i + 1 < n) moment += (f.joint_position[i + 1] - f.joint_position[i]).cross(force);
    moment += (f.link_com[i] - f.joint_position[i]).cross(f_link) + inertia * alpha[i] +
              omega[i].cross(inertia * omega[i]);
    force += f_link;
    tau[i] = f.joint_axis[i].dot(moment);
  }
  return tau;
}

// Composite rigid bodies: joint i accelerating at unit rate moves links i..n-1 as one body
// (mass m, centre c, rotational inertia I about c); M(j, i), j <= i, is the moment of the
// force that takes about joint j's axis.
LegMatrix crba(const LegModel& leg, const LegFrames& f, const LinkInertias& inertias) {
  const int n = f.count;
  LegMatrix m(n, n);
  double mass = 0;
  Eigen::Vector3d first_moment = Eigen::Vector3d::Zero();
  Eigen::Matrix3d second_moment = Eigen::Matrix3d::Zero();  // about the leg frame's origin
  for (int i = n - 1; i >= 0; --i) {
    const Inertial& link = leg.joints[static_cast<std::size_t>(i)].link;
    const Eigen::Vector3d& c = f.link_com[i];
    second_moment += inertias[i] + link.mass * (c.squaredNorm() * Eigen::Matrix3d::Identity() -
                                                c * c.transpose());
    mass += link.mass;
    first_moment += link.mass * c;
    const Eigen::Vector3d centre = mass > 0 ? Eigen::Vector3d(first_moment / mass) : f.link_com[i];
    const Eigen::Matrix3d inertia =
        second_moment -
        mass * (centre.squaredNorm() * Eigen::Matrix3d::Identity() - centre * centre.transpose());
    const Eigen::Vector3d& z = f.joint_axis[i];
    const Eigen::Vector3d momentum = mass * z.cross(centre - f.joint_position[i]);
    const Eigen::Vector3d spin = inertia * z;
    for (int j = 0; j <= i; ++j) {
      m(j, i) = f.joint_axis[j].dot(spin + (centre - f.joint_position[j]).cross(momentum));
      m(i, j) = m(j, i);
    }
  }
  return m;
}

}  // namespace

Eigen::Vector3d gravity_in_leg_frame(const LegModel& leg, const Eigen::Matrix3d& body_to_world,
                                     const Eigen::Vector3d& gravity_world) {
  return leg.mount_rotation.transpose() * body_to_world.transpose() * gravity_world;
}

namespace yaw_pitch_pitch {

Eigen::Matrix3d mass_matrix(const LegModel& leg, const Eigen::Vector3d& q) {
  const LegFrames f = frames(leg, q);
  return mass_matrix_from(leg, link_jacobians(leg, f));
}

Eigen::Vector3d coriolis_torque(const LegModel& leg, const Eigen::Vector3d& q,
                                const Eigen::Vector3d& qd) {
  const LegFrames f = frames(leg, q);
  return coriolis_from(mass_matrix_derivatives(leg, f, link_jacobians(leg, f)), qd);
}

Eigen::Vector3d gravity_torque(const LegModel& leg, const Eigen::Vector3d& q,
                               const Eigen::Vector3d& gravity_leg) {
  return gravity_from(leg, link_jacobians(leg, frames(leg, q)), gravity_leg);
}

Eigen::Vector3d inverse_dynamics(const LegModel& leg, const Eigen::Vector3d& q,
                                 const Eigen::Vector3d& qd, const Eigen::Vector3d& qdd,
                                 const Eigen::Vector3d& gravity_leg,
                                 const Eigen::Vector3d& foot_force_leg) {
  const LegFrames f = frames(leg, q);
  const LinkJacobians lj = link_jacobians(leg, f);
  return mass_matrix_from(leg, lj) * qdd + coriolis_from(mass_matrix_derivatives(leg, f, lj), qd) +
         gravity_from(leg, lj, gravity_leg) - jacobian(leg, q).transpose() * foot_force_leg;
}

}  // namespace yaw_pitch_pitch

LegMatrix mass_matrix(const LegModel& leg, const LegFrames& f) {
  return crba(leg, f, link_inertias(leg, f));
}

LegVector bias_torque(const LegModel& leg, const LegFrames& frames, const LegVector& qd,
                      const Eigen::Vector3d& gravity_leg) {
  return rnea(leg, frames, link_inertias(leg, frames), qd, LegVector::Zero(frames.count),
              gravity_leg);
}

LegDynamicsTerms dynamics_terms(const LegModel& leg, const LegFrames& frames, const LegVector& qd,
                                const Eigen::Vector3d& gravity_leg) {
  const LinkInertias inertias = link_inertias(leg, frames);
  return {crba(leg, frames, inertias),
          rnea(leg, frames, inertias, qd, LegVector::Zero(frames.count), gravity_leg)};
}

LegVector inverse_dynamics(const LegModel& leg, const LegFrames& f, const LegVector& qd,
                           const LegVector& qdd, const Eigen::Vector3d& gravity_leg,
                           const Eigen::Vector3d& foot_force_leg) {
  LegVector tau = rnea(leg, f, link_inertias(leg, f), qd, qdd, gravity_leg);
  for (int i = 0; i < f.count; ++i) {
    tau[i] -= f.joint_axis[i].cross(f.foot - f.joint_position[i]).dot(foot_force_leg);
  }
  return tau;
}

LegMatrix mass_matrix(const LegModel& leg, const LegVector& q) {
  return mass_matrix(leg, leg_frames(leg, q));
}

// H and G are the bias torque without gravity and without motion.
LegVector coriolis_torque(const LegModel& leg, const LegVector& q, const LegVector& qd) {
  return bias_torque(leg, leg_frames(leg, q), qd, Eigen::Vector3d::Zero());
}

LegVector gravity_torque(const LegModel& leg, const LegVector& q,
                         const Eigen::Vector3d& gravity_leg) {
  return bias_torque(leg, leg_frames(leg, q), LegVector::Zero(leg.joint_count()), gravity_leg);
}

LegVector inverse_dynamics(const LegModel& leg, const LegVector& q, const LegVector& qd,
                           const LegVector& qdd, const Eigen::Vector3d& gravity_leg,
                           const Eigen::Vector3d& foot_force_leg) {
  return inverse_dynamics(leg, leg_frames(leg, q), qd, qdd, gravity_leg, foot_force_leg);
}

double leg_kinetic_energy(const LegModel& leg, const LegVector& q, const LegVector& qd) {
  return 0.5 * qd.dot(mass_matrix(leg, q) * qd);
}

double leg_potential_energy(const LegModel& leg, const LegVector& q,
                            const Eigen::Vector3d& gravity_leg) {
  const LegFrames f = leg_frames(leg, q);
  double v = 0;
  for (int i = 0; i < f.count; ++i) {
    v -= leg.joints[static_cast<std::size_t>(i)].link.mass * gravity_leg.dot(f.link_com[i]);
  }
  return v;
}

}  // namespace gaitlab
