// The standing posture derived from each leg's workspace, within its joint limits
// (docs/robots.md, "Stance and stride").
#pragma once

#include <Eigen/Core>
#include <vector>

#include "gaitlab/robot/robot_model.hpp"

namespace gaitlab::urdf_detail {

// The standing posture from each leg's workspace (docs/robots.md, "Stance and stride").
// For one foot height common to all legs (candidates from a third of the shortest reach
// to all of it below the highest mount), each leg's foot is tried under its first joint
// and outward of it (away from the body's centre, or along the leg's own direction at zero
// angles) up to half its reach, in every knee bend IK finds within the limits; a
// foothold's worth is the step it leaves (step_room_at), ties going to the posture farther
// from its limits. The height whose worst leg has the most room wins.
// Which way a derived stance bends each leg's knee (the overlay's `knees:`): any way (the bend
// that leaves the most room, the default), or with the knee ahead of, behind, toward or away
// from the body's centre (see knee_bends).
enum class KneeBend { Any, Forward, Backward, Inward, Outward };

struct StanceChoice {
  std::vector<LegVector> postures;  // per leg; empty where none was found
  double step_room = 0;             // m, the least half stride over the legs
  // Where no height serves every leg: whether each leg had a foothold at some height (the
  // legs without one are the ones to name).
  std::vector<bool> stands_somewhere;
};
// Only postures bending each leg's knee as its `knees` entry says are kept, and, where
// foot_load (N) is above 0, only postures (the stance and its stride's ends) whose joints hold
// that vertical force on the foot within their effort.
StanceChoice choose_stance(const std::vector<LegModel>& legs, const std::vector<bool>& derive,
                           const Eigen::Vector3d& centre, const std::vector<KneeBend>& knees,
                           double foot_load);

// Whether posture q (of a leg of two joints or more) bends its knee as `knees` says: the knee
// is the last joint's point, and its offset from the line joining the joint before it to the
// foot points along the body's +x (Forward), -x (Backward), or horizontally toward (Inward) or
// away from (Outward) the body's centre by a fifth of its length at least, and that offset
// more than a thousandth of the leg's reach.
bool knee_bends(const LegModel& leg, const LegVector& q, const Eigen::Vector3d& centre,
                KneeBend knees);

// The stance for a foot at height foot_z (body frame), as choose_stance finds it for one leg.
LegVector derive_stance_at(const LegModel& leg, const Eigen::Vector3d& centre, double foot_z);

}  // namespace gaitlab::urdf_detail
