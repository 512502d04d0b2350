#pragma once
// The swing foot's path in time, as the walking planner plans it, and what it asks of the
// legs' joints: a quintic blend along the step (zero rate and acceleration at both ends)
// and a lift of 64 p^3 (1 - p)^3, peak 1 at mid-swing.
#include "gaitlab/robot/robot_model.hpp"

namespace gaitlab {

// The blend 0 -> 1 over the swing's progress p and its first two derivatives in p.
inline double swing_blend(double p) {
  return p * p * p * (10 + p * (-15 + 6 * p));
}
inline double swing_blend_d(double p) {
  return 30 * p * p * (1 - p) * (1 - p);
}
inline double swing_blend_dd(double p) {
  return 60 * p * (1 - p) * (1 - 2 * p);
}
// The lift, 0 at both ends, 1 at p = 1/2, and its first two derivatives.
inline double swing_lift(double p) {
  const double s = p * (1 - p);
  return 64 * s * s * s;
}
inline double swing_lift_d(double p) {
  return 192 * p * p * (1 - p) * (1 - p) * (1 - 2 * p);
}
inline double swing_lift_dd(double p) {
  return 384 * p * (1 - p) * ((1 - 2 * p) * (1 - 2 * p) - p * (1 - p));
}

// The largest joint rate a swing asks for, over the joint's speed (JointModel::max_speed),
// over every leg: each foot swung forward along the body's x by `stride` about its stance
// foot (from half a stride behind it to half ahead), lifted `step_height`, in `swing_time`
// seconds. Where a leg cannot reach a point of the swing, the rates are those of the clamped
// posture inverse kinematics gives, which is what the planner commands there. 0 for joints
// without a speed limit (or a swing time or target that is not a number).
double swing_speed_ratio(const RobotModel& robot, double stride, double step_height,
                         double swing_time);

}  // namespace gaitlab
