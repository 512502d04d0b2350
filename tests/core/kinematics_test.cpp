// Kinematics against independent oracles: the chapter's numbers, FK of IK, finite differences.
#include "gaitlab/robot/kinematics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "test_util.hpp"

namespace gaitlab {
namespace {

const LegModel& leg0() {
  return test::reference_hexapod().leg(0);
}

TEST(Kinematics, NominalStanceMatchesModelMd) {
  // The chapter's model: theta_f = 0.3, theta_t = -1.7 puts the foot 0.147 m out, 0.095 m below.
  const Eigen::Vector3d foot = leg_forward_kinematics(leg0(), Eigen::Vector3d(0.0, 0.3, -1.7));
  EXPECT_NEAR(foot.x(), 0.147, 5e-4);
  EXPECT_NEAR(foot.y(), 0.0, 1e-15);
  EXPECT_NEAR(foot.z(), -0.095, 5e-4);
}

TEST(Kinematics, ForwardKinematicsAgreesWithChainedFrames) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-3, 3);
  for (int i = 0; i < 1000; ++i) {
    const Eigen::Vector3d q(u(rng), u(rng), u(rng));
    EXPECT_LT((leg_forward_kinematics(leg0(), q) - leg_frames(leg0(), q).foot).norm(), 1e-15);
  }
}

// The centre of mass an analyser gets from the step's shared frames is the one computed from
// the joint angles, to the bit, and the mass-weighted mean of every link's centre taken on
// the chain's frames (the general path, not the chapter's closed forms).
TEST(Kinematics, CentreOfMassFromSharedFramesIsTheOneFromTheAngles) {
  const RobotModel& robot = test::reference_hexapod();
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<LegFrames> frames;
  for (int k = 0; k < 200; ++k) {
    Eigen::VectorXd q(static_cast<Eigen::Index>(robot.joint_count()));
    for (Eigen::Index j = 0; j < q.size(); ++j) q[j] = u(rng);
    const Eigen::Vector3d position(u(rng), u(rng), 0.2 + 0.1 * u(rng));
    const Eigen::Matrix3d rotation = rpy_to_matrix(0.3 * u(rng), 0.3 * u(rng), 3 * u(rng));
    robot_leg_frames(robot, q, frames);
    ASSERT_EQ(frames.size(), robot.leg_count());
    const Eigen::Vector3d shared = robot_centre_of_mass(robot, position, rotation, frames);
    EXPECT_EQ(shared, robot_centre_of_mass(robot, position, rotation, q));
    Eigen::Vector3d weighted = robot.body().inertial.mass * robot.body().inertial.com;
    for (std::size_t l = 0; l < robot.leg_count(); ++l) {
      const LegModel& leg = robot.leg(l);
      const LegFrames f = chain::frames(leg, q.segment(leg.first_joint, leg.joint_count()));
      for (int i = 0; i < f.count; ++i) {
        weighted +=
            leg.joints[static_cast<std::size_t>(i)].link.mass * leg_to_body(leg, f.link_com[i]);
      }
    }
    const Eigen::Vector3d oracle = position + rotation * (weighted / robot.total_mass());
    EXPECT_LT((shared - oracle).norm(), 1e-12);
  }
}

TEST(Kinematics, InverseOfForwardOverRandomReachablePostures) {
  const LegModel& leg = leg0();
  std::mt19937_64 rng(42);
  // Joint limits, with the tibia kept 2 degrees from straight: at theta_t = 0 the leg is
  // fully stretched, the IK's square root has zero slope-conditioning and any method loses
  // half the digits there (an error ~ sqrt(eps) instead of eps).
  const double margin = 2.0 * std::numbers::pi / 180.0;
  std::uniform_real_distribution<double> coxa(leg.joints[0].lower, leg.joints[0].upper);
  std::uniform_real_distribution<double> femur(leg.joints[1].lower, leg.joints[1].upper);
  std::uniform_real_distribution<double> tibia(leg.joints[2].lower, leg.joints[2].upper - margin);
  int checked = 0;
  double worst = 0;
  while (checked < 10000) {
    const Eigen::Vector3d q(coxa(rng), femur(rng), tibia(rng));
    const Eigen::Vector3d foot = leg_forward_kinematics(leg, q);
    // Postures with the foot behind the coxa axis (radius <= 0) are not reachable by the
    // knee-up branch with this coxa angle; skip them as the chapter defines reachability.
    if (leg.yaw_pitch_pitch->coxa + leg.yaw_pitch_pitch->femur * std::cos(q[1]) +
            leg.yaw_pitch_pitch->tibia * std::cos(q[1] + q[2]) <=
        1e-3) {
      continue;
    }
    const IkResult ik = leg_inverse_kinematics(leg, foot);
    ASSERT_TRUE(ik.ok()) << "q = " << q.transpose() << ": " << to_string(ik.status);
    worst = std::max(worst, (Eigen::Vector3d(ik.q) - q).cwiseAbs().maxCoeff());
    ++checked;
  }
  EXPECT_LT(worst, 1e-9) << "worst joint error over " << checked << " postures";
}

