// Running the matplotlib scripts (tools/plot_run.py, tools/plot_study.py) on a folder.
#pragma once

#include <filesystem>
#include <string>

namespace gaitlab::cli {

// Runs SCRIPT (a file name in share/gaitlab once installed, else in the source tree's
// tools/) on `folder` with Debian's python3. Plots are a convenience on top of the result
// files: a failure (no matplotlib) is a warning on stderr, and false.
bool run_plot_script(const std::string& script, const std::string& folder);

}  // namespace gaitlab::cli
