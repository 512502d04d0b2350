#include "gaitlab/plugin/loader.hpp"

#include <dlfcn.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>

#include "gaitlab/common/install_location.hpp"
#include "gaitlab/plugin/python_plugins.hpp"
#include "gaitlab/plugin/schema.hpp"

namespace gaitlab {
namespace fs = std::filesystem;

const char* to_string(PluginKind kind) {
  switch (kind) {
    case PluginKind::Physics: return "physics";
    case PluginKind::Terrain: return "terrain";
    case PluginKind::Gait: return "gait";
    case PluginKind::Controller: return "controller";
    case PluginKind::Analyser: return "analyser";
  }
  return "unknown";
}

namespace {

bool valid_kind(std::uint32_t kind) {
  return kind >= 1 && kind <= 5;
}

// Checks everything in the descriptor beyond the handshake; returns "" or the reason. A
// defined plugin's descriptor has no functions (its definition's closures are checked) and
// its type is named by the config ("python:..."), not by kind.
std::string check_descriptor(const PluginDescriptor& d, bool defined = false) {
  if (!valid_kind(static_cast<std::uint32_t>(d.kind))) {
    return "descriptor has an unknown kind " + std::to_string(static_cast<std::uint32_t>(d.kind));
  }
  if (d.type_name == nullptr || d.version == nullptr || d.summary == nullptr) {
    return "descriptor lacks a type name, version or summary";
  }
  const std::string prefix = std::string(to_string(d.kind)) + ".";
  const std::string type = d.type_name;
  if (!defined && (type.rfind(prefix, 0) != 0 || type.size() == prefix.size())) {
    return "type name '" + type + "' must start with '" + prefix + "' for a " + to_string(d.kind) +
           " plugin";
  }
  if (!defined && (d.create == nullptr || d.destroy == nullptr))
    return "descriptor lacks create or destroy";
  if (d.param_count > 0 && d.params == nullptr)
    return "descriptor declares parameters but has none";
  const bool controller = d.kind == PluginKind::Controller;
  if (controller !=
      (d.command_mode == CommandMode::Torque || d.command_mode == CommandMode::PositionServo)) {
    return controller ? "a controller's descriptor must state its command mode"
                      : "descriptor states a command mode, but only a controller has one";
  }
  if (!defined && (d.kind == PluginKind::Analyser) != (d.declare_channels != nullptr)) {
    return d.kind == PluginKind::Analyser ? "an analyser's descriptor must declare its channels"
                                          : "descriptor declares channels, but only an analyser "
                                            "records them";
  }
  if (d.kind != PluginKind::Physics && d.capabilities != 0)
    return "descriptor states capabilities, but only a physics backend has them";
  std::string schema_problem = check_schema(d);
  if (!schema_problem.empty()) return schema_problem;
  return "";
}

}  // namespace

// A definition with the descriptor and parameter specs that point into its text.
struct PluginModule::Defined {
  PluginDefinition definition;
  std::vector<ParamSpec> specs;
  PluginDescriptor descriptor{};
};

PluginModule::PluginModule(std::string path, void* handle, const PluginDescriptor* descriptor)
    : path_(std::move(path)), handle_(handle), descriptor_(descriptor) {}

PluginModule::PluginModule(std::unique_ptr<Defined> defined)
    : path_(defined->definition.origin),
      descriptor_(&defined->descriptor),
      defined_(std::move(defined)) {}

PluginModule::~PluginModule() {
  if (handle_ != nullptr) dlclose(handle_);
}

void* PluginModule::create(const Params& params) const {
  return defined_ ? defined_->definition.create(params) : descriptor_->create(params);
}

void PluginModule::destroy(void* object) const {
  if (defined_) {
    defined_->definition.destroy(object);
  } else {
    descriptor_->destroy(object);
  }
}

std::vector<ChannelSpec> PluginModule::channels(const Params& params,
                                                const RobotModel& robot) const {
  if (defined_) {
    return defined_->definition.channels ? defined_->definition.channels(params, robot)
                                         : std::vector<ChannelSpec>{};
  }
  return descriptor_->declare_channels != nullptr ? descriptor_->declare_channels(params, robot)
                                                  : std::vector<ChannelSpec>{};
}

std::shared_ptr<const PluginModule> PluginModule::define(PluginDefinition definition) {
  auto defined = std::make_unique<Defined>();
  defined->definition = std::move(definition);
  const PluginDefinition& def = defined->definition;
  for (const ParamDefinition& p : def.params) {
    defined->specs.push_back(
        {p.name.c_str(), p.type, p.default_value ? p.default_value->c_str() : nullptr, p.min, p.max,
         p.unit.c_str(), p.doc.c_str(), p.choices.empty() ? nullptr : p.choices.c_str()});
  }
  PluginDescriptor& d = defined->descriptor;
  d.magic = kPluginMagic;
  d.abi_version = kPluginAbiVersion;
  d.descriptor_size = sizeof(PluginDescriptor);
  d.build_abi = kBuildAbi;
  d.kind = def.kind;
  d.type_name = def.type_name.c_str();
  d.version = def.version.c_str();
  d.summary = def.summary.c_str();
  d.params = defined->specs.data();
  d.param_count = static_cast<std::uint32_t>(defined->specs.size());
  d.command_mode = def.command_mode;
  std::string problem = check_descriptor(d, true);
  if (problem.empty() && (!def.create || !def.destroy)) problem = "it has no create or destroy";
  if (problem.empty() && def.kind == PluginKind::Analyser && !def.channels)
    problem = "an analyser must declare its channels";
  if (!problem.empty()) throw PluginLoadError(def.origin + ": " + def.type_name + ": " + problem);
  return std::shared_ptr<const PluginModule>(new PluginModule(std::move(defined)));
}

std::shared_ptr<const PluginModule> PluginModule::open(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw PluginLoadError(path + ": file not found");
  dlerror();
  // RTLD_NOW: an unresolved symbol is found here, not as a crash in the middle of a run.
  void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) {
    const char* err = dlerror();
    std::string reason = err != nullptr ? err : "unknown dlopen error";
    if (reason.find("undefined symbol") != std::string::npos) {
      throw PluginLoadError(path + ": unresolved symbol: " + reason);
    }
    throw PluginLoadError(path + ": cannot be opened: " + reason);
  }
  auto fail = [&](const std::string& reason) {
    dlclose(handle);
    throw PluginLoadError(path + ": " + reason);
  };
  dlerror();
  void* symbol = dlsym(handle, GAITLAB_PLUGIN_ENTRY_SYMBOL);
  if (symbol == nullptr) {
    fail("no entry point " GAITLAB_PLUGIN_ENTRY_SYMBOL "() (not a gaitlab plugin)");
  }
  using Entry = const PluginDescriptor* (*)();
  const auto entry = reinterpret_cast<Entry>(symbol);
  const PluginDescriptor* d = entry();
  if (d == nullptr) fail("entry point returned no descriptor");
  // The handshake: only these three fields are read before they match.
  if (d->magic != kPluginMagic) fail("wrong magic number (not a gaitlab plugin descriptor)");
  if (d->abi_version != kPluginAbiVersion) {
    fail("built for plugin ABI version " + std::to_string(d->abi_version) +
         ", this gaitlab needs version " + std::to_string(kPluginAbiVersion) + "; rebuild it");
  }
  if (d->descriptor_size != sizeof(PluginDescriptor)) {
    fail("descriptor size " + std::to_string(d->descriptor_size) + " bytes, expected " +
         std::to_string(sizeof(PluginDescriptor)));
  }
  if (d->build_abi == nullptr || std::strcmp(d->build_abi, kBuildAbi) != 0) {
    fail(std::string("built with ") +
         (d->build_abi != nullptr ? d->build_abi : "no build ABI tag") + ", this gaitlab with " +
         kBuildAbi + "; rebuild it against this gaitlab");
  }
  const std::string problem = check_descriptor(*d);
  if (!problem.empty()) fail(problem);
  return std::shared_ptr<const PluginModule>(new PluginModule(path, handle, d));
}

