#include "gaitlab/robot/robot_search.hpp"

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>

namespace gaitlab {
namespace fs = std::filesystem;

std::vector<std::string> robot_search_folders() {
  std::vector<std::string> folders;
  if (const char* env = std::getenv("GAITLAB_ROBOT_PATH")) {
    const std::string paths = env;
    std::size_t start = 0;
    while (start <= paths.size()) {
      const std::size_t end = std::min(paths.find(':', start), paths.size());
      if (end > start) folders.push_back(paths.substr(start, end - start));
      start = end + 1;
    }
  }
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&robot_search_folders), &info) != 0 &&
      info.dli_fname != nullptr) {
    const fs::path libdir = fs::path(info.dli_fname).parent_path();
    folders.push_back((libdir.parent_path() / "share" / "gaitlab" / "robots").string());
  }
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
