// Checking a .pcd or .ply file's header before PCL reads it: PCL's readers have crashed on
// malformed files (pcl #2107, #2122, #2138, #5854), so gaitlab refuses what it can see is
// wrong first (missing x/y/z, inconsistent field lists, absurd or mismatched point counts,
// data shorter than declared) with a message naming the file.
#pragma once

#include <string>

namespace gaitlab::cloud {

// More points than this in one file is refused (8 GiB of xyz floats).
inline constexpr long long kMaxPoints = 700ll * 1000 * 1000;

// Throws InputError naming `file` (and the header line where there is one) when the header
// of `bytes` is malformed or does not match the file's length. Returns the number of points.
long long check_cloud_header(const std::string& bytes, const std::string& file);

}  // namespace gaitlab::cloud
