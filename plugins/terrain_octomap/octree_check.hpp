// Checking an OctoMap file (.bt binary or .ot full) before OctoMap reads it. OctoMap 1.9.7's
// readers recurse once per nested node with no depth limit and no end-of-data check: a valid
// header followed by 200 KB of 0xFF bytes overflows the stack, a short body builds nodes past
// the end of the file (a known OctoMap trap). This walks the node stream itself, iteratively, with
// the octree's depth limit, and accepts only a stream that ends exactly where the file ends and
// holds the node count its header declares; only then are the bytes handed to OctoMap.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace gaitlab::octree {

enum class Format {
  Binary,  // .bt: two bytes of child states per inner node (free / occupied / inner)
  Full,    // .ot: each node's float log-odds, then one byte of child flags
};

// OctoMap's trees are 16 levels deep below the root.
inline constexpr int kTreeDepth = 16;
// More nodes than this is refused (a .ot node holds 5 bytes: 2.5 GB).
inline constexpr std::uint64_t kMaxNodes = 500ull * 1000 * 1000;

struct OctreeFile {
  Format format = Format::Binary;
  std::string id;               // the tree type; only "OcTree" is accepted
  double resolution = 0;        // m, leaf voxel size
  std::uint64_t nodes = 0;      // the node count, as declared and as counted
  std::size_t data_offset = 0;  // where the node stream starts
};

// Throws InputError naming `file` (with the header line, or the byte offset in the node
// stream) when `bytes` is not a well-formed OcTree file.
OctreeFile check_octree_file(std::string_view bytes, const std::string& file);

}  // namespace gaitlab::octree
