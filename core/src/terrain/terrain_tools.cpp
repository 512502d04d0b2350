#include "gaitlab/terrain/terrain_tools.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "gaitlab/common/diagnostics.hpp"
#include "gaitlab/common/format.hpp"

namespace gaitlab {

std::string read_terrain_file(const std::string& path, std::uintmax_t max_bytes) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw InputError({path, 0, 0}, "", "file not found");
  if (std::filesystem::file_size(path, ec) > max_bytes) {
    throw InputError({path, 0, 0}, "",
                     "file is larger than " + std::to_string(max_bytes) + " bytes");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError({path, 0, 0}, "", "cannot be read");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void fill_unmeasured(int nx, int ny, std::vector<double>& heights,
                     const std::vector<std::uint8_t>& measured) {
  const std::size_t cells = static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny);
  if (heights.size() != cells || measured.size() != cells) {
    throw std::invalid_argument("fill_unmeasured: sizes do not match the grid");
  }
  std::vector<std::uint8_t> known(measured);
  std::deque<std::size_t> frontier;
  const auto neighbours = [&](std::size_t i, auto&& visit) {
    const int x = static_cast<int>(i % nx), y = static_cast<int>(i / nx);
    if (x > 0) visit(i - 1);
    if (x + 1 < nx) visit(i + 1);
    if (y > 0) visit(i - nx);
    if (y + 1 < ny) visit(i + nx);
  };
  std::size_t measured_count = 0;
  for (std::size_t i = 0; i < cells; ++i) {
    if (known[i] == 0) continue;
    ++measured_count;
    bool borders_hole = false;
    neighbours(i, [&](std::size_t j) { borders_hole = borders_hole || known[j] == 0; });
    if (borders_hole) frontier.push_back(i);
  }
  if (measured_count == 0)
    throw std::invalid_argument("no cell of the grid holds a measured height");
  // Breadth first from the measured cells: each hole takes the mean of the cells known
  // before it, so heights spread from the nearest measurements.
  std::vector<std::uint8_t> queued(known);
  std::deque<std::size_t> next;
  while (!frontier.empty()) {
    for (std::size_t i : frontier) {
      neighbours(i, [&](std::size_t j) {
        if (queued[j] == 0) {
          queued[j] = 1;
          next.push_back(j);
        }
      });
    }
    for (std::size_t j : next) {
      double sum = 0;
      int n = 0;
      neighbours(j, [&](std::size_t k) {
        if (known[k] != 0) {
          sum += heights[k];
          ++n;
        }
      });
      heights[j] = sum / n;
    }
    for (std::size_t j : next) known[j] = 1;
    frontier.swap(next);
    next.clear();
  }
}

TerrainStatistics terrain_statistics(const Heightfield& t) {
  TerrainStatistics s;
  s.nx = t.nx();
  s.ny = t.ny();
  s.resolution = t.resolution();
  s.size_x = (t.nx() - 1) * t.resolution();
  s.size_y = (t.ny() - 1) * t.resolution();
  s.min_height = t.min_height();
  s.max_height = t.max_height();
  double sum = 0;
  std::size_t filled = 0;
  for (double h : t.heights()) sum += h;
  s.mean_height = sum / static_cast<double>(t.heights().size());
  double sq = 0;
  for (double h : t.heights()) sq += (h - s.mean_height) * (h - s.mean_height);
  s.rms_height = std::sqrt(sq / static_cast<double>(t.heights().size()));
  std::vector<double> slopes;
  slopes.reserve(t.heights().size());
  for (int iy = 0; iy < t.ny(); ++iy) {
    for (int ix = 0; ix < t.nx(); ++ix) {
      if (!t.measured_at(ix, iy)) ++filled;
      // Central differences inside, one-sided at the edges.
      const int x0 = std::max(ix - 1, 0), x1 = std::min(ix + 1, t.nx() - 1);
      const int y0 = std::max(iy - 1, 0), y1 = std::min(iy + 1, t.ny() - 1);
      const double gx = (t.at(x1, iy) - t.at(x0, iy)) / ((x1 - x0) * t.resolution());
      const double gy = (t.at(ix, y1) - t.at(ix, y0)) / ((y1 - y0) * t.resolution());
      slopes.push_back(std::atan(std::hypot(gx, gy)) * 180.0 / std::numbers::pi);
    }
  }
  std::sort(slopes.begin(), slopes.end());
  const auto at = [&](double q) {
    return slopes[static_cast<std::size_t>(q * static_cast<double>(slopes.size() - 1))];
  };
  s.slope_median = at(0.5);
  s.slope_p90 = at(0.9);
  s.slope_max = slopes.back();
  s.filled_share = static_cast<double>(filled) / static_cast<double>(t.heights().size());
  return s;
}

std::string to_text(const TerrainStatistics& s) {
  std::ostringstream out;
  out.precision(4);
  out << "size:        " << s.nx << " x " << s.ny << " cells, " << s.size_x << " x " << s.size_y
      << " m\n"
      << "resolution:  " << s.resolution << " m\n"
      << "height:      " << s.min_height << " .. " << s.max_height << " m (mean " << s.mean_height
      << " m)\n"
      << "roughness:   RMS height " << s.rms_height << " m\n"
      << "slope:       median " << s.slope_median << " deg, 90% below " << s.slope_p90
      << " deg, max " << s.slope_max << " deg\n"
      << "filled:      " << 100.0 * s.filled_share << " % of cells (not measured)\n";
  return out.str();
}

}  // namespace gaitlab
