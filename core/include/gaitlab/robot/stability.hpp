// Static stability: where the centre of mass stands over the support polygon.
#pragma once

#include <Eigen/Core>
#include <span>
#include <vector>

namespace gaitlab {

// Convex hull of points in the plane, counter-clockwise, no repeated or collinear points.
std::vector<Eigen::Vector2d> convex_hull(std::span<const Eigen::Vector2d> points);

// Static stability margin, m: the distance from `com` to the nearest edge of the convex hull
// of `support` (the stance feet, projected on the ground plane); negative outside the hull.
// With fewer than 3 support points (no polygon) it is minus the distance to the nearest
// support point or segment.
double static_stability_margin(std::span<const Eigen::Vector2d> support,
                               const Eigen::Vector2d& com);

}  // namespace gaitlab
