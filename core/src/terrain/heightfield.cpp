#include "gaitlab/terrain/heightfield.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

namespace gaitlab {

Heightfield::Heightfield(int nx, int ny, double resolution, const Eigen::Vector2d& origin,
                         std::vector<double> heights, double default_friction,
                         std::vector<double> friction, std::vector<std::uint8_t> measured)
    : nx_(nx),
      ny_(ny),
      resolution_(resolution),
      origin_(origin),
      heights_(std::move(heights)),
      default_friction_(default_friction),
      friction_(std::move(friction)),
      measured_(std::move(measured)) {
  if (nx < 2 || ny < 2) throw std::invalid_argument("a heightfield needs at least 2 x 2 cells");
  if (!(resolution > 0) || !std::isfinite(resolution)) {
    throw std::invalid_argument("heightfield resolution must be a positive number");
  }
  if (!origin.allFinite()) throw std::invalid_argument("heightfield origin must be finite");
  const std::size_t cells = static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny);
  if (heights_.size() != cells)
    throw std::invalid_argument("heightfield has the wrong number of heights");
  if (!friction_.empty() && friction_.size() != cells) {
    throw std::invalid_argument("heightfield has the wrong number of friction values");
  }
  if (!measured_.empty() && measured_.size() != cells) {
    throw std::invalid_argument("heightfield mask has the wrong number of cells");
  }
  if (!(default_friction >= 0) || !std::isfinite(default_friction)) {
    throw std::invalid_argument("friction must be a finite non-negative number");
  }
  for (double h : heights_) {
    if (!std::isfinite(h)) throw std::invalid_argument("heightfield holds a non-finite height");
  }
  for (double f : friction_) {
    if (!(f >= 0) || !std::isfinite(f))
      throw std::invalid_argument("heightfield holds an invalid friction");
  }
  const auto [lo, hi] = std::minmax_element(heights_.begin(), heights_.end());
  min_height_ = *lo;
  max_height_ = *hi;
}

Heightfield Heightfield::flat(double size, double resolution, double height, double friction) {
  const int n = std::max(2, static_cast<int>(std::ceil(size / resolution)) + 1);
  const double half = 0.5 * (n - 1) * resolution;
  return Heightfield(n, n, resolution, {-half, -half},
                     std::vector<double>(static_cast<std::size_t>(n) * n, height), friction);
}

Eigen::Vector2d Heightfield::extent_max() const {
  return origin_ + resolution_ * Eigen::Vector2d(nx_ - 1, ny_ - 1);
}

double Heightfield::friction_at(int ix, int iy) const {
  return friction_.empty() ? default_friction_ : friction_[index(ix, iy)];
}

bool Heightfield::measured_at(int ix, int iy) const {
  return measured_.empty() || measured_[index(ix, iy)] != 0;
}

void Heightfield::set_outside(OutsidePolicy policy, double flat_height) {
  outside_ = policy;
  outside_height_ = flat_height;
}

bool Heightfield::inside(double x, double y) const {
  const Eigen::Vector2d hi = extent_max();
  return x >= origin_.x() && x <= hi.x() && y >= origin_.y() && y <= hi.y();
}

double Heightfield::height(double x, double y) const {
  if (!inside(x, y)) {
    if (outside_ == OutsidePolicy::Flat) return outside_height_;
    if (outside_ == OutsidePolicy::Error) {
      throw std::out_of_range("point (" + std::to_string(x) + ", " + std::to_string(y) +
                              ") is outside the terrain grid");
    }
  }
  return interpolate(x, y);
}

namespace {

// Along one axis of the grid: a coordinate's cell and the weight of the cell's far corner.
struct GridAxis {
  int cell;
  double weight;
};
GridAxis grid_axis(double coordinate, double origin, double resolution, int count) {
  const double f = std::clamp((coordinate - origin) / resolution, 0.0, count - 1.0);
  const int cell = std::min(static_cast<int>(f), count - 2);
  return {cell, f - cell};
}
double bilinear(const Heightfield& grid, const GridAxis& column, const GridAxis& row) {
  const int ix = column.cell, iy = row.cell;
  const double tx = column.weight, ty = row.weight;
  return (1 - ty) * ((1 - tx) * grid.at(ix, iy) + tx * grid.at(ix + 1, iy)) +
         ty * ((1 - tx) * grid.at(ix, iy + 1) + tx * grid.at(ix + 1, iy + 1));
}

}  // namespace

double Heightfield::interpolate(double x, double y) const {
  return bilinear(*this, grid_axis(x, origin_.x(), resolution_, nx_),
                  grid_axis(y, origin_.y(), resolution_, ny_));
}

