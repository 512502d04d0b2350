// Where the core library lives and the folder lists users set in the environment: the one
// rule by which plugins (loader.cpp) and installed robots (robot_search.cpp) are found.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace gaitlab {

// The folder libgaitlab_core was loaded from: <build>/lib in a build tree, <prefix>/<libdir>
// once installed; empty if the dynamic loader cannot say.
std::filesystem::path core_library_folder();

// The folders of environment variable `name`, a ':'-separated list; none when it is unset.
std::vector<std::string> folders_from_environment(const char* name);

}  // namespace gaitlab
