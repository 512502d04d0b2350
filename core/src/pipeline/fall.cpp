#include "gaitlab/pipeline/fall.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

namespace gaitlab {

// The points of each body shape (body frame) that can touch the ground first: a box's
// corners, a sphere's lowest point, a cylinder's rims (16 points each).
FallCheck::FallCheck(const RobotModel& robot, const Heightfield& terrain, FallLimits limits)
    : terrain_(terrain), limits_(limits) {
  for (const BodyShape& shape : robot.body().shapes) {
    switch (shape.kind) {
      case BodyShape::Kind::Box: {
        const Eigen::Vector3d half = 0.5 * shape.size;
        for (int corner = 0; corner < 8; ++corner) {
          candidates_.push_back(
              {shape.position + shape.rotation * Eigen::Vector3d((corner & 1 ? 1 : -1) * half.x(),
                                                                 (corner & 2 ? 1 : -1) * half.y(),
                                                                 (corner & 4 ? 1 : -1) * half.z()),
               0.0});
        }
        break;
      }
      case BodyShape::Kind::Sphere: candidates_.push_back({shape.position, shape.size.x()}); break;
      case BodyShape::Kind::Cylinder:
        for (int end = -1; end <= 1; end += 2) {
          for (int k = 0; k < 16; ++k) {
            const double a = 2 * M_PI * k / 16;
            candidates_.push_back(
                {shape.position + shape.rotation * Eigen::Vector3d(shape.size.x() * std::cos(a),
                                                                   shape.size.x() * std::sin(a),
                                                                   0.5 * end * shape.size.y()),
                 0.0});
          }
        }
        break;
    }
  }
}

std::optional<FallReport> FallCheck::find(const RobotState& state) const {
  const Eigen::Matrix3d R = state.body.orientation.toRotationMatrix();
  // The angle between the body's z axis and the world's: roll and pitch together.
  const double tilt = std::acos(std::clamp(R(2, 2), -1.0, 1.0));
  char text[160];
  if (tilt > limits_.tilt) {
    std::snprintf(text, sizeof text, "the body tipped over (tilt %.1f deg)", tilt * 180 / M_PI);
    return FallReport{text};
  }
  for (const Candidate& c : candidates_) {
    const Eigen::Vector3d local =
        c.sphere_radius > 0
            ? Eigen::Vector3d(c.point - c.sphere_radius * R.transpose() * Eigen::Vector3d::UnitZ())
            : c.point;
    const Eigen::Vector3d p = state.body.position + R * local;
    const double clearance = p.z() - terrain_.height(p.x(), p.y());
    if (clearance < limits_.ground_margin) {
      std::snprintf(text, sizeof text,
                    "the body touched the ground (corner (%.3f, %.3f, %.3f) %.1f mm low)",
                    local.x(), local.y(), local.z(), -clearance * 1000);
      return FallReport{text};
    }
  }
  return std::nullopt;
}

}  // namespace gaitlab
