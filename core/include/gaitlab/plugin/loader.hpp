// Finding, checking and opening plugin modules.
//
// A module is refused, with one message naming its file and the reason, when: the file is
// missing; it cannot be opened (an unresolved symbol: modules are opened with RTLD_NOW); it
// has no entry point; its descriptor has the wrong magic, ABI version or size, or is
// malformed; or it is asked for in a slot of another kind. Two modules offering one type
// name are refused together, naming both files.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "gaitlab/plugin/abi.hpp"
#include "gaitlab/plugin/kinds.hpp"
#include "gaitlab/plugin/params.hpp"

namespace gaitlab {

// The kind to_string names so ("gait"); none for another name.
std::optional<PluginKind> plugin_kind_named(const std::string& name);

class PluginLoadError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// One parameter of a PluginDefinition: a ParamSpec that owns its text.
struct ParamDefinition {
  std::string name;
  ParamType type = ParamType::Real;
  std::optional<std::string> default_value;  // YAML text; none: the config must give it
  double min = 0;
  double max = 0;
  std::string unit;
  std::string doc;
  std::string choices;  // a Choice's values, '|'-separated
};

// A plugin defined while the program runs (a Python class, plugins/python.md) rather than by
// a module's constant descriptor: the same data, owned, and its functions as closures (a
// descriptor's are context-free function pointers, which cannot say which class to make).
struct PluginDefinition {
  std::string origin;  // where it is defined (a Python class's source file): path()
  PluginKind kind = PluginKind::Gait;
  std::string type_name;  // as the config names it, e.g. "python:my_gaits.Crawl"
  std::string version;
  std::string summary;
  std::vector<ParamDefinition> params;
  CommandMode command_mode = CommandMode::None;  // a controller's
  std::function<void*(const Params&)> create;    // may throw std::exception
  std::function<void(void*)> destroy;
  std::function<std::vector<ChannelSpec>(const Params&, const RobotModel&)> channels;  // analyser
};

// An open, checked module, or a plugin defined at run time. The library stays loaded while
// any PluginModule pointer or any object created from it lives.
class PluginModule {
 public:
  ~PluginModule();
  PluginModule(const PluginModule&) = delete;
  PluginModule& operator=(const PluginModule&) = delete;

  // The module's file, or where a defined plugin is defined.
  const std::string& path() const { return path_; }
  // Its data; a defined plugin's has no function pointers (call create, destroy, channels).
  const PluginDescriptor& descriptor() const { return *descriptor_; }
  PluginKind kind() const { return descriptor_->kind; }
  std::string type_name() const { return descriptor_->type_name; }

  // The plugin's own functions, whichever way it was made.
  void* create(const Params& params) const;
  void destroy(void* object) const;
  std::vector<ChannelSpec> channels(const Params& params, const RobotModel& robot) const;

  // Opens and checks the module at `path`; throws PluginLoadError("<path>: <reason>").
  static std::shared_ptr<const PluginModule> open(const std::string& path);
  // Checks a definition as a module's descriptor is checked; throws PluginLoadError naming
  // its origin.
  static std::shared_ptr<const PluginModule> define(PluginDefinition definition);

 private:
  struct Defined;
  PluginModule(std::string path, void* handle, const PluginDescriptor* descriptor);
  explicit PluginModule(std::unique_ptr<Defined> defined);
  std::string path_;
  void* handle_ = nullptr;
  const PluginDescriptor* descriptor_ = nullptr;
  std::unique_ptr<Defined> defined_;  // a defined plugin's definition and descriptor
};

// Destroys an object with its module's own destroy and keeps the module loaded until then.
template <class Interface>
struct PluginDeleter {
  std::shared_ptr<const PluginModule> module;
  void operator()(Interface* object) const {
    if (object != nullptr) module->destroy(object);
  }
};
template <class Interface>
using PluginPtr = std::unique_ptr<Interface, PluginDeleter<Interface>>;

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

// What a module offers, known from its manifest without opening it.
struct PluginEntry {
  std::string type;  // "gait.wave"
  PluginKind kind = PluginKind::Gait;
  std::string version;
  std::string summary;
  std::string path;  // the module
};

// The manifest beside a module: MODULE.manifest, written at build time (gaitlab_add_plugin
// runs gaitlab-manifest on each module it builds) from the module's descriptor, with the
// module's size, so that a manifest of another build is not trusted.
std::string manifest_path(const std::string& module_path);
// Opens and checks the module, and returns its manifest's text.
std::string make_manifest(const std::string& module_path);
// The entry a manifest describes, when it is one of this gaitlab's and describes the module
// as it is on disk; nothing otherwise (the module is then opened to find out).
std::optional<PluginEntry> read_manifest(const std::string& module_path);

// Every module found in a search path, by type name. A module with a valid manifest is opened
// only when a type it offers is asked for, so a run on flat ground maps no point-cloud
// library; one without is opened at scan time. Either way a module is checked (handshake,
// descriptor) when it is opened, and its type must be the one its manifest names.
class PluginRegistry {
 public:
  // Scans each folder for gaitlab-*.so modules (folders that do not exist are skipped).
  // Broken modules and duplicate type names are kept as problems, not thrown.
  static PluginRegistry scan(const std::vector<std::string>& folders);

  // Where a `python:MODULE.CLASS` type is looked for besides Python's own sys.path (the
  // config's folder).
  void set_python_folders(std::vector<std::string> folders) {
    python_folders_ = std::move(folders);
  }

  const std::vector<PluginEntry>& entries() const { return entries_; }
  const std::vector<std::string>& problems() const { return problems_; }
  // The module offering `type_name`, opened on first use, or nullptr with the reason in `why`.
  // A `python:MODULE.CLASS` type is a Python class, defined through find_python_plugin.
  std::shared_ptr<const PluginModule> find(const std::string& type_name, std::string& why) const;
  const std::vector<std::string>& folders() const { return folders_; }

 private:
  std::vector<std::string> folders_;
  std::vector<std::string> python_folders_;
  std::vector<PluginEntry> entries_;
  // Per entry, the module once opened (kept from the scan for modules without manifests).
  mutable std::vector<std::shared_ptr<const PluginModule>> opened_;
  std::vector<std::string> problems_;
  std::vector<std::pair<std::string, std::string>> duplicates_;  // type name, message
};

// The default search path: the built-in plugin folder next to the core library (the build
// tree's, or the install prefix's), then each folder of GAITLAB_PLUGIN_PATH (':'-separated).
std::vector<std::string> default_plugin_folders();

}  // namespace gaitlab