TEST(Kinematics, UnreachableTargetsAreReportedNeverNaN) {
  const LegModel& leg = leg0();
  const Eigen::Vector3d targets[] = {
      {1.0, 0.0, 0.0},     // far beyond femur + tibia
      {0.05, 0.0, 0.0},    // at the femur joint: closer than |lf - lt|
      {0.0, 0.0, -0.1},    // on the coxa axis
      {0.0, 0.2, -0.05},   // coxa 90 degrees: beyond its 60 degree limit
      {0.07, 0.0, 0.195},  // steeply above the coxa: femur beyond +90 degrees
      {std::nan(""), 0.0, 0.0},
  };
  const IkStatus expected[] = {IkStatus::OutOfReach, IkStatus::OutOfReach, IkStatus::OnCoxaAxis,
                               IkStatus::JointLimit, IkStatus::JointLimit, IkStatus::NotFinite};
  for (std::size_t i = 0; i < std::size(targets); ++i) {
    const IkResult ik = leg_inverse_kinematics(leg, targets[i]);
    EXPECT_EQ(ik.status, expected[i]) << "target " << i << ": " << to_string(ik.status);
    EXPECT_TRUE(ik.q.allFinite()) << "target " << i;
    for (int j = 0; j < 3; ++j) {
      EXPECT_GE(ik.q[j], leg.joints[j].lower);
      EXPECT_LE(ik.q[j], leg.joints[j].upper);
    }
  }
  EXPECT_EQ(leg_inverse_kinematics(leg, targets[3]).joint, 0);
  EXPECT_EQ(leg_inverse_kinematics(leg, targets[4]).joint, 1);
}

TEST(Kinematics, JacobianMatchesFiniteDifferences) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-2, 2);
  const double h = 1e-6;
  for (int n = 0; n < 200; ++n) {
    const Eigen::Vector3d q(u(rng), u(rng), u(rng));
    Eigen::Matrix3d fd;
    for (int j = 0; j < 3; ++j) {
      Eigen::Vector3d dq = Eigen::Vector3d::Zero();
      dq[j] = h;
      fd.col(j) =
          (leg_forward_kinematics(leg0(), q + dq) - leg_forward_kinematics(leg0(), q - dq)) /
          (2 * h);
    }
    // Central differences: truncation ~ h^2 * |x'''| ~ 1e-13, rounding ~ eps / h ~ 1e-10.
    EXPECT_LT((leg_jacobian(leg0(), q) - fd).cwiseAbs().maxCoeff(), 1e-9);
  }
}

TEST(Kinematics, JacobianDotMatchesFiniteDifferencesAlongTheMotion) {
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> u(-2, 2);
  const double h = 1e-6;
  for (int n = 0; n < 200; ++n) {
    const Eigen::Vector3d q(u(rng), u(rng), u(rng));
    const Eigen::Vector3d qd(u(rng), u(rng), u(rng));
    const Eigen::Matrix3d fd =
        (leg_jacobian(leg0(), q + h * qd) - leg_jacobian(leg0(), q - h * qd)) / (2 * h);
    EXPECT_LT((leg_jacobian_dot(leg0(), q, qd) - fd).cwiseAbs().maxCoeff(), 1e-8);
  }
}

TEST(Kinematics, RollPitchYawRoundTripAndConvention) {
  // R = Rz(yaw) Ry(pitch) Rx(roll): a pure yaw turns x into y.
  const Eigen::Matrix3d yaw = rpy_to_matrix(0, 0, std::numbers::pi / 2);
  EXPECT_LT((yaw * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm(), 1e-15);
  // Positive pitch about y tips the nose (x) down.
  EXPECT_LT(rpy_to_matrix(0, 0.3, 0)(2, 0), 0.0);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> a(-3, 3), p(-1.5, 1.5);
  for (int i = 0; i < 1000; ++i) {
    const Eigen::Vector3d rpy(a(rng), p(rng), a(rng));
    const Eigen::Vector3d back = matrix_to_rpy(rpy_to_matrix(rpy.x(), rpy.y(), rpy.z()));
    EXPECT_LT((back - rpy).norm(), 1e-12);
  }
}

TEST(Kinematics, LegMountsPlaceFeetAroundTheBody) {
  const RobotModel& robot = test::reference_hexapod();
  for (const LegModel& leg : robot.legs()) {
    const Eigen::Vector3d foot = leg_to_body(leg, leg_forward_kinematics(leg, leg.stance));
    // The foot lies on the leg's neutral direction (the leg frame's x), outside the mount.
    const Eigen::Vector3d out = foot - leg.mount;
    const Eigen::Vector3d neutral = leg.mount_rotation.col(0);
    EXPECT_NEAR(std::atan2(out.y(), out.x()), std::atan2(neutral.y(), neutral.x()), 1e-12)
        << leg.name;
    EXPECT_LT((body_to_leg(leg, foot) - leg_forward_kinematics(leg, leg.stance)).norm(), 1e-15);
  }
}

}  // namespace
}  // namespace gaitlab
