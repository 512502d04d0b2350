#include "gaitlab/robot/stability.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <limits>

namespace gaitlab {
namespace {

double cross(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
}

double distance_to_segment(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                           const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

}  // namespace

std::vector<Eigen::Vector2d> convex_hull(std::span<const Eigen::Vector2d> points) {
  std::vector<Eigen::Vector2d> p(points.begin(), points.end());
  std::sort(p.begin(), p.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  p.erase(std::unique(p.begin(), p.end()), p.end());
  if (p.size() < 3) return p;
  // Andrew's monotone chain.
  std::vector<Eigen::Vector2d> hull(2 * p.size());
  std::size_t k = 0;
  for (const auto& q : p) {
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], q) <= 0) --k;
    hull[k++] = q;
  }
  for (std::size_t i = p.size() - 1, lower = k + 1; i-- > 0;) {
    while (k >= lower && cross(hull[k - 2], hull[k - 1], p[i]) <= 0) --k;
    hull[k++] = p[i];
  }
  hull.resize(k - 1);
  return hull;
}

double static_stability_margin(std::span<const Eigen::Vector2d> support,
                               const Eigen::Vector2d& com) {
  const std::vector<Eigen::Vector2d> hull = convex_hull(support);
  if (hull.empty()) return -std::numeric_limits<double>::infinity();
  if (hull.size() == 1) return -(hull[0] - com).norm();
  if (hull.size() == 2) return -distance_to_segment(com, hull[0], hull[1]);
  bool inside = true;
  double nearest = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const Eigen::Vector2d& a = hull[i];
    const Eigen::Vector2d& b = hull[(i + 1) % hull.size()];
    if (cross(a, b, com) < 0) inside = false;
    nearest = std::min(nearest, distance_to_segment(com, a, b));
  }
  return inside ? nearest : -nearest;
}

std::vector<Eigen::Vector2d> inward_normals(std::span<const Eigen::Vector2d> hull) {
  std::vector<Eigen::Vector2d> normal(hull.size());
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const Eigen::Vector2d edge = hull[(i + 1) % hull.size()] - hull[i];
    normal[i] = Eigen::Vector2d(-edge.y(), edge.x()).normalized();
  }
  return normal;
}

// The deepest point p and its margin t maximise t with every edge's slack n . p - c >= t (n
// the edge's inward normal): a linear programme whose optimum is where three edges' slacks
// are equal, so the best feasible such point over every three edges is it.
double deepest_margin(std::span<const Eigen::Vector2d> support) {
  const std::vector<Eigen::Vector2d> hull = convex_hull(support);
  const std::size_t n = hull.size();
  if (n < 3) return 0;
  const std::vector<Eigen::Vector2d> normal = inward_normals(hull);
  std::vector<double> offset(n);
  for (std::size_t i = 0; i < n; ++i) offset[i] = normal[i].dot(hull[i]);
  double deepest = 0;
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      for (std::size_t k = j + 1; k < n; ++k) {
        Eigen::Matrix3d rows;
        rows << normal[i].transpose(), -1, normal[j].transpose(), -1, normal[k].transpose(), -1;
        const Eigen::FullPivLU<Eigen::Matrix3d> lu(rows);
        if (!lu.isInvertible()) continue;
        const Eigen::Vector3d x = lu.solve(Eigen::Vector3d(offset[i], offset[j], offset[k]));
        bool inside = true;
        for (std::size_t e = 0; e < n && inside; ++e) {
          inside = normal[e].dot(x.head<2>()) - offset[e] >= x.z() - 1e-12;
        }
        if (inside) deepest = std::max(deepest, x.z());
      }
    }
  }
  return deepest;
}

std::vector<double> support_loads(std::span<const Eigen::Vector2d> feet,
                                  std::span<const double> shares, const Eigen::Vector2d& com,
                                  double weight) {
  std::vector<double> loads(feet.size(), 0.0);
  // A share below this carries nothing (its 1 / share would swamp the solve).
  constexpr double kLeastShare = 1e-6;
  // The loads' norm is weighed this much below their moment (relative to the points' spread),
  // so it chooses only among loads of (near) least moment.
  constexpr double kNormWeight = 1e-9;
  std::vector<std::size_t> active;
  for (std::size_t i = 0; i < feet.size(); ++i) {
    if (shares[i] >= kLeastShare) active.push_back(i);
  }
  while (!active.empty()) {
    const auto n = static_cast<Eigen::Index>(active.size());
    Eigen::MatrixXd lever(2, n);
    double spread = 0;
    for (Eigen::Index k = 0; k < n; ++k) {
      lever.col(k) = feet[active[static_cast<std::size_t>(k)]] - com;
      spread = std::max(spread, lever.col(k).squaredNorm());
    }
    const double norm_weight = kNormWeight * std::max(spread, 1e-12);
    // Least ||lever f||^2 + norm_weight sum f^2 / share with sum f = weight: its KKT system.
    Eigen::MatrixXd kkt = Eigen::MatrixXd::Zero(n + 1, n + 1);
    kkt.topLeftCorner(n, n) = 2 * lever.transpose() * lever;
    for (Eigen::Index k = 0; k < n; ++k) {
      kkt(k, k) += 2 * norm_weight / shares[active[static_cast<std::size_t>(k)]];
      kkt(k, n) = kkt(n, k) = 1;
    }
    Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n + 1);
    rhs[n] = weight;
    const Eigen::VectorXd solution = kkt.partialPivLu().solve(rhs);
    Eigen::Index most_negative = 0;
    const double least = solution.head(n).minCoeff(&most_negative);
    if (least >= 0 || n == 1) {
      for (Eigen::Index k = 0; k < n; ++k) {
        loads[active[static_cast<std::size_t>(k)]] = std::max(0.0, solution[k]);
      }
      break;
    }
    active.erase(active.begin() + most_negative);
  }
  return loads;
}

}  // namespace gaitlab
