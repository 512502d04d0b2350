#include "gaitlab/pipeline/fall.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "gaitlab/robot/kinematics.hpp"

namespace gaitlab {

// The points of each body shape (body frame) that can touch the ground first: a box's
// corners, a sphere's lowest point, a cylinder's rims (16 points each).
FallCheck::FallCheck(const RobotModel& robot, const Heightfield& terrain, FallLimits limits)
    : robot_(robot), terrain_(terrain), limits_(limits) {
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
  return find(state, state.body.orientation.toRotationMatrix());
}

std::optional<FallReport> FallCheck::find(const RobotState& state, const Eigen::Matrix3d& R) const {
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

std::optional<FallReport> FallCheck::sunk(const RobotState& state, const Eigen::Matrix3d& R) const {
  char text[200];
  for (const Candidate& c : candidates_) {
    const Eigen::Vector3d p = state.body.position + R * c.point;
    if (!over_terrain(p)) continue;
    const double depth = terrain_.height(p.x(), p.y()) - (p.z() - c.sphere_radius);
    if (depth > kSinkDepth) {
      std::snprintf(text, sizeof text, "the body sank %.3f m into the ground at (%.3f, %.3f) m",
                    depth, p.x(), p.y());
      return FallReport{text};
    }
  }
  for (std::size_t l = 0; l < feet_.size(); ++l) {
    const LegModel& leg = robot_.leg(l);
    const Eigen::Vector3d& foot = feet_[l];
    const double depth = terrain_.height(foot.x(), foot.y()) - (foot.z() - leg.foot_radius);
    if (depth > kSinkDepth) {
      std::snprintf(text, sizeof text, "foot %s sank %.3f m into the ground at (%.3f, %.3f) m",
                    leg.name.c_str(), depth, foot.x(), foot.y());
      return FallReport{text};
    }
  }
  return std::nullopt;
}

bool FallCheck::over_terrain(const Eigen::Vector3d& p) const {
  return (p.head<2>().array() >= terrain_.extent_min().array()).all() &&
         (p.head<2>().array() <= terrain_.extent_max().array()).all();
}

std::optional<GroundReport> FallCheck::check(const RobotState& state) {
  if (!over_terrain(state.body.position)) {
    return GroundReport{GroundReport::Kind::LeftTerrain, "", state.body.position};
  }
  const Eigen::Matrix3d R = state.body.orientation.toRotationMatrix();
  feet_.resize(robot_.leg_count());
  for (std::size_t l = 0; l < feet_.size(); ++l) {
    const LegModel& leg = robot_.leg(l);
    feet_[l] = state.body.position +
               R * leg_to_body(leg, leg_forward_kinematics(
                                        leg, state.q.segment(leg.first_joint, leg.joint_count())));
    if (!over_terrain(feet_[l])) return GroundReport{GroundReport::Kind::LeftTerrain, "", feet_[l]};
  }
  if (auto s = sunk(state, R))
    return GroundReport{GroundReport::Kind::Sank, std::move(s->what), Eigen::Vector3d::Zero()};
  if (auto f = find(state, R))
    return GroundReport{GroundReport::Kind::Fell, std::move(f->what), Eigen::Vector3d::Zero()};
  return std::nullopt;
}

}  // namespace gaitlab
