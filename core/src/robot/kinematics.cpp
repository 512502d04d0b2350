#include "gaitlab/robot/kinematics.hpp"

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>

namespace gaitlab {
namespace {

double wrap_angle(double a) {
  while (a > std::numbers::pi) a -= 2 * std::numbers::pi;
  while (a <= -std::numbers::pi) a += 2 * std::numbers::pi;
  return a;
}

// Clamps q into the joint limits; returns the first joint that was outside, or -1.
int clamp_to_limits(const LegModel& leg, LegVector& q) {
  int first = -1;
  for (int j = 0; j < leg.joint_count(); ++j) {
    const double clamped = std::clamp(q[j], leg.joints[j].lower, leg.joints[j].upper);
    if (clamped != q[j] && first < 0) first = j;
    q[j] = clamped;
  }
  return first;
}

Eigen::Vector3d head3(const LegVector& v) {
  return v.head<3>();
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

Eigen::Vector3d leg_to_body(const LegModel& leg, const Eigen::Vector3d& p_leg) {
  return leg.mount + leg.mount_rotation * p_leg;
}

Eigen::Vector3d body_to_leg(const LegModel& leg, const Eigen::Vector3d& p_body) {
  return leg.mount_rotation.transpose() * (p_body - leg.mount);
}

const char* to_string(IkStatus status) {
  switch (status) {
    case IkStatus::Ok: return "ok";
    case IkStatus::NotFinite: return "target is not finite";
    case IkStatus::OnCoxaAxis: return "target on the coxa axis";
    case IkStatus::OutOfReach: return "target out of reach";
    case IkStatus::JointLimit: return "joint limit";
    case IkStatus::NotConverged: return "inverse kinematics did not converge";
  }
  return "unknown";
}

// ---- the chapter's analytic kernels ----------------------------------------------------

namespace yaw_pitch_pitch {

Eigen::Vector3d forward_kinematics(const LegModel& leg, const Eigen::Vector3d& q) {
  const double lc = leg.yaw_pitch_pitch->coxa, lf = leg.yaw_pitch_pitch->femur,
               lt = leg.yaw_pitch_pitch->tibia;
  const double r = lc + lf * std::cos(q[1]) + lt * std::cos(q[1] + q[2]);
  return {std::cos(q[0]) * r, std::sin(q[0]) * r, lf * std::sin(q[1]) + lt * std::sin(q[1] + q[2])};
}

namespace {
// The closed form, and where `trig` is given the sines and cosines of the coxa and femur
// angles it found (none where a limit moved them, or there are no angles).
IkResult solve(const LegModel& leg, const Eigen::Vector3d& foot,
               std::optional<std::array<double, 4>>* trig) {
  const double lc = leg.yaw_pitch_pitch->coxa, lf = leg.yaw_pitch_pitch->femur,
               lt = leg.yaw_pitch_pitch->tibia;
  if (trig != nullptr) trig->reset();
  IkResult result;
  result.q = LegVector::Zero(3);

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
    clamp_to_limits(leg, result.q);
    return result;
  }
  const double coxa = std::atan2(foot.y(), foot.x());  // eq. 12
  const double cc = std::cos(coxa), sc = std::sin(coxa);
  double a = foot.x() * cc + foot.y() * sc - lc;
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
  const double cf = std::cos(femur), sf = std::sin(femur);
  const double tibia = std::atan2(z * cf - a * sf, a * cf - lf + z * sf);  // eq. 22
  result.q << coxa, femur, tibia;

  const int violated = clamp_to_limits(leg, result.q);
  if (violated >= 0 && result.status == IkStatus::Ok) {
    result.status = IkStatus::JointLimit;
    result.joint = violated;
  }
  if (trig != nullptr && result.q[0] == coxa && result.q[1] == femur) {
    *trig = std::array<double, 4>{sc, cc, sf, cf};
  }
  return result;
}

}  // namespace

IkResult inverse_kinematics(const LegModel& leg, const Eigen::Vector3d& foot) {
  return solve(leg, foot, nullptr);
}

namespace {

// sin and cos of the coxa angle, the femur angle and their sum with the tibia's: all the
// Jacobian and its derivative need of q.
struct Trig {
  double sc, cc, sf, cf, s12, c12;
};
Trig trig_of(const Eigen::Vector3d& q) {
  return {std::sin(q[0]), std::cos(q[0]),        std::sin(q[1]),
          std::cos(q[1]), std::sin(q[1] + q[2]), std::cos(q[1] + q[2])};
}

Eigen::Matrix3d jacobian_at(const LegModel& leg, const Trig& t) {
  const double lc = leg.yaw_pitch_pitch->coxa, lf = leg.yaw_pitch_pitch->femur,
               lt = leg.yaw_pitch_pitch->tibia;
  const double sc = t.sc, cc = t.cc, s12 = t.s12, c12 = t.c12;
  const double r = lc + lf * t.cf + lt * c12;
  const double s = lf * t.sf + lt * s12;
  Eigen::Matrix3d j;
  j << -sc * r, -cc * s, -cc * lt * s12,  //
      cc * r, -sc * s, -sc * lt * s12,    //
      0.0, lf * t.cf + lt * c12, lt * c12;
  return j;
}

Eigen::Matrix3d jacobian_dot_at(const LegModel& leg, const Trig& t, const Eigen::Vector3d& qd) {
  const double lc = leg.yaw_pitch_pitch->coxa, lf = leg.yaw_pitch_pitch->femur,
               lt = leg.yaw_pitch_pitch->tibia;
  const double sc = t.sc, cc = t.cc, sf = t.sf, cf = t.cf;
  const double u = lt * t.s12;  // tibia's rise
  const double w = lt * t.c12;  // tibia's reach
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

}  // namespace

Eigen::Matrix3d jacobian(const LegModel& leg, const Eigen::Vector3d& q) {
  return jacobian_at(leg, trig_of(q));
}

Eigen::Matrix3d jacobian_dot(const LegModel& leg, const Eigen::Vector3d& q,
                             const Eigen::Vector3d& qd) {
  return jacobian_dot_at(leg, trig_of(q), qd);
}

// Three sines and cosines for the whole leg: the link frames are Rz(coxa) Ry(-a) for the
// femur's and the tibia's pitch a, written out.
LegFrames frames(const LegModel& leg, const Eigen::Vector3d& q) {
  const double lc = leg.yaw_pitch_pitch->coxa, lf = leg.yaw_pitch_pitch->femur,
               lt = leg.yaw_pitch_pitch->tibia;
  const double sc = std::sin(q[0]), cc = std::cos(q[0]);
  const double s1 = std::sin(q[1]), c1 = std::cos(q[1]);
  const double s12 = std::sin(q[1] + q[2]), c12 = std::cos(q[1] + q[2]);
  LegFrames f;
  f.count = 3;
  f.link_rotation[0] << cc, -sc, 0, sc, cc, 0, 0, 0, 1;
  f.link_rotation[1] << cc * c1, -sc, -cc * s1, sc * c1, cc, -sc * s1, s1, 0, c1;
  f.link_rotation[2] << cc * c12, -sc, -cc * s12, sc * c12, cc, -sc * s12, s12, 0, c12;
  f.joint_position[0].setZero();
  f.joint_axis[0] = Eigen::Vector3d::UnitZ();
  // Positive femur and tibia rotation lifts the distal link: about -y of the coxa frame.
  const Eigen::Vector3d pitch_axis(sc, -cc, 0);
  f.joint_axis[1] = pitch_axis;
  f.joint_axis[2] = pitch_axis;
  f.joint_position[1] = Eigen::Vector3d(cc * lc, sc * lc, 0);
  const double r2 = lc + lf * c1, r3 = r2 + lt * c12;
  f.joint_position[2] = Eigen::Vector3d(cc * r2, sc * r2, lf * s1);
  f.foot = Eigen::Vector3d(cc * r3, sc * r3, lf * s1 + lt * s12);
  for (int i = 0; i < 3; ++i) {
    f.link_com[i] = f.joint_position[i] + f.link_rotation[i] * leg.joints[i].link.com;
  }
  return f;
}

}  // namespace yaw_pitch_pitch

// ---- on frames computed once --------------------------------------------------------------

LegJacobian jacobian(const LegFrames& f) {
  LegJacobian j(3, f.count);
  for (int i = 0; i < f.count; ++i) j.col(i) = f.joint_axis[i].cross(f.foot - f.joint_position[i]);
  return j;
}

// d/dt of column i, z_i x (foot - p_i): the axis turns with the links proximal to it
// (z_i' = w_i x z_i, w_i the angular velocity of joint i's link), and the points move with
// the joints proximal to them.
LegJacobian jacobian_dot(const LegFrames& f, const LegVector& qd) {
  const int n = f.count;
  LegJacobian jd(3, n);
  Eigen::Vector3d foot_velocity = Eigen::Vector3d::Zero();
  for (int k = 0; k < n; ++k) {
    foot_velocity += f.joint_axis[k].cross(f.foot - f.joint_position[k]) * qd[k];
  }
  Eigen::Vector3d omega = Eigen::Vector3d::Zero();           // of the link carrying joint i
  Eigen::Vector3d point_velocity = Eigen::Vector3d::Zero();  // of joint i's point
  for (int i = 0; i < n; ++i) {
    if (i > 0) {
      point_velocity += omega.cross(f.joint_position[i] - f.joint_position[i - 1]);
    }
    const Eigen::Vector3d axis_rate = omega.cross(f.joint_axis[i]);
    jd.col(i) = axis_rate.cross(f.foot - f.joint_position[i]) +
                f.joint_axis[i].cross(foot_velocity - point_velocity);
    omega += f.joint_axis[i] * qd[i];
  }
  return jd;
}

// ---- any chain ---------------------------------------------------------------------------

namespace chain {

namespace {

// The frame r carried through a joint's fixed origin rotation and then its rotation by q.
// Most joints (every sample robot's, most URDFs') have no origin rotation and turn about one
// of their frame's own axes: then the product touches two of r's columns (the rotation's
// 2 x 2 block, its entries as Eigen's AngleAxis gives them, so the same bits as the full
// 3 x 3 products) instead of two full matrix products.
struct JointTurn {
  bool plain_origin = false;  // origin_rotation is the identity
  int axis = -1;              // the frame axis the joint turns about, or -1: any other axis
  double sign = 1;            // +1 or -1: along or against it
};

JointTurn joint_turn(const JointModel& joint) {
  JointTurn t;
  t.plain_origin = joint.origin_rotation == Eigen::Matrix3d::Identity();
  const Eigen::Vector3d& a = joint.axis;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(a[k]) == 1 && a[(k + 1) % 3] == 0 && a[(k + 2) % 3] == 0) {
      t.axis = k;
      t.sign = a[k];
    }
  }
  return t;
}

// r := r * origin_rotation; returns the joint's axis in r's new frame.
Eigen::Vector3d to_joint_frame(Eigen::Matrix3d& r, const JointModel& joint, const JointTurn& t) {
  if (!t.plain_origin) r = r * joint.origin_rotation;
  return t.axis >= 0 ? Eigen::Vector3d(t.sign * r.col(t.axis)) : Eigen::Vector3d(r * joint.axis);
}

// r := r * (the joint's rotation by angle).
void turn(Eigen::Matrix3d& r, const JointModel& joint, const JointTurn& t, double angle) {
  if (t.axis < 0) {
    r = r * Eigen::AngleAxisd(angle, joint.axis).toRotationMatrix();
    return;
  }
  const double s = t.sign * std::sin(angle), c = std::cos(angle);
  // AngleAxis's entries: c on the block's diagonal, -s and s off it, (1 - c) + c on the axis.
  const int a = (t.axis + 1) % 3, b = (t.axis + 2) % 3;
  const Eigen::Vector3d ra = r.col(a), rb = r.col(b);
  r.col(a) = ra * c + rb * s;
  r.col(b) = ra * -s + rb * c;
  r.col(t.axis) *= (1 - c) + c;
}

}  // namespace

LegFrames frames(const LegModel& leg, const LegVector& q) {
  LegFrames f;
  f.count = leg.joint_count();
  Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  for (int i = 0; i < f.count; ++i) {
    const JointModel& joint = leg.joints[static_cast<std::size_t>(i)];
    const JointTurn t = joint_turn(joint);
    p += r * joint.origin;
    f.joint_position[i] = p;
    f.joint_axis[i] = to_joint_frame(r, joint, t);
    turn(r, joint, t, q[i]);
    f.link_rotation[i] = r;
    f.link_com[i] = p + r * joint.link.com;
  }
  f.foot = p + r * leg.foot;
  return f;
}

Eigen::Vector3d forward_kinematics(const LegModel& leg, const LegVector& q) {
  Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  for (int i = 0; i < leg.joint_count(); ++i) {
    const JointModel& joint = leg.joints[static_cast<std::size_t>(i)];
    const JointTurn t = joint_turn(joint);
    p += r * joint.origin;
    if (!t.plain_origin) r = r * joint.origin_rotation;
    turn(r, joint, t, q[i]);
  }
  return p + r * leg.foot;
}

LegJacobian jacobian(const LegModel& leg, const LegVector& q) {
  return gaitlab::jacobian(frames(leg, q));
}

LegJacobian jacobian_dot(const LegModel& leg, const LegVector& q, const LegVector& qd) {
  return gaitlab::jacobian_dot(frames(leg, q), qd);
}

namespace {

// One damped-least-squares solve's end: the posture, the foot's error and the frames there.
struct Solve {
  LegVector q;
  double error = 0;
  LegFrames frames;
};

// One damped-least-squares solve from `start`; `start_frames` (may be null) are the frames at
// `start`, which the caller has within the limits (inverse_kinematics checks it of the seed).
Solve solve_from(const LegModel& leg, const Eigen::Vector3d& target, const LegVector& start,
                 const LegFrames* start_frames, double tolerance) {
  const int n = leg.joint_count();
  IkResult result;
  result.q = start;
  clamp_to_limits(leg, result.q);
  const double reach = leg_reach(leg);
  // Levenberg-Marquardt damping, lambda^2 in m^2: small against a healthy J J^T (singular
  // values of the order of the links' lengths), so steps are Gauss-Newton away from singular
  // postures; raised tenfold whenever a step (clamped into the limits) would not bring the
  // foot closer, lowered after one that does.
  const double lambda_min = 1e-10 * reach * reach;
  double lambda2 = 1e3 * lambda_min;
  constexpr int kIterations = 200;
  constexpr double kMaxStep = 0.5;  // rad per iteration: keeps the solve on its branch
  LegFrames f = start_frames != nullptr ? *start_frames : frames(leg, result.q);
  double error = (target - f.foot).norm();
  for (int it = 0; it < kIterations && error > tolerance; ++it) {
    const Eigen::Vector3d e = target - f.foot;
    LegJacobian j(3, n);
    for (int i = 0; i < n; ++i) j.col(i) = f.joint_axis[i].cross(f.foot - f.joint_position[i]);
    const Eigen::Matrix3d jjt = j * j.transpose() + lambda2 * Eigen::Matrix3d::Identity();
    // (Zero first: GCC 12 sees fixed-maximum-size vectors as maybe uninitialised.)
    LegVector step = LegVector::Zero(n);
    step.noalias() = j.transpose() * jjt.ldlt().solve(e);
    const double largest = step.cwiseAbs().maxCoeff();
    if (largest > kMaxStep) step *= kMaxStep / largest;
    if (largest < 1e-15) break;  // stalled: nothing moves the foot any closer
    LegVector trial = result.q + step;
    clamp_to_limits(leg, trial);
    const LegFrames trial_frames = frames(leg, trial);
    const double trial_error = (target - trial_frames.foot).norm();
    if (trial_error < error) {
      result.q = trial;
      f = trial_frames;
      error = trial_error;
      lambda2 = std::max(lambda_min, 0.1 * lambda2);
    } else {
      lambda2 *= 10;
      if (lambda2 > 1e6 * reach * reach) break;  // no step helps: a local minimum
    }
  }
  return {result.q, error, f};
}

// `angle` or a turn of it (+-2 pi) within the joint's limits, the one nearest `near`; none
// when no turn fits.
std::optional<double> within_limits(const JointModel& joint, double angle, double near) {
  std::optional<double> best;
  for (const double a : {angle, angle - 2 * std::numbers::pi, angle + 2 * std::numbers::pi}) {
    if (a < joint.lower || a > joint.upper) continue;
    if (!best || std::abs(a - near) < std::abs(*best - near)) best = a;
  }
  return best;
}

// The two angles q with x cos q + y sin q = ratio * hypot(x, y), |ratio| <= 1: atan2(y, x)
// +- acos(ratio). Their cosines and sines come from the angle sum, not from further calls.
struct AngleChoice {
  double angle[2], cos[2], sin[2];
};
AngleChoice angle_choice(double x, double y, double ratio) {
  const double r = std::hypot(x, y);
  const double centre = std::atan2(y, x), spread = std::acos(ratio);
  const double cc = x / r, sc = y / r, cs = ratio, ss = std::sqrt(std::max(0.0, 1 - ratio * ratio));
  AngleChoice c{};
  for (int k = 0; k < 2; ++k) {
    const double side = k == 0 ? 1 : -1;
    c.angle[k] = wrap_angle(centre + side * spread);
    c.cos[k] = cc * cs - side * sc * ss;
    c.sin[k] = sc * cs + side * cc * ss;
  }
  return c;
}

// Of an AngleChoice for `joint` (scaled by `sign` first), the order to try them in: the one
// nearer `near` within the limits first; -1 where neither or only one fits.
struct Tried {
  int order[2] = {-1, -1};
  double angle[2] = {0, 0};  // within the limits, by order
};
Tried try_order(const JointModel& joint, const AngleChoice& c, double sign, double near) {
  Tried t;
  std::optional<double> fit[2];
  for (int k = 0; k < 2; ++k) fit[k] = within_limits(joint, wrap_angle(sign * c.angle[k]), near);
  const bool second_first =
      fit[1] && (!fit[0] || std::abs(*fit[1] - near) < std::abs(*fit[0] - near));
  int n = 0;
  for (const int k : {second_first ? 1 : 0, second_first ? 0 : 1}) {
    if (fit[k]) {
      t.order[n] = k;
      t.angle[n++] = *fit[k];
    }
  }
  return t;
}

}  // namespace

// The closed form of a parallel-pair leg's inverse kinematics. The thigh and knee keep the
// foot at plane_offset along their axis, which fixes the hip angle up to two choices; the
// foot's distance from the thigh's axis fixes the knee bend (two choices, the law of
// cosines); the thigh angle then turns the bent leg onto the target. The hip angle nearest
// the seed's within the limits, and with it the knee bend nearest the seed's (a walk's last
// posture: it stays on its branch); the other choices where those find no posture. None
// where the target is out of reach, on the hip's axis (every hip angle fits), or within
// reach only beyond a limit: the iterative solve answers those, with the nearest posture and
// a status.
std::optional<LegVector> parallel_pair_inverse_kinematics(const LegModel& leg,
                                                          const Eigen::Vector3d& target,
                                                          const LegVector& seed, bool* ruled_out) {
  if (ruled_out != nullptr) *ruled_out = false;
  if (!leg.parallel_pair || leg.joint_count() != 3 || seed.size() != 3 || !target.allFinite()) {
    return std::nullopt;
  }
  const ParallelPairLeg& pair = *leg.parallel_pair;
  const JointModel& hip = leg.joints[0];
  const Eigen::Vector3d& a = hip.axis;
  const Eigen::Vector3d& u = pair.axis;
  const Eigen::Vector3d v = hip.origin_rotation.transpose() * (target - hip.origin);
  // (Rot(a, q1) u) . v = plane_offset, as A cos q1 + B sin q1 = -C (Rodrigues' formula).
  const double au = a.dot(u), av = a.dot(v);
  const double A = u.dot(v) - au * av, B = a.cross(u).dot(v), C = au * av - pair.plane_offset;
  const double R = std::hypot(A, B);
  const Eigen::Vector3d& k = pair.to_knee;
  const Eigen::Vector3d& f = pair.to_foot;
  if (R <= 1e-12 * (k.norm() + f.norm() + v.norm())) return std::nullopt;  // on the hip's axis
  // From here every posture that puts the foot on the target is looked at: at most two hip
  // angles, with each at most two knee bends, each with its one thigh angle.
  if (ruled_out != nullptr) *ruled_out = true;
  if (std::abs(C) > R) return std::nullopt;
  const AngleChoice hips = angle_choice(A, B, -C / R);
  const Tried hip_order = try_order(hip, hips, 1, seed[0]);
  // The knee: |to_knee + Rot(u, theta) to_foot|^2 = (the target's distance from the axis)^2,
  // as alpha cos theta + beta sin theta = (distance^2 - |to_knee|^2 - |to_foot|^2) / 2.
  const Eigen::Vector3d u_f = u.cross(f);
  const double alpha = k.dot(f), beta = k.dot(u_f), K = std::hypot(alpha, beta);
  const double k2f2 = k.squaredNorm() + f.squaredNorm();
  const JointModel& knee = leg.joints[2];
  for (int h = 0; h < 2 && hip_order.order[h] >= 0; ++h) {
    const int side = hip_order.order[h];
    const double c1 = hips.cos[side], s1 = hips.sin[side];
    // The target in the hip's link frame (v turned back by q1 about a), from the thigh joint,
    // across the axis.
    const Eigen::Vector3d in_hip = v * c1 - a.cross(v) * s1 + (1 - c1) * av * a - pair.thigh;
    const Eigen::Vector3d across = in_hip - u.dot(in_hip) * u;
    const double bend = (across.squaredNorm() - k2f2) / (2 * K);
    if (std::abs(bend) > 1) continue;
    const AngleChoice knees = angle_choice(alpha, beta, bend);
    const Tried knee_order = try_order(knee, knees, pair.knee_sign, seed[2]);
    for (int b = 0; b < 2 && knee_order.order[b] >= 0; ++b) {
      const int bent_side = knee_order.order[b];
      const Eigen::Vector3d bent = k + knees.cos[bent_side] * f + knees.sin[bent_side] * u_f;
      const std::optional<double> q2 = within_limits(
          leg.joints[1], std::atan2(u.dot(bent.cross(across)), bent.dot(across)), seed[1]);
      if (!q2) continue;
      LegVector q(3);
      q << hip_order.angle[h], *q2, knee_order.angle[b];
      if (ruled_out != nullptr) *ruled_out = false;
      return q;
    }
  }
  return std::nullopt;
}

IkResult inverse_kinematics(const LegModel& leg, const Eigen::Vector3d& target,
                            IkWarmStart& start_state) {
  const int n = leg.joint_count();
  const LegVector& seed = start_state.q;
  const LegFrames& frames = start_state.frames;
  IkResult result;
  const bool seeded = seed.size() == n;
  result.q = seeded ? seed : leg.stance;
  if (result.q.size() != n) result.q = LegVector::Zero(n);
  clamp_to_limits(leg, result.q);
  // The kept frames are the seed's; the solve starts from them where it starts there.
  const LegFrames* seed_frames =
      seeded && frames.count == n && result.q == seed ? &frames : nullptr;
  if (!target.allFinite()) {
    result.status = IkStatus::NotFinite;
    start_state = {result.q, {}};
    return result;
  }
  const double reach = leg_reach(leg);
  // Converged when the foot is this close to the target (m): far below a sensor's reading,
  // near the rounding of the forward kinematics.
  const double tolerance = 1e-12 * std::max(1.0, reach) + 1e-13;
  const LegVector start = result.q;
  // The closed form where the leg has one and it has an answer (the foot checked on the
  // target, as the iterative solve's end is); everything else goes on to the iterative solve.
  bool ruled_out = false;
  if (const std::optional<LegVector> q =
          parallel_pair_inverse_kinematics(leg, target, start, &ruled_out)) {
    LegFrames at = chain::frames(leg, *q);
    if ((target - at.foot).norm() <= tolerance) {
      result.q = *q;
      start_state = {*q, at};
      return result;
    }
  }
  Solve solution = solve_from(leg, target, start, seed_frames, tolerance);
  // Where the closed form found no posture within the limits at all, restarts cannot find one
  // either: the answer is the warm start's nearest posture (the walk's branch).
  if (solution.error > 1e3 * tolerance && !ruled_out) {
    // A local solve can end on a joint limit or in a fold of the workspace: start again from
    // the stance and from each knee-bend combination, and keep the converged posture nearest
    // the warm start (so a walk stays on its branch). Only failures pay for this.
    double nearest = std::numeric_limits<double>::infinity();
    for (int signs = -1; signs < (1 << (n - 1)); ++signs) {
      LegVector restart = leg.stance.size() == n ? leg.stance : LegVector(LegVector::Zero(n));
      for (int j = 1; signs >= 0 && j < n; ++j) restart[j] = (signs >> (j - 1)) & 1 ? -0.6 : 0.6;
      Solve s = solve_from(leg, target, restart, nullptr, tolerance);
      if (s.error <= 1e3 * tolerance && (s.q - start).norm() < nearest) {
        nearest = (s.q - start).norm();
        solution = std::move(s);
      }
    }
  }
  result.q = solution.q;
  start_state = {solution.q, solution.frames};
  if (solution.error <= 1e3 * tolerance) return result;
  // Not there: out of reach, or held off by a joint limit.
  const Eigen::Vector3d first = leg.joints.front().origin;
  if ((target - first).norm() > reach) {
    result.status = IkStatus::OutOfReach;
    return result;
  }
  for (int i = 0; i < n; ++i) {
    const JointModel& joint = leg.joints[static_cast<std::size_t>(i)];
    if (result.q[i] <= joint.lower || result.q[i] >= joint.upper) {
      result.status = IkStatus::JointLimit;
      result.joint = i;
      return result;
    }
  }
  result.status = IkStatus::NotConverged;
  return result;
}

IkResult inverse_kinematics(const LegModel& leg, const Eigen::Vector3d& target,
                            const LegVector& seed) {
  IkWarmStart start{seed, {}};
  return inverse_kinematics(leg, target, start);
}

}  // namespace chain

// ---- dispatch ------------------------------------------------------------------------------

Eigen::Vector3d leg_forward_kinematics(const LegModel& leg, const LegVector& q) {
  if (leg.yaw_pitch_pitch) return yaw_pitch_pitch::forward_kinematics(leg, head3(q));
  return chain::forward_kinematics(leg, q);
}

Eigen::Vector3d standing_foot(const LegModel& leg) {
  return leg_to_body(leg, leg_forward_kinematics(leg, leg.stance));
}

LegFrames leg_frames(const LegModel& leg, const LegVector& q) {
  if (leg.yaw_pitch_pitch) return yaw_pitch_pitch::frames(leg, head3(q));
  return chain::frames(leg, q);
}

LegJacobian leg_jacobian(const LegModel& leg, const LegVector& q) {
  if (leg.yaw_pitch_pitch) return yaw_pitch_pitch::jacobian(leg, head3(q));
  return chain::jacobian(leg, q);
}

LegJacobian leg_jacobian_dot(const LegModel& leg, const LegVector& q, const LegVector& qd) {
  if (leg.yaw_pitch_pitch) return yaw_pitch_pitch::jacobian_dot(leg, head3(q), head3(qd));
  return chain::jacobian_dot(leg, q, qd);
}

LegJacobianAt::LegJacobianAt(const LegModel& leg, const LegVector& q, const IkWarmStart* solved)
    : leg_(leg) {
  if (leg.yaw_pitch_pitch) {
    yaw_pitch_pitch::Trig t;
    if (solved != nullptr && solved->chapter_trig) {
      const std::array<double, 4>& known = *solved->chapter_trig;
      t = {known[0], known[1], known[2], known[3], std::sin(q[1] + q[2]), std::cos(q[1] + q[2])};
    } else {
      t = yaw_pitch_pitch::trig_of(head3(q));
    }
    trig_ = {t.sc, t.cc, t.sf, t.cf, t.s12, t.c12};
    jacobian_ = yaw_pitch_pitch::jacobian_at(leg, t);
    return;
  }
  if (solved != nullptr && solved->frames.count == leg.joint_count()) {
    frames_ = &solved->frames;
  } else {
    own_frames_ = chain::frames(leg, q);
    frames_ = &own_frames_;
  }
  jacobian_ = gaitlab::jacobian(*frames_);
}

LegJacobianAt::LegJacobianAt(const LegModel& leg, const LegVector& q)
    : LegJacobianAt(leg, q, nullptr) {}

LegJacobianAt::LegJacobianAt(const LegModel& leg, const IkWarmStart& solved)
    : LegJacobianAt(leg, solved.q, &solved) {}

LegJacobian LegJacobianAt::derivative(const LegVector& qd) const {
  if (!leg_.yaw_pitch_pitch) return gaitlab::jacobian_dot(*frames_, qd);
  const auto& t = trig_;
  return yaw_pitch_pitch::jacobian_dot_at(leg_, {t[0], t[1], t[2], t[3], t[4], t[5]}, head3(qd));
}

double planned_limit_margin(const JointModel& joint) {
  return std::min(0.1, 0.1 * (joint.upper - joint.lower));
}

bool within_planned_margin(const LegModel& leg, const LegVector& q) {
  for (int j = 0; j < leg.joint_count(); ++j) {
    const JointModel& joint = leg.joints[static_cast<std::size_t>(j)];
    const double m = planned_limit_margin(joint);
    if (q[j] < joint.lower + m || q[j] > joint.upper - m) return false;
  }
  return true;
}

IkResult leg_inverse_kinematics(const LegModel& leg, const Eigen::Vector3d& foot_leg,
                                const LegVector& seed) {
  if (leg.yaw_pitch_pitch) return yaw_pitch_pitch::inverse_kinematics(leg, foot_leg);
  return chain::inverse_kinematics(leg, foot_leg, seed);
}

IkResult leg_inverse_kinematics(const LegModel& leg, const Eigen::Vector3d& foot_leg,
                                IkWarmStart& start) {
  if (!leg.yaw_pitch_pitch) return chain::inverse_kinematics(leg, foot_leg, start);
  // The closed form needs no frames and no start; it keeps the sines and cosines it found.
  start.frames.count = 0;
  IkResult result = yaw_pitch_pitch::solve(leg, foot_leg, &start.chapter_trig);
  start.q = result.q;
  return result;
}

double leg_reach(const LegModel& leg) {
  double reach = 0;
  for (std::size_t i = 1; i < leg.joints.size(); ++i) reach += leg.joints[i].origin.norm();
  return reach + leg.foot.norm();
}

void robot_leg_frames(const RobotModel& robot, const Eigen::VectorXd& q,
                      std::vector<LegFrames>& out) {
  out.resize(robot.leg_count());
  for (std::size_t i = 0; i < robot.leg_count(); ++i) {
    const LegModel& leg = robot.leg(i);
    out[i] = leg_frames(leg, q.segment(leg.first_joint, leg.joint_count()));
  }
}

namespace {
// The whole robot's centre of mass in the world, leg l's frames given by frames_of(l).
template <class FramesOf>
Eigen::Vector3d centre_of_mass(const RobotModel& robot, const Eigen::Vector3d& body_position,
                               const Eigen::Matrix3d& body_to_world, FramesOf frames_of) {
  const Inertial& body = robot.body().inertial;
  Eigen::Vector3d weighted = body.mass * body.com;  // body frame
  for (std::size_t l = 0; l < robot.leg_count(); ++l) {
    const LegModel& leg = robot.leg(l);
    const LegFrames& frames = frames_of(l);
    for (int i = 0; i < frames.count; ++i) {
      weighted +=
          leg.joints[static_cast<std::size_t>(i)].link.mass * leg_to_body(leg, frames.link_com[i]);
    }
  }
  return body_position + body_to_world * (weighted / robot.total_mass());
}
}  // namespace

Eigen::Vector3d robot_centre_of_mass(const RobotModel& robot, const Eigen::Vector3d& body_position,
                                     const Eigen::Matrix3d& body_to_world,
                                     std::span<const LegFrames> frames) {
  return centre_of_mass(robot, body_position, body_to_world,
                        [&](std::size_t l) -> const LegFrames& { return frames[l]; });
}

Eigen::Vector3d robot_centre_of_mass(const RobotModel& robot, const Eigen::Vector3d& body_position,
                                     const Eigen::Matrix3d& body_to_world,
                                     const Eigen::VectorXd& q) {
  return centre_of_mass(robot, body_position, body_to_world, [&](std::size_t l) {
    const LegModel& leg = robot.leg(l);
    return leg_frames(leg, q.segment(leg.first_joint, leg.joint_count()));
  });
}

double stance_body_height(const RobotModel& robot) {
  // Any sign: a body frame at the top plate stands above its feet, one at the bottom of a
  // tall body may stand below the level of the foot centres.
  double height = -std::numeric_limits<double>::infinity();
  for (const LegModel& leg : robot.legs()) {
    const Eigen::Vector3d foot = standing_foot(leg);
    height = std::max(height, -foot.z() + leg.foot_radius);
  }
  return height;
}

LegVector joint_rates_for(const LegJacobian& jacobian, const Eigen::Vector3d& foot_velocity) {
  return jacobian.completeOrthogonalDecomposition().solve(foot_velocity);
}

}  // namespace gaitlab