void require_kind(const PluginModule& module, PluginKind kind) {
  if (module.kind() != kind) {
    throw PluginLoadError(module.path() + ": offers a " + to_string(module.kind()) + " plugin (" +
                          module.type_name() + "), but a " + to_string(kind) +
                          " plugin is needed here");
  }
}

void* create_raw(const PluginModule& module, const Params& params) {
  void* object = nullptr;
  try {
    object = module.create(params);
  } catch (const std::exception& e) {
    throw PluginLoadError(module.path() + ": " + module.type_name() + ": " + e.what());
  }
  if (object == nullptr) {
    throw PluginLoadError(module.path() + ": " + module.type_name() + ": create returned null");
  }
  return object;
}

namespace {

constexpr const char* kManifestHeader = "gaitlab plugin manifest 1";

}  // namespace

std::optional<PluginKind> plugin_kind_named(const std::string& name) {
  for (auto k : {PluginKind::Physics, PluginKind::Terrain, PluginKind::Gait, PluginKind::Controller,
                 PluginKind::Analyser}) {
    if (name == to_string(k)) return k;
  }
  return std::nullopt;
}

std::string manifest_path(const std::string& module_path) {
  return module_path + ".manifest";
}

// Line-based, one key and value a line: read without a parser, written by the same code.
std::string make_manifest(const std::string& module_path) {
  const auto module = PluginModule::open(module_path);
  const PluginDescriptor& d = module->descriptor();
  std::error_code ec;
  const std::uintmax_t size = fs::file_size(module_path, ec);
  std::string out = std::string(kManifestHeader) + "\n";
  out += "abi_version " + std::to_string(d.abi_version) + "\n";
  out += std::string("build_abi ") + d.build_abi + "\n";
  out += "module_size " + std::to_string(size) + "\n";
  out += std::string("kind ") + to_string(d.kind) + "\n";
  out += std::string("type ") + d.type_name + "\n";
  out += std::string("version ") + d.version + "\n";
  out += std::string("summary ") + d.summary + "\n";
  return out;
}

