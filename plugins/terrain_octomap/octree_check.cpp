#include "octree_check.hpp"

#include <cmath>
#include <cstring>
#include <sstream>
#include <vector>

#include "gaitlab/common/diagnostics.hpp"

namespace gaitlab::octree {
namespace {

constexpr std::string_view kBinaryHeader = "# Octomap OcTree binary file";
constexpr std::string_view kFullHeader = "# Octomap OcTree file";

[[noreturn]] void fail(const std::string& file, int line, const std::string& what) {
  throw InputError({file, line, 0}, "", what);
}

[[noreturn]] void fail_at_byte(const std::string& file, std::size_t offset,
                               const std::string& what) {
  throw InputError({file, 0, 0}, "", "node data, byte " + std::to_string(offset) + ": " + what);
}

// What one node's record in the stream says: how many children it has, and how many of them
// are inner nodes whose own records follow, depth first.
struct NodeRecord {
  int children = 0;
  int inner = 0;
};

// Walks a stream of node records (`record_bytes` each, read by `read`) depth first from the
// root, counting the nodes (the root and every child) against the header's `declared` size.
// An inner node below `deepest_parent` has no room in the tree; its error names the byte at
// `child_bits` within the record. Returns the node count; `end` is where the stream ended.
template <class ReadRecord>
std::uint64_t walk_depth_first(std::string_view data, std::size_t base, std::uint64_t declared,
                               const std::string& file, std::size_t record_bytes,
                               std::size_t child_bits, int deepest_parent, ReadRecord read,
                               std::size_t& end) {
  // pending[d] = inner nodes at depth d still to be read.
  std::vector<int> pending(kTreeDepth + 1, 0);
  pending[0] = 1;
  int depth = 0;
  std::uint64_t nodes = 1;
  std::size_t at = 0;
  while (depth >= 0) {
    if (pending[depth] == 0) {
      --depth;
      continue;
    }
    --pending[depth];
    if (at + record_bytes > data.size())
      fail_at_byte(file, base + at, "the file ends inside the tree (truncated)");
    const NodeRecord node = read(at);
    nodes += static_cast<std::uint64_t>(node.children);
    if (nodes > declared)
      fail_at_byte(file, base + at,
                   "more nodes than the header's size " + std::to_string(declared));
    if (node.inner > 0) {
      if (depth > deepest_parent)
        fail_at_byte(file, base + at + child_bits,
                     "the tree nests deeper than " + std::to_string(kTreeDepth) + " levels");
      pending[depth + 1] = node.inner;
      ++depth;
    }
    at += record_bytes;
  }
  end = at;
  return nodes;
}

// The .bt stream: per inner node two bytes, two bits per child (01 occupied leaf, 10 free
// leaf, 11 inner node, 00 none). Nodes at depth kTreeDepth are leaves, so an inner node's
// children may be inner only down to kTreeDepth - 2.
std::uint64_t walk_binary(std::string_view data, std::size_t base, std::uint64_t declared,
                          const std::string& file, std::size_t& end) {
  const auto read = [&](std::size_t at) {
    NodeRecord node;
    for (int b = 0; b < 2; ++b) {
      const auto bits = static_cast<unsigned char>(data[at + b]);
      for (int child = 0; child < 4; ++child) {
        const unsigned state = (bits >> (2 * child)) & 3u;
        node.children += state != 0 ? 1 : 0;
        node.inner += state == 3 ? 1 : 0;
      }
    }
    return node;
  };
  return walk_depth_first(data, base, declared, file, 2, 0, kTreeDepth - 2, read, end);
}

// The .ot stream: per node a float log-odds, then one byte with a bit per existing child,
// every child a record of its own.
std::uint64_t walk_full(std::string_view data, std::size_t base, std::uint64_t declared,
                        const std::string& file, std::size_t& end) {
  const auto read = [&](std::size_t at) {
    float log_odds;
    std::memcpy(&log_odds, data.data() + at, sizeof log_odds);
    if (!std::isfinite(log_odds)) fail_at_byte(file, base + at, "a node's log-odds is not finite");
    const int children = __builtin_popcount(static_cast<unsigned char>(data[at + sizeof(float)]));
    return NodeRecord{children, children};
  };
  return walk_depth_first(data, base, declared, file, sizeof(float) + 1, sizeof(float),
                          kTreeDepth - 1, read, end);
}

}  // namespace

OctreeFile check_octree_file(std::string_view bytes, const std::string& file) {
  if (bytes.empty()) fail(file, 0, "the file is empty");
  OctreeFile out;
  bool have_size = false, have_res = false, have_data = false;
  std::size_t at = 0;
  int line = 0;
  while (at < bytes.size() && !have_data) {
    const std::size_t newline = bytes.find('\n', at);
    if (newline == std::string_view::npos || newline - at > 256)
      fail(file, line + 1, "not an OctoMap header line (no end of line within 256 bytes)");
    const std::string text(bytes.substr(at, newline - at));
    at = newline + 1;
    ++line;
    if (line > 64) fail(file, line, "the header has no 'data' line in its first 64 lines");
    if (line == 1) {
      if (text.rfind(kBinaryHeader, 0) == 0)
        out.format = Format::Binary;
      else if (text.rfind(kFullHeader, 0) == 0)
        out.format = Format::Full;
      else
        fail(file, 1,
             "not an OctoMap file: the first line is not '" + std::string(kBinaryHeader) +
                 "' or '" + std::string(kFullHeader) + "'");
      continue;
    }
    std::istringstream words(text);
    std::string key, value, extra;
    words >> key;
    if (key.empty() || key[0] == '#') continue;
    if (key == "data") {
      have_data = true;
      continue;
    }
    words >> value;
    if (value.empty() || (words >> extra))
      fail(file, line, "header line '" + text + "' is not 'key value'");
    if (key == "id") {
      out.id = value;
    } else if (key == "size") {
      if (value.size() > 12 || value.find_first_not_of("0123456789") != std::string::npos)
        fail(file, line, "size '" + value + "' is not a whole number");
      out.nodes = std::stoull(value);
      if (out.nodes > kMaxNodes)
        fail(file, line, "size " + value + " is more than " + std::to_string(kMaxNodes) + " nodes");
      have_size = true;
    } else if (key == "res") {
      char* parse_end = nullptr;
      out.resolution = std::strtod(value.c_str(), &parse_end);
      if (*parse_end != '\0' || !std::isfinite(out.resolution) || out.resolution < 1e-4 ||
          out.resolution > 100)
        fail(file, line, "res '" + value + "' is not a voxel size in [0.0001, 100] m");
      have_res = true;
    } else {
      fail(file, line, "unknown header key '" + key + "'");
    }
  }
  if (!have_data) fail(file, line, "the header ends without a 'data' line");
  if (out.id != "OcTree")
    fail(file, 0,
         out.id.empty() ? "the header names no tree type (id)"
                        : "tree type '" + out.id + "' is not supported: only OcTree");
  if (!have_res) fail(file, 0, "the header gives no resolution (res)");
  if (!have_size) fail(file, 0, "the header gives no node count (size)");
  if (out.nodes == 0) fail(file, 0, "the octree is empty (size 0)");
  out.data_offset = at;
  const std::string_view data = bytes.substr(at);
  std::size_t end = 0;
  const std::uint64_t counted = out.format == Format::Binary
                                    ? walk_binary(data, at, out.nodes, file, end)
                                    : walk_full(data, at, out.nodes, file, end);
  if (counted != out.nodes)
    fail(file, 0,
         "the header declares " + std::to_string(out.nodes) + " nodes, the data holds " +
             std::to_string(counted));
  if (end != data.size())
    fail_at_byte(file, at + end,
                 std::to_string(data.size() - end) + " bytes after the end of the tree");
  return out;
}

}  // namespace gaitlab::octree
