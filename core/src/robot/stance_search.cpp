#include "stance_search.hpp"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>

#include "gaitlab/robot/kinematics.hpp"

namespace gaitlab::urdf_detail {
namespace {

using Eigen::Vector3d;

constexpr double kInf = std::numeric_limits<double>::infinity();
// The least lever a stance leaves the leg's joints over its foot in each direction they move
// it in, as a share of its reach (see levers); and below what share a lever is none at all.
constexpr double kLeastLever = 0.05;
constexpr double kNoLever = 1e-6;
// rad: the most a joint turns from the stance to reach either end of a step (step_room_at).
constexpr double kMostStepTravel = 1.0;

struct Foothold {
  LegVector q;               // empty: no posture reaches a foothold at this height
  double room = -1;          // m, the half stride it leaves (step_room_at)
  double clearance = -kInf;  // rad, its least distance from a joint limit
};

double clearance_of(const LegModel& leg, const LegVector& q) {
  double c = kInf;
  for (int j = 0; j < leg.joint_count(); ++j) {
    const JointModel& joint = leg.joints[static_cast<std::size_t>(j)];
    c = std::min({c, q[j] - joint.lower, joint.upper - q[j]});
  }
  return c;
}

// The singular values of the foot's Jacobian at q over the leg's reach, largest first: how
// far the joints move the foot per radian in each of the directions they move it at all.
// Where one that is there in other postures is near 0 the leg is at a singularity: a foot on
// its first joint's axis (a spread leg folded under its coxa), a straight knee. In that
// direction the joints barely move the foot and so cannot hold it there either (a force
// along it loads no joint), and a step of s along it takes joint travel of s over the lever.
Eigen::VectorXd levers(const LegModel& leg, const LegVector& q) {
  const Eigen::JacobiSVD<Eigen::Matrix3Xd> svd(jacobian(chain::frames(leg, q)));
  return svd.singularValues() / leg_reach(leg);
}

// Whether the leg at q holds a vertical ground force `load` (N, body frame) on its foot with
// each joint's static torque, J^T f, within its effort: a posture past it cannot carry that
// load whatever the servo's gains. 0: any posture.
bool holds(const LegModel& leg, const LegVector& q, double load) {
  if (!(load > 0)) return true;
  const Vector3d f = leg_rotation(leg).transpose() * Vector3d(0, 0, load);
  const Eigen::VectorXd torque = chain::jacobian(leg, q).transpose() * f;
  for (int j = 0; j < leg.joint_count(); ++j) {
    const JointModel& joint = leg.joints[static_cast<std::size_t>(j)];
    if (std::abs(torque[j]) > joint.max_torque) return false;
  }
  return true;
}

// Whether IK reached the target (leg frame): exactly, or, for a chain that cannot move its
// foot in every direction (a planar leg of two joints), to a thousandth of its reach.
bool reached(const LegModel& leg, const IkResult& ik, const Vector3d& target_leg) {
  if (ik.ok()) return true;
  if (ik.status != IkStatus::NotConverged || ik.q.size() == 0) return false;
  return (chain::forward_kinematics(leg, ik.q) - target_leg).norm() <= 1e-3 * leg_reach(leg);
}

// The step a leg can make about foot p (body frame) from posture q: the largest half
// stride s (a growing share of the reach) such that the feet at p - s x, p + s x (front
// and back of the stride) and p + s z / 2 (the lifted foot) are each reached by IK from q
// (the same knee bend) with every joint inside its limits by planned_limit_margin, and none
// turned more than kMostStepTravel from q: a step of s about an axis r from the foot turns
// that joint by atan(s / r), and beyond a radian the foot's straight stride is an arc of it
// that the joint sweeps through again in every swing (a foot folded in near its coxa's axis,
// which continuous joints allow); and the stride's two ends hold the foot's load (holds). 0
// when even the smallest step is not.
double step_room_at(const LegModel& leg, const Vector3d& p, const LegVector& q, double load) {
  const double reach = leg_reach(leg);
  double room = 0;
  for (const double share : {0.03, 0.06, 0.1, 0.15, 0.2, 0.25, 0.3}) {
    const double s = share * reach;
    for (const Vector3d& d : {Vector3d(s, 0, 0), Vector3d(-s, 0, 0), Vector3d(0, 0, s / 2)}) {
      const Vector3d target = body_to_leg(leg, p + d);
      const IkResult ik = chain::inverse_kinematics(leg, target, q);
      if (!reached(leg, ik, target) || !within_planned_margin(leg, ik.q) ||
          (ik.q - q).cwiseAbs().maxCoeff() > kMostStepTravel ||
          (d.z() == 0 && !holds(leg, ik.q, load))) {
        return room;
      }
    }
    room = s;
  }
  return room;
}

// The postures IK finds for a foot target (leg frame) from seeds bending each joint after
// the first either way: every knee bend within the limits, or none.
std::vector<LegVector> postures_for(const LegModel& leg, const Vector3d& target_leg) {
  const int n = leg.joint_count();
  std::vector<LegVector> found;
  for (int signs = 0; signs < (1 << (n - 1)); ++signs) {
    LegVector seed = LegVector::Zero(n);
    for (int j = 0; j < n; ++j) {
      const JointModel& joint = leg.joints[static_cast<std::size_t>(j)];
      const double want = j == 0 ? 0.0 : ((signs >> (j - 1)) & 1 ? -0.6 : 0.6);
      seed[j] = std::clamp(want, joint.lower, joint.upper);
    }
    const IkResult ik = chain::inverse_kinematics(leg, target_leg, seed);
    if (!reached(leg, ik, target_leg)) continue;
    const bool seen = std::any_of(found.begin(), found.end(), [&](const LegVector& q) {
      return (q - ik.q).cwiseAbs().maxCoeff() < 1e-6;
    });
    if (!seen) found.push_back(ik.q);
  }
  return found;
}

}  // namespace

bool knee_bends(const LegModel& leg, const LegVector& q, const Vector3d& centre, KneeBend knees) {
  if (knees == KneeBend::Any) return true;
  const int n = leg.joint_count();
  if (n < 2) return false;
  const LegFrames f = chain::frames(leg, q);
  const Vector3d thigh = leg_to_body(leg, f.joint_position[static_cast<std::size_t>(n - 2)]);
  const Vector3d knee = leg_to_body(leg, f.joint_position[static_cast<std::size_t>(n - 1)]);
  const Vector3d foot = leg_to_body(leg, f.foot);
  const Vector3d along = (foot - thigh).normalized();
  const Vector3d bend = (knee - thigh) - (knee - thigh).dot(along) * along;
  Vector3d out = leg.mount - centre;
  out.z() = 0;
  if (out.norm() > 1e-9) out.normalize();
  double toward = 0;
  switch (knees) {
    case KneeBend::Forward: toward = bend.x(); break;
    case KneeBend::Backward: toward = -bend.x(); break;
    case KneeBend::Outward: toward = bend.dot(out); break;
    case KneeBend::Inward: toward = -bend.dot(out); break;
    case KneeBend::Any: break;
  }
  // Bent at all, and that way by a fifth of the bend at least (a spread leg's knee points up
  // and out; a joint axis tilted a few degrees does not make a sideways bend a forward one).
  return toward > 0.2 * bend.norm() && bend.norm() > 1e-3 * leg_reach(leg);
}

namespace {

// The leg's best foothold at height foot_z: see choose_stance.
Foothold best_foothold(const LegModel& leg, const Vector3d& centre, double foot_z, KneeBend knees,
                       double load) {
  const double reach = leg_reach(leg);
  LegVector zero = LegVector::Zero(leg.joint_count());
  for (int j = 0; j < leg.joint_count(); ++j) {
    const JointModel& joint = leg.joints[static_cast<std::size_t>(j)];
    zero[j] = std::clamp(0.0, joint.lower, joint.upper);
  }
  const Vector3d neutral = leg_to_body(leg, chain::forward_kinematics(leg, zero)) - leg.mount;
  // Every posture within the limits (with margin) and the knee bend asked for; then the
  // best of those that leave the joints a lever over the foot in each direction the leg's
  // joints move it in any of them (a leg whose last joint never moves its foot is not
  // singular for it, only weaker).
  struct Candidate {
    Vector3d target;
    LegVector q;
    Eigen::VectorXd levers;
  };
  std::vector<Candidate> candidates;
  Eigen::Index directions = 0;
  for (Vector3d out : {Vector3d(leg.mount - centre), neutral}) {
    out.z() = 0;
    const double length = out.norm();
    if (length > 1e-9) out /= length;
    for (const double share : {0.0, 0.1, 0.2, 0.3, 0.4, 0.5}) {
      if (share > 0 && length <= 1e-9) break;  // no outward direction to speak of
      Vector3d target = leg.mount + share * reach * out;
      target.z() = foot_z;
      for (LegVector& q : postures_for(leg, body_to_leg(leg, target))) {
        if (!within_planned_margin(leg, q) || !knee_bends(leg, q, centre, knees) ||
            !holds(leg, q, load)) {
          continue;
        }
        Eigen::VectorXd l = levers(leg, q);
        directions = std::max(directions, (l.array() > kNoLever).count());
        candidates.push_back({target, std::move(q), std::move(l)});
      }
    }
  }
  Foothold best;
  for (Candidate& c : candidates) {
    if (directions > 0 && c.levers[directions - 1] < kLeastLever) continue;
    Foothold f{std::move(c.q), 0.0, 0.0};
    f.room = step_room_at(leg, c.target, f.q, load);
    f.clearance = clearance_of(leg, f.q);
    if (f.room > best.room + 1e-9 ||
        (f.room > best.room - 1e-9 && f.clearance > best.clearance + 1e-9)) {
      best = std::move(f);
    }
  }
  return best;
}

}  // namespace

StanceChoice choose_stance(const std::vector<LegModel>& legs, const std::vector<bool>& derive,
                           const Vector3d& centre, const std::vector<KneeBend>& knees,
                           double foot_load) {
  double top = -kInf, shortest = kInf;
  for (std::size_t l = 0; l < legs.size(); ++l) {
    if (!derive[l]) continue;
    top = std::max(top, legs[l].mount.z());
    shortest = std::min(shortest, leg_reach(legs[l]));
  }
  StanceChoice best;
  best.postures.resize(legs.size());  // empty postures: none found at any height
  std::vector<bool> stands(derive.begin(), derive.end());
  stands.flip();  // a leg whose stance is given stands
  double best_room = -1;
  // Heights from the middle outward: among heights of equal room the first wins, the
  // one nearest 0.7 of the reach (a leg spanning three quarters of its reach, a quarter of
  // it outward), which keeps the body clear of the ground. Last, the straight leg: no room
  // to step, but a stance for a leg that has no other (a knee on the foot's point).
  for (const double depth : {0.7, 0.6, 0.8, 0.5, 0.9, 0.4, 0.35, 1.0}) {
    const double foot_z = top - depth * shortest;
    StanceChoice here;
    here.postures.resize(legs.size());
    double room = kInf;
    for (std::size_t l = 0; l < legs.size() && room > best_room - 1e-12; ++l) {
      if (!derive[l]) continue;
      const Foothold f = best_foothold(legs[l], centre, foot_z, knees[l], foot_load);
      room = std::min(room, f.room);
      stands[l] = stands[l] || f.q.size() > 0;
      here.postures[l] = f.q;
    }
    if (room > best_room + 1e-9 && room >= 0) {
      best_room = room;
      here.step_room = std::max(room, 0.0);
      best = std::move(here);
    }
  }
  if (best_room < 0) best.stands_somewhere = std::move(stands);
  return best;
}

// The stance for a foot at height foot_z (body frame), as choose_stance finds it for one leg.
LegVector derive_stance_at(const LegModel& leg, const Vector3d& centre, double foot_z) {
  return best_foothold(leg, centre, foot_z, KneeBend::Any, 0.0).q;
}

}  // namespace gaitlab::urdf_detail