std::optional<PluginEntry> read_manifest(const std::string& module_path) {
  std::ifstream in(manifest_path(module_path));
  if (!in) return std::nullopt;
  std::map<std::string, std::string> fields;
  std::string line;
  if (!std::getline(in, line) || line != kManifestHeader) return std::nullopt;
  while (std::getline(in, line)) {
    const std::size_t space = line.find(' ');
    if (space == std::string::npos) return std::nullopt;
    fields[line.substr(0, space)] = line.substr(space + 1);
  }
  for (const char* key :
       {"abi_version", "build_abi", "module_size", "kind", "type", "version", "summary"}) {
    if (fields.count(key) == 0) return std::nullopt;
  }
  if (fields["abi_version"] != std::to_string(kPluginAbiVersion) ||
      fields["build_abi"] != kBuildAbi) {
    return std::nullopt;
  }
  // The size tells another build of the module (installing rewrites only its RPATH, in
  // place); opening it later checks it offers the type named here.
  std::error_code ec;
  if (fields["module_size"] != std::to_string(fs::file_size(module_path, ec))) return std::nullopt;
  const std::optional<PluginKind> kind = plugin_kind_named(fields["kind"]);
  if (!kind) return std::nullopt;
  PluginEntry entry;
  entry.kind = *kind;
  entry.type = fields["type"];
  entry.version = fields["version"];
  entry.summary = fields["summary"];
  entry.path = module_path;
  return entry;
}

