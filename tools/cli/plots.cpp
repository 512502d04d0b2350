#include "plots.hpp"

#include <spdlog/spdlog.h>

#include <cstdlib>
#include <filesystem>

#include "gaitlab/common/install_location.hpp"

namespace gaitlab::cli {
namespace fs = std::filesystem;
namespace {

std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (const char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

}  // namespace

bool run_plot_script(const std::string& script, const std::string& folder) {
  // Debian's interpreter first: python3-matplotlib is installed for it, not for whatever
  // other python3 may come first on PATH.
  std::error_code ec;
  const std::string python = fs::exists("/usr/bin/python3", ec) ? "/usr/bin/python3" : "python3";
  const std::string command = python + " " +
                              shell_quote((plot_scripts_folder() / script).string()) + " " +
                              shell_quote(folder) + " > /dev/null";
  if (std::system(command.c_str()) == 0) return true;
  spdlog::warn("no plots for {}: {} failed (is python3-matplotlib installed?)", folder, script);
  return false;
}

}  // namespace gaitlab::cli