Eigen::Vector3d Heightfield::normal(double x, double y) const {
  // Central differences over one cell of the bilinear surface.
  const double h = 0.5 * resolution_;
  const double dzdx = (height(x + h, y) - height(x - h, y)) / (2 * h);
  const double dzdy = (height(x, y + h) - height(x, y - h)) / (2 * h);
  return Eigen::Vector3d(-dzdx, -dzdy, 1.0).normalized();
}

double Heightfield::friction(double x, double y) const {
  const int ix =
      std::clamp(static_cast<int>(std::lround((x - origin_.x()) / resolution_)), 0, nx_ - 1);
  const int iy =
      std::clamp(static_cast<int>(std::lround((y - origin_.y()) / resolution_)), 0, ny_ - 1);
  return friction_at(ix, iy);
}

SphereFootprint::SphereFootprint(double r) : radius(r) {
  if (!(r >= 0) || !std::isfinite(r)) {
    throw std::invalid_argument("a sphere's radius must be a finite non-negative number");
  }
  for (int k = -4; k <= 4; ++k) offsets[k + 4] = radius * k / 4;
  std::size_t n = 0;
  for (int i = -4; i <= 4; ++i) {
    for (int j = -4; j <= 4; ++j) {
      if (i * i + j * j > 16) continue;
      const double dx = offsets[i + 4], dy = offsets[j + 4];
      samples[n++] = {i, j, std::sqrt(radius * radius - (dx * dx + dy * dy))};
    }
  }
}

double Heightfield::sphere_rest_height(double x, double y, double radius) const {
  return sphere_rest_height(x, y, SphereFootprint(radius));
}

double Heightfield::sphere_rest_height(double x, double y, const SphereFootprint& foot) const {
  // The planner asks this of every swinging foot at every step. A footprint wholly inside the
  // grid (the usual case) is sampled without the outside policy's checks, by the arithmetic
  // interpolate() does, so the answer is the same to the bit as height()'s: each sample
  // column's cell and weight are found once, and so is its blend along x on each grid row
  // the footprint touches (the nine sample rows fall on a few grid rows: samples are
  // radius / 4 apart, cells a resolution), leaving each sample the blend of two of those
  // along y.
  // The highest of the centre and every sample lifted, the surface's height at sample (i, j)
  // from `surface`, in one order whichever way it is found.
  const auto resting = [&](const auto& surface) {
    double best = surface(0, 0) + foot.radius;
    for (const SphereFootprint::Sample& s : foot.samples) {
      best = std::max(best, surface(s.i, s.j) + s.lift);
    }
    return best;
  };
  const double r = foot.radius;
  if (!(inside(x - r, y - r) && inside(x + r, y + r))) {
    return resting(
        [&](int i, int j) { return height(x + foot.offsets[i + 4], y + foot.offsets[j + 4]); });
  }
  std::array<GridAxis, 9> columns{}, rows{};
  for (std::size_t k = 0; k < 9; ++k) {
    columns[k] = grid_axis(x + foot.offsets[k], origin_.x(), resolution_, nx_);
    rows[k] = grid_axis(y + foot.offsets[k], origin_.y(), resolution_, ny_);
  }
  // The grid rows touched run from the first sample row's cell to the last one's + 1: at most
  // kMaxRows while the radius is below 2.5 cells (a 12 mm foot on a 5 mm grid: 2.4); a
  // larger footprint blends each sample from its four corners.
  constexpr int kMaxRows = 6;
  const int first_row = rows.front().cell;
  const int row_count = rows.back().cell + 2 - first_row;
  if (row_count > kMaxRows) {
    return resting([&](int i, int j) { return bilinear(*this, columns[i + 4], rows[j + 4]); });
  }
  std::array<std::array<double, kMaxRows>, 9> along_x;  // [sample column][grid row - first]
  for (std::size_t k = 0; k < 9; ++k) {
    const int ix = columns[k].cell;
    const double tx = columns[k].weight;
    for (int row = 0; row < row_count; ++row) {
      const int iy = first_row + row;
      along_x[k][row] = (1 - tx) * at(ix, iy) + tx * at(ix + 1, iy);
    }
  }
  return resting([&](int i, int j) {
    const GridAxis& row = rows[j + 4];
    const std::array<double, kMaxRows>& blends = along_x[i + 4];
    const int below = row.cell - first_row;
    return (1 - row.weight) * blends[below] + row.weight * blends[below + 1];
  });
}

}  // namespace gaitlab
