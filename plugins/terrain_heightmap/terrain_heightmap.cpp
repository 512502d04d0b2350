// terrain.heightmap: a terrain from a heightmap file: 8- or 16-bit grayscale PNG or PGM, an
// ESRI ASCII grid (.asc, NODATA cells filled and kept in the mask) or a CSV grid (empty cells
// filled likewise). The map is centred on `origin`; images and CSV grids have their top row
// at the north (+y) edge, as a map seen from above.
#include <cmath>

#include "gaitlab/common/diagnostics.hpp"

#include "gaitlab/plugin/export.hpp"
#include "gaitlab/plugin/terrain_support.hpp"
#include "gaitlab/terrain/terrain_tools.hpp"
#include "heightmap_reader.hpp"

namespace {

constexpr std::uintmax_t kMaxFileBytes = 1ull << 31;  // 2 GiB

class HeightmapTerrain : public gaitlab::TerrainSource {
 public:
  explicit HeightmapTerrain(const gaitlab::Params& p) : params_(p) {
    const auto& range = p.reals("height_range");
    if (!range.empty() && (range.size() != 2 || !(range[0] < range[1]))) {
      throw std::invalid_argument("height_range must be [min, max] with min < max");
    }
    if (p.reals("origin").size() != 2) throw std::invalid_argument("origin must be [x, y]");
  }

  gaitlab::Heightfield produce(const gaitlab::TerrainRequest&) override {
    const std::string& file = params_.text("file");
    const gaitlab::heightmap::RawGrid g =
        gaitlab::heightmap::read_heightmap(gaitlab::read_terrain_file(file, kMaxFileBytes), file);
    double resolution = params_.real("resolution");
    if (resolution == 0) {
      if (!g.cell_size) {
        throw gaitlab::InputError({file, 0, 0}, "resolution",
                                  "this format does not say its cell size: give params.resolution");
      }
      resolution = *g.cell_size;
    }
    std::vector<double> heights(g.values.size());
    const auto& range = params_.reals("height_range");
    for (std::size_t i = 0; i < heights.size(); ++i) {
      // Images map their gray range onto height_range when it is given.
      heights[i] = (!range.empty() && g.full_scale > 0)
                       ? range[0] + (range[1] - range[0]) * g.values[i] / g.full_scale
                       : params_.real("height_offset") + params_.real("height_scale") * g.values[i];
    }
    if (!g.measured.empty()) gaitlab::fill_unmeasured(g.nx, g.ny, heights, g.measured);
    const auto& origin = params_.reals("origin");
    const Eigen::Vector2d centre(origin[0], origin[1]);
    const Eigen::Vector2d corner = centre - 0.5 * resolution * Eigen::Vector2d(g.nx - 1, g.ny - 1);
    gaitlab::Heightfield terrain(g.nx, g.ny, resolution, corner, std::move(heights),
                                 params_.real("friction"), {}, g.measured);
    gaitlab::apply_outside_policy(terrain, params_);
    return terrain;
  }

 private:
  gaitlab::Params params_;
};

constexpr gaitlab::ParamSpec kParams[] = {
    gaitlab::path_param("file", nullptr,
                        "the heightmap: .png or .pgm (grayscale, 8 or 16 bit), .asc, .csv"),
    gaitlab::real_param("resolution", "0", 0.0, 1e4, "m",
                        "cell size; 0 takes it from the file (.asc only)"),
    gaitlab::real_param("height_scale", "1.0", -1e6, 1e6, "m per unit",
                        "height per gray level or grid unit"),
    gaitlab::real_param("height_offset", "0.0", -1e6, 1e6, "m", "added to every height"),
    gaitlab::real_list_param(
        "height_range", "[]", -1e6, 1e6, "m",
        "[min, max]: images map black..white onto it (instead of height_scale)"),
    gaitlab::kTerrainOriginParam,
    gaitlab::kTerrainFrictionParam,
    GAITLAB_TERRAIN_OUTSIDE_PARAMS("clamp"),
};

}  // namespace

GAITLAB_PLUGIN(gaitlab::PluginKind::Terrain, HeightmapTerrain, "terrain.heightmap", "1.0.0",
               "heightmap file: PNG/PGM (8/16-bit), ESRI ASCII grid, CSV grid", kParams)
