#include "gaitlab/robot/robot_search.hpp"

#include <filesystem>

#include "gaitlab/common/install_location.hpp"

namespace gaitlab {
namespace fs = std::filesystem;

std::vector<std::string> robot_search_folders() {
  std::vector<std::string> folders = folders_from_environment("GAITLAB_ROBOT_PATH");
  const fs::path data = installed_data_folder();
  if (!data.empty()) folders.push_back((data / "robots").string());
  return folders;
}

std::string find_robot_file(const std::string& name, const std::string& config_dir,
                            std::vector<std::string>& searched) {
  const fs::path given(name);
  std::error_code ec;
  if (given.is_absolute()) {
    searched = {given.parent_path().string()};
    return fs::is_regular_file(given, ec) ? given.lexically_normal().string() : std::string();
  }
  searched = {config_dir};
  for (const std::string& f : robot_search_folders()) searched.push_back(f);
  for (const std::string& folder : searched) {
    const fs::path candidate = (fs::path(folder) / given).lexically_normal();
    if (fs::is_regular_file(candidate, ec)) return candidate.string();
  }
  return "";
}

}  // namespace gaitlab
