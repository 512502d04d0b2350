// What the terrain sources share of their params (as backend_support.hpp holds the physics
// backends'): the ground's friction, a file's placement, and what height(x, y) answers
// outside the grid.
#pragma once

#include "gaitlab/plugin/export.hpp"
#include "gaitlab/terrain/heightfield.hpp"

namespace gaitlab {

// The ground's Coulomb friction coefficient: every terrain's `friction`.
inline constexpr ParamSpec kTerrainFrictionParam =
    real_param("friction", "0.8", 0.0, 10.0, "", "Coulomb friction coefficient");
// Where a terrain read from a file lies: the world position of its grid's centre.
inline constexpr ParamSpec kTerrainOriginParam =
    real_list_param("origin", "[0, 0]", -1e9, 1e9, "m", "world position of the grid's centre");

// Applies a terrain plugin's "outside" and "outside_height" params (see the macro below).
void apply_outside_policy(Heightfield& terrain, const Params& params);

}  // namespace gaitlab

// The two params every terrain plugin declares for what height(x, y) answers outside the grid.
#define GAITLAB_TERRAIN_OUTSIDE_PARAMS(DEFAULT)                                                \
  ::gaitlab::choice_param("outside", DEFAULT, "clamp|flat|error",                              \
                          "outside the grid: the nearest edge cell's height, a flat plane at " \
                          "outside_height, or an error"),                                      \
      ::gaitlab::real_param("outside_height", "0.0", -1e4, 1e4, "m",                           \
                            "height of the plane outside the grid (outside: flat)")
