// The core's terrain: a regular grid of heights with friction and a measured/filled mask.
// Terrain sources produce it; physics backends collide with it; planners read it.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace gaitlab {

// The footprint of a sphere resting on the ground, as Heightfield::sphere_rest_height
// samples it: a 9 x 9 grid of points radius / 4 apart, those within the radius, each with
// its lift (how far above that point the sphere's centre is when the sphere touches it).
// Made once per radius, so the lifts' square roots are not taken again at every call.
struct SphereFootprint {
  explicit SphereFootprint(double radius);  // throws std::invalid_argument unless >= 0, finite
  struct Sample {
    int i, j;     // the offset from the centre, in radius / 4
    double lift;  // sqrt(radius^2 - distance^2), m
  };
  double radius;
  std::array<double, 9> offsets;   // radius * k / 4 for k = -4 ... 4, m
  std::array<Sample, 49> samples;  // in rows of i, then j, from -4 to 4
};

// What height(x, y) and friends answer outside the grid.
enum class OutsidePolicy { Clamp, Flat, Error };

class Heightfield {
 public:
  // `heights` is row-major, ny rows of nx columns; cell (ix, iy) is centred at
  // origin + (ix, iy) * resolution. `friction` is one value per cell, or empty for
  // `default_friction` everywhere; `measured` is 1 for measured cells, 0 for filled ones,
  // or empty when every cell was measured. Throws std::invalid_argument on bad sizes or
  // non-finite values.
  Heightfield(int nx, int ny, double resolution, const Eigen::Vector2d& origin,
              std::vector<double> heights, double default_friction,
              std::vector<double> friction = {}, std::vector<std::uint8_t> measured = {});

  // A flat square grid of side `size`, centred on (0, 0), at `height`.
  static Heightfield flat(double size, double resolution, double height, double friction);

  int nx() const { return nx_; }
  int ny() const { return ny_; }
  double resolution() const { return resolution_; }          // m per cell
  const Eigen::Vector2d& origin() const { return origin_; }  // centre of cell (0, 0)
  double at(int ix, int iy) const { return heights_[index(ix, iy)]; }
  double friction_at(int ix, int iy) const;
  bool measured_at(int ix, int iy) const;
  const std::vector<double>& heights() const { return heights_; }
  double min_height() const { return min_height_; }
  double max_height() const { return max_height_; }
  Eigen::Vector2d extent_min() const { return origin_; }
  Eigen::Vector2d extent_max() const;

  void set_outside(OutsidePolicy policy, double flat_height = 0.0);
  // Bilinear height, m. Outside the grid per the outside policy (Error throws
  // std::out_of_range).
  double height(double x, double y) const;
  // Unit upward normal from the bilinear surface's gradient.
  Eigen::Vector3d normal(double x, double y) const;
  // Friction coefficient of the nearest cell.
  double friction(double x, double y) const;
  // Height of the centre of a sphere of `radius` resting on the surface with its centre
  // above (x, y), m: the highest point of the surface under it lifts it, not the one at its
  // centre (a foot in a dip rests on the dip's sides). Sampled every radius / 4.
  double sphere_rest_height(double x, double y, double radius) const;
  double sphere_rest_height(double x, double y, const SphereFootprint& footprint) const;

 private:
  std::size_t index(int ix, int iy) const { return static_cast<std::size_t>(iy) * nx_ + ix; }
  bool inside(double x, double y) const;
  double interpolate(double x, double y) const;  // bilinear, for a point inside()
  int nx_, ny_;
  double resolution_;
  Eigen::Vector2d origin_;
  std::vector<double> heights_;
  double default_friction_;
  std::vector<double> friction_;
  std::vector<std::uint8_t> measured_;
  double min_height_ = 0, max_height_ = 0;
  OutsidePolicy outside_ = OutsidePolicy::Clamp;
  double outside_height_ = 0;
};

}  // namespace gaitlab
