// Where a config's `robot:` file is looked for, so a config copied out of the repository
// still finds an installed robot by name.
#pragma once

#include <string>
#include <vector>

namespace gaitlab {

// After the config's own folder: each folder of GAITLAB_ROBOT_PATH (':'-separated), then the
// installed robots beside the core library (<prefix>/share/gaitlab/robots once installed,
// <build>/share/gaitlab/robots in a build tree: one rule for both).
std::vector<std::string> robot_search_folders();

// The file `name` (as the config gives it) names: an absolute path as it is; a relative one
// relative to `config_dir`, else to each of robot_search_folders(). Empty when no folder
// holds it; `searched` lists the folders looked in.
std::string find_robot_file(const std::string& name, const std::string& config_dir,
                            std::vector<std::string>& searched);

}  // namespace gaitlab
