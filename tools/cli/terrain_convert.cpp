#include "terrain_convert.hpp"

#include <png.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "gaitlab/common/diagnostics.hpp"
#include "gaitlab/common/format.hpp"
#include "gaitlab/pipeline/output_files.hpp"

namespace gaitlab::cli {
namespace {

std::string number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.9g", v);
  return text;
}

// Row r of the file is grid row ny - 1 - r: files have their top row at the north edge.
std::string ascii_grid(const Heightfield& t) {
  const Eigen::Vector2d corner = t.origin() - Eigen::Vector2d::Constant(0.5 * t.resolution());
  std::string s = "ncols " + std::to_string(t.nx()) + "\nnrows " + std::to_string(t.ny()) +
                  "\nxllcorner " + number(corner.x()) + "\nyllcorner " + number(corner.y()) +
                  "\ncellsize " + number(t.resolution()) + "\nNODATA_value -9999\n";
  for (int r = 0; r < t.ny(); ++r) {
    const int iy = t.ny() - 1 - r;
    for (int ix = 0; ix < t.nx(); ++ix) {
      if (ix > 0) s += ' ';
      s += t.measured_at(ix, iy) ? number(t.at(ix, iy)) : "-9999";
    }
    s += '\n';
  }
  return s;
}

void append_png_bytes(png_structp png, png_bytep data, png_size_t length) {
  auto* out = static_cast<std::string*>(png_get_io_ptr(png));
  out->append(reinterpret_cast<const char*>(data), length);
}

// A 16-bit grayscale PNG encoded by libpng into memory (so it can be written atomically).
std::string png_grid(const Heightfield& t, const std::string& output) {
  const double lo = t.min_height(), span = t.max_height() - t.min_height();
  std::vector<png_uint_16> samples(static_cast<std::size_t>(t.nx()) * t.ny());
  for (int r = 0; r < t.ny(); ++r)
    for (int ix = 0; ix < t.nx(); ++ix) {
      const double level = span > 0 ? (t.at(ix, t.ny() - 1 - r) - lo) / span * 65535.0 : 0.0;
      samples[static_cast<std::size_t>(r) * t.nx() + ix] =
          static_cast<png_uint_16>(std::lround(std::clamp(level, 0.0, 65535.0)));
    }
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  std::string bytes;
  if (info == nullptr || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw InputError({output, 0, 0}, "", "libpng could not encode the image");
  }
  png_set_write_fn(png, &bytes, append_png_bytes, nullptr);
  png_set_IHDR(png, info, static_cast<png_uint_32>(t.nx()), static_cast<png_uint_32>(t.ny()), 16,
               PNG_COLOR_TYPE_GRAY, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  png_set_swap(png);  // PNG stores 16-bit samples big-endian
  for (int r = 0; r < t.ny(); ++r)
    png_write_row(png, reinterpret_cast<png_bytep>(&samples[static_cast<std::size_t>(r) * t.nx()]));
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return bytes;
}

}  // namespace

std::string convert_terrain(const Heightfield& terrain, const std::string& source,
                            const std::string& output) {
  std::string ext = std::filesystem::path(output).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  if (ext != ".png" && ext != ".asc")
    throw InputError({output, 0, 0}, "", "the output must be a .png or an .asc file");
  const Eigen::Vector2d centre = 0.5 * (terrain.extent_min() + terrain.extent_max());
  std::string sidecar = "# terrain.heightmap stage written by `gaitlab terrain convert` from\n# " +
                        source + "\ntype: terrain.heightmap\nparams:\n  file: " +
                        std::filesystem::path(output).filename().string() +
                        "\n  resolution: " + number(terrain.resolution());
  if (ext == ".png") {
    write_file_atomically(output, png_grid(terrain, output));
    sidecar += "\n  height_range: [" + number(terrain.min_height()) + ", " +
               number(terrain.max_height()) + "]  # black..white; a gray level is " +
               number((terrain.max_height() - terrain.min_height()) / 65535.0) + " m";
  } else {
    write_file_atomically(output, ascii_grid(terrain));
  }
  sidecar += "\n  origin: [" + number(centre.x()) + ", " + number(centre.y()) + "]" +
             "\n  friction: " + number(terrain.friction(centre.x(), centre.y())) + "\n";
  const std::string sidecar_path = output + ".yaml";
  write_file_atomically(sidecar_path, sidecar);
  return sidecar_path;
}

}  // namespace gaitlab::cli
