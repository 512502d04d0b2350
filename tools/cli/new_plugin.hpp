// `gaitlab new-plugin KIND NAME`: writes a plugin project a third party builds against the
// installed gaitlab: the plugin's source, its unit test on gaitlab's test kit, and the
// CMakeLists that builds both. The downstream test builds every kind's output.
#pragma once

#include <string>

namespace gaitlab::cli {

// Writes the project for `kind` (physics, terrain, gait, controller or analyser) and `name`
// (lower case letters, digits and underscores, starting with a letter) into `folder`, which
// must not exist or be empty. Returns the files written, one per line. Throws
// std::invalid_argument (a bad kind or name, a folder in use) or std::runtime_error (a file
// that cannot be written).
std::string write_new_plugin(const std::string& kind, const std::string& name,
                             const std::string& folder);

}  // namespace gaitlab::cli
