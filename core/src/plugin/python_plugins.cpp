#include "gaitlab/plugin/python_plugins.hpp"

#include <dlfcn.h>

#include <filesystem>
#include <mutex>

#include "gaitlab/common/install_location.hpp"

namespace gaitlab {
namespace fs = std::filesystem;

namespace {

std::mutex& resolver_mutex() {
  static std::mutex m;
  return m;
}
PythonPluginResolver& installed_resolver() {
  static PythonPluginResolver resolver;
  return resolver;
}

PythonPluginResolver current_resolver() {
  const std::lock_guard<std::mutex> lock(resolver_mutex());
  return installed_resolver();
}

// The embedded interpreter: the package's host library initialises Python and imports the
// package, whose extension installs the resolver. Loaded RTLD_GLOBAL, as a python executable
// carries libpython: the extension modules Python then imports (numpy's, gaitlab's own)
// resolve the interpreter's symbols from it. Never unloaded: the interpreter lives as long
// as the process.
void start_python() {
  const fs::path package = python_package_folder();
  if (package.empty()) {
    throw PluginLoadError(
        "this gaitlab was built without its Python package (GAITLAB_WITH_PYTHON needs "
        "pybind11-dev), so it cannot run Python plugins");
  }
  const fs::path host = package / "libgaitlab_python_host.so";
  dlerror();
  void* handle = dlopen(host.c_str(), RTLD_NOW | RTLD_GLOBAL);
  if (handle == nullptr) {
    const char* err = dlerror();
    throw PluginLoadError(host.string() + ": cannot start Python: " +
                          (err != nullptr ? err : "unknown dlopen error"));
  }
  using Start = int (*)(const char* package_parent, char* message, std::size_t size);
  const auto start = reinterpret_cast<Start>(dlsym(handle, "gaitlab_python_host_start"));
  if (start == nullptr) {
    throw PluginLoadError(host.string() + ": no gaitlab_python_host_start (not gaitlab's host)");
  }
  char message[4096] = "";
  if (start(package.parent_path().c_str(), message, sizeof message) != 0) {
    throw PluginLoadError(host.string() + ": Python did not start: " + message);
  }
}

}  // namespace

bool is_python_type(const std::string& type) {
  return type.rfind(kPythonTypePrefix, 0) == 0;
}

void set_python_plugin_resolver(PythonPluginResolver resolver) {
  const std::lock_guard<std::mutex> lock(resolver_mutex());
  installed_resolver() = std::move(resolver);
}

std::shared_ptr<const PluginModule> find_python_plugin(const std::string& type,
                                                       const std::vector<std::string>& folders) {
  PythonPluginResolver resolver = current_resolver();
  if (!resolver) {
    static std::mutex start_mutex;
    const std::lock_guard<std::mutex> lock(start_mutex);
    if (!current_resolver()) start_python();
    resolver = current_resolver();
    if (!resolver) {
      throw PluginLoadError("Python started, but the gaitlab package installed no plugin resolver");
    }
  }
  return resolver(type, folders);
}

}  // namespace gaitlab
