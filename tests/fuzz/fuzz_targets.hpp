// The fuzz targets: each feeds one input through a real loader, the way a user's file would
// reach it. An input may be rejected (any std::exception); a crash, a sanitizer report, a
// hang, or a terrain with non-finite heights is a finding. Each returns whether the input
// loaded (replay.cpp --must-load holds the seeds that must to it). The same functions run under
// libFuzzer (fuzz_main.cpp) and, in every test build, over the kept inputs (replay.cpp).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace gaitlab::fuzz {

// The first byte picks the file type (.png, .pgm, .asc, .csv); the rest is the file.
bool heightmap(const std::uint8_t* data, std::size_t size);
// The first byte picks .pcd or .ply; the rest is the file.
bool cloud(const std::uint8_t* data, std::size_t size);
// The first byte picks .bt or .ot; the rest is the file.
bool octomap(const std::uint8_t* data, std::size_t size);
// The input is a pipeline config (with no plugins in the search path) and a robot file.
bool config(const std::uint8_t* data, std::size_t size);

// The input is a URDF (robot.urdf, no overlay) read by the importer; the first byte, when it
// is odd, adds an overlay asking for the inertia repair.
bool urdf(const std::uint8_t* data, std::size_t size);

using Target = bool (*)(const std::uint8_t*, std::size_t);
// The target of that name, or nullptr.
Target target_named(const std::string& name);

}  // namespace gaitlab::fuzz
