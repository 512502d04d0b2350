// terrain.pointcloud and the core rasteriser: statistics per cell, recentring without loss,
// the filters, bad files; and the hexapod standing on a terrain made from a cloud.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "gaitlab/plugin/terrain_source.hpp"
#include "gaitlab/terrain/rasterise.hpp"
#include "gaitlab/terrain/terrain_tools.hpp"
#include "gaitlab/testing/plugin_test_kit.hpp"
#include "test_util.hpp"

namespace gaitlab {
namespace {

namespace kit = gaitlab::testing;
namespace fs = std::filesystem;

std::string write(const std::string& name, const std::string& bytes) {
  const std::string p = test::temp_path("cloud", name);
  std::ofstream(p, std::ios::binary) << bytes;
  return p;
}

// A binary PCD of doubles.
std::string pcd_doubles(const std::vector<std::array<double, 3>>& pts) {
  std::string s = "VERSION 0.7\nFIELDS x y z\nSIZE 8 8 8\nTYPE F F F\nCOUNT 1 1 1\nWIDTH " +
                  std::to_string(pts.size()) + "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " +
                  std::to_string(pts.size()) + "\nDATA binary\n";
  for (const auto& p : pts) s.append(reinterpret_cast<const char*>(p.data()), 24);
  return s;
}

Heightfield from_cloud(const std::string& path, const std::string& extra = "") {
  auto module =
      kit::load_module(std::string(GAITLAB_BUILD_PLUGIN_DIR) + "/gaitlab-terrain-pointcloud.so");
  return kit::create<TerrainSource>(module, "{file: " + path + extra + "}")->produce({0});
}

std::string error_of(const std::string& name, const std::string& bytes,
                     const std::string& extra = "") {
  const std::string path = write(name, bytes);
  try {
    from_cloud(path, extra);
  } catch (const std::exception& e) {
    fs::remove(path);
    return e.what();
  }
  fs::remove(path);
  return "";
}

TEST(Rasterise, EachStatisticOfACellsHeights) {
  // Cell (0, 0) holds heights 1..5 at its centre; the other three corners one point each.
  std::vector<CloudPoint> pts = {{0, 0, 1}, {0, 0, 5}, {0, 0, 3}, {0, 0, 2},
                                 {0, 0, 4}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}};
  const auto at = [&](const std::string& s, double pct = 90) {
    RasteriseOptions o;
    o.resolution = 1;
    o.statistic = parse_cell_statistic(s);
    o.percentile = pct;
    return rasterise(pts, o).at(0, 0);
  };
  EXPECT_EQ(at("max"), 5);
  EXPECT_EQ(at("min"), 1);
  EXPECT_EQ(at("mean"), 3);
  EXPECT_EQ(at("median"), 3);
  EXPECT_EQ(at("percentile", 75), 4);
  EXPECT_EQ(at("percentile", 0), 1);
  pts.push_back({NAN, 0, 0});  // non-finite points are skipped
  EXPECT_EQ(at("max"), 5);
  RasteriseOptions o;
  o.resolution = 1;
  EXPECT_THROW(rasterise(std::vector<CloudPoint>{{0, 0, 1}, {0.1f, 0.2f, 3}}, o),
               std::invalid_argument);
  EXPECT_THROW(rasterise(std::vector<CloudPoint>{{NAN, 0, 1}}, o), std::invalid_argument);
}

TEST(TerrainPointcloud, RecentresSurveyCoordinatesWithoutLosingMillimetres) {
  // A 1 m square at UTM coordinates, heights 300 m + 1 mm steps: in float the coordinates
  // alone would be 3-50 cm apart.
  std::vector<std::array<double, 3>> pts;
  for (int i = 0; i <= 10; ++i)
    for (int j = 0; j <= 10; ++j)
      pts.push_back({512000.1 + 0.1 * i, 5400000.2 + 0.1 * j, 300.0 + 0.001 * i});
  const Heightfield t =
      from_cloud(write("utm.pcd", pcd_doubles(pts)), ", resolution: 0.1, statistic: max");
  ASSERT_EQ(t.nx(), 11);
  ASSERT_EQ(t.ny(), 11);
  for (int i = 0; i <= 10; ++i) EXPECT_NEAR(t.at(i, 3), 0.001 * i, 1e-6) << i;
  EXPECT_NEAR(t.extent_min().x(), -0.5, 1e-6);  // centred on the origin
  const Heightfield scaled =
      from_cloud(write("utm2.pcd", pcd_doubles(pts)), ", resolution: 1, scale: 10, statistic: max");
  EXPECT_NEAR(scaled.at(10, 0), 0.1, 1e-5);  // 10 x larger: 1 m spacing, 1 cm steps
}

TEST(TerrainPointcloud, CropsAndRemovesOutliers) {
  const std::string sample = test::source_path("terrains/rubble_field.pcd");
  const Heightfield raw = from_cloud(sample, ", statistic: min");
  const Heightfield clean =
      from_cloud(sample, ", statistic: min, outlier_neighbours: 16, outlier_stddev: 1.0");
  // The sample's stray points lie 0.1-0.5 m off the ground, isolated; its ground is within
  // 2 mm of noise. Recentring put z = 0 at the lowest stray point, 0.5 m under the ground.
  EXPECT_LT(raw.min_height(), 0.01);
  EXPECT_GT(clean.min_height(), raw.min_height() + 0.3);
  const Heightfield cropped = from_cloud(sample, ", crop_box: [-0.5, -0.5, -10, 0.5, 0.5, 10]");
  EXPECT_NEAR((cropped.nx() - 1) * cropped.resolution(), 1.0, 0.03);
}

// The sample's vegetation tufts (tools/make_sample_cloud.py: 5-40 cm above the ground at
// three spots) are gone with ground extraction; the rubble (2-8 cm blocks) stays.
TEST(TerrainPointcloud, GroundExtractionRemovesVegetationAndKeepsRubble) {
  const std::string sample = test::source_path("terrains/rubble_field.pcd");
  // Low outliers go first: a morphological filter takes the lowest returns for ground.
  const std::string base = ", statistic: max, outlier_neighbours: 16";
  const Heightfield all = from_cloud(sample, base);
  const Heightfield ground = from_cloud(sample, base + ", ground: morphological");
  // Relief within 10 cm around the tuft at (0.5, 2.4) of the survey, (-1.0, 0.9) here
  // (recentred about the 3 x 3 m patch's centre).
  const auto relief = [](const Heightfield& h, double cx, double cy) {
    double lo = INFINITY, hi = -INFINITY;
    for (double x = cx - 0.1; x <= cx + 0.1; x += 0.02)
      for (double y = cy - 0.1; y <= cy + 0.1; y += 0.02) {
        lo = std::min(lo, h.height(x, y));
        hi = std::max(hi, h.height(x, y));
      }
    return hi - lo;
  };
  for (const auto& [x, y] : {std::pair{-1.0, 0.9}, {1.0, -0.9}, {0.7, 1.0}}) {
    EXPECT_GT(relief(all, x, y), 0.25) << x << ", " << y;
    EXPECT_LT(relief(ground, x, y), 0.1) << x << ", " << y;
  }
  // The rubble stays: the ground terrain still stands 2-8 cm blocks on the slope.
  EXPECT_GT(terrain_statistics(ground).slope_p90, 5.0);
  // Nothing above the rubble is left: the ground rises 0.02 * 3 + 0.01 * 3 = 0.09 m over the
  // 3 x 3 m patch, the tallest block stands 0.08 m over it, and the returns scatter by
  // 2 mm (at most 1 cm over 42,000 of them): 0.18 m. A tuft left standing would add 5-40 cm.
  // (Measured: 0.094 m.)
  EXPECT_LT(ground.max_height() - ground.min_height(), 0.09 + 0.08 + 0.01);
}

TEST(TerrainPointcloud, BadFilesGetOneClearMessage) {
  EXPECT_NE(error_of("empty.pcd", "").find("the file is empty"), std::string::npos);
  EXPECT_NE(error_of("junk.pcd", "hello\nworld\n").find("unknown PCD header line 'hello'"),
            std::string::npos);
  EXPECT_NE(
      error_of(
          "noxyz.pcd",
          "FIELDS a b c\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 2 3\n")
          .find("no 'x' field"),
      std::string::npos);
  EXPECT_NE(
      error_of("zero.pcd",
               "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 0\nHEIGHT 1\nPOINTS 0\nDATA ascii\n")
          .find("zero points"),
      std::string::npos);
  EXPECT_NE(
      error_of("absurd.pcd",
               "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 999999999999\nHEIGHT 1\nDATA binary\n")
          .find("more than gaitlab reads"),
      std::string::npos);
  std::string truncated = pcd_doubles({{0, 0, 0}, {1, 1, 1}, {2, 2, 2}});
  truncated.resize(truncated.size() - 30);
  EXPECT_NE(error_of("short.pcd", truncated)
                .find("truncated: 42 bytes of binary data, the header declares 72"),
            std::string::npos);
  EXPECT_NE(error_of("onecell.pcd", pcd_doubles({{0, 0, 0}, {0.001, 0.001, 1}}))
                .find("all points fall within one cell"),
            std::string::npos);
  EXPECT_NE(error_of("nan.pcd", pcd_doubles({{NAN, 0, 0}, {0, NAN, 1}})).find("no finite point"),
            std::string::npos);
  EXPECT_NE(error_of("bad.ply",
                     "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float "
                     "y\nend_header\n1 2\n3 4\n")
                .find("no 'z' property"),
            std::string::npos);
  EXPECT_NE(error_of("short.ply",
                     "ply\nformat binary_little_endian 1.0\nelement vertex 100\nproperty float x\n"
                     "property float y\nproperty float z\nend_header\nabc")
                .find("truncated: 3 bytes of vertex data, the header declares 1200"),
            std::string::npos);
  EXPECT_NE(error_of("magic.ply", "plx\n").find("not a PLY file"), std::string::npos);
  // Found by fuzzing: PCL only warns about ascii rows with too few or too many values.
  const std::string rows =
      "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
      "WIDTH 3\nHEIGHT 1\nPOINTS 3\nDATA ascii\n0 0 0\n1 1\n2 2 2\n";
  EXPECT_NE(error_of("rows.pcd", rows).find(":11: a point has 2 values, the header declares 3"),
            std::string::npos);
  EXPECT_NE(error_of("short.pcd", rows.substr(0, rows.size() - 10)).find("truncated: 1 rows"),
            std::string::npos);
  // ... and a second header after DATA crashed PCL's binary reader.
  EXPECT_NE(error_of("twice.pcd", pcd_doubles({{0, 0, 0}, {1, 1, 1}})
                                      .insert(pcd_doubles({{0, 0, 0}}).find("DATA binary\n") + 12,
                                              "FIELDS x y z\n"))
                .find(":11: header line 'FIELDS' after DATA"),
            std::string::npos);
  // ... and a handful of points kilometres apart made a 40-million-cell grid.
  std::vector<std::array<double, 3>> far = {{0, 0, 0}, {0.1, 0, 0}, {0, 8000, 0}};
  EXPECT_NE(error_of("spread.pcd", pcd_doubles(far)).find("fewer than one point per 100 cells"),
            std::string::npos);
}

// An airborne survey at the default 2 cm cells: the error describes the cloud and names a
// resolution that fits.
TEST(TerrainPointcloud, ACloudTooWideForItsResolutionIsDescribed) {
  std::vector<std::array<double, 3>> survey;
  for (int i = 0; i < 100; ++i) {
    for (int j = 0; j < 100; ++j) survey.push_back({i * 20.0, j * 20.0, 0.1 * (i % 7)});
  }
  const std::string error = error_of("survey.pcd", pcd_doubles(survey));
  EXPECT_NE(error.find("at resolution 0.02 m the grid has 9801198001 cells, more than 64 Mi "
                       "cells: 10000 points over 1980 x 1980 m, about 19.8 m apart; a "
                       "resolution of 2 m or coarser fits"),
            std::string::npos)
      << error;
}

TEST(TerrainPointcloud, ReadsAsciiPly) {
  std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float "
      "z\nend_header\n";
  ply += "0 0 0.1\n1 0 0.2\n0 1 0.3\n1 1 0.4\n";
  const Heightfield t =
      from_cloud(write("ok.ply", ply), ", resolution: 1, statistic: max, recentre: false");
  EXPECT_NEAR(t.at(1, 1), 0.4, 1e-6);
}

using test::run_cli;

TEST(TerrainPointcloud, TheHexapodStandsOnACloudTerrainWithEitherBackend) {
  for (const char* backend : {"physics.ode", "physics.bullet"}) {
    const std::string dir = test::temp_path("cloud", std::string("stand_") + backend);
    std::string log;
    ASSERT_EQ(run_cli("run " + test::source_path("configs/examples/stand_on_pointcloud.yaml") +
                          " --set physics.type=" + backend + " --set task.duration=2 --out " + dir,
                      &log),
              0)
        << log;
    std::ifstream in(dir + "/summary.json");
    const auto summary = nlohmann::json::parse(in);
    EXPECT_EQ(summary["run"]["completed"], true) << backend;
    EXPECT_EQ(summary["plugins"]["terrain"]["type"], "terrain.pointcloud");
    // Standing: over the last second the body stays still (its height within 3 mm) and
    // level, and it never sinks more than 1 cm below where it started (the nominal stance's
    // height over the ground at the centre; the feet stand on the ground around it, a few
    // millimetres higher or lower). Rigid feet on the cloud's 2 mm roughness chatter (two or
    // three feet touch at a time, with impulsive forces), so the contact state of one
    // instant is not the test.
    const auto rows = test::csv_rows(test::read_file(dir + "/timeseries.csv"));
    ASSERT_GT(rows.size(), 150u);
    const double z0 = rows.front().at("body_z[m]");
    double lo = 1e9, hi = -1e9;
    for (const auto& r : rows)
      EXPECT_GT(r.at("body_z[m]"), z0 - 0.01) << backend << " t = " << r.at("time[s]");
    double roll_lo = 1e9, roll_hi = -1e9, pitch_lo = 1e9, pitch_hi = -1e9;
    for (std::size_t k = rows.size() - 100; k < rows.size(); ++k) {
      lo = std::min(lo, rows[k].at("body_z[m]"));
      hi = std::max(hi, rows[k].at("body_z[m]"));
      roll_lo = std::min(roll_lo, rows[k].at("roll[rad]"));
      roll_hi = std::max(roll_hi, rows[k].at("roll[rad]"));
      pitch_lo = std::min(pitch_lo, rows[k].at("pitch[rad]"));
      pitch_hi = std::max(pitch_hi, rows[k].at("pitch[rad]"));
      // Level: the feet stand about 0.3 m apart, and one standing 3 mm higher than the
      // others (the cloud's 2 mm scatter, through each cell's 90th percentile) would tilt the
      // body by 0.01 rad. (Measured: under 2e-4 rad in both engines.)
      EXPECT_LT(std::abs(rows[k].at("roll[rad]")), 0.01) << backend;
      EXPECT_LT(std::abs(rows[k].at("pitch[rad]")), 0.01) << backend;
    }
    std::cout << backend << ": body height range over the last second " << hi - lo << " m\n";
    std::cout << backend << ": roll " << roll_lo << " .. " << roll_hi << ", pitch " << pitch_lo
              << " .. " << pitch_hi << " rad over the last second\n";
    // Both settle (0.02 mm measured). Bullet kept bouncing over a 6.7 mm range while the
    // servo's damping was 0.2 N m s/rad: the chatter of six feet held on uneven ground.
    EXPECT_LT(hi - lo, 0.003) << backend << ": body height range over the last second, m";
    fs::remove_all(dir);
  }
}

}  // namespace
}  // namespace gaitlab
