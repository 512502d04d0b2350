// Reading heightmap files into a grid of raw values: 8- and 16-bit grayscale PNG and PGM
// (through stb_image), ESRI ASCII grids (.asc, with NODATA) and CSV grids. Kept apart from
// the plugin so the fuzz target drives exactly what the plugin reads.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace gaitlab::heightmap {

// Row 0 is the southern edge (y grows with the row), as the core's grids are; files store
// their northern row first and are flipped on reading.
struct RawGrid {
  int nx = 0, ny = 0;
  std::vector<double> values;          // row-major, nx * ny
  std::vector<std::uint8_t> measured;  // empty when every cell is measured
  std::optional<double> cell_size;     // m, when the file says (ESRI ASCII)
  double full_scale = 0;               // images: the largest gray level (255 or 65535); else 0
};

// The largest grid accepted: beyond this a file is a mistake, not a terrain (16384^2 cells
// of doubles would be 2 GiB).
inline constexpr long long kMaxCells = 64ll * 1024 * 1024;
inline constexpr int kMaxSide = 16384;

// Reads `bytes` of a file called `name` (its extension picks the format). Throws InputError
// naming the file, and the line:column for text formats, on anything malformed.
RawGrid read_heightmap(const std::string& bytes, const std::string& name);

}  // namespace gaitlab::heightmap
