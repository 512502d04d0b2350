#include "gaitlab/robot/kinematics.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>

namespace gaitlab {
namespace {

Eigen::Matrix3d rot_z(double a) {
  return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

// Link frame rotation for a pitch `a` of the leg plane at coxa angle `coxa`:
// Rz(coxa) * Ry(-a), so that the link's x axis rises with positive `a`.
Eigen::Matrix3d rot_leg_plane(double coxa, double a) {
  return rot_z(coxa) * Eigen::AngleAxisd(-a, Eigen::Vector3d::UnitY()).toRotationMatrix();
}

double wrap_angle(double a) {
  while (a > std::numbers::pi) a -= 2 * std::numbers::pi;
  while (a <= -std::numbers::pi) a += 2 * std::numbers::pi;
  return a;
}

// Clamps q into the joint limits; returns the first joint that was outside, or -1.
int clamp_to_limits(const LegModel& leg, Eigen::Vector3d& q) {
  int first = -1;
  for (int j = 0; j < 3; ++j) {
    const double clamped = std::clamp(q[j], leg.joints[j].lower, leg.joints[j].upper);
    if (clamped != q[j] && first < 0) first = j;
    q[j] = clamped;
  }
  return first;
}

}  // namespace

Eigen::Matrix3d rpy_to_matrix(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Eigen::Vector3d matrix_to_rpy(const Eigen::Matrix3d& r) {
  const double pitch = std::asin(std::clamp(-r(2, 0), -1.0, 1.0));
  const double roll = std::atan2(r(2, 1), r(2, 2));
  const double yaw = std::atan2(r(1, 0), r(0, 0));
  return {roll, pitch, yaw};
}

Eigen::Vector3d leg_forward_kinematics(const LegModel& leg, const Eigen::Vector3d& q) {
  const double lc = leg.links[kCoxa].length;
  const double lf = leg.links[kFemur].length;
  const double lt = leg.links[kTibia].length;
  const double r = lc + lf * std::cos(q[1]) + lt * std::cos(q[1] + q[2]);
  return {std::cos(q[0]) * r, std::sin(q[0]) * r, lf * std::sin(q[1]) + lt * std::sin(q[1] + q[2])};
}

Eigen::Matrix3d leg_rotation(const LegModel& leg) {
  return rot_z(leg.mount_yaw);
}

Eigen::Vector3d leg_to_body(const LegModel& leg, const Eigen::Vector3d& p_leg) {
  return leg.mount + leg_rotation(leg) * p_leg;
}

Eigen::Vector3d body_to_leg(const LegModel& leg, const Eigen::Vector3d& p_body) {
  return leg_rotation(leg).transpose() * (p_body - leg.mount);
}

IkResult leg_inverse_kinematics(const LegModel& leg, const Eigen::Vector3d& foot) {
  const double lc = leg.links[kCoxa].length;
  const double lf = leg.links[kFemur].length;
  const double lt = leg.links[kTibia].length;
  IkResult result;

  if (!foot.allFinite()) {
    result.status = IkStatus::NotFinite;
    clamp_to_limits(leg, result.q);
    return result;
  }
  const double radial = std::hypot(foot.x(), foot.y());
  // Below this the coxa angle is numerically meaningless (m; far below any link length).
  constexpr double kAxisTolerance = 1e-9;
  if (radial < kAxisTolerance) {
    result.status = IkStatus::OnCoxaAxis;
    result.q = Eigen::Vector3d::Zero();
    clamp_to_limits(leg, result.q);
    return result;
  }
  const double coxa = std::atan2(foot.y(), foot.x());  // eq. 12
  double a = foot.x() * std::cos(coxa) + foot.y() * std::sin(coxa) - lc;
  double z = foot.z();

  // Reachable iff |lf - lt| <= distance <= lf + lt; otherwise aim at the nearest point.
  const double distance = std::hypot(a, z);
  const double reach_min = std::abs(lf - lt);
  const double reach_max = lf + lt;
  if (distance > reach_max || distance < reach_min || distance == 0.0) {
    result.status = IkStatus::OutOfReach;
    const double target = std::clamp(distance, reach_min, reach_max);
    if (distance > 0.0) {
      a *= target / distance;
      z *= target / distance;
    } else {
      a = target;
    }
  }

  const double g = (a * a + lf * lf + z * z - lt * lt) / (2 * lf);
  // A reachable target gives a non-negative radicand up to rounding.
  const double root = std::sqrt(std::max(0.0, a * a + z * z - g * g));
  const double femur = wrap_angle(std::atan2(z, a) + std::atan2(root, g));  // eq. 20
  const double tibia = std::atan2(z * std::cos(femur) - a * std::sin(femur),
                                  a * std::cos(femur) - lf + z * std::sin(femur));  // eq. 22
  result.q = {coxa, femur, tibia};

  const int violated = clamp_to_limits(leg, result.q);
  if (violated >= 0 && result.status == IkStatus::Ok) {
    result.status = IkStatus::JointLimit;
    result.joint = violated;
  }
  return result;
}

const char* to_string(IkStatus status) {
  switch (status) {
    case IkStatus::Ok: return "ok";
    case IkStatus::NotFinite: return "target is not finite";
    case IkStatus::OnCoxaAxis: return "target on the coxa axis";
    case IkStatus::OutOfReach: return "target out of reach";
    case IkStatus::JointLimit: return "joint limit";
  }
  return "unknown";
}

Eigen::Matrix3d leg_jacobian(const LegModel& leg, const Eigen::Vector3d& q) {
  const double lc = leg.links[kCoxa].length;
  const double lf = leg.links[kFemur].length;
  const double lt = leg.links[kTibia].length;
  const double sc = std::sin(q[0]), cc = std::cos(q[0]);
  const double s12 = std::sin(q[1] + q[2]), c12 = std::cos(q[1] + q[2]);
  const double r = lc + lf * std::cos(q[1]) + lt * c12;
  const double s = lf * std::sin(q[1]) + lt * s12;
  Eigen::Matrix3d j;
  j << -sc * r, -cc * s, -cc * lt * s12,  //
      cc * r, -sc * s, -sc * lt * s12,    //
      0.0, lf * std::cos(q[1]) + lt * c12, lt * c12;
  return j;
}

Eigen::Matrix3d leg_jacobian_dot(const LegModel& leg, const Eigen::Vector3d& q,
                                 const Eigen::Vector3d& qd) {
  const double lc = leg.links[kCoxa].length;
  const double lf = leg.links[kFemur].length;
  const double lt = leg.links[kTibia].length;
  const double sc = std::sin(q[0]), cc = std::cos(q[0]);
  const double sf = std::sin(q[1]), cf = std::cos(q[1]);
  const double u = lt * std::sin(q[1] + q[2]);  // tibia's rise
  const double w = lt * std::cos(q[1] + q[2]);  // tibia's reach
  const double r = lc + lf * cf + w;
  const double s = lf * sf + u;
  const double c = lf * cf + w;
  const double rate12 = qd[1] + qd[2];
  // Time derivatives of the entries' building blocks.
  const double r_dot = -s * qd[1] - u * qd[2];
  const double s_dot = c * qd[1] + w * qd[2];
  const double u_dot = w * rate12;
  const double w_dot = -u * rate12;
  Eigen::Matrix3d jd;
  jd << -cc * qd[0] * r - sc * r_dot, sc * qd[0] * s - cc * s_dot, sc * qd[0] * u - cc * u_dot,
      -sc * qd[0] * r + cc * r_dot, -cc * qd[0] * s - sc * s_dot, -cc * qd[0] * u - sc * u_dot, 0.0,
      r_dot, w_dot;
  return jd;
}

LegFrames leg_frames(const LegModel& leg, const Eigen::Vector3d& q) {
  LegFrames f;
  f.link_rotation[kCoxa] = rot_z(q[0]);
  f.link_rotation[kFemur] = rot_leg_plane(q[0], q[1]);
  f.link_rotation[kTibia] = rot_leg_plane(q[0], q[1] + q[2]);
  f.joint_position[kCoxa] = Eigen::Vector3d::Zero();
  f.joint_axis[kCoxa] = Eigen::Vector3d::UnitZ();
  // Positive femur and tibia rotation lifts the distal link: about -y of the coxa frame.
  const Eigen::Vector3d pitch_axis = f.link_rotation[kCoxa] * -Eigen::Vector3d::UnitY();
  f.joint_axis[kFemur] = pitch_axis;
  f.joint_axis[kTibia] = pitch_axis;
  f.joint_position[kFemur] =
      f.link_rotation[kCoxa] * Eigen::Vector3d(leg.links[kCoxa].length, 0, 0);
  f.joint_position[kTibia] =
      f.joint_position[kFemur] +
      f.link_rotation[kFemur] * Eigen::Vector3d(leg.links[kFemur].length, 0, 0);
  f.foot = f.joint_position[kTibia] +
           f.link_rotation[kTibia] * Eigen::Vector3d(leg.links[kTibia].length, 0, 0);
  for (int i = 0; i < 3; ++i) {
    f.link_com[i] = f.joint_position[i] + f.link_rotation[i] * leg.links[i].com;
  }
  return f;
}

Eigen::Vector3d robot_centre_of_mass(const RobotModel& robot, const Eigen::Vector3d& body_position,
                                     const Eigen::Matrix3d& body_to_world,
                                     const Eigen::VectorXd& q) {
  Eigen::Vector3d weighted = robot.body().mass * robot.body().com;  // body frame
  for (std::size_t leg = 0; leg < robot.leg_count(); ++leg) {
    const LegModel& model = robot.leg(leg);
    const LegFrames frames = leg_frames(model, q.segment<3>(static_cast<Eigen::Index>(3 * leg)));
    for (int i = 0; i < 3; ++i) {
      weighted += model.links[i].mass * leg_to_body(model, frames.link_com[i]);
    }
  }
  return body_position + body_to_world * (weighted / robot.total_mass());
}

}  // namespace gaitlab
