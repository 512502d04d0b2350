#include "core_location.hpp"

#include <dlfcn.h>

#include <algorithm>
#include <cstdlib>

namespace gaitlab {

std::filesystem::path core_library_folder() {
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&core_library_folder), &info) == 0 ||
      info.dli_fname == nullptr) {
    return {};
  }
  return std::filesystem::path(info.dli_fname).parent_path();
}

std::vector<std::string> folders_from_environment(const char* name) {
  std::vector<std::string> folders;
  const char* env = std::getenv(name);
  if (env == nullptr) return folders;
  const std::string paths = env;
  std::size_t start = 0;
  while (start <= paths.size()) {
    const std::size_t end = std::min(paths.find(':', start), paths.size());
    if (end > start) folders.push_back(paths.substr(start, end - start));
    start = end + 1;
  }
  return folders;
}

}  // namespace gaitlab
