#include "gaitlab/terrain/rasterise.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <vector>

#include "gaitlab/common/format.hpp"
#include "gaitlab/terrain/terrain_tools.hpp"

namespace gaitlab {

CellStatistic parse_cell_statistic(const std::string& name) {
  if (name == "max") return CellStatistic::Max;
  if (name == "min") return CellStatistic::Min;
  if (name == "mean") return CellStatistic::Mean;
  if (name == "median") return CellStatistic::Median;
  if (name == "percentile") return CellStatistic::Percentile;
  throw std::invalid_argument("unknown cell statistic '" + name + "'");
}

namespace {

// "1,000 points over 8000 x 6000 m, about 219 m apart; a resolution of 500 m or coarser
// fits": what a user needs to pick a resolution for a cloud too sparse or too wide for one.
std::string describe_cloud(std::size_t points, double width, double depth, double limit_cells) {
  const double area = std::max(width, 1e-9) * std::max(depth, 1e-9);
  const double spacing = std::sqrt(area / static_cast<double>(points));
  // The finest 1, 2, 5 x 10^k whose grid has at most limit_cells cells.
  double fits = std::sqrt(area / limit_cells);
  const double decade = std::pow(10.0, std::floor(std::log10(fits)));
  for (const double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * decade >= fits) {
      fits = m * decade;
      break;
    }
  }
  char text[256];
  std::snprintf(text, sizeof text,
                "%zu points over %.6g x %.6g m, about %.3g m apart; a resolution of %.3g m or "
                "coarser fits",
                points, width, depth, spacing, fits);
  return text;
}

}  // namespace

Heightfield rasterise(std::span<const CloudPoint> points, const RasteriseOptions& o) {
  if (!(o.resolution > 0)) throw std::invalid_argument("resolution must be positive");
  float lo_x = std::numeric_limits<float>::infinity(), lo_y = lo_x, hi_x = -lo_x, hi_y = -lo_x;
  std::size_t finite = 0;
  for (const CloudPoint& p : points) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
    ++finite;
    lo_x = std::min(lo_x, p.x);
    hi_x = std::max(hi_x, p.x);
    lo_y = std::min(lo_y, p.y);
    hi_y = std::max(hi_y, p.y);
  }
  if (finite == 0) throw std::invalid_argument("the cloud holds no finite point");
  const double res = o.resolution;
  const double nxd = std::floor((hi_x - lo_x) / res + 0.5) + 1,
               nyd = std::floor((hi_y - lo_y) / res + 0.5) + 1;
  if (nxd < 2 || nyd < 2) {
    throw std::invalid_argument("all points fall within one cell row or column at resolution " +
                                std::to_string(res) + " m: no terrain to make");
  }
  // A grid mostly invented by hole filling is no measurement of the terrain (and costs
  // time): a few points kilometres apart made a 40-million-cell grid (found by fuzzing).
  const double max_cells = std::min(64.0 * 1024 * 1024, 100.0 * static_cast<double>(finite) + 1e4);
  if (nxd * nyd > max_cells) {
    const std::string why = nxd * nyd > 64.0 * 1024 * 1024 ? "more than 64 Mi cells"
                                                           : "fewer than one point per 100 cells";
    // As a double: a cloud spanning 1e17 m has more cells than any integer holds (fuzzing).
    char count[32];
    std::snprintf(count, sizeof count, "%.15g", nxd * nyd);
    throw std::invalid_argument("at resolution " + format_number(res) + " m the grid has " + count +
                                " cells, " + why + ": " +
                                describe_cloud(finite, hi_x - lo_x, hi_y - lo_y, max_cells) +
                                " (or crop the cloud)");
  }
  const int nx = static_cast<int>(nxd), ny = static_cast<int>(nyd);
  const std::size_t cells = static_cast<std::size_t>(nx) * ny;
  const double inv = 1.0 / res;
  const auto cell_of = [&](const CloudPoint& p) {
    const int ix = std::min(nx - 1, static_cast<int>(std::lround((p.x - lo_x) * inv)));
    const int iy = std::min(ny - 1, static_cast<int>(std::lround((p.y - lo_y) * inv)));
    return static_cast<std::size_t>(iy) * nx + ix;
  };
  std::vector<double> heights(cells, 0.0);
  std::vector<std::uint8_t> measured(cells, 0);
  if (o.statistic == CellStatistic::Max || o.statistic == CellStatistic::Min ||
      o.statistic == CellStatistic::Mean) {
    // One pass, an accumulator per cell.
    std::vector<std::uint32_t> count(cells, 0);
    for (const CloudPoint& p : points) {
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
      const std::size_t c = cell_of(p);
      const double z = p.z;
      if (count[c] == 0) {
        heights[c] = z;
      } else if (o.statistic == CellStatistic::Max) {
        heights[c] = std::max(heights[c], z);
      } else if (o.statistic == CellStatistic::Min) {
        heights[c] = std::min(heights[c], z);
      } else {
        heights[c] += z;
      }
      ++count[c];
    }
    for (std::size_t c = 0; c < cells; ++c) {
      if (count[c] == 0) continue;
      measured[c] = 1;
      if (o.statistic == CellStatistic::Mean) heights[c] /= count[c];
    }
  } else {
    // Counting sort of the heights by cell, then a selection within each cell. Each point's
    // cell is computed once and kept for the scatter pass (the rounding is most of the cost).
    constexpr std::uint32_t kSkip = std::numeric_limits<std::uint32_t>::max();
    std::vector<std::uint32_t> cell_index(points.size());
    std::vector<std::uint32_t> start(cells + 1, 0);
    for (std::size_t i = 0; i < points.size(); ++i) {
      const CloudPoint& p = points[i];
      if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z)) {
        cell_index[i] = static_cast<std::uint32_t>(cell_of(p));
        ++start[cell_index[i] + 1];
      } else {
        cell_index[i] = kSkip;
      }
    }
    for (std::size_t c = 0; c < cells; ++c) start[c + 1] += start[c];
    std::vector<float> z(finite);
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (std::size_t i = 0; i < points.size(); ++i) {
      if (cell_index[i] != kSkip) z[fill[cell_index[i]]++] = points[i].z;
    }
    const double q =
        o.statistic == CellStatistic::Median ? 0.5 : std::clamp(o.percentile, 0.0, 100.0) / 100.0;
    for (std::size_t c = 0; c < cells; ++c) {
      const std::uint32_t n = start[c + 1] - start[c];
      if (n == 0) continue;
      auto* first = z.data() + start[c];
      const auto k = static_cast<std::uint32_t>(std::lround(q * (n - 1)));
      std::nth_element(first, first + k, first + n);
      heights[c] = first[k];
      measured[c] = 1;
    }
  }
  const bool all_measured =
      std::all_of(measured.begin(), measured.end(), [](std::uint8_t m) { return m != 0; });
  if (!all_measured) fill_unmeasured(nx, ny, heights, measured);
  return Heightfield(nx, ny, res, {lo_x, lo_y}, std::move(heights), o.friction, {},
                     all_measured ? std::vector<std::uint8_t>{} : std::move(measured));
}

}  // namespace gaitlab
