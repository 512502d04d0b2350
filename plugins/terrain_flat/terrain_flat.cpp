// terrain.flat: level ground of a given size, height and friction.
#include "gaitlab/plugin/export.hpp"
#include "gaitlab/plugin/terrain_support.hpp"
#include "gaitlab/terrain/terrain_tools.hpp"

namespace {

class FlatTerrain : public gaitlab::TerrainSource {
 public:
  explicit FlatTerrain(const gaitlab::Params& p)
      : params_(p),
        size_(p.real("size")),
        height_(p.real("height")),
        friction_(p.real("friction")),
        resolution_(p.real("resolution")) {}

  gaitlab::Heightfield produce(const gaitlab::TerrainRequest& /*request*/) override {
    gaitlab::Heightfield terrain =
        gaitlab::Heightfield::flat(size_, resolution_, height_, friction_);
    gaitlab::apply_outside_policy(terrain, params_);
    return terrain;
  }

 private:
  gaitlab::Params params_;
  double size_, height_, friction_, resolution_;
};

constexpr gaitlab::ParamSpec kParams[] = {
    gaitlab::real_param("size", "10.0", 0.1, 1e4, "m",
                        "side of the square of ground, centred on the origin"),
    gaitlab::real_param("height", "0.0", -1e4, 1e4, "m", "ground height"),
    gaitlab::kTerrainFrictionParam,
    GAITLAB_TERRAIN_OUTSIDE_PARAMS("clamp"),
    gaitlab::real_param("resolution", "0.5", 0.001, 100.0, "m",
                        "grid spacing (flat: only the grid's size)"),
};

}  // namespace

GAITLAB_PLUGIN(gaitlab::PluginKind::Terrain, FlatTerrain, "terrain.flat", "1.0.0",
               "flat ground: size, height, friction", kParams)
