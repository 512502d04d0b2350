// Rasterising a point cloud into the core's heightfield: one statistic of the points' heights
// per cell, unmeasured cells filled and kept in the mask. No PCL here: the point-cloud plugin
// reads and filters with PCL, then hands its points to this.
#pragma once

#include <span>
#include <string>

#include "gaitlab/terrain/heightfield.hpp"

namespace gaitlab {

struct CloudPoint {
  float x, y, z;  // m, already recentred (small numbers: a float's step is ~1e-7 of them)
};

enum class CellStatistic { Max, Min, Mean, Median, Percentile };
CellStatistic parse_cell_statistic(const std::string& name);  // throws std::invalid_argument

struct RasteriseOptions {
  double resolution = 0.02;  // m
  CellStatistic statistic = CellStatistic::Max;
  double percentile = 90;  // for Percentile, in [0, 100]
  double friction = 0.8;
};

// The grid spans the points' bounding box (cells centred on multiples of the resolution from
// its lower corner). Non-finite points are skipped. Throws std::invalid_argument when no
// finite point remains, when the points span fewer than 2 x 2 cells, or when the grid would
// exceed 64 Mi cells, or when it would hold more than 100 cells per point (plus 10,000).
Heightfield rasterise(std::span<const CloudPoint> points, const RasteriseOptions& options);

}  // namespace gaitlab
