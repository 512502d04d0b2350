#include "gaitlab/common/install_location.hpp"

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
  // The loader's name for the library may run through a RUNPATH's "..": canonical, so that
  // its parent folders are the real ones (the Python extension finds the core through
  // $ORIGIN/../../..).
  std::error_code ec;
  const std::filesystem::path file = std::filesystem::weakly_canonical(info.dli_fname, ec);
  return (ec ? std::filesystem::path(info.dli_fname) : file).parent_path();
}

std::filesystem::path installed_data_folder() {
  const std::filesystem::path libdir = core_library_folder();
  if (libdir.empty()) return {};
  return (libdir / GAITLAB_LIBDIR_TO_DATADIR / "gaitlab").lexically_normal();
}

std::filesystem::path plot_scripts_folder() {
  std::error_code ec;
  std::filesystem::path installed = installed_data_folder();
  if (std::filesystem::exists(installed / "plot_run.py", ec)) return installed;
  return GAITLAB_SOURCE_TOOLS_DIR;
}

std::filesystem::path command_line_program() {
  return (core_library_folder() / GAITLAB_LIBDIR_TO_BINDIR / "gaitlab").lexically_normal();
}

std::filesystem::path python_package_folder() {
#if defined(GAITLAB_LIBDIR_TO_PYTHON_PACKAGE) && defined(GAITLAB_BUILD_PYTHON_PACKAGE)
  std::error_code ec;
  std::filesystem::path installed =
      (core_library_folder() / GAITLAB_LIBDIR_TO_PYTHON_PACKAGE).lexically_normal();
  if (std::filesystem::exists(installed / "__init__.py", ec)) return installed;
  return GAITLAB_BUILD_PYTHON_PACKAGE;
#else
  return {};
#endif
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
