// terrain.octomap: a terrain from an OctoMap (.bt or .ot): per column of voxels, the top of
// the walkable surface: the highest occupied voxel under an optional ceiling with a clearance
// of free space above it. An indoor scan thus gives the floor, not the ceiling (nothing known
// lies above a ceiling), and a table gives its top only if there is room to stand on it.
// Columns without such a voxel (walls, pillars, unscanned ground) are filled from their
// neighbours and kept in the mask as unmeasured.
//
// Bytes are checked (octree_check.cpp) before OctoMap reads them: its readers recurse without
// bound on crafted input.
#include <octomap/AbstractOcTree.h>
#include <octomap/OcTree.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>

#include "gaitlab/common/diagnostics.hpp"
#include "gaitlab/plugin/export.hpp"
#include "gaitlab/plugin/terrain_support.hpp"
#include "gaitlab/terrain/terrain_tools.hpp"
#include "octree_check.hpp"

namespace {

// The dense voxel grid the columns are scanned in is capped (one byte per voxel).
constexpr std::uint64_t kMaxVoxels = 64ull * 1024 * 1024;

enum Voxel : std::uint8_t { kUnknown = 0, kFree = 1, kOccupied = 2 };

std::unique_ptr<octomap::OcTree> read_tree(const std::string& bytes, const std::string& file) {
  const auto checked = gaitlab::octree::check_octree_file(bytes, file);
  std::istringstream stream(bytes);
  // OctoMap reports progress and errors on std::cerr; keep them for our own message instead.
  std::ostringstream chatter;
  struct Restore {
    std::streambuf* saved;
    ~Restore() { std::cerr.rdbuf(saved); }
  } restore{std::cerr.rdbuf(chatter.rdbuf())};
  if (checked.format == gaitlab::octree::Format::Binary) {
    auto tree = std::make_unique<octomap::OcTree>(checked.resolution);
    if (!tree->readBinary(stream))
      throw gaitlab::InputError({file, 0, 0}, "",
                                "OctoMap could not read the binary tree: " + chatter.str());
    return tree;
  }
  std::unique_ptr<octomap::AbstractOcTree> any(octomap::AbstractOcTree::read(stream));
  auto* tree = dynamic_cast<octomap::OcTree*>(any.get());
  if (tree == nullptr)
    throw gaitlab::InputError({file, 0, 0}, "",
                              "OctoMap could not read the tree: " + chatter.str());
  any.release();
  return std::unique_ptr<octomap::OcTree>(tree);
}

class OctomapTerrain : public gaitlab::TerrainSource {
 public:
  explicit OctomapTerrain(const gaitlab::Params& p) : params_(p) {
    if (p.reals("origin").size() != 2) throw std::invalid_argument("origin must be [x, y]");
  }

  gaitlab::Heightfield produce(const gaitlab::TerrainRequest&) override {
    const std::string& file = params_.text("file");
    const auto tree = read_tree(gaitlab::read_terrain_file(file), file);
    try {
      return surface_of(*tree);
    } catch (const std::invalid_argument& e) {
      throw gaitlab::InputError({file, 0, 0}, "", e.what());
    }
  }

 private:
  gaitlab::Heightfield surface_of(const octomap::OcTree& tree) const {
    const double res = tree.getResolution();
    double lo[3], hi[3];
    tree.getMetricMin(lo[0], lo[1], lo[2]);
    tree.getMetricMax(hi[0], hi[1], hi[2]);
    int n[3];
    std::uint64_t voxels = 1;
    for (int a = 0; a < 3; ++a) {
      n[a] = static_cast<int>(std::lround((hi[a] - lo[a]) / res));
      if (n[a] < 1) throw std::invalid_argument("the map holds no known voxel");
      voxels *= static_cast<std::uint64_t>(n[a]);
    }
    if (voxels > kMaxVoxels)
      throw std::invalid_argument("the map's known space spans " + std::to_string(voxels) +
                                  " voxels, more than " + std::to_string(kMaxVoxels) +
                                  ": crop or coarsen the map first");
    if (n[0] < 2 || n[1] < 2) throw std::invalid_argument("the map spans fewer than 2 x 2 columns");
    const auto index = [&](int ix, int iy, int iz) {
      return (static_cast<std::size_t>(iy) * n[0] + ix) * n[2] + iz;
    };
    std::vector<std::uint8_t> grid(voxels, kUnknown);
    const double threshold = params_.real("occupancy_threshold");
    for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
      const double size = it.getSize();
      const octomap::point3d c = it.getCoordinate();
      const double centre[3] = {c.x(), c.y(), c.z()};
      int first[3], last[3];
      for (int a = 0; a < 3; ++a) {
        first[a] =
            std::max(0, static_cast<int>(std::lround((centre[a] - 0.5 * size - lo[a]) / res)));
        last[a] =
            std::min(n[a], static_cast<int>(std::lround((centre[a] + 0.5 * size - lo[a]) / res)));
      }
      const std::uint8_t state = it->getOccupancy() > threshold ? kOccupied : kFree;
      for (int iy = first[1]; iy < last[1]; ++iy)
        for (int ix = first[0]; ix < last[0]; ++ix)
          for (int iz = first[2]; iz < last[2]; ++iz) grid[index(ix, iy, iz)] = state;
    }

