// Produces the terrain a run walks on.
#pragma once

#include <cstdint>

#include "gaitlab/terrain/heightfield.hpp"

namespace gaitlab {

struct TerrainRequest {
  std::uint64_t seed = 0;  // the task's seed, for procedural terrain
};

class TerrainSource {
 public:
  virtual ~TerrainSource() = default;
  // Throws InputError (naming the file) or std::exception on failure.
  virtual Heightfield produce(const TerrainRequest& request) = 0;
};

}  // namespace gaitlab
