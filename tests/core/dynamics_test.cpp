// Leg dynamics against independent oracles: a recursive Newton-Euler written here from
// scratch, finite differences of the mass matrix and of the potential energy, energy
// conservation of an unactuated swinging leg, and the allocation counter.
#include "gaitlab/robot/dynamics.hpp"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <Eigen/LU>
#include <random>
#include <vector>

#include "alloc_counter.hpp"
#include "gaitlab/robot/kinematics.hpp"
#include "test_util.hpp"

namespace gaitlab {
namespace {

const LegModel& leg0() {
  return test::reference_hexapod().leg(0);
}
const Eigen::Vector3d kGravity(0, 0, -kStandardGravity);

// Recursive Newton-Euler for the fixed-base leg, in the leg frame, from the joint points and
// axes alone: gravity enters as an upward acceleration of the base; F acts on the foot.
Eigen::Vector3d rnea(const LegModel& leg, const Eigen::Vector3d& q, const Eigen::Vector3d& qd,
                     const Eigen::Vector3d& qdd, const Eigen::Vector3d& g,
                     const Eigen::Vector3d& f_foot) {
  const LegFrames fr = leg_frames(leg, q);
  std::array<Eigen::Vector3d, 3> w, dw, a_joint, a_com;
  Eigen::Vector3d w_prev = Eigen::Vector3d::Zero(), dw_prev = Eigen::Vector3d::Zero();
  Eigen::Vector3d a_prev_joint = -g, p_prev = Eigen::Vector3d::Zero();
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d& z = fr.joint_axis[i];
    const Eigen::Vector3d d = fr.joint_position[i] - p_prev;
    a_joint[i] = a_prev_joint + dw_prev.cross(d) + w_prev.cross(w_prev.cross(d));
    w[i] = w_prev + z * qd[i];
    dw[i] = dw_prev + z * qdd[i] + w_prev.cross(z * qd[i]);
    const Eigen::Vector3d r = fr.link_com[i] - fr.joint_position[i];
    a_com[i] = a_joint[i] + dw[i].cross(r) + w[i].cross(w[i].cross(r));
    w_prev = w[i];
    dw_prev = dw[i];
    a_prev_joint = a_joint[i];
    p_prev = fr.joint_position[i];
  }
  Eigen::Vector3d tau;
  Eigen::Vector3d f_next = -f_foot;  // force link i exerts on what follows it
  Eigen::Vector3d n_next = Eigen::Vector3d::Zero();
  Eigen::Vector3d p_next = fr.foot;
  for (int i = 2; i >= 0; --i) {
    const Inertial& link = leg.joints[static_cast<std::size_t>(i)].link;
    const Eigen::Matrix3d inertia =
        fr.link_rotation[i] * link.inertia * fr.link_rotation[i].transpose();
    const Eigen::Vector3d f = link.mass * a_com[i] + f_next;
    const Eigen::Vector3d n = inertia * dw[i] + w[i].cross(inertia * w[i]) +
                              (fr.link_com[i] - fr.joint_position[i]).cross(link.mass * a_com[i]) +
                              n_next + (p_next - fr.joint_position[i]).cross(f_next);
    tau[i] = fr.joint_axis[i].dot(n);
    f_next = f;
    n_next = n;
    p_next = fr.joint_position[i];
  }
  return tau;
}

struct Sampler {
  std::mt19937_64 rng{11};
  std::uniform_real_distribution<double> angle{-2.5, 2.5}, rate{-6, 6};
  Eigen::Vector3d q() { return {angle(rng), angle(rng), angle(rng)}; }
  Eigen::Vector3d qd() { return {rate(rng), rate(rng), rate(rng)}; }
};

TEST(Dynamics, MassMatrixIsSymmetricPositiveDefinite) {
  Sampler s;
  for (int n = 0; n < 1000; ++n) {
    const Eigen::Matrix3d m = mass_matrix(leg0(), s.q());
    EXPECT_LT((m - m.transpose()).cwiseAbs().maxCoeff(), 1e-18);
    EXPECT_EQ(Eigen::LLT<Eigen::Matrix3d>(m).info(), Eigen::Success);
  }
}

TEST(Dynamics, InverseDynamicsEqualsRecursiveNewtonEuler) {
  Sampler s;
  for (int n = 0; n < 1000; ++n) {
    const Eigen::Vector3d q = s.q(), qd = s.qd(), qdd = 10 * s.qd();
    const Eigen::Vector3d f(s.rate(s.rng), s.rate(s.rng), 5 * std::abs(s.rate(s.rng)));
    const Eigen::Vector3d g = gravity_in_leg_frame(leg0(), rpy_to_matrix(0.1, -0.2, 0.3), kGravity);
    const Eigen::Vector3d expected = rnea(leg0(), q, qd, qdd, g, f);
    // Torques are O(1) N m; two exact methods agree to rounding (~1e-15 relative).
    EXPECT_LT((inverse_dynamics(leg0(), q, qd, qdd, g, f) - expected).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST(Dynamics, CoriolisMatchesFiniteDifferencesOfTheMassMatrix) {
  Sampler s;
  const double h = 1e-6;
  for (int n = 0; n < 200; ++n) {
    const Eigen::Vector3d q = s.q(), qd = s.qd();
    std::array<Eigen::Matrix3d, 3> dm;
    for (int k = 0; k < 3; ++k) {
      Eigen::Vector3d dq = Eigen::Vector3d::Zero();
      dq[k] = h;
      dm[k] = (mass_matrix(leg0(), q + dq) - mass_matrix(leg0(), q - dq)) / (2 * h);
    }
    Eigen::Vector3d expected = Eigen::Vector3d::Zero();
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        for (int k = 0; k < 3; ++k)
          expected[i] += (dm[k](i, j) - 0.5 * dm[i](j, k)) * qd[j] * qd[k];
    // M ~ 1e-3 kg m^2: rounding in the differences ~ 1e-16 / 1e-6 * 36 (rates^2) ~ 4e-9.
    EXPECT_LT((coriolis_torque(leg0(), q, qd) - expected).cwiseAbs().maxCoeff(), 1e-8);
  }
}

TEST(Dynamics, GravityTorqueIsTheGradientOfPotentialEnergy) {
  Sampler s;
  const double h = 1e-6;
  for (int n = 0; n < 200; ++n) {
    const Eigen::Vector3d q = s.q();
    Eigen::Vector3d expected;
    for (int k = 0; k < 3; ++k) {
      Eigen::Vector3d dq = Eigen::Vector3d::Zero();
      dq[k] = h;
      expected[k] = (leg_potential_energy(leg0(), q + dq, kGravity) -
                     leg_potential_energy(leg0(), q - dq, kGravity)) /
                    (2 * h);
    }
    EXPECT_LT((gravity_torque(leg0(), q, kGravity) - expected).cwiseAbs().maxCoeff(), 1e-8);
  }
}

TEST(Dynamics, UnactuatedLegConservesEnergy) {
  // Integrate M qdd = -H - G with RK4 at 0.1 ms for 2 s of free swinging from near-horizontal.
  const LegModel& leg = leg0();
  auto accel = [&](const Eigen::Vector3d& q, const Eigen::Vector3d& qd) -> Eigen::Vector3d {
    return mass_matrix(leg, q).ldlt().solve(-coriolis_torque(leg, q, qd) -
                                            gravity_torque(leg, q, kGravity));
  };
  Eigen::Vector3d q(0.4, 0.2, -0.3), qd(1.0, 0.0, 0.0);
  auto energy = [&] {
    return leg_kinetic_energy(leg, q, qd) + leg_potential_energy(leg, q, kGravity);
  };
  const double e0 = energy();
  const double dt = 1e-4;
  double worst = 0;
  for (int step = 0; step < 20000; ++step) {
    const Eigen::Vector3d k1q = qd, k1v = accel(q, qd);
    const Eigen::Vector3d k2q = qd + 0.5 * dt * k1v,
                          k2v = accel(q + 0.5 * dt * k1q, qd + 0.5 * dt * k1v);
    const Eigen::Vector3d k3q = qd + 0.5 * dt * k2v,
                          k3v = accel(q + 0.5 * dt * k2q, qd + 0.5 * dt * k2v);
    const Eigen::Vector3d k4q = qd + dt * k3v, k4v = accel(q + dt * k3q, qd + dt * k3v);
    q += dt / 6 * (k1q + 2 * k2q + 2 * k3q + k4q);
    qd += dt / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
    worst = std::max(worst, std::abs(energy() - e0));
  }
  // The leg swings through ~0.3 J of potential energy; RK4's local error at this step is
  // ~dt^5 |q^(5)|, far below 1e-9 J over the run. A wrong H (not the Christoffel form of
  // this M) drifts by orders of magnitude more.
  EXPECT_LT(worst, 1e-9) << "energy drift, J";
  EXPECT_GT(qd.norm(), 0.1);  // it did swing
}

TEST(Dynamics, KernelsDoNotAllocate) {
  const LegModel& leg = leg0();
  const Eigen::Vector3d q(0.1, 0.3, -1.7), qd(0.5, -0.2, 0.3), qdd(1, 2, 3), f(0, 0, 4);
  volatile double sink = 0;
  const long before = test::allocation_count();
  for (int i = 0; i < 10; ++i) {
    sink = sink + leg_forward_kinematics(leg, q).sum() +
           leg_inverse_kinematics(leg, {0.15, 0, -0.09}).q.sum() + leg_jacobian(leg, q).sum() +
           leg_jacobian_dot(leg, q, qd).sum() + mass_matrix(leg, q).sum() +
           coriolis_torque(leg, q, qd).sum() + gravity_torque(leg, q, kGravity).sum() +
           inverse_dynamics(leg, q, qd, qdd, kGravity, f).sum();
  }
  EXPECT_EQ(test::allocation_count() - before, 0);
}

// The counter above is not blind to Eigen: a heap matrix (Eigen's aligned_malloc, from
// malloc) and a std::vector (operator new) are each seen.
TEST(Dynamics, TheAllocationCounterSeesEigensHeapAndOperatorNew) {
  if (!test::counts_malloc()) GTEST_SKIP() << "the sanitizer's runtime owns malloc";
  long before = test::allocation_count();
  {
    const Eigen::MatrixXd heap = Eigen::MatrixXd::Identity(7, 7);
    EXPECT_EQ(heap.trace(), 7.0);
  }
  EXPECT_GE(test::allocation_count() - before, 1) << "an Eigen::MatrixXd";
  before = test::allocation_count();
  {
    const std::vector<double> v(100, 1.0);
    EXPECT_EQ(v.size(), 100u);
  }
  EXPECT_GE(test::allocation_count() - before, 1) << "a std::vector";
}

TEST(Dynamics, StaticStanceTorquesBalanceTheFootForce) {
  // A leg at rest with the foot pushed up by F: tau = G - J^T F, and the same from RNEA.
  const LegModel& leg = leg0();
  const Eigen::Vector3d q = test::reference_hexapod().leg(0).stance;
  const Eigen::Vector3d f(0, 0, test::reference_hexapod().total_mass() * kStandardGravity / 6);
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  const Eigen::Vector3d tau = inverse_dynamics(leg, q, zero, zero, kGravity, f);
  EXPECT_LT((tau - rnea(leg, q, zero, zero, kGravity, f)).norm(), 1e-12);
  // The femur carries the body: the vertical force at 0.147 - 0.05 m from its axis.
  EXPECT_GT(std::abs(tau[1]), 0.3);
  EXPECT_NEAR(tau[0], 0.0, 1e-12);  // vertical forces make no torque about the vertical axis
}

}  // namespace
}  // namespace gaitlab
