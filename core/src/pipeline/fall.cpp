#include "gaitlab/pipeline/fall.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace gaitlab {

std::optional<FallReport> find_fall(const RobotModel& robot, const RobotState& state,
                                    const Heightfield& terrain, const FallLimits& limits) {
  const Eigen::Matrix3d R = state.body.orientation.toRotationMatrix();
  // The angle between the body's z axis and the world's: roll and pitch together.
  const double tilt = std::acos(std::clamp(R(2, 2), -1.0, 1.0));
  char text[160];
  if (tilt > limits.tilt) {
    std::snprintf(text, sizeof text, "the body tipped over (tilt %.1f deg)", tilt * 180 / M_PI);
    return FallReport{text};
  }
  const Eigen::Vector3d half = 0.5 * robot.body().size;
  for (int corner = 0; corner < 8; ++corner) {
    const Eigen::Vector3d local((corner & 1 ? 1 : -1) * half.x(), (corner & 2 ? 1 : -1) * half.y(),
                                (corner & 4 ? 1 : -1) * half.z());
    const Eigen::Vector3d p = state.body.position + R * local;
    const double clearance = p.z() - terrain.height(p.x(), p.y());
    if (clearance < limits.ground_margin) {
      std::snprintf(text, sizeof text,
                    "the body touched the ground (corner (%.3f, %.3f, %.3f) %.1f mm low)",
                    local.x(), local.y(), local.z(), -clearance * 1000);
      return FallReport{text};
    }
  }
  return std::nullopt;
}

}  // namespace gaitlab