    // Per column, top down: the first occupied voxel under the ceiling with `clearance`
    // metres of free voxels directly above it.
    const int needed = static_cast<int>(std::ceil(params_.real("clearance") / res - 1e-9));
    const double ceiling = params_.real("ceiling");
    const bool unknown_is_free = params_.boolean("unknown_is_free");
    std::vector<double> heights(static_cast<std::size_t>(n[0]) * n[1], 0.0);
    std::vector<std::uint8_t> measured(heights.size(), 0);
    std::size_t found = 0;
    for (int iy = 0; iy < n[1]; ++iy) {
      for (int ix = 0; ix < n[0]; ++ix) {
        int free_above = unknown_is_free ? needed : 0;  // above the map: unknown
        for (int iz = n[2] - 1; iz >= 0; --iz) {
          const std::uint8_t v = grid[index(ix, iy, iz)];
          const double top = lo[2] + (iz + 1) * res;
          if (v == kOccupied && free_above >= needed && top <= ceiling + 1e-9) {
            const std::size_t cell = static_cast<std::size_t>(iy) * n[0] + ix;
            heights[cell] = top;
            measured[cell] = 1;
            ++found;
            break;
          }
          free_above = (v == kFree || (v == kUnknown && unknown_is_free)) ? free_above + 1 : 0;
        }
      }
    }
    if (found == 0)
      throw std::invalid_argument("no column has an occupied voxel with " +
                                  std::to_string(params_.real("clearance")) +
                                  " m of free space above it under the ceiling");
    // A surface mostly invented by hole filling is no scan of the ground: a few coarse nodes
    // made a 512 x 512 grid of which 50 columns were seen (found by fuzzing).
    if (static_cast<double>(found) * 100 + 1e4 < static_cast<double>(heights.size()))
      throw std::invalid_argument("only " + std::to_string(found) + " of " +
                                  std::to_string(heights.size()) +
                                  " columns have a walkable surface: fewer than one in 100");
    gaitlab::fill_unmeasured(n[0], n[1], heights, measured);
    if (found == heights.size()) measured.clear();
    const auto& origin = params_.reals("origin");
    const Eigen::Vector2d corner =
        Eigen::Vector2d(origin[0], origin[1]) - 0.5 * res * Eigen::Vector2d(n[0] - 1, n[1] - 1);
    gaitlab::Heightfield terrain(n[0], n[1], res, corner, std::move(heights),
                                 params_.real("friction"), {}, std::move(measured));
    gaitlab::apply_outside_policy(terrain, params_);
    return terrain;
  }

  gaitlab::Params params_;
};

constexpr gaitlab::ParamSpec kParams[] = {
    gaitlab::path_param("file", nullptr,
                        "the OctoMap: .bt (binary) or .ot (full), tree type OcTree"),
    gaitlab::real_param("occupancy_threshold", "0.5", 0.0, 1.0, "",
                        "occupancy probability above which a voxel is occupied"),
    gaitlab::real_param("clearance", "0.3", 0.0, 100.0, "m",
                        "free space needed above a voxel for it to be walkable ground"),
    gaitlab::real_param("ceiling", "10000", -1e4, 1e4, "m",
                        "surfaces whose top is above this height are ignored"),
    gaitlab::bool_param("unknown_is_free", "false",
                        "count unknown voxels as free space for the clearance"),
    gaitlab::kTerrainOriginParam,
    gaitlab::kTerrainFrictionParam,
    GAITLAB_TERRAIN_OUTSIDE_PARAMS("clamp"),
};

}  // namespace

GAITLAB_PLUGIN(gaitlab::PluginKind::Terrain, OctomapTerrain, "terrain.octomap", "1.0.0",
               "OctoMap (.bt, .ot): the highest occupied voxel with free space above, per column",
               kParams)
