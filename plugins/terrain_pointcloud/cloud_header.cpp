#include "cloud_header.hpp"

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <vector>

#include "gaitlab/common/diagnostics.hpp"

namespace gaitlab::cloud {
namespace {

[[noreturn]] void fail(const std::string& file, int line, const std::string& what) {
  throw InputError({file, line, 0}, "", what);
}

std::vector<std::string> words(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> out;
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

long long whole(const std::string& text, const std::string& file, int line, const char* what) {
  if (text.empty() || text.size() > 12 || !std::all_of(text.begin(), text.end(), ::isdigit)) {
    fail(file, line, std::string(what) + " '" + text + "' is not a whole number");
  }
  return std::stoll(text);
}

// An ascii body: the first `rows` non-empty lines after the header, from byte `at` (file
// line `line` + 1 on), each of `values` numbers. PCL's readers only warn about a short or
// long row and go on with whatever it makes of it.
void check_ascii_rows(const std::string& bytes, std::size_t at, int line, long long rows,
                      long long values, const std::string& file) {
  long long seen = 0;
  while (seen < rows) {
    if (at >= bytes.size()) {
      fail(file, line,
           "truncated: " + std::to_string(seen) + " rows of ascii data, the header declares " +
               std::to_string(rows));
    }
    const std::size_t end = std::min(bytes.find('\n', at), bytes.size());
    const std::string text = bytes.substr(at, end - at);
    at = end + 1;
    ++line;
    const auto w = words(text);
    if (w.empty()) continue;
    if (static_cast<long long>(w.size()) != values) {
      fail(file, line,
           "a point has " + std::to_string(w.size()) + " values, the header declares " +
               std::to_string(values));
    }
    ++seen;
  }
}

long long check_pcd(const std::string& bytes, const std::string& file) {
  std::vector<std::string> fields, sizes, types, counts;
  long long width = -1, height = -1, points = -1;
  std::string data;
  std::size_t at = 0;
  int line = 0;
  while (at < bytes.size() && data.empty()) {
    const std::size_t end = std::min(bytes.find('\n', at), bytes.size());
    const std::string text = bytes.substr(at, end - at);
    at = end + 1;
    ++line;
    if (line > 64) fail(file, line, "PCD header has no DATA line in its first 64 lines");
    const auto w = words(text);
    if (w.empty() || w[0][0] == '#') continue;
    const std::string& key = w[0];
    const std::vector<std::string> rest(w.begin() + 1, w.end());
    if (key == "FIELDS")
      fields = rest;
    else if (key == "SIZE")
      sizes = rest;
    else if (key == "TYPE")
      types = rest;
    else if (key == "COUNT")
      counts = rest;
    else if (key == "WIDTH" && rest.size() == 1)
      width = whole(rest[0], file, line, "WIDTH");
    else if (key == "HEIGHT" && rest.size() == 1)
      height = whole(rest[0], file, line, "HEIGHT");
    else if (key == "POINTS" && rest.size() == 1)
      points = whole(rest[0], file, line, "POINTS");
    else if (key == "DATA" && rest.size() == 1)
      data = rest[0];
    else if (key != "VERSION" && key != "VIEWPOINT")
      fail(file, line, "unknown PCD header line '" + key + "'");
  }
  if (data.empty()) fail(file, line, "PCD header ends without a DATA line");
  // PCL's header reader does not stop at DATA: it reads on while lines start with a header
  // key, and a second FIELDS or COUNT after DATA crashed its binary reader (fuzzing).
  {
    std::size_t next = at;
    int next_line = line;
    while (next < bytes.size()) {
      const std::size_t end = std::min(bytes.find('\n', next), bytes.size());
      const auto w = words(bytes.substr(next, std::min<std::size_t>(end - next, 64)));
      ++next_line;
      next = end + 1;
      if (!w.empty() && w[0][0] == '#') continue;
      static const char* const kKeys[] = {"VERSION",   "FIELDS", "COLUMNS", "SIZE",
                                          "TYPE",      "COUNT",  "WIDTH",   "HEIGHT",
                                          "VIEWPOINT", "POINTS", "DATA"};
      for (const char* key : kKeys) {
        if (!w.empty() && w[0] == key)
          fail(file, next_line,
               "header line '" + w[0] + "' after DATA (PCL would read it as header)");
      }
      break;
    }
  }
  if (fields.empty() || sizes.size() != fields.size() || types.size() != fields.size() ||
      (!counts.empty() && counts.size() != fields.size())) {
    fail(file, 0, "PCD header: FIELDS, SIZE, TYPE and COUNT do not list the same number of fields");
  }
  long long point_size = 0, values_per_point = 0;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    const long long size = whole(sizes[i], file, 0, "SIZE");
    const long long count = counts.empty() ? 1 : whole(counts[i], file, 0, "COUNT");
    if ((size != 1 && size != 2 && size != 4 && size != 8) ||
        (types[i] != "F" && types[i] != "I" && types[i] != "U")) {
      fail(file, 0,
           "PCD header: field '" + fields[i] + "' has size " + sizes[i] + " and type " + types[i]);
    }
    if (count < 1 || count > 1024)
      fail(file, 0, "PCD header: field '" + fields[i] + "' has COUNT " + std::to_string(count));
    const bool coordinate = fields[i] == "x" || fields[i] == "y" || fields[i] == "z";
    if (coordinate && (types[i] != "F" || size < 4 || count != 1)) {
      fail(file, 0, "PCD header: coordinate '" + fields[i] + "' must be one float of 4 or 8 bytes");
    }
    point_size += size * count;
    values_per_point += count;
  }
  for (const char* axis : {"x", "y", "z"}) {
    if (std::find(fields.begin(), fields.end(), axis) == fields.end()) {
      fail(file, 0, std::string("PCD has no '") + axis + "' field: not a cloud of 3D points");
    }
  }
  if (width < 0 || height < 0) fail(file, 0, "PCD header lacks WIDTH or HEIGHT");
  if (points < 0) points = width * height;
  if (points != width * height) fail(file, 0, "PCD header: POINTS is not WIDTH x HEIGHT");
  if (points == 0) fail(file, 0, "the cloud holds zero points");
  if (points > kMaxPoints)
    fail(file, 0,
         "the cloud declares " + std::to_string(points) + " points, more than gaitlab reads");
  const std::size_t body = at <= bytes.size() ? bytes.size() - at : 0;
  if (data == "binary") {
    if (static_cast<long long>(body) < points * point_size) {
      fail(file, 0,
           "truncated: " + std::to_string(body) + " bytes of binary data, the header declares " +
               std::to_string(points * point_size));
    }
  } else if (data == "binary_compressed") {
    if (body < 8) fail(file, 0, "truncated: binary_compressed data lacks its sizes");
    std::uint32_t compressed = 0, uncompressed = 0;
    std::memcpy(&compressed, bytes.data() + at, 4);
    std::memcpy(&uncompressed, bytes.data() + at + 4, 4);
    if (static_cast<long long>(uncompressed) != points * point_size) {
      fail(file, 0,
           "binary_compressed data unpacks to " + std::to_string(uncompressed) +
               " bytes, the header declares " + std::to_string(points * point_size));
    }
    if (compressed > body - 8)
      fail(file, 0, "truncated: compressed data shorter than its declared size");
  } else if (data != "ascii") {
    fail(file, line, "PCD DATA '" + data + "' is not ascii, binary or binary_compressed");
  } else if (body == 0) {
    fail(file, line, "the cloud declares points but holds no data");
  } else {
    check_ascii_rows(bytes, at, line, points, values_per_point, file);
  }
  return points;
}

long long check_ply(const std::string& bytes, const std::string& file) {
  std::size_t at = 0;
  int line = 0;
  long long vertices = -1;
  bool in_vertex = false, first_element = true, ended = false;
  long long vertex_size = 0;
  std::string format;
  std::vector<std::string> properties;
  while (at < bytes.size() && !ended) {
    const std::size_t end = std::min(bytes.find('\n', at), bytes.size());
    std::string text = bytes.substr(at, end - at);
    if (!text.empty() && text.back() == '\r') text.pop_back();
    at = end + 1;
    ++line;
    if (line > 256) fail(file, line, "PLY header has no end_header in its first 256 lines");
    const auto w = words(text);
    if (line == 1) {
      if (w.size() != 1 || w[0] != "ply") fail(file, 1, "not a PLY file (no 'ply' magic)");
      continue;
    }
    if (w.empty() || w[0] == "comment" || w[0] == "obj_info") continue;
    if (w[0] == "format" && w.size() == 3) {
      format = w[1];
      if (format != "ascii" && format != "binary_little_endian" && format != "binary_big_endian") {
        fail(file, line, "unknown PLY format '" + format + "'");
      }
    } else if (w[0] == "element" && w.size() == 3) {
      in_vertex = w[1] == "vertex";
      if (in_vertex) {
        if (!first_element) fail(file, line, "PLY: the vertex element must come first");
        vertices = whole(w[2], file, line, "vertex count");
      }
      first_element = false;
    } else if (w[0] == "property" && w.size() >= 3) {
      if (!in_vertex) continue;
      if (w[1] == "list") fail(file, line, "PLY: a list property in the vertex element");
      static const std::vector<std::pair<std::string, int>> kSizes = {
          {"char", 1},  {"uchar", 1},   {"int8", 1},   {"uint8", 1},  {"short", 2}, {"ushort", 2},
          {"int16", 2}, {"uint16", 2},  {"int", 4},    {"uint", 4},   {"int32", 4}, {"uint32", 4},
          {"float", 4}, {"float32", 4}, {"double", 8}, {"float64", 8}};
      const auto it = std::find_if(kSizes.begin(), kSizes.end(),
                                   [&](const auto& p) { return p.first == w[1]; });
      if (it == kSizes.end()) fail(file, line, "PLY: unknown property type '" + w[1] + "'");
      vertex_size += it->second;
      properties.push_back(w[2]);
    } else if (w[0] == "end_header") {
      ended = true;
    } else {
      fail(file, line, "unknown PLY header line '" + w[0] + "'");
    }
  }
  if (!ended) fail(file, line, "PLY header ends without end_header");
  if (format.empty()) fail(file, 0, "PLY header lacks its format line");
  if (vertices < 0) fail(file, 0, "PLY has no vertex element");
  if (vertices == 0) fail(file, 0, "the cloud holds zero points");
  if (vertices > kMaxPoints)
    fail(file, 0,
         "the cloud declares " + std::to_string(vertices) + " points, more than gaitlab reads");
  for (const char* axis : {"x", "y", "z"}) {
    if (std::find(properties.begin(), properties.end(), axis) == properties.end()) {
      fail(file, 0, std::string("PLY vertices have no '") + axis + "' property");
    }
  }
  const std::size_t body = at <= bytes.size() ? bytes.size() - at : 0;
  if (format != "ascii" && static_cast<long long>(body) < vertices * vertex_size) {
    fail(file, 0,
         "truncated: " + std::to_string(body) + " bytes of vertex data, the header declares " +
             std::to_string(vertices * vertex_size));
  }
  if (format == "ascii" && body == 0) fail(file, 0, "the cloud declares points but holds no data");
  if (format == "ascii")
    check_ascii_rows(bytes, at, line, vertices, static_cast<long long>(properties.size()), file);
  return vertices;
}

}  // namespace

long long check_cloud_header(const std::string& bytes, const std::string& file) {
  if (bytes.empty()) fail(file, 0, "the file is empty");
  std::string ext = std::filesystem::path(file).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  if (ext == ".pcd") return check_pcd(bytes, file);
  if (ext == ".ply") return check_ply(bytes, file);
  fail(file, 0, "unknown point cloud format '" + ext + "' (known: .pcd, .ply)");
}

}  // namespace gaitlab::cloud
