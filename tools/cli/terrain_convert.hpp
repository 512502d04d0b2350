// `gaitlab terrain convert`: any terrain to a heightmap file a colleague can load with
// terrain.heightmap, plus a sidecar OUTPUT.yaml that is that terrain stage, ready to paste
// into a config (file, resolution, height range, origin, friction).
#pragma once

#include <string>

#include "gaitlab/terrain/heightfield.hpp"

namespace gaitlab::cli {

// OUTPUT ends in .png (16-bit grayscale, heights mapped min..max onto 0..65535: a step of
// (max - min) / 65535) or .asc (ESRI ASCII grid, 9 significant digits, unmeasured cells as
// NODATA so they load as filled again). Both files are written atomically. Throws
// InputError naming OUTPUT for any other extension. Returns the sidecar's path.
std::string convert_terrain(const Heightfield& terrain, const std::string& source,
                            const std::string& output);

}  // namespace gaitlab::cli
