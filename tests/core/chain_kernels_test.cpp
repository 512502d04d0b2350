// The kernels for any chain (chain::) against the chapter's analytic ones on the reference
// hexapod, and against independent oracles on the sample robots' legs (hips about x, joints
// about x in legs along y, planar two-joint legs): Jacobians against finite differences of
// the forward kinematics, the composite-rigid-body M against the Lagrange-Euler sum
// m Jv^T Jv + Jw^T I Jw, Newton-Euler's H against the Christoffel form of finite differences
// of M, G against the gradient of the potential energy; and none of them allocates.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <optional>
#include <random>

#include "alloc_counter.hpp"
#include "gaitlab/robot/dynamics.hpp"
#include "gaitlab/robot/kinematics.hpp"
#include "test_util.hpp"

namespace gaitlab {
namespace {

const Eigen::Vector3d kGravity(0, 0, -kStandardGravity);

struct Sampler {
  std::mt19937_64 rng{3};
  std::uniform_real_distribution<double> unit{0, 1}, rate{-6, 6};
  // A posture within the leg's limits (continuous joints: within +-pi).
  LegVector q(const LegModel& leg) {
    LegVector v(leg.joint_count());
    for (int j = 0; j < leg.joint_count(); ++j) {
      const JointModel& joint = leg.joints[static_cast<std::size_t>(j)];
      const double lo = std::max(joint.lower, -M_PI), hi = std::min(joint.upper, M_PI);
      v[j] = lo + (hi - lo) * unit(rng);
    }
    return v;
  }
  LegVector qd(int n) {
    LegVector v(n);
    for (int j = 0; j < n; ++j) v[j] = rate(rng);
    return v;
  }
};

double max_abs(const Eigen::MatrixXd& m) {
  return m.cwiseAbs().maxCoeff();
}

TEST(ChainKernels, EqualTheChaptersAnalyticKernelsOnTheReferenceHexapod) {
  const LegModel& leg = test::reference_hexapod().leg(1);
  ASSERT_TRUE(leg.yaw_pitch_pitch.has_value());
  Sampler s;
  const Eigen::Vector3d g = gravity_in_leg_frame(leg, rpy_to_matrix(0.1, -0.2, 0.3), kGravity);
  double worst_kinematics = 0, worst_dynamics = 0;
  for (int k = 0; k < 1000; ++k) {
    const LegVector q = s.q(leg), qd = s.qd(3), qdd = 10 * s.qd(3);
    const Eigen::Vector3d f(s.rate(s.rng), s.rate(s.rng), 5 * std::abs(s.rate(s.rng)));
    const Eigen::Vector3d q3 = q, qd3 = qd, qdd3 = qdd;
    const LegFrames a = yaw_pitch_pitch::frames(leg, q3), b = chain::frames(leg, q);
    for (int i = 0; i < 3; ++i) {
      worst_kinematics =
          std::max({worst_kinematics, max_abs(a.joint_position[i] - b.joint_position[i]),
                    max_abs(a.joint_axis[i] - b.joint_axis[i]),
                    max_abs(a.link_rotation[i] - b.link_rotation[i]),
                    max_abs(a.link_com[i] - b.link_com[i])});
    }
    worst_kinematics = std::max(
        {worst_kinematics,
         max_abs(yaw_pitch_pitch::forward_kinematics(leg, q3) - chain::forward_kinematics(leg, q)),
         max_abs(yaw_pitch_pitch::jacobian(leg, q3) - chain::jacobian(leg, q)),
         max_abs(yaw_pitch_pitch::jacobian_dot(leg, q3, qd3) - chain::jacobian_dot(leg, q, qd))});
    // The Newton-Euler and composite-body kernels on either set of frames (the chapter's
    // closed forms, the chain's) against Lagrange-Euler; the frame-based Jacobians too.
    const LegVector zero = LegVector::Zero(3);
    for (const LegFrames* frames : {&a, &b}) {
      worst_kinematics = std::max(
          {worst_kinematics, max_abs(yaw_pitch_pitch::jacobian(leg, q3) - jacobian(*frames)),
           max_abs(yaw_pitch_pitch::jacobian_dot(leg, q3, qd3) - jacobian_dot(*frames, qd))});
      worst_dynamics = std::max(
          {worst_dynamics,
           max_abs(yaw_pitch_pitch::mass_matrix(leg, q3) - mass_matrix(leg, *frames)),
           max_abs(yaw_pitch_pitch::coriolis_torque(leg, q3, qd3) +
                   yaw_pitch_pitch::gravity_torque(leg, q3, g) - bias_torque(leg, *frames, qd, g)),
           max_abs(yaw_pitch_pitch::gravity_torque(leg, q3, g) -
                   bias_torque(leg, *frames, zero, g)),
           max_abs(yaw_pitch_pitch::inverse_dynamics(leg, q3, qd3, qdd3, g, f) -
                   inverse_dynamics(leg, *frames, qd, qdd, g, f))});
      const LegDynamicsTerms terms = dynamics_terms(leg, *frames, qd, g);
      worst_dynamics =
          std::max({worst_dynamics, max_abs(yaw_pitch_pitch::mass_matrix(leg, q3) - terms.mass),
                    max_abs(yaw_pitch_pitch::coriolis_torque(leg, q3, qd3) +
                            yaw_pitch_pitch::gravity_torque(leg, q3, g) - terms.bias)});
    }
  }
  EXPECT_LT(worst_kinematics, 1e-12) << "m, rad, m/s";
  EXPECT_LT(worst_dynamics, 1e-12) << "kg m^2, N m";
}

// Every leg of every sample robot, through the chain kernels (none has the chapter's shape).
std::vector<RobotModel> sample_robots() {
  std::vector<RobotModel> robots;
  for (const char* f : {"configs/robots/quadruped.urdf", "configs/robots/hexapod_sideways.urdf",
                        "tests/robots/biped.urdf"}) {
    robots.push_back(load_robot_file(test::source_path(f)));
  }
  return robots;
}

// M by Lagrange-Euler: sum over links of m Jv^T Jv + Jw^T I Jw, each link's Jacobians at its
// centre of mass from the frames alone.
LegMatrix lagrange_euler_mass_matrix(const LegModel& leg, const LegVector& q) {
  const LegFrames f = chain::frames(leg, q);
  const int n = f.count;
  LegMatrix m = LegMatrix::Zero(n, n);
  for (int i = 0; i < n; ++i) {
    Eigen::MatrixXd jv = Eigen::MatrixXd::Zero(3, n), jw = Eigen::MatrixXd::Zero(3, n);
    for (int j = 0; j <= i; ++j) {
      jv.col(j) = f.joint_axis[j].cross(f.link_com[i] - f.joint_position[j]);
      jw.col(j) = f.joint_axis[j];
    }
    const Inertial& link = leg.joints[static_cast<std::size_t>(i)].link;
    const Eigen::Matrix3d inertia =
        f.link_rotation[i] * link.inertia * f.link_rotation[i].transpose();
    m += link.mass * jv.transpose() * jv + jw.transpose() * inertia * jw;
  }
  return m;
}

TEST(ChainKernels, AgreeWithIndependentOraclesOnEverySampleLeg) {
  Sampler s;
  const double h = 1e-6;
  for (const RobotModel& robot : sample_robots()) {
    for (const LegModel& leg : robot.legs()) {
      ASSERT_FALSE(leg.yaw_pitch_pitch.has_value());
      const int n = leg.joint_count();
      double worst_j = 0, worst_jd = 0, worst_m = 0, worst_h = 0, worst_g = 0, worst_id = 0;
      for (int k = 0; k < 100; ++k) {
        const LegVector q = s.q(leg), qd = s.qd(n), qdd = 10 * s.qd(n);
        const LegJacobian j = leg_jacobian(leg, q);
        std::vector<LegMatrix> dm(static_cast<std::size_t>(n));
        Eigen::MatrixXd j_fd(3, n), jd_fd = Eigen::MatrixXd::Zero(3, n);
        LegVector g_fd(n);
        for (int c = 0; c < n; ++c) {
          LegVector dq = LegVector::Zero(n);
          dq[c] = h;
          j_fd.col(c) =
              (leg_forward_kinematics(leg, q + dq) - leg_forward_kinematics(leg, q - dq)) / (2 * h);
          jd_fd += qd[c] *
                   (Eigen::MatrixXd(leg_jacobian(leg, q + dq)) -
                    Eigen::MatrixXd(leg_jacobian(leg, q - dq))) /
                   (2 * h);
          dm[static_cast<std::size_t>(c)] =
              (mass_matrix(leg, q + dq) - mass_matrix(leg, q - dq)) / (2 * h);
          g_fd[c] = (leg_potential_energy(leg, q + dq, kGravity) -
                     leg_potential_energy(leg, q - dq, kGravity)) /
                    (2 * h);
        }
        worst_j = std::max(worst_j, max_abs(Eigen::MatrixXd(j) - j_fd));
        worst_jd =
            std::max(worst_jd, max_abs(Eigen::MatrixXd(leg_jacobian_dot(leg, q, qd)) - jd_fd));
        const LegMatrix m = mass_matrix(leg, q);
        worst_m = std::max(worst_m, max_abs(m - lagrange_euler_mass_matrix(leg, q)));
        EXPECT_LT(max_abs(m - m.transpose()), 1e-15);
        EXPECT_EQ(Eigen::LLT<Eigen::MatrixXd>(Eigen::MatrixXd(m)).info(), Eigen::Success);
        LegVector christoffel = LegVector::Zero(n);
        for (int a = 0; a < n; ++a)
          for (int b = 0; b < n; ++b)
            for (int c = 0; c < n; ++c)
              christoffel[a] += (dm[static_cast<std::size_t>(c)](a, b) -
                                 0.5 * dm[static_cast<std::size_t>(a)](b, c)) *
                                qd[b] * qd[c];
        worst_h = std::max(worst_h, max_abs(coriolis_torque(leg, q, qd) - christoffel));
        worst_g = std::max(worst_g, max_abs(gravity_torque(leg, q, kGravity) - g_fd));
        const Eigen::Vector3d f(s.rate(s.rng), s.rate(s.rng), 20 * std::abs(s.rate(s.rng)));
        const LegVector expected = m * qdd + coriolis_torque(leg, q, qd) +
                                   gravity_torque(leg, q, kGravity) - j.transpose() * f;
        worst_id =
            std::max(worst_id, max_abs(inverse_dynamics(leg, q, qd, qdd, kGravity, f) - expected));
      }
      const std::string where = robot.name() + " " + leg.name;
      EXPECT_LT(worst_j, 1e-8) << where << ": Jacobian vs finite differences, m/rad";
      EXPECT_LT(worst_jd, 1e-6) << where << ": its derivative vs finite differences";
      EXPECT_LT(worst_m, 1e-14) << where << ": CRBA vs Lagrange-Euler, kg m^2";
      // The quadruped's M ~ 0.1 kg m^2: rounding in the differences ~ 1e-17 / 1e-6 * 36.
      EXPECT_LT(worst_h, 1e-7) << where << ": RNEA's H vs the Christoffel form, N m";
      EXPECT_LT(worst_g, 1e-7) << where << ": G vs the potential energy's gradient, N m";
      EXPECT_LT(worst_id, 1e-10) << where << ": inverse dynamics vs M qdd + H + G - J^T F, N m";
    }
  }
}

// The chain's frames as the plain product of each joint's origin, origin rotation and
// AngleAxis rotation: the kernels' shortcut for joints about a frame axis (and their sign)
// gives the same numbers, and the general path serves tilted axes and rotated origins.
TEST(ChainKernels, FramesEqualThePlainProductOfTheJointsRotations) {
  std::vector<LegModel> legs;
  for (const RobotModel& robot : sample_robots())
    for (const LegModel& leg : robot.legs()) legs.push_back(leg);
  LegModel tilted = legs.front();
  tilted.joints[0].axis = Eigen::Vector3d(0.2, -0.3, 1).normalized();
  tilted.joints[1].origin_rotation = rpy_to_matrix(0.1, 0.2, -0.3);
  tilted.joints[1].axis = -tilted.joints[1].axis;
  tilted.joints[2].axis = Eigen::Vector3d(0, -1, 0);
  legs.push_back(tilted);
  Sampler s;
  for (const LegModel& leg : legs) {
    for (int k = 0; k < 20; ++k) {
      const LegVector q = s.q(leg);
      const LegFrames f = chain::frames(leg, q);
      Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
      Eigen::Vector3d p = Eigen::Vector3d::Zero();
      for (int i = 0; i < leg.joint_count(); ++i) {
        const JointModel& joint = leg.joints[static_cast<std::size_t>(i)];
        p += r * joint.origin;
        r = r * joint.origin_rotation;
        EXPECT_EQ(f.joint_axis[i], r * joint.axis) << leg.name << " joint " << i;
        r = r * Eigen::AngleAxisd(q[i], joint.axis).toRotationMatrix();
        EXPECT_EQ(f.joint_position[i], p) << leg.name << " joint " << i;
        EXPECT_EQ(f.link_rotation[i], r) << leg.name << " joint " << i;
      }
      EXPECT_EQ(f.foot, p + r * leg.foot) << leg.name;
      EXPECT_EQ(chain::forward_kinematics(leg, q), f.foot) << leg.name;
    }
  }
}

// The planner's shared Jacobian (sines and cosines or frames computed once for J and J-dot)
// gives the separate kernels' answers exactly, on chapter legs and on chains.
TEST(ChainKernels, TheSharedJacobianAndItsDerivativeEqualTheSeparateKernels) {
  Sampler s;
  std::vector<const LegModel*> legs{&test::reference_hexapod().leg(2)};
  const std::vector<RobotModel> robots = sample_robots();
  for (const RobotModel& robot : robots)
    for (const LegModel& leg : robot.legs()) legs.push_back(&leg);
  for (const LegModel* leg : legs) {
    for (int k = 0; k < 50; ++k) {
      const LegVector q = s.q(*leg), qd = s.qd(leg->joint_count());
      const LegJacobianAt at(*leg, q);
      EXPECT_EQ(Eigen::MatrixXd(at.jacobian()), Eigen::MatrixXd(leg_jacobian(*leg, q)))
          << leg->name;
      EXPECT_EQ(Eigen::MatrixXd(at.derivative(qd)), Eigen::MatrixXd(leg_jacobian_dot(*leg, q, qd)))
          << leg->name;
    }
  }
}

// The Jacobian at a solve's end, from what the solve kept (a chain's frames, a chapter leg's
// sines and cosines), equals the one computed afresh from the solved posture, to the bit:
// over a walk that now and then asks beyond reach and beyond the joint limits.
TEST(ChainKernels, TheJacobianAtASolveEqualsTheOneAtItsPosture) {
  Sampler s;
  std::vector<const LegModel*> legs{&test::reference_hexapod().leg(0),
                                    &test::reference_hexapod().leg(3)};
  const std::vector<RobotModel> robots = sample_robots();
  for (const RobotModel& robot : robots) legs.push_back(&robot.leg(0));
  for (const LegModel* leg : legs) {
    IkWarmStart warm{leg->stance, {}};
    Eigen::Vector3d target = leg_forward_kinematics(*leg, leg->stance);
    int kept = 0;
    for (int k = 0; k < 400; ++k) {
      target += 2e-3 * Eigen::Vector3d(s.rate(s.rng), s.rate(s.rng), s.rate(s.rng)) / 6;
      const Eigen::Vector3d asked = k % 40 == 39 ? Eigen::Vector3d(10 * target) : target;
      const IkResult ik = leg_inverse_kinematics(*leg, asked, warm);
      const LegVector qd = s.qd(leg->joint_count());
      const LegJacobianAt from_solve(*leg, warm), afresh(*leg, ik.q);
      ASSERT_EQ(Eigen::MatrixXd(from_solve.jacobian()), Eigen::MatrixXd(afresh.jacobian()))
          << leg->name << " step " << k;
      ASSERT_EQ(Eigen::MatrixXd(from_solve.derivative(qd)), Eigen::MatrixXd(afresh.derivative(qd)))
          << leg->name << " step " << k;
      if (leg->yaw_pitch_pitch) {
        // Kept where the coxa and femur angles are the closed form's own, not a limit's.
        const bool has = warm.chapter_trig.has_value();
        if (ik.status == IkStatus::Ok) {
          EXPECT_TRUE(has) << leg->name << " step " << k;
        }
        if (ik.status == IkStatus::JointLimit) {
          EXPECT_EQ(has, ik.joint == 2) << leg->name << " step " << k;
        }
        kept += has;
      }
      if (!ik.ok()) target = leg_forward_kinematics(*leg, warm.q);  // back within reach
    }
    if (leg->yaw_pitch_pitch) {
      EXPECT_GT(kept, 300) << leg->name;
    }
  }
}

// A walk's IK: each solve from the last solution and the frames kept there (IkWarmStart)
// gives the same postures and statuses as the plain solve from that posture, and keeps the
// frames of the posture it returns, to the bit (those of a failed solve too).
TEST(ChainKernels, IkFromAWarmStartEqualsThePlainSolve) {
  Sampler s;
  for (const RobotModel& robot : sample_robots()) {
    for (const LegModel& leg : robot.legs()) {
      IkWarmStart warm{leg.stance, {}};
      Eigen::Vector3d target = leg_forward_kinematics(leg, leg.stance);
      for (int k = 0; k < 300; ++k) {
        // Small steps as a walk takes them, and now and then a jump out of reach.
        target += 1e-3 * Eigen::Vector3d(s.rate(s.rng), s.rate(s.rng), s.rate(s.rng)) / 6;
        const Eigen::Vector3d asked = k % 50 == 49 ? Eigen::Vector3d(10 * target) : target;
        const IkResult plain = leg_inverse_kinematics(leg, asked, warm.q);
        const IkResult warm_started = leg_inverse_kinematics(leg, asked, warm);
        ASSERT_EQ(warm_started.q, plain.q) << leg.name << " step " << k;
        ASSERT_EQ(warm_started.status, plain.status) << leg.name << " step " << k;
        ASSERT_EQ(warm.q, plain.q) << leg.name << " step " << k;
        const LegFrames expected = chain::frames(leg, plain.q);
        ASSERT_EQ(warm.frames.count, leg.joint_count());
        for (int i = 0; i < warm.frames.count; ++i) {
          ASSERT_EQ(warm.frames.joint_position[i], expected.joint_position[i]) << leg.name;
          ASSERT_EQ(warm.frames.link_rotation[i], expected.link_rotation[i]) << leg.name;
        }
        ASSERT_EQ(warm.frames.foot, expected.foot) << leg.name;
        if (!plain.ok()) target = leg_forward_kinematics(leg, warm.q);  // back within reach
      }
    }
  }
  const LegModel& chapter_leg = test::reference_hexapod().leg(0);
  IkWarmStart warm{chapter_leg.stance, {}};
  warm.frames.count = 3;
  const IkResult ik = leg_inverse_kinematics(
      chapter_leg, leg_forward_kinematics(chapter_leg, chapter_leg.stance), warm);
  EXPECT_EQ(warm.q, ik.q);
  EXPECT_EQ(warm.frames.count, 0) << "a chapter leg's closed form keeps no frames";
}

// A leg of the parallel-pair shape with nothing lined up: the hip tilted and set off, the
// thigh's origin rotated about a slanted axis, the knee's axis given against the thigh's in a
// frame rotated again, links leaving the plane; every joint free over a full turn.
LegModel slanted_parallel_pair_leg() {
  LegModel leg = test::reference_hexapod().leg(0);
  leg.yaw_pitch_pitch.reset();
  const auto turn = [](double angle, const Eigen::Vector3d& axis) {
    return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
  };
  JointModel& hip = leg.joints[0];
  JointModel& thigh = leg.joints[1];
  JointModel& knee = leg.joints[2];
  hip.origin = {0.01, -0.02, 0.03};
  hip.origin_rotation = turn(0.3, {1, 2, 0});
  hip.axis = Eigen::Vector3d(0.2, 0.1, 1).normalized();
  thigh.origin = {0.06, 0.015, -0.01};
  thigh.origin_rotation = turn(0.7, {0.3, -1, 0.5});
  thigh.axis = Eigen::Vector3d(0.1, -1, 0.2).normalized();
  knee.origin = {0.12, 0.02, 0.01};
  knee.origin_rotation = turn(-0.4, {1, 1, 1});
  knee.axis = -(knee.origin_rotation.transpose() * thigh.axis);  // against the thigh's
  leg.foot = {0.15, -0.01, 0.02};
  for (JointModel& j : leg.joints) {
    j.lower = -M_PI;
    j.upper = M_PI;
  }
  leg.stance = LegVector::Zero(3);
  leg.parallel_pair = parallel_pair_topology(leg);
  return leg;
}

// The legs the closed form solves: every three-joint sample leg, the chapter's leg taken as
// a chain, and the slanted one.
std::vector<LegModel> parallel_pair_legs() {
  std::vector<LegModel> legs;
  for (const RobotModel& robot : sample_robots()) {
    for (const LegModel& leg : robot.legs()) {
      if (leg.joint_count() == 3) legs.push_back(leg);
    }
  }
  LegModel chapter_leg = test::reference_hexapod().leg(0);
  chapter_leg.yaw_pitch_pitch.reset();
  legs.push_back(chapter_leg);
  legs.push_back(slanted_parallel_pair_leg());
  return legs;
}

TEST(ChainKernels, ParallelPairShapeIsFoundWhereTheThighAndKneeAxesAreParallel) {
  for (const LegModel& leg : parallel_pair_legs()) {
    EXPECT_TRUE(leg.parallel_pair.has_value()) << leg.name;
  }
  EXPECT_EQ(slanted_parallel_pair_leg().parallel_pair->knee_sign, -1);
  LegModel tilted = slanted_parallel_pair_leg();
  tilted.joints[2].axis =
      (tilted.joints[2].axis + Eigen::Vector3d(1e-3, 0, 0)).normalized();  // a mrad off
  EXPECT_FALSE(parallel_pair_topology(tilted).has_value());
  LegModel flat = test::reference_hexapod().leg(0);
  flat.joints[0].axis = -Eigen::Vector3d::UnitY();  // the hip about the thigh's own axis
  EXPECT_FALSE(parallel_pair_topology(flat).has_value());
  for (const RobotModel& robot : sample_robots()) {
    for (const LegModel& leg : robot.legs()) {
      if (leg.joint_count() != 3) {
        EXPECT_FALSE(leg.parallel_pair.has_value()) << leg.name;
      }
    }
  }
}

// Every posture within the limits is recovered from its own foot (seeded there): the foot on
// the target to rounding, the posture to the precision the law of cosines leaves near a
// straight knee.
TEST(ChainKernels, ParallelPairClosedFormRecoversEveryPostureFromItsFoot) {
  Sampler s;
  for (const LegModel& leg : parallel_pair_legs()) {
    double worst_foot = 0, worst_q = 0;
    for (int k = 0; k < 2000; ++k) {
      const LegVector q = s.q(leg);
      const Eigen::Vector3d target = chain::forward_kinematics(leg, q);
      const std::optional<LegVector> solved =
          chain::parallel_pair_inverse_kinematics(leg, target, q);
      ASSERT_TRUE(solved.has_value()) << leg.name << " q " << q.transpose();
      worst_foot = std::max(worst_foot, (chain::forward_kinematics(leg, *solved) - target).norm());
      worst_q = std::max(worst_q, max_abs(*solved - q));
    }
    // An order below the iterative solve's own tolerance (1e-12 m); measured 1.8e-14 at worst.
    EXPECT_LT(worst_foot, 1e-13) << leg.name << ", m";
    EXPECT_LT(worst_q, 1e-6) << leg.name << ", rad";
  }
}

// A walk's solves, warm-started as the planner runs them: the closed form gives the postures
// and statuses of the iterative solve (the same leg without its parallel pair) from the same
// last solution, through small steps and jumps out of reach.
TEST(ChainKernels, ParallelPairClosedFormEqualsTheIterativeSolveOverAWalk) {
  Sampler s;
  for (const LegModel& leg : parallel_pair_legs()) {
    LegModel iterative = leg;
    iterative.parallel_pair.reset();
    IkWarmStart closed{leg.stance, {}}, plain{leg.stance, {}};
    Eigen::Vector3d target = chain::forward_kinematics(leg, leg.stance);
    double worst = 0;
    for (int k = 0; k < 500; ++k) {
      target += 2e-3 * Eigen::Vector3d(s.rate(s.rng), s.rate(s.rng), s.rate(s.rng)) / 6;
      const Eigen::Vector3d asked = k % 50 == 49 ? Eigen::Vector3d(10 * target) : target;
      const IkResult a = chain::inverse_kinematics(leg, asked, closed);
      const IkResult b = chain::inverse_kinematics(iterative, asked, plain);
      ASSERT_EQ(a.status, b.status) << leg.name << " step " << k;
      worst = std::max(worst, max_abs(a.q - b.q));
      // Equal seeds from here: a difference does not carry on.
      plain = closed;
      if (!a.ok()) {
        // Back to the stance: an out-of-reach answer is the leg stretched straight, where the
        // two knee bends are equally near and either solve may take either.
        target = chain::forward_kinematics(leg, leg.stance);
        closed = plain = {leg.stance, {}};
      }
    }
    // The iterative solve stops within 1e-12 m of the target; its posture is that close.
    EXPECT_LT(worst, 1e-9) << leg.name << ", rad";
  }
}

// Targets the leg reaches only with a joint beyond its limit: where the closed form finds no
// posture within the limits it says the target is ruled out, and the solve then skips its
// restarts (none could converge), with the same answer as the iterative solve that makes
// them, to the bit; where it finds one, it is within the limits and on the target.
TEST(ChainKernels, ParallelPairRulesOutWhatOnlyABrokenLimitReaches) {
  Sampler s;
  int ruled_out_count = 0, found_count = 0;
  for (const RobotModel& robot : sample_robots()) {
    for (const LegModel& leg : robot.legs()) {
      if (!leg.parallel_pair) continue;
      LegModel iterative = leg;
      iterative.parallel_pair.reset();
      for (int k = 0; k < 200; ++k) {
        LegVector q = s.q(leg);
        const int broken = k % 3;  // the joint set beyond its limit
        const JointModel& joint = leg.joints[static_cast<std::size_t>(broken)];
        if (!std::isfinite(joint.upper) || !std::isfinite(joint.lower)) continue;
        q[broken] = k % 2 ? joint.upper + 0.05 + 0.3 * s.unit(s.rng)
                          : joint.lower - 0.05 - 0.3 * s.unit(s.rng);
        const Eigen::Vector3d target = chain::forward_kinematics(leg, q);
        bool ruled_out = false;
        const LegVector seed = s.q(leg);
        const std::optional<LegVector> closed =
            chain::parallel_pair_inverse_kinematics(leg, target, seed, &ruled_out);
        if (closed) {
          ++found_count;
          EXPECT_FALSE(ruled_out);
          EXPECT_LT((chain::forward_kinematics(leg, *closed) - target).norm(), 1e-12);
          for (int j = 0; j < 3; ++j) {
            EXPECT_GE((*closed)[j], leg.joints[static_cast<std::size_t>(j)].lower);
            EXPECT_LE((*closed)[j], leg.joints[static_cast<std::size_t>(j)].upper);
          }
          continue;
        }
        EXPECT_TRUE(ruled_out) << leg.name << " q " << q.transpose();
        ++ruled_out_count;
        IkWarmStart a{seed, {}}, b{seed, {}};
        const IkResult with_closed_form = chain::inverse_kinematics(leg, target, a);
        const IkResult with_restarts = chain::inverse_kinematics(iterative, target, b);
        ASSERT_EQ(with_closed_form.status, with_restarts.status) << leg.name << " case " << k;
        ASSERT_EQ(with_closed_form.q, with_restarts.q) << leg.name << " case " << k;
        EXPECT_NE(with_closed_form.status, IkStatus::Ok) << leg.name << " case " << k;
      }
    }
  }
  EXPECT_GT(ruled_out_count, 100);
  EXPECT_GT(found_count, 10);
}

TEST(ChainKernels, DoNotAllocate) {
  const RobotModel robot = load_robot_file(test::source_path("configs/robots/quadruped.urdf"));
  const LegModel& leg = robot.leg(0);
  const LegVector q = leg.stance, qd = LegVector::Constant(3, 0.3), qdd = LegVector::Constant(3, 1);
  const Eigen::Vector3d f(0, 0, 30),
      target = leg_forward_kinematics(leg, q) + Eigen::Vector3d(0.01, 0, 0.01);
  volatile double sink = 0;
  IkWarmStart warm{q, {}};
  const long before = test::allocation_count();
  for (int i = 0; i < 10; ++i) {
    sink = sink + leg_forward_kinematics(leg, q).sum() + leg_jacobian(leg, q).sum() +
           leg_jacobian_dot(leg, q, qd).sum() + mass_matrix(leg, q).sum() +
           coriolis_torque(leg, q, qd).sum() + gravity_torque(leg, q, kGravity).sum() +
           inverse_dynamics(leg, q, qd, qdd, kGravity, f).sum() +
           LegJacobianAt(leg, q).derivative(qd).sum() +
           leg_inverse_kinematics(leg, target, q).q.sum() +
           leg_inverse_kinematics(leg, target, warm).q.sum() +
           joint_rates_for(leg_jacobian(leg, q), Eigen::Vector3d(0.1, 0, 0)).sum();
  }
  EXPECT_EQ(test::allocation_count() - before, 0);
}

}  // namespace
}  // namespace gaitlab
