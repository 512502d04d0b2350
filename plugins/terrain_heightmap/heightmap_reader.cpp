#include "heightmap_reader.hpp"

#include <stb_image.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "gaitlab/common/diagnostics.hpp"

namespace gaitlab::heightmap {
namespace {

std::string extension_of(const std::string& name) {
  std::string ext = std::filesystem::path(name).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  return ext;
}

[[noreturn]] void fail(const std::string& file, int line, int column, const std::string& what) {
  throw InputError({file, line, column}, "", what);
}

void check_size(const std::string& file, long long nx, long long ny) {
  if (nx < 2 || ny < 2)
    fail(file, 0, 0,
         "the grid is " + std::to_string(nx) + " x " + std::to_string(ny) +
             ": a terrain needs at least 2 x 2 cells");
  if (nx > kMaxSide || ny > kMaxSide || nx * ny > kMaxCells) {
    fail(file, 0, 0,
         "the grid is " + std::to_string(nx) + " x " + std::to_string(ny) +
             " cells, more than the " + std::to_string(kMaxSide) + " per side or " +
             std::to_string(kMaxCells) + " in all gaitlab reads");
  }
}

// PNG through stb_image: grayscale only, 8 or 16 bits.
RawGrid read_image(const std::string& bytes, const std::string& file) {
  if (bytes.size() > static_cast<std::size_t>(std::numeric_limits<int>::max()))
    fail(file, 0, 0, "file too large");
  // stb_image decodes whatever format it recognises, whatever the file is called: a
  // truncated PGM named .png decoded as a 4345 x 3456 image of zeros (found by fuzzing).
  // Only a PNG is read here.
  static constexpr char kSignature[] = "\x89PNG\r\n\x1a\n";
  if (bytes.compare(0, 8, kSignature, 8) != 0)
    fail(file, 0, 0, "not a readable PNG image: no PNG signature");
  const auto* data = reinterpret_cast<const stbi_uc*>(bytes.data());
  const int length = static_cast<int>(bytes.size());
  int w = 0, h = 0, channels = 0;
  if (stbi_info_from_memory(data, length, &w, &h, &channels) == 0) {
    fail(file, 0, 0, std::string("not a readable PNG image: ") + stbi_failure_reason());
  }
  check_size(file, w, h);
  if (channels != 1) {
    fail(file, 0, 0,
         "has " + std::to_string(channels) + " channels; a heightmap image must be grayscale");
  }
  RawGrid g;
  g.nx = w;
  g.ny = h;
  g.values.resize(static_cast<std::size_t>(w) * h);
  // Each row read into the grid's row ny - 1 - r: the image's top row is the north edge.
  const auto flipped_into_grid = [&](auto* pixels) {
    if (pixels == nullptr)
      fail(file, 0, 0, std::string("cannot be decoded: ") + stbi_failure_reason());
    for (int r = 0; r < h; ++r)
      for (int c = 0; c < w; ++c)
        g.values[static_cast<std::size_t>(h - 1 - r) * w + c] =
            pixels[static_cast<std::size_t>(r) * w + c];
    stbi_image_free(pixels);
  };
  int rw = 0, rh = 0, rc = 0;
  if (stbi_is_16_bit_from_memory(data, length) != 0) {
    flipped_into_grid(stbi_load_16_from_memory(data, length, &rw, &rh, &rc, 1));
    g.full_scale = 65535;
  } else {
    flipped_into_grid(stbi_load_from_memory(data, length, &rw, &rh, &rc, 1));
    g.full_scale = 255;
  }
  return g;
}

// Binary PGM (P5), read here rather than by stb_image: stb 2.27 (Debian 12) copies 16-bit
// samples without swapping them from the format's big-endian order and does not notice a
// truncated file, leaving the rest of the image uninitialised.
RawGrid read_pgm(const std::string& bytes, const std::string& file) {
  std::size_t at = 0;
  if (bytes.size() < 2 || bytes[0] != 'P' || bytes[1] != '5')
    fail(file, 1, 1, "not a binary PGM file (no P5 magic)");
  at = 2;
  // Header fields: whitespace separated, '#' comments to the end of a line.
  const auto field = [&](const char* name) -> long long {
    while (at < bytes.size()) {
      if (bytes[at] == '#') {
        while (at < bytes.size() && bytes[at] != '\n') ++at;
      } else if (std::isspace(static_cast<unsigned char>(bytes[at]))) {
        ++at;
      } else {
        break;
      }
    }
    long long v = 0;
    std::size_t digits = 0;
    while (at < bytes.size() && std::isdigit(static_cast<unsigned char>(bytes[at])) &&
           digits < 12) {
      v = 10 * v + (bytes[at++] - '0');
      ++digits;
    }
    if (digits == 0) fail(file, 0, 0, std::string("PGM header: no ") + name);
    return v;
  };
  const long long w = field("width"), h = field("height"), maxval = field("maximum gray value");
  check_size(file, w, h);
  if (maxval < 1 || maxval > 65535)
    fail(file, 0, 0, "PGM maximum gray value " + std::to_string(maxval) + " is outside 1..65535");
  if (at >= bytes.size() || !std::isspace(static_cast<unsigned char>(bytes[at])))
    fail(file, 0, 0, "PGM header is not followed by data");
  ++at;  // the single whitespace before the samples
  const std::size_t sample = maxval < 256 ? 1 : 2;
  const std::size_t need = static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * sample;
  if (bytes.size() - at < need) {
    fail(file, 0, 0,
         "truncated: " + std::to_string(bytes.size() - at) +
             " bytes of samples, the header declares " + std::to_string(need));
  }
  RawGrid g;
  g.nx = static_cast<int>(w);
  g.ny = static_cast<int>(h);
  g.full_scale = static_cast<double>(maxval);
  g.values.resize(static_cast<std::size_t>(w) * h);
  const auto* data = reinterpret_cast<const unsigned char*>(bytes.data() + at);
  for (long long r = 0; r < h; ++r) {
    for (long long c = 0; c < w; ++c) {
      const std::size_t k = static_cast<std::size_t>(r * w + c);
      const double v = sample == 1 ? data[k] : 256.0 * data[2 * k] + data[2 * k + 1];
      if (v > maxval) fail(file, 0, 0, "a sample exceeds the maximum gray value");
      g.values[static_cast<std::size_t>((h - 1 - r) * w + c)] = v;
    }
  }
  return g;
}

// Splits text into tokens with their line and column (1-based), on whitespace and, for CSV,
// commas; a line break ends a CSV row.
struct Token {
  std::string text;
  int line = 0, column = 0;
};

double parse_number(const Token& t, const std::string& file) {
  double v = 0;
  const char* begin = t.text.data();
  const char* end = begin + t.text.size();
  if (!t.text.empty() && *begin == '+') ++begin;
  const auto [ptr, ec] = std::from_chars(begin, end, v);
  if (ec != std::errc() || ptr != end)
    fail(file, t.line, t.column, "'" + t.text + "' is not a number");
  if (!std::isfinite(v)) fail(file, t.line, t.column, "'" + t.text + "' is not a finite number");
  return v;
}

RawGrid read_esri_ascii(const std::string& bytes, const std::string& file) {
  std::vector<Token> tokens;
  int line = 1, column = 1;
  for (std::size_t i = 0; i < bytes.size();) {
    const char c = bytes[i];
    if (c == '\n') {
      ++line;
      column = 1;
      ++i;
      continue;
    }
    if (std::isspace(static_cast<unsigned char>(c))) {
      ++column;
      ++i;
      continue;
    }
    Token t{"", line, column};
    while (i < bytes.size() && !std::isspace(static_cast<unsigned char>(bytes[i]))) {
      t.text += bytes[i++];
      ++column;
      if (t.text.size() > 64) fail(file, t.line, t.column, "a token longer than 64 characters");
    }
    tokens.push_back(std::move(t));
  }
  std::map<std::string, Token> header;
  std::size_t at = 0;
  static const char* const kKeys[] = {"ncols",     "nrows",     "xllcorner", "yllcorner",
                                      "xllcenter", "yllcenter", "cellsize",  "nodata_value"};
  while (at + 1 < tokens.size()) {
    std::string key = tokens[at].text;
    std::transform(key.begin(), key.end(), key.begin(),
                   [](unsigned char c) { return std::tolower(c); });
    if (std::find(std::begin(kKeys), std::end(kKeys), key) == std::end(kKeys)) break;
    header[key] = tokens[at + 1];
    at += 2;
  }
  for (const char* key : {"ncols", "nrows", "cellsize"}) {
    if (header.count(key) == 0) fail(file, 1, 1, std::string("ESRI ASCII header lacks ") + key);
  }
  const double ncols = parse_number(header["ncols"], file),
               nrows = parse_number(header["nrows"], file);
  if (ncols != std::floor(ncols) || nrows != std::floor(nrows)) {
    fail(file, header["ncols"].line, header["ncols"].column,
         "ncols and nrows must be whole numbers");
  }
  // Checked as numbers before they are cast: a number beyond long long's range has no cast.
  const std::string grid = "the grid is " + header["ncols"].text + " x " + header["nrows"].text;
  if (!(ncols >= 2 && nrows >= 2)) {
    fail(file, header["ncols"].line, header["ncols"].column,
         grid + ": a terrain needs at least 2 x 2 cells");
  }
  if (ncols > kMaxSide || nrows > kMaxSide) {
    fail(file, header["ncols"].line, header["ncols"].column,
         grid + " cells, more than the " + std::to_string(kMaxSide) + " per side gaitlab reads");
  }
  check_size(file, static_cast<long long>(ncols), static_cast<long long>(nrows));
  const double cell = parse_number(header["cellsize"], file);
  if (!(cell > 0))
    fail(file, header["cellsize"].line, header["cellsize"].column, "cellsize must be positive");
  std::optional<double> nodata;
  if (header.count("nodata_value") != 0) nodata = parse_number(header["nodata_value"], file);
  RawGrid g;
  g.nx = static_cast<int>(ncols);
  g.ny = static_cast<int>(nrows);
  g.cell_size = cell;
  const std::size_t cells = static_cast<std::size_t>(g.nx) * g.ny;
  if (tokens.size() - at != cells) {
    const Token& where = at < tokens.size() ? tokens.back() : header["cellsize"];
    fail(file, where.line, where.column,
         "holds " + std::to_string(tokens.size() - at) + " values, the header declares " +
             std::to_string(g.nx) + " x " + std::to_string(g.ny) + " = " + std::to_string(cells));
  }
  g.values.resize(cells);
  g.measured.assign(cells, 1);
  bool any_missing = false;
  for (std::size_t k = 0; k < cells; ++k) {
    const double v = parse_number(tokens[at + k], file);
    const std::size_t r = k / g.nx, c = k % g.nx;
    const std::size_t index = (g.ny - 1 - r) * g.nx + c;  // first row is the north edge
    if (nodata && v == *nodata) {
      g.measured[index] = 0;
      any_missing = true;
    } else {
      g.values[index] = v;
    }
  }
  if (!any_missing) g.measured.clear();
  return g;
}

RawGrid read_csv(const std::string& bytes, const std::string& file) {
  std::vector<std::vector<Token>> rows;
  std::istringstream in(bytes);
  std::string text;
  int line = 0;
  while (std::getline(in, text)) {
    ++line;
    if (!text.empty() && text.back() == '\r') text.pop_back();
    if (text.empty() || text[0] == '#') continue;
    std::vector<Token> row;
    int column = 1;
    std::size_t start = 0;
    while (true) {
      const std::size_t comma = text.find(',', start);
      std::string cell =
          text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
      const auto first = cell.find_first_not_of(" \t"), last = cell.find_last_not_of(" \t");
      cell = first == std::string::npos ? "" : cell.substr(first, last - first + 1);
      row.push_back(
          {cell, line, column + static_cast<int>(first == std::string::npos ? 0 : first)});
      if (comma == std::string::npos) break;
      column += static_cast<int>(comma - start) + 1;
      start = comma + 1;
    }
    if (!rows.empty() && row.size() != rows.front().size()) {
      fail(file, line, 1,
           "has " + std::to_string(row.size()) + " cells, the first row " +
               std::to_string(rows.front().size()));
    }
    rows.push_back(std::move(row));
    if (rows.size() > static_cast<std::size_t>(kMaxSide))
      check_size(file, 2, static_cast<long long>(rows.size()));
  }
  if (rows.empty()) fail(file, 0, 0, "holds no grid rows");
  check_size(file, static_cast<long long>(rows.front().size()),
             static_cast<long long>(rows.size()));
  RawGrid g;
  g.nx = static_cast<int>(rows.front().size());
  g.ny = static_cast<int>(rows.size());
  const std::size_t cells = static_cast<std::size_t>(g.nx) * g.ny;
  g.values.assign(cells, 0.0);
  g.measured.assign(cells, 1);
  bool any_missing = false;
  for (int r = 0; r < g.ny; ++r) {
    for (int c = 0; c < g.nx; ++c) {
      const Token& t = rows[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)];
      const std::size_t index = static_cast<std::size_t>(g.ny - 1 - r) * g.nx + c;
      if (t.text.empty()) {  // an empty cell is a missing measurement
        g.measured[index] = 0;
        any_missing = true;
      } else {
        g.values[index] = parse_number(t, file);
      }
    }
  }
  if (!any_missing) g.measured.clear();
  return g;
}

}  // namespace

RawGrid read_heightmap(const std::string& bytes, const std::string& name) {
  if (bytes.empty()) fail(name, 0, 0, "the file is empty");
  const std::string ext = extension_of(name);
  if (ext == ".png") return read_image(bytes, name);
  if (ext == ".pgm") return read_pgm(bytes, name);
  if (ext == ".asc") return read_esri_ascii(bytes, name);
  if (ext == ".csv") return read_csv(bytes, name);
  fail(name, 0, 0, "unknown heightmap format '" + ext + "' (known: .png, .pgm, .asc, .csv)");
}

}  // namespace gaitlab::heightmap
