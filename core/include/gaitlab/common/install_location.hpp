// Where the core library lives, where an installed gaitlab keeps its data, and the folder
// lists users set in the environment: the one rule by which plugins (loader.cpp), installed
// robots (robot_search.cpp), the plot scripts and the replay player are found.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace gaitlab {

// The folder libgaitlab_core was loaded from: <build>/lib in a build tree, <prefix>/<libdir>
// once installed; empty if the dynamic loader cannot say.
std::filesystem::path core_library_folder();

// Where an installed core's data is, <prefix>/<datadir>/gaitlab (its robots/, configs/, ...),
// found from the core library's folder as GNUInstallDirs laid them out; empty if the dynamic
// loader cannot say. In a build tree it names a folder that does not exist.
std::filesystem::path installed_data_folder();

// Where plot_run.py and plot_study.py are: the installed data folder, where it holds them,
// else the source tree's tools/ (a build tree's core).
std::filesystem::path plot_scripts_folder();

// The gaitlab command line installed (or built) beside this core: <bindir>/gaitlab.
std::filesystem::path command_line_program();

// The gaitlab Python package beside this core: <libdir>/python3.X/site-packages/gaitlab
// once installed, else the build tree's python/gaitlab; empty when this build has none.
std::filesystem::path python_package_folder();

// The folders of environment variable `name`, a ':'-separated list; none when it is unset.
std::vector<std::string> folders_from_environment(const char* name);

}  // namespace gaitlab
