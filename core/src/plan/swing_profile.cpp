#include "gaitlab/plan/swing_profile.hpp"

#include <algorithm>
#include <cmath>

#include "gaitlab/robot/kinematics.hpp"

namespace gaitlab {

double swing_speed_ratio(const RobotModel& robot, double stride, double step_height,
                         double swing_time) {
  if (!(swing_time > 0)) return 0;
  // Enough samples that the finite difference of the quintic is within 0.1 % of its peak rate.
  constexpr int kSamples = 64;
  const double dt = swing_time / kSamples;
  double worst = 0;
  for (const LegModel& leg : robot.legs()) {
    const Eigen::Vector3d foot = standing_foot(leg);
    IkWarmStart ik;
    ik.q = leg.stance;
    LegVector previous;
    for (int k = 0; k <= kSamples; ++k) {
      const double p = static_cast<double>(k) / kSamples;
      const Eigen::Vector3d at =
          foot + Eigen::Vector3d((swing_blend(p) - 0.5) * stride, 0, step_height * swing_lift(p));
      const IkResult solved = leg_inverse_kinematics(leg, body_to_leg(leg, at), ik);
      if (solved.status == IkStatus::NotFinite) return 0;
      if (k > 0) {
        for (int j = 0; j < leg.joint_count(); ++j) {
          const double max_speed = leg.joints[static_cast<std::size_t>(j)].max_speed;
          if (!(max_speed > 0) || !std::isfinite(max_speed)) continue;
          worst = std::max(worst, std::abs(solved.q[j] - previous[j]) / dt / max_speed);
        }
      }
      previous = solved.q;
    }
  }
  return worst;
}

}  // namespace gaitlab
