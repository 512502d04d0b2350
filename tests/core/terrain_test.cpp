// Terrain: the core grid's queries, hole filling, and the terrain plugins on sample and
// deliberately broken files.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>

#include "gaitlab/common/diagnostics.hpp"
#include "gaitlab/plugin/terrain_source.hpp"
#include "gaitlab/terrain/terrain_tools.hpp"
#include "gaitlab/testing/plugin_test_kit.hpp"
#include "test_util.hpp"

namespace gaitlab {
namespace {

namespace kit = gaitlab::testing;
namespace fs = std::filesystem;

constexpr std::uint64_t kRoughDigest = 15425969260141884079ull;  // see TerrainRough below

std::shared_ptr<const PluginModule> terrain_module(const std::string& name) {
  return kit::load_module(std::string(GAITLAB_BUILD_PLUGIN_DIR) + "/gaitlab-terrain-" + name +
                          ".so");
}

Heightfield produce(const std::string& name, const std::string& params, std::uint64_t seed = 0) {
  return kit::create<TerrainSource>(terrain_module(name), params)->produce({seed});
}

std::string write_temp(const std::string& name, const std::string& bytes) {
  const fs::path p =
      fs::temp_directory_path() / ("gaitlab_terrain_" + std::to_string(::getpid()) + "_" + name);
  std::ofstream(p, std::ios::binary) << bytes;
  return p.string();
}

// The error a terrain file gets, or "" if it loads.
std::string error_of(const std::string& name, const std::string& bytes,
                     const std::string& extra = "") {
  const std::string path = write_temp(name, bytes);
  try {
    produce("heightmap", "{file: " + path + ", resolution: 0.01" + extra + "}");
  } catch (const std::exception& e) {
    fs::remove(path);
    return e.what();
  }
  fs::remove(path);
  return "";
}

TEST(Heightfield, BilinearHeightNormalAndOutsidePolicies) {
  // z = 0.1 x + 0.2 y is reproduced exactly by bilinear interpolation.
  std::vector<double> h;
  for (int iy = 0; iy < 3; ++iy)
    for (int ix = 0; ix < 4; ++ix) h.push_back(0.1 * ix * 0.5 + 0.2 * iy * 0.5);
  Heightfield t(4, 3, 0.5, {0, 0}, h, 0.7);
  EXPECT_NEAR(t.height(0.8, 0.3), 0.1 * 0.8 + 0.2 * 0.3, 1e-15);
  EXPECT_LT((t.normal(0.6, 0.4) - Eigen::Vector3d(-0.1, -0.2, 1).normalized()).norm(), 1e-12);
  EXPECT_DOUBLE_EQ(t.friction(1.0, 0.5), 0.7);
  EXPECT_NEAR(t.height(10, 0), t.height(1.5, 0), 1e-15);  // clamp: the edge's height
  t.set_outside(OutsidePolicy::Flat, -2.0);
  EXPECT_DOUBLE_EQ(t.height(10, 0), -2.0);
  t.set_outside(OutsidePolicy::Error);
  EXPECT_THROW(t.height(10, 0), std::out_of_range);
  EXPECT_THROW(Heightfield(2, 2, 0.1, {0, 0}, {0, 0, std::nan(""), 0}, 0.8), std::invalid_argument);
}

TEST(Heightfield, HolesFillFromTheNearestMeasurements) {
  // A 5 x 1 strip... as 5 x 2: measured 1 at the left column, 5 at the right, holes between.
  std::vector<double> h = {1, 0, 0, 0, 5, 1, 0, 0, 0, 5};
  const std::vector<std::uint8_t> m = {1, 0, 0, 0, 1, 1, 0, 0, 0, 1};
  fill_unmeasured(5, 2, h, m);
  EXPECT_DOUBLE_EQ(h[1], 1.0);  // next to the left edge
  EXPECT_DOUBLE_EQ(h[3], 5.0);  // next to the right edge
  EXPECT_DOUBLE_EQ(h[2], 3.0);  // between them, equally near both
  std::vector<double> none(4, 0.0);
  EXPECT_THROW(fill_unmeasured(2, 2, none, std::vector<std::uint8_t>(4, 0)), std::invalid_argument);
}

// The rest height the plain way: every sample of the 9 x 9 footprint grid through height().
double plain_sphere_rest_height(const Heightfield& t, double x, double y, double r) {
  double best = t.height(x, y) + r;
  for (int i = -4; i <= 4; ++i) {
    for (int j = -4; j <= 4; ++j) {
      const double dx = r * i / 4, dy = r * j / 4;
      const double d2 = dx * dx + dy * dy;
      if (d2 <= r * r) best = std::max(best, t.height(x + dx, y + dy) + std::sqrt(r * r - d2));
    }
  }
  return best;
}

TEST(Heightfield, SphereRestsOnTheHighestPointUnderItsFootprint) {
  // Flat ground: the centre sits one radius up.
  const Heightfield flat = Heightfield::flat(1.0, 0.02, 0.25, 0.8);
  EXPECT_DOUBLE_EQ(flat.sphere_rest_height(0.1, -0.2, 0.012), 0.25 + 0.012);
  EXPECT_THROW(SphereFootprint(-0.01), std::invalid_argument);
  EXPECT_THROW(SphereFootprint(std::nan("")), std::invalid_argument);
  // A V-shaped groove along y, z = |x|: a sphere centred over it rests on its flanks, higher
  // than one radius above the groove's bottom (sqrt(2) r for walls at 45 degrees, less the
  // sampling's shortfall).
  std::vector<double> v;
  for (int iy = 0; iy < 11; ++iy)
    for (int ix = 0; ix < 11; ++ix) v.push_back(std::abs(ix - 5) * 0.01);
  const Heightfield groove(11, 11, 0.01, {-0.05, -0.05}, v, 0.8);
  const double over_groove = groove.sphere_rest_height(0, 0, 0.012);
  EXPECT_GT(over_groove, 0.012 * 1.3);
  EXPECT_LE(over_groove, 0.012 * std::sqrt(2.0) + 1e-15);

  // Rough ground, a foot of 12 mm on grids of 2 cm, 5 mm (up to six grid rows under the
  // footprint) and 4 mm (more: the plain blend of four corners) and footprints reaching over
  // the edge (the outside policy's way): the same bits as the plain evaluation.
  for (const double resolution : {0.02, 0.005, 0.004}) {
    const int n = 60;
    std::vector<double> h;
    for (int iy = 0; iy < n; ++iy)
      for (int ix = 0; ix < n; ++ix) h.push_back(0.03 * std::sin(1.7 * ix + 0.3 * iy * iy));
    const Heightfield rough(n, n, resolution, {-0.3, 0.1}, h, 0.8);
    const double side = (n - 1) * resolution;
    for (int k = 0; k < 4000; ++k) {
      const double x = -0.3 - 0.02 + (side + 0.04) * std::fmod(k * 0.6180339887498949, 1.0);
      const double y = 0.1 - 0.02 + (side + 0.04) * std::fmod(k * 0.7548776662466927, 1.0);
      ASSERT_EQ(rough.sphere_rest_height(x, y, 0.012), plain_sphere_rest_height(rough, x, y, 0.012))
          << "resolution " << resolution << " at (" << x << ", " << y << ")";
    }
  }
}
TEST(TerrainHeightmap, ReadsThe16BitSamplePng) {
  const Heightfield t =
      produce("heightmap", "{file: " + test::source_path("terrains/rough_16bit.png") +
                               ", resolution: 0.02, height_range: [0, 0.08]}");
  EXPECT_EQ(t.nx(), 256);
  EXPECT_EQ(t.ny(), 256);
  // The sample's flat start zone is gray 0.5 (32768 / 65535) in its middle: 0.04 m.
  EXPECT_NEAR(t.height(0, 0), 0.08 * 32768 / 65535, 1e-12);
  EXPECT_NEAR(t.extent_min().x(), -0.5 * 255 * 0.02, 1e-12);  // centred on the origin
}

TEST(TerrainHeightmap, ReadsPgmOf8And16Bits) {
  // 3 x 2 images; the first row of the file is the north (+y) edge.
  const std::string pgm8 =
      std::string("P5\n3 2\n255\n") + std::string("\x00\x80\xff\x10\x20\x30", 6);
  const Heightfield a = produce(
      "heightmap", "{file: " + write_temp("a.pgm", pgm8) + ", resolution: 1, height_scale: 0.01}");
  EXPECT_DOUBLE_EQ(a.at(1, 1), 0.01 * 0x80);  // north row, middle
  EXPECT_DOUBLE_EQ(a.at(2, 0), 0.01 * 0x30);  // south row, east
  const std::string pgm16 =
      std::string("P5\n2 2\n65535\n") + std::string("\x00\x01\xff\xff\x12\x34\x00\x00", 8);
  const Heightfield b = produce("heightmap", "{file: " + write_temp("b.pgm", pgm16) +
                                                 ", resolution: 1, height_range: [0, 1]}");
  EXPECT_DOUBLE_EQ(b.at(1, 1), 1.0);
  EXPECT_NEAR(b.at(0, 0), 0x1234 / 65535.0, 1e-15);
}

TEST(TerrainHeightmap, ReadsAnEsriGridWithNodataAndKeepsTheMask) {
  const Heightfield t =
      produce("heightmap", "{file: " + test::source_path("terrains/steps.asc") + "}");
  EXPECT_EQ(t.nx(), 80);
  EXPECT_DOUBLE_EQ(t.resolution(), 0.05);  // from the file's cellsize
  int filled = 0;
  for (int iy = 0; iy < t.ny(); ++iy)
    for (int ix = 0; ix < t.nx(); ++ix) filled += t.measured_at(ix, iy) ? 0 : 1;
  EXPECT_EQ(filled, 16);  // the 4 x 4 hole
  EXPECT_DOUBLE_EQ(t.max_height(), 0.06);
}

TEST(TerrainHeightmap, BadFilesGetOneClearMessage) {
  EXPECT_NE(error_of("empty.png", "").find("the file is empty"), std::string::npos);
  EXPECT_NE(error_of("magic.png", "not a png at all").find("not a readable PNG image"),
            std::string::npos);
  const std::string png =
      std::string("\x89PNG\r\n\x1a\n", 8) + std::string("\x00\x00\x00\x0dIHDR\x00\x00\x01", 11);
  EXPECT_NE(error_of("truncated.png", png).find("not a readable PNG image"), std::string::npos);
  // Found by fuzzing: a truncated PGM named .png was decoded by stb as a large blank image.
  EXPECT_NE(error_of("pgm.png", "P5\n4345 \n3456l").find("no PNG signature"), std::string::npos);
  EXPECT_NE(error_of("huge.pgm", "P5\n100000 100000\n255\n").find("more than the 16384 per side"),
            std::string::npos);
  EXPECT_NE(error_of("short.pgm", std::string("P5\n3 2\n255\n\x01\x02", 13))
                .find("truncated: 2 bytes of samples, the header declares 6"),
            std::string::npos);
  EXPECT_NE(error_of("magic.pgm", "P2\n2 2\n255\n1 2 3 4\n").find("not a binary PGM file"),
            std::string::npos);
  EXPECT_NE(error_of("one.pgm", std::string("P5\n1 1\n255\n\x05", 12)).find("at least 2 x 2"),
            std::string::npos);
  EXPECT_NE(error_of("nan.csv", "1,2\nnan,4\n").find(":2:1: 'nan' is not a finite number"),
            std::string::npos);
  EXPECT_NE(error_of("ragged.csv", "1,2,3\n4,5\n").find(":2:1: has 2 cells, the first row 3"),
            std::string::npos);
  EXPECT_NE(error_of("count.asc", "ncols 3\nnrows 2\ncellsize 1\n1 2 3 4 5\n")
                .find("holds 5 values, the header declares 3 x 2 = 6"),
            std::string::npos);
  EXPECT_NE(error_of("absurd.asc", "ncols 1e9\nnrows 1e9\ncellsize 1\n")
                .find("more than the 16384 per side"),
            std::string::npos);
  // Found by fuzzing: sizes beyond long long's range were cast before they were checked.
  EXPECT_NE(error_of("beyond.asc", "ncols 3e36\nnrows 6\ncellsize 1\n")
                .find(":1:7: the grid is 3e36 x 6 cells, more than the 16384 per side"),
            std::string::npos);
  EXPECT_NE(error_of("negative.asc", "ncols -3e36\nnrows 6\ncellsize 1\n")
                .find("the grid is -3e36 x 6: a terrain needs at least 2 x 2 cells"),
            std::string::npos);
  EXPECT_NE(error_of("nohead.asc", "1 2\n3 4\n").find("ESRI ASCII header lacks ncols"),
            std::string::npos);
  EXPECT_NE(
      error_of("allnodata.asc", "ncols 2\nnrows 2\ncellsize 1\nNODATA_value -1\n-1 -1\n-1 -1\n")
          .find("no cell of the grid holds a measured height"),
      std::string::npos);
  EXPECT_NE(error_of("what.tif", "II*").find("unknown heightmap format '.tif'"), std::string::npos);
}

// terrain.flat's params reach the ground: its height everywhere on it, its friction in every
// cell, its size as the grid's extent.
TEST(TerrainFlat, IsLevelAtItsHeightWithItsFriction) {
  const Heightfield g = produce("flat", "{size: 4, height: 0.25, friction: 0.35}");
  for (const double x : {-1.9, 0.0, 1.3}) {
    for (const double y : {-1.5, 0.4}) {
      EXPECT_EQ(g.height(x, y), 0.25) << x << ", " << y;
      EXPECT_EQ(g.friction(x, y), 0.35) << x << ", " << y;
    }
  }
  EXPECT_NEAR(g.extent_max().x() - g.extent_min().x(), 4.0, g.resolution());
  EXPECT_EQ(produce("flat", "{}").height(0.3, -0.2), 0.0);  // the default: z = 0
  EXPECT_EQ(produce("flat", "{}").friction(0.3, -0.2), 0.8);
}

// One feature by hand: coverage small enough that the first bump covers it, the flat zone
// far away. The bump's draws (centre, radius, height, sign) from the 64-bit Mersenne Twister
// as the generator's comment specifies them, and its height (1 - (r/R)^2)^3 at cells around
// its centre, written out here from that formula.
TEST(TerrainRough, OneFeatureIsTheFormulasBump) {
  const Heightfield g = produce("rough",
                                "{size: 4, resolution: 0.02, amplitude: 0.03, feature_size: 0.25, "
                                "coverage: 0.0001, flat_centre: [100, 100]}",
                                3);
  std::mt19937_64 rng(3 * 0x9E3779B97F4A7C15ull + 0);  // the task's seed 3, the stage's 0
  const auto unit = [&] { return static_cast<double>(rng() >> 11) * 0x1.0p-53; };
  const double half = 2.0, cx = -half + unit() * 2 * half, cy = -half + unit() * 2 * half;
  const double radius = 0.25 * (0.5 + unit());
  const double magnitude = 0.03 * (0.5 + 0.5 * unit());
  const double height = unit() < 0.5 ? -magnitude : magnitude;
  const int ic = static_cast<int>(std::lround((cx + half) / 0.02));
  const int jc = static_cast<int>(std::lround((cy + half) / 0.02));
  int checked = 0;
  for (const int di : {-5, 0, 3}) {
    for (const int dj : {-2, 0, 4}) {
      const int ix = ic + di, iy = jc + dj;
      if (ix < 0 || iy < 0 || ix >= g.nx() || iy >= g.ny()) continue;
      const double dx = -half + ix * 0.02 - cx, dy = -half + iy * 0.02 - cy;
      const double s = 1 - (dx * dx + dy * dy) / (radius * radius);
      EXPECT_NEAR(g.at(ix, iy), s > 0 ? height * s * s * s : 0.0, 1e-15) << ix << ", " << iy;
      ++checked;
    }
  }
  EXPECT_GE(checked, 4);
  EXPECT_EQ(g.at(0, 0), 0.0);  // far from the one bump
}

TEST(TerrainRough, TheSameSeedGivesTheSameTerrainAndTheStartIsFlat) {
  const std::string params = "{size: 4, resolution: 0.02, amplitude: 0.03, flat_radius: 0.4}";
  const Heightfield a = produce("rough", params, 7), b = produce("rough", params, 7),
                    c = produce("rough", params, 8);
  EXPECT_EQ(a.heights(), b.heights());
  EXPECT_NE(a.heights(), c.heights());
  for (double x : {0.0, 0.2, -0.3}) EXPECT_EQ(a.height(x, 0.1), 0.0) << x;
  const TerrainStatistics s = terrain_statistics(a);
  EXPECT_GT(s.max_height, 0.01);   // elevations
  EXPECT_LT(s.min_height, -0.01);  // and depressions
  EXPECT_LT(s.max_height, 0.07);   // overlapping bumps stay within a few amplitudes
  // Reproducible everywhere: gaitlab's generator uses no std distribution and no libm, so a
  // seed's terrain is fixed. This digest (FNV-1a of the heights' bytes) was recorded from
  // the generator as written; a change to it changes every user's terrain and must be
  // deliberate.
  std::uint64_t digest = 1469598103934665603ull;
  for (double v : a.heights()) {
    unsigned char b[sizeof v];
    std::memcpy(b, &v, sizeof v);
    for (unsigned char c : b) digest = (digest ^ c) * 1099511628211ull;
  }
  std::cout << "terrain.rough digest: " << digest << "\n";
  EXPECT_EQ(digest, kRoughDigest);
}

}  // namespace
}  // namespace gaitlab
