// Finding, checking and opening plugin modules.
//
// A module is refused, with one message naming its file and the reason, when: the file is
// missing; it cannot be opened (an unresolved symbol: modules are opened with RTLD_NOW); it
// has no entry point; its descriptor has the wrong magic, ABI version or size, or is
// malformed; or it is asked for in a slot of another kind. Two modules offering one type
// name are refused together, naming both files.
#pragma once

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "gaitlab/plugin/abi.hpp"
#include "gaitlab/plugin/params.hpp"

namespace gaitlab {

class PluginLoadError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// An open, checked module. The library stays loaded while any PluginModule pointer or any
// object created from it lives.
class PluginModule {
 public:
  ~PluginModule();
  PluginModule(const PluginModule&) = delete;
  PluginModule& operator=(const PluginModule&) = delete;

  const std::string& path() const { return path_; }
  const PluginDescriptor& descriptor() const { return *descriptor_; }
  PluginKind kind() const { return descriptor_->kind; }
  std::string type_name() const { return descriptor_->type_name; }

  // Opens and checks the module at `path`; throws PluginLoadError("<path>: <reason>").
  static std::shared_ptr<const PluginModule> open(const std::string& path);

 private:
  PluginModule(std::string path, void* handle, const PluginDescriptor* descriptor);
  std::string path_;
  void* handle_;
  const PluginDescriptor* descriptor_;
};

// Destroys an object with its module's own destroy and keeps the module loaded until then.
template <class Interface>
struct PluginDeleter {
  std::shared_ptr<const PluginModule> module;
  void operator()(Interface* object) const {
    if (object != nullptr) module->descriptor().destroy(object);
  }
};
template <class Interface>
using PluginPtr = std::unique_ptr<Interface, PluginDeleter<Interface>>;

template <class Interface>
constexpr PluginKind kind_of();
class PhysicsBackend;
class TerrainSource;
class Gait;
class Controller;
class Analyser;
template <>
constexpr PluginKind kind_of<PhysicsBackend>() {
  return PluginKind::Physics;
}
template <>
constexpr PluginKind kind_of<TerrainSource>() {
  return PluginKind::Terrain;
}
template <>
constexpr PluginKind kind_of<Gait>() {
  return PluginKind::Gait;
}
template <>
constexpr PluginKind kind_of<Controller>() {
  return PluginKind::Controller;
}
template <>
constexpr PluginKind kind_of<Analyser>() {
  return PluginKind::Analyser;
}

// Checks that `module` is of `kind`; throws PluginLoadError naming the file otherwise.
void require_kind(const PluginModule& module, PluginKind kind);
// Calls the module's create; wraps what it throws in PluginLoadError naming the file.
void* create_raw(const PluginModule& module, const Params& params);

// Creates a plugin object of the module's kind. `params` must have passed validation.
template <class Interface>
PluginPtr<Interface> create_plugin(const std::shared_ptr<const PluginModule>& module,
                                   const Params& params) {
  require_kind(*module, kind_of<Interface>());
  return PluginPtr<Interface>(static_cast<Interface*>(create_raw(*module, params)),
                              PluginDeleter<Interface>{module});
}

// Every module found in a search path, by type name.
class PluginRegistry {
 public:
  // Scans each folder for gaitlab-*.so modules (folders that do not exist are skipped).
  // Broken modules and duplicate type names are kept as problems, not thrown.
  static PluginRegistry scan(const std::vector<std::string>& folders);

  const std::vector<std::shared_ptr<const PluginModule>>& modules() const { return modules_; }
  const std::vector<std::string>& problems() const { return problems_; }
  // The module offering `type_name`, or nullptr with the reason in `why`.
  std::shared_ptr<const PluginModule> find(const std::string& type_name, std::string& why) const;
  const std::vector<std::string>& folders() const { return folders_; }

 private:
  std::vector<std::string> folders_;
  std::vector<std::shared_ptr<const PluginModule>> modules_;
  std::vector<std::string> problems_;
  std::vector<std::pair<std::string, std::string>> duplicates_;  // type name, message
};

// The default search path: the built-in plugin folder next to the core library (the build
// tree's, or the install prefix's), then each folder of GAITLAB_PLUGIN_PATH (':'-separated).
std::vector<std::string> default_plugin_folders();

}  // namespace gaitlab
