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

// The left unit normals of a counter-clockwise polygon's edges (edge i from corner i to
// i + 1, as convex_hull lists them): they point inside.
std::vector<Eigen::Vector2d> inward_normals(std::span<const Eigen::Vector2d> hull);

// The greatest static margin of any point over the convex hull of `support`, m: the radius of
// the largest circle inside it (a triangle's inradius); 0 with fewer than 3 points.
double deepest_margin(std::span<const Eigen::Vector2d> support);

// The vertical loads (N) on support points (`feet`, on the ground plane) that hold `weight`
// (N) with their centre of pressure at `com`, or where it cannot be (fewer than three points,
// or com outside them) nearest it: among the loads summing to `weight`, those of least moment
// about com, and among those the least sum of f^2 / share (`shares` in [0, 1] per point: a
// point's share of carrying, 0 carries nothing). No point pulls: a load that would be
// negative is 0 and the others share the weight. No point with a share: all zero.
std::vector<double> support_loads(std::span<const Eigen::Vector2d> feet,
                                  std::span<const double> shares, const Eigen::Vector2d& com,
                                  double weight);

}  // namespace gaitlab
