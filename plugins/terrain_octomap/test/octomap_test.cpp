// terrain.octomap: the walkable surface per column (floor, not ceiling; clearance; ceiling;
// occupancy threshold), both file formats, the sample room, and bad files that OctoMap's own
// reader would crash on.
#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "gaitlab/plugin/terrain_source.hpp"
#include "gaitlab/testing/plugin_test_kit.hpp"
#include "test_util.hpp"

namespace gaitlab {
namespace {

namespace kit = gaitlab::testing;
namespace fs = std::filesystem;

Heightfield from_octomap(const std::string& path, const std::string& extra = "") {
  auto module =
      kit::load_module(std::string(GAITLAB_BUILD_PLUGIN_DIR) + "/gaitlab-terrain-octomap.so");
  return kit::create<TerrainSource>(module, "{file: " + path + extra + "}")->produce({0});
}

std::string error_of(const std::string& name, const std::string& bytes) {
  const std::string path = test::temp_path("octo", name);
  std::ofstream(path, std::ios::binary) << bytes;
  std::string message;
  try {
    from_octomap(path);
  } catch (const std::exception& e) {
    message = e.what();
  }
  fs::remove(path);
  return message;
}

constexpr double kRes = 0.1;

// A 1 x 1 m patch (10 x 10 columns): floor voxels with tops at 0, free space above them up
// to 2 m; a 0.4 x 0.4 m table top at 0.6 m (voxel 0.5..0.6) in one corner; occupied ceiling
// voxels at 2.0..2.1 m over everything.
octomap::OcTree room_with_table(double table_log_odds = 5.0) {
  octomap::OcTree tree(kRes);
  for (int iy = 0; iy < 10; ++iy) {
    for (int ix = 0; ix < 10; ++ix) {
      const double x = (ix + 0.5) * kRes, y = (iy + 0.5) * kRes;
      const bool table = ix < 4 && iy < 4;
      tree.updateNode(octomap::point3d(x, y, -0.05), true);
      for (int iz = 0; iz < 20; ++iz) {
        const double z = (iz + 0.5) * kRes;
        if (table && iz == 5) {
          tree.setNodeValue(octomap::point3d(x, y, z), static_cast<float>(table_log_odds));
        } else {
          tree.updateNode(octomap::point3d(x, y, z), false);
        }
      }
      tree.updateNode(octomap::point3d(x, y, 2.05), true);
    }
  }
  return tree;
}

std::string write_tree(const octomap::OcTree& tree, const std::string& name, bool binary) {
  const std::string path = test::temp_path("octo", name);
  if (binary) {
    EXPECT_TRUE(tree.writeBinaryConst(path));
  } else {
    EXPECT_TRUE(tree.write(path));
  }
  return path;
}

// Height of the column whose centre is (x, y) in the tree's frame: the grid spans the tree's
// known space and is recentred on (0, 0), here by half a metre.
double height_at(const Heightfield& h, double x, double y) {
  return h.height(x - 0.5, y - 0.5);
}

TEST(OctomapTerrain, FloorNotCeilingAndTheTableOnlyWithRoomAboveIt) {
  const std::string path = write_tree(room_with_table(), "room.bt", true);
  // Clearance 0.3 m: the table top (1.4 m free above it) is walkable; the ceiling never is.
  const Heightfield with_table = from_octomap(path, ", clearance: 0.3");
  EXPECT_EQ(with_table.nx(), 10);
  EXPECT_NEAR(height_at(with_table, 0.15, 0.15), 0.6, 1e-9);
  EXPECT_NEAR(height_at(with_table, 0.75, 0.75), 0.0, 1e-9);
  EXPECT_NEAR(with_table.max_height(), 0.6, 1e-9);
  // A clearance taller than the room above the table (1.4 m) leaves the floor under it.
  const Heightfield floor_only = from_octomap(path, ", clearance: 1.45");
  EXPECT_NEAR(floor_only.max_height(), 0.0, 1e-9);
  // A ceiling below the table top ignores the table.
  EXPECT_NEAR(from_octomap(path, ", ceiling: 0.5").max_height(), 0.0, 1e-9);
  // Counting unknown space (above the ceiling voxels) as free makes the ceiling the surface.
  EXPECT_NEAR(from_octomap(path, ", unknown_is_free: true").max_height(), 2.1, 1e-9);
  fs::remove(path);
}

TEST(OctomapTerrain, OccupancyThresholdDecidesWhatIsSolid) {
  // The table top at log-odds 0.5 (probability 0.62) in the full format, which keeps it; the
  // floor voxels were hit once (probability 0.7).
  const std::string path = write_tree(room_with_table(0.5), "weak.ot", false);
  EXPECT_NEAR(from_octomap(path, ", occupancy_threshold: 0.5").max_height(), 0.6, 1e-9);
  EXPECT_NEAR(from_octomap(path, ", occupancy_threshold: 0.65").max_height(), 0.0, 1e-9);
  fs::remove(path);
}

// A map whose known space is mostly unseen columns is refused, not filled in.
TEST(OctomapTerrain, RefusesAMapWithFewerThanOneSurfaceColumnIn100) {
  auto tree = room_with_table();
  tree.updateNode(octomap::point3d(20.05, 20.05, 0.05), false);  // one free voxel far away
  const std::string path = write_tree(tree, "sparse.bt", true);
  try {
    from_octomap(path);
    ADD_FAILURE() << "a 201 x 201 column map with 100 columns seen was accepted";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("only 100 of 40401 columns"), std::string::npos)
        << e.what();
  }
  fs::remove(path);
}

TEST(OctomapTerrain, BinaryAndFullFormatsGiveTheSameSurface) {
  const auto tree = room_with_table();
  const std::string bt = write_tree(tree, "same.bt", true), ot = write_tree(tree, "same.ot", false);
  EXPECT_EQ(from_octomap(bt).heights(), from_octomap(ot).heights());
  fs::remove(bt);
  fs::remove(ot);
}

TEST(OctomapTerrain, SampleRoomGivesFloorRampAndStepsAndFillsThePillar) {
  const Heightfield h = from_octomap(test::source_path("terrains/steps_room.bt"));
  EXPECT_EQ(h.nx(), 150);
  EXPECT_EQ(h.ny(), 150);
  EXPECT_NEAR(h.height(0, 0), 0.0, 1e-9);
  EXPECT_NEAR(h.height(-0.61, 0.31), 0.04, 1e-9);  // first step
  EXPECT_NEAR(h.height(-1.31, 0.31), 0.12, 1e-9);  // third step
  EXPECT_NEAR(h.height(1.35, 0.31), 0.12, 1e-9);   // landing above the ramp
  EXPECT_NEAR(h.max_height(), 0.12, 1e-9);         // never the ceiling at 1.0 m
  int filled = 0;
  for (int iy = 0; iy < h.ny(); ++iy)
    for (int ix = 0; ix < h.nx(); ++ix) filled += h.measured_at(ix, iy) ? 0 : 1;
  EXPECT_EQ(filled, 100);  // the pillar's 10 x 10 columns
}

std::string bt_header(const std::string& size, const std::string& res = "0.1") {
  return "# Octomap OcTree binary file\nid OcTree\nsize " + size + "\nres " + res + "\ndata\n";
}

TEST(OctomapTerrain, BadFilesGetAClearErrorAndNeverReachOctoMapsReader) {
  EXPECT_NE(error_of("empty.bt", "").find("empty"), std::string::npos);
  EXPECT_NE(error_of("magic.bt", "# not an octomap\n").find(":1: not an OctoMap file"),
            std::string::npos);
  EXPECT_NE(error_of("nodata.bt", "# Octomap OcTree binary file\nid OcTree\nres 0.1\n")
                .find("without a 'data' line"),
            std::string::npos);
  EXPECT_NE(error_of("res.bt", bt_header("9", "nan")).find(":4: res 'nan'"), std::string::npos);
  EXPECT_NE(error_of("size.bt", bt_header("99999999999999")).find(":3: size"), std::string::npos);
  EXPECT_NE(error_of("color.ot", "# Octomap OcTree file\nid ColorOcTree\nsize 1\nres 0.1\ndata\n")
                .find("'ColorOcTree' is not supported"),
            std::string::npos);
  // A known OctoMap trap: a valid header and 200 KB of 0xFF overflow OctoMap's stack.
  EXPECT_NE(error_of("ff.bt", bt_header("400000000") + std::string(200000, '\xff'))
                .find("nests deeper than 16 levels"),
            std::string::npos);
  // A one-byte body: OctoMap would build nodes past the end of the file.
  EXPECT_NE(error_of("short.bt", bt_header("3") + "\x05").find("truncated"), std::string::npos);
  // Root with two free leaves, declared as four nodes: counts must agree.
  EXPECT_NE(error_of("count.bt", bt_header("4") + std::string("\x05\x00", 2))
                .find("declares 4 nodes, the data holds 3"),
            std::string::npos);
  EXPECT_NE(error_of("trailing.bt", bt_header("3") + std::string("\x05\x00\x00", 3))
                .find("1 bytes after the end of the tree"),
            std::string::npos);
  const float nan = NAN;
  std::string ot = "# Octomap OcTree file\nid OcTree\nsize 1\nres 0.1\ndata\n";
  ot.append(reinterpret_cast<const char*>(&nan), sizeof nan);
  ot.push_back('\0');
  EXPECT_NE(error_of("nan.ot", ot).find("log-odds is not finite"), std::string::npos);
  std::string deep = "# Octomap OcTree file\nid OcTree\nsize 400000000\nres 0.1\ndata\n";
  const float zero = 0;
  for (int i = 0; i < 40000; ++i) {
    deep.append(reinterpret_cast<const char*>(&zero), sizeof zero);
    deep.push_back('\xff');
  }
  EXPECT_NE(error_of("deep.ot", deep).find("nests deeper"), std::string::npos);
  // Found by fuzzing: a few coarse nodes made a 512 x 512 x 1024 voxel grid.
  const std::string coarse =
      test::source_path("tests/fuzz/regressions/octomap/coarse_nodes_sparse_columns_timeout");
  std::ifstream in(coarse, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(error_of("coarse.bt", bytes.substr(1)).find("crop or coarsen the map first"),
            std::string::npos);
  // Every message names the file.
  EXPECT_NE(error_of("named.bt", "x").find("named.bt"), std::string::npos);
}

}  // namespace
}  // namespace gaitlab
