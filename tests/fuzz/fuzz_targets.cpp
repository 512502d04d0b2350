#include "fuzz_targets.hpp"

#include <stdlib.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>

#include "gaitlab/common/yaml_source.hpp"
#include "gaitlab/config/pipeline_config.hpp"
#include "gaitlab/plugin/loader.hpp"
#include "gaitlab/plugin/schema.hpp"
#include "gaitlab/plugin/terrain_source.hpp"
#include "gaitlab/robot/robot_model.hpp"
#include "gaitlab/robot/urdf_import.hpp"
#include "gaitlab/study/study.hpp"

namespace gaitlab::fuzz {
namespace {

namespace fs = std::filesystem;

// The fuzzed files live in a folder of the process's own, emptied and removed at exit, so
// what a relative path inside an input (a URDF's mesh, a config's robot file) can reach is
// the same on every machine: the other scratch files of this process and nothing else.
class ScratchFolder {
 public:
  ScratchFolder() {
    const fs::path base = fs::exists("/dev/shm") ? fs::path("/dev/shm") : fs::temp_directory_path();
    std::string pattern = (base / "gaitlab_fuzz_XXXXXX").string();
    if (::mkdtemp(pattern.data()) == nullptr) std::abort();
    path_ = pattern;
  }
  ~ScratchFolder() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  ScratchFolder(const ScratchFolder&) = delete;
  ScratchFolder& operator=(const ScratchFolder&) = delete;
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

// One scratch file per extension, rewritten for every input.
std::string scratch(const std::string& extension, const std::uint8_t* data, std::size_t size) {
  static const ScratchFolder folder;
  const std::string path = (folder.path() / ("input" + extension)).string();
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path;
}

// Modules stay open for the whole run: opening them once keeps the fuzzer fast and their
// coverage counters registered.
std::shared_ptr<const PluginModule> module_for(const std::string& name) {
  static std::map<std::string, std::shared_ptr<const PluginModule>> modules;
  auto& m = modules[name];
  if (!m) m = PluginModule::open(std::string(GAITLAB_BUILD_PLUGIN_DIR) + "/" + name);
  return m;
}

// Loads `bytes` as a file of `extension` through a terrain plugin with default params.
bool terrain(const char* module, const std::string& extension, const std::uint8_t* data,
             std::size_t size, const char* extra_yaml = "{}") {
  const std::string path = scratch(extension, data, size);
  const auto m = module_for(module);
  YAML::Node params = load_yaml_text(extra_yaml, "fuzz");
  params["file"] = path;
  Diagnostics d;
  const Params p = validate_params(schema_of(m->descriptor()), params, {"fuzz", "params", ""}, d);
  if (!d.empty()) std::abort();  // the target's own params are wrong: not a finding
  try {
    const Heightfield h = create_plugin<TerrainSource>(m, p)->produce({0});
    // A terrain that loads has finite heights and frictions in every cell (not only at its
    // extremes): the physics and planner trust it.
    if (h.nx() < 1 || h.ny() < 1 || !std::isfinite(h.resolution()) || !(h.resolution() > 0) ||
        !h.origin().allFinite()) {
      std::abort();
    }
    for (int iy = 0; iy < h.ny(); ++iy) {
      for (int ix = 0; ix < h.nx(); ++ix) {
        if (!std::isfinite(h.at(ix, iy)) || !std::isfinite(h.friction_at(ix, iy))) std::abort();
      }
    }
    return true;
  } catch (const std::exception&) {
    return false;  // rejected with a message: what a bad file should get
  }
}

}  // namespace

bool heightmap(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return false;
  static const char* const kTypes[] = {".png", ".pgm", ".asc", ".csv"};
  return terrain("gaitlab-terrain-heightmap.so", kTypes[data[0] % 4], data + 1, size - 1,
                 "{resolution: 0.05}");
}

bool cloud(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return false;
  return terrain("gaitlab-terrain-pointcloud.so", data[0] % 2 ? ".ply" : ".pcd", data + 1,
                 size - 1);
}

bool octomap(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return false;
  return terrain("gaitlab-terrain-octomap.so", data[0] % 2 ? ".ot" : ".bt", data + 1, size - 1,
                 "{clearance: 0.1}");
}

bool config(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  bool loaded = false;
  try {
    load_robot_text(text, "fuzz-robot");
    loaded = true;
  } catch (const std::exception&) {
  }
  const std::string path = scratch(".yaml", data, size);
  try {
    load_pipeline_config(path, {}, {});
    loaded = true;
  } catch (const std::exception&) {
  }
  // The same bytes as a study file: read, checked and expanded into its grid. The seeds'
  // studies name this base file, which sits beside the scratch file.
  static const bool base_written = [&] {
    std::ofstream(fs::path(path).parent_path() / "gaitlab_fuzz_base.yaml") << "robot: r.yaml\n";
    return true;
  }();
  (void)base_written;
  try {
    expand_study(load_study_config(path), {});
    loaded = true;
  } catch (const std::exception&) {
  }
  return loaded;
}

bool urdf(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return false;
  const std::string path = scratch(".urdf", data + 1, size - 1);
  const std::shared_ptr<const YAML::Node> overlay =
      data[0] % 2 ? std::make_shared<const YAML::Node>(load_yaml_text("{inertia: repair}", "fuzz"))
                  : nullptr;
  try {
    const RobotModel robot = load_robot(RobotSource{path, overlay, "fuzz"});
    // A robot that loads is one the kernels can use: a finite stance, masses and limits.
    if (!robot.standing_q().allFinite() || !(robot.total_mass() > 0)) std::abort();
    for (const LegModel& leg : robot.legs()) {
      if (!leg.foot.allFinite() || !(leg.foot_radius > 0)) std::abort();
    }
    return true;
  } catch (const std::exception&) {
    return false;  // rejected with a message: what a bad robot file should get
  }
}

Target target_named(const std::string& name) {
  if (name == "urdf") return urdf;
  if (name == "heightmap") return heightmap;
  if (name == "cloud") return cloud;
  if (name == "octomap") return octomap;
  if (name == "config") return config;
  return nullptr;
}

}  // namespace gaitlab::fuzz