PluginRegistry PluginRegistry::scan(const std::vector<std::string>& folders) {
  PluginRegistry registry;
  std::vector<std::string> seen_files;
  struct Found {
    PluginEntry entry;
    std::shared_ptr<const PluginModule> module;  // null: known from its manifest
  };
  std::map<std::string, std::vector<Found>> by_type;
  for (const std::string& folder : folders) {
    std::error_code ec;
    if (!fs::is_directory(folder, ec)) continue;
    const std::string canonical_folder = fs::weakly_canonical(folder, ec).string();
    if (std::find(registry.folders_.begin(), registry.folders_.end(), canonical_folder) !=
        registry.folders_.end()) {
      continue;
    }
    registry.folders_.push_back(canonical_folder);
    std::vector<std::string> files;
    for (const auto& entry : fs::directory_iterator(folder, ec)) {
      const std::string name = entry.path().filename().string();
      if (name.rfind("gaitlab-", 0) == 0 && entry.path().extension() == ".so") {
        files.push_back(fs::weakly_canonical(entry.path(), ec).string());
      }
    }
    std::sort(files.begin(), files.end());  // a stable order, whatever the file system's
    for (const std::string& file : files) {
      if (std::find(seen_files.begin(), seen_files.end(), file) != seen_files.end()) continue;
      seen_files.push_back(file);
      if (auto entry = read_manifest(file)) {
        by_type[entry->type].push_back({*entry, nullptr});
        continue;
      }
      try {
        auto module = PluginModule::open(file);
        const PluginDescriptor& d = module->descriptor();
        by_type[d.type_name].push_back(
            {{d.type_name, d.kind, d.version, d.summary, module->path()}, module});
      } catch (const PluginLoadError& e) {
        registry.problems_.push_back(e.what());
      }
    }
  }
  for (auto& [type, found] : by_type) {
    if (found.size() == 1) {
      registry.entries_.push_back(found.front().entry);
      registry.opened_.push_back(found.front().module);
      continue;
    }
    std::string message = "type name '" + type + "' is offered by more than one module:";
    for (const auto& f : found) message += " " + f.entry.path;
    registry.problems_.push_back(message);
    registry.duplicates_.emplace_back(type, message);
  }
  return registry;
}

std::shared_ptr<const PluginModule> PluginRegistry::find(const std::string& type_name,
                                                         std::string& why) const {
  if (is_python_type(type_name)) {
    try {
      return find_python_plugin(type_name, python_folders_);
    } catch (const PluginLoadError& e) {
      why = e.what();
      return nullptr;
    }
  }
  for (std::size_t i = 0; i < entries_.size(); ++i) {
    if (entries_[i].type != type_name) continue;
    if (!opened_[i]) {
      try {
        auto module = PluginModule::open(entries_[i].path);
        if (module->type_name() != type_name) {
          why = entries_[i].path + ": offers '" + module->type_name() + "', its manifest says '" +
                type_name + "'";
          return nullptr;
        }
        opened_[i] = std::move(module);
      } catch (const PluginLoadError& e) {
        why = e.what();
        return nullptr;
      }
    }
    return opened_[i];
  }
  for (const auto& [type, message] : duplicates_) {
    if (type == type_name) {
      why = message;
      return nullptr;
    }
  }
  why = "no plugin offers type '" + type_name + "' (searched:";
  for (const std::string& f : folders_) why += " " + f;
  why += "; `gaitlab plugins` lists what is found)";
  return nullptr;
}

std::vector<std::string> default_plugin_folders() {
  std::vector<std::string> folders;
  // The folder beside the core library: build/lib/gaitlab/plugins in the build tree,
  // <prefix>/<libdir>/gaitlab/plugins once installed. One rule for both, so an installed
  // copy and a build tree never offer the same types twice.
  const fs::path libdir = core_library_folder();
  if (!libdir.empty()) folders.push_back((libdir / "gaitlab" / "plugins").string());
  for (std::string& f : folders_from_environment("GAITLAB_PLUGIN_PATH")) {
    folders.push_back(std::move(f));
  }
  return folders;
}

}  // namespace gaitlab
