// Shared terrain helpers: filling unmeasured cells, statistics, reading a terrain file
// (plugin/terrain_support.hpp holds what terrain plugins share of their params).
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "gaitlab/terrain/heightfield.hpp"

namespace gaitlab {

// Fills every cell whose mask is 0 with the mean of its already-known 4-neighbours, in order
// of distance (breadth first) from the measured cells: the nearest measured heights spread
// smoothly into holes. `heights` is row-major nx * ny. Throws std::invalid_argument when no
// cell is measured.
void fill_unmeasured(int nx, int ny, std::vector<double>& heights,
                     const std::vector<std::uint8_t>& measured);

struct TerrainStatistics {
  int nx = 0, ny = 0;
  double resolution = 0;                                   // m
  double size_x = 0, size_y = 0;                           // m
  double min_height = 0, max_height = 0, mean_height = 0;  // m
  double rms_height = 0;                                   // m, about the mean
  double slope_median = 0, slope_p90 = 0, slope_max = 0;   // degrees
  double filled_share = 0;  // share of cells that were filled, not measured
};
TerrainStatistics terrain_statistics(const Heightfield& terrain);
std::string to_text(const TerrainStatistics& s);

// A terrain file's bytes, or an InputError naming it (not found, larger than `max_bytes`,
// unreadable). Every file-reading terrain plugin reads through this.
std::string read_terrain_file(
    const std::string& path, std::uintmax_t max_bytes = std::numeric_limits<std::uintmax_t>::max());

}  // namespace gaitlab
