// terrain.rough: the chapter's "random regions of depression and elevation". Bumps of
// random sign, height and width are scattered over a square until they cover `coverage` of
// it; a flat zone is kept around the start. The generator is gaitlab's own arithmetic on a
// 64-bit Mersenne Twister (fully specified by the C++ standard) and compactly supported
// polynomial bumps (no libm calls), so a seed gives the same terrain, bit for bit, on every
// machine; std's distributions are implementation-defined and are not used.
#include <cmath>
#include <random>

#include "gaitlab/plugin/export.hpp"
#include "gaitlab/plugin/terrain_support.hpp"
#include "gaitlab/terrain/terrain_tools.hpp"

namespace {

// Uniform in [0, 1) from the top 53 bits: the same on every platform.
double unit(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

// (1 - s)^3 for s = (r / R)^2 < 1: smooth, flat at its rim, 1 at its centre.
double bump(double r2, double radius2) {
  if (r2 >= radius2) return 0.0;
  const double s = 1.0 - r2 / radius2;
  return s * s * s;
}

double smoothstep(double x) {
  if (x <= 0) return 0;
  if (x >= 1) return 1;
  return x * x * (3 - 2 * x);
}

class RoughTerrain : public gaitlab::TerrainSource {
 public:
  explicit RoughTerrain(const gaitlab::Params& p) : params_(p) {
    if (p.reals("flat_centre").size() != 2)
      throw std::invalid_argument("flat_centre must be [x, y]");
  }

  gaitlab::Heightfield produce(const gaitlab::TerrainRequest& request) override {
    const double size = params_.real("size"), res = params_.real("resolution");
    const double amplitude = params_.real("amplitude"), feature = params_.real("feature_size");
    const int n = static_cast<int>(std::lround(size / res)) + 1;
    if (static_cast<long long>(n) * n > 64ll * 1024 * 1024) {
      throw std::invalid_argument("size / resolution gives more than 64 Mi cells");
    }
    const double half = 0.5 * (n - 1) * res;
    std::vector<double> h(static_cast<std::size_t>(n) * n, 0.0);
    // The seed of the task, mixed with this stage's own so two rough terrains can differ.
    std::mt19937_64 rng(request.seed * 0x9E3779B97F4A7C15ull +
                        static_cast<std::uint64_t>(params_.integer("seed")));
    // Bumps of radius feature * [0.5, 1.5] until their discs' area reaches coverage * area.
    const double target = params_.real("coverage") * size * size;
    double covered = 0;
    while (covered < target) {
      const double cx = -half + unit(rng) * 2 * half, cy = -half + unit(rng) * 2 * half;
      const double radius = feature * (0.5 + unit(rng));
      const double height = amplitude * (0.5 + 0.5 * unit(rng)) * (unit(rng) < 0.5 ? -1.0 : 1.0);
      covered += 3.14159265358979 * radius * radius;
      const int x0 = std::max(0, static_cast<int>((cx - radius + half) / res));
      const int x1 = std::min(n - 1, static_cast<int>((cx + radius + half) / res) + 1);
      const int y0 = std::max(0, static_cast<int>((cy - radius + half) / res));
      const int y1 = std::min(n - 1, static_cast<int>((cy + radius + half) / res) + 1);
      for (int iy = y0; iy <= y1; ++iy) {
        for (int ix = x0; ix <= x1; ++ix) {
          const double dx = -half + ix * res - cx, dy = -half + iy * res - cy;
          h[static_cast<std::size_t>(iy) * n + ix] +=
              height * bump(dx * dx + dy * dy, radius * radius);
        }
      }
    }
    // The start zone: flat inside flat_radius, blending into the relief over one feature size.
    const auto& c = params_.reals("flat_centre");
    const double r_flat = params_.real("flat_radius");
    for (int iy = 0; iy < n; ++iy) {
      for (int ix = 0; ix < n; ++ix) {
        const double d = std::sqrt((-half + ix * res - c[0]) * (-half + ix * res - c[0]) +
                                   (-half + iy * res - c[1]) * (-half + iy * res - c[1]));
        h[static_cast<std::size_t>(iy) * n + ix] *= smoothstep((d - r_flat) / feature);
      }
    }
    gaitlab::Heightfield terrain(n, n, res, {-half, -half}, std::move(h), params_.real("friction"));
    gaitlab::apply_outside_policy(terrain, params_);
    return terrain;
  }

 private:
  gaitlab::Params params_;
};

constexpr gaitlab::ParamSpec kParams[] = {
    gaitlab::real_param("size", "8.0", 0.1, 1e3, "m", "side of the square, centred on the origin"),
    gaitlab::real_param("resolution", "0.02", 0.001, 10.0, "m", "grid spacing"),
    gaitlab::real_param("amplitude", "0.03", 0.0, 10.0, "m",
                        "largest height or depth of a feature"),
    gaitlab::real_param("feature_size", "0.25", 0.005, 100.0, "m", "typical radius of a feature"),
    gaitlab::real_param("coverage", "0.6", 0.0, 20.0, "",
                        "summed feature area over the square's area"),
    gaitlab::real_param("flat_radius", "0.4", 0.0, 1e3, "m", "radius of the flat start zone"),
    gaitlab::real_list_param("flat_centre", "[0, 0]", -1e6, 1e6, "m",
                             "centre of the flat start zone"),
    gaitlab::integer_param("seed", "0", 0, 9.0e15, "mixed with the task's seed"),
    gaitlab::kTerrainFrictionParam,
    GAITLAB_TERRAIN_OUTSIDE_PARAMS("clamp"),
};

}  // namespace

GAITLAB_PLUGIN(gaitlab::PluginKind::Terrain, RoughTerrain, "terrain.rough", "1.0.0",
               "procedural rough ground: random depressions and elevations, seeded", kParams)
