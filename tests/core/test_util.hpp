// Helpers shared by the core tests.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "gaitlab/plugin/summary.hpp"
#include "gaitlab/robot/robot_model.hpp"

// Skips the test where a plugin it runs is not built: OPTION is GAITLAB_WITH_ODE, _BULLET,
// _MUJOCO, _PCL or _OCTOMAP, defined as 0 or 1 for every test program (tests/CMakeLists.txt).
#define GAITLAB_SKIP_UNLESS_BUILT(OPTION) \
  if (!(OPTION)) GTEST_SKIP() << #OPTION " is OFF in this build"

// Skips a test in the sanitizer build where the sanitizers cannot add anything to it: a test
// of what SIGKILL leaves behind kills the processes that would report a finding. It runs in
// the Release build; the runs it kills are run whole, under the sanitizers, by other tests.
#if defined(__SANITIZE_ADDRESS__)
#define GAITLAB_UNDER_SANITIZERS 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define GAITLAB_UNDER_SANITIZERS 1
#endif
#endif
#ifdef GAITLAB_UNDER_SANITIZERS
#define GAITLAB_SKIP_UNDER_SANITIZERS(WHY) GTEST_SKIP() << "not under the sanitizers: " WHY
#else
#define GAITLAB_SKIP_UNDER_SANITIZERS(WHY) static_cast<void>(0)
#endif

namespace gaitlab::test {

inline std::string source_path(const std::string& relative) {
  return std::string(GAITLAB_SOURCE_DIR) + "/" + relative;
}

// Whether every optional plugin a file needs is built: the ones a config's text names
// (physics.ode, terrain.octomap, ...) or, for a terrain file, the one that reads it.
inline bool needs_only_built_plugins(const std::string& path) {
  const std::filesystem::path file(path);
  const std::string ext = file.extension().string();
  if ((ext == ".pcd" || ext == ".ply") && !GAITLAB_WITH_PCL) return false;
  if ((ext == ".bt" || ext == ".ot") && !GAITLAB_WITH_OCTOMAP) return false;
  if (ext != ".yaml") return true;
  std::ifstream in(file);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::pair<const char*, bool> plugins[] = {
      {"physics.ode", GAITLAB_WITH_ODE},         {"physics.bullet", GAITLAB_WITH_BULLET},
      {"physics.mujoco", GAITLAB_WITH_MUJOCO},   {"terrain.pointcloud", GAITLAB_WITH_PCL},
      {"terrain.octomap", GAITLAB_WITH_OCTOMAP}, {"type: python:", GAITLAB_HAS_PYTHON}};
  for (const auto& [type, built] : plugins) {
    if (!built && text.find(type) != std::string::npos) return false;
  }
  return true;
}

// The physics backends this build has, by type.
inline std::vector<const char*> built_backends() {
  std::vector<const char*> types;
  if (GAITLAB_WITH_ODE) types.push_back("physics.ode");
  if (GAITLAB_WITH_BULLET) types.push_back("physics.bullet");
  if (GAITLAB_WITH_MUJOCO) types.push_back("physics.mujoco");
  return types;
}

inline const RobotModel& reference_hexapod() {
  static const RobotModel model = load_robot_file(source_path("configs/robots/hexapod.yaml"));
  return model;
}

// Runs the gaitlab command with `args` (shell words), with `environment` ("NAME=value ...")
// set for it; returns its exit code and, when asked, its stdout and stderr together.
inline int run_cli(const std::string& args, std::string* output = nullptr,
                   const std::string& environment = "") {
  const std::string command =
      (environment.empty() ? "" : "env " + environment + " ") + GAITLAB_CLI + " " + args + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  std::string out;
  char buffer[4096];
  while (std::size_t n = std::fread(buffer, 1, sizeof buffer, pipe)) out.append(buffer, n);
  const int status = pclose(pipe);
  if (output != nullptr) *output = out;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// An empty folder in the temporary directory, unique to this test process.
// A path in the temporary folder for this process's file `name` of the tests tagged `tag`.
inline std::string temp_path(const std::string& tag, const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("gaitlab_" + tag + "_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

// An ASCII-grid height map of 4 x 4 m at 2 cm, centred on the origin (so a walk's goal and a
// robot's footprint are on the grid): flat at 0, then `depth` m lower from grid column
// `first_low_column` on (x = -2 + 0.02 column).
inline void write_drop_heightmap(const std::filesystem::path& path, int first_low_column,
                                 double depth) {
  std::ofstream asc(path);
  asc << "ncols 201\nnrows 201\nxllcorner -2\nyllcorner -2\ncellsize 0.02\n"
         "NODATA_value -9999\n";
  for (int row = 0; row < 201; ++row) {
    for (int ix = 0; ix < 201; ++ix) {
      if (ix >= first_low_column) {
        asc << -depth << " ";
      } else {
        asc << "0 ";
      }
    }
    asc << "\n";
  }
}

inline std::filesystem::path fresh_temp_folder(const std::string& tag) {
  const std::filesystem::path p = std::filesystem::temp_directory_path() /
                                  ("gaitlab_" + tag + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p);
  return p;
}

inline std::string read_file(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The rows of a timeseries.csv text, each by its header's column names ("L1_q[rad]").
inline std::vector<std::map<std::string, double>> csv_rows(const std::string& csv) {
  std::istringstream in(csv);
  std::string header, line;
  std::getline(in, header);
  std::vector<std::map<std::string, double>> rows;
  while (std::getline(in, line)) {
    std::map<std::string, double> row;
    std::istringstream names(header), values(line);
    for (std::string name, value;
         std::getline(names, name, ',') && std::getline(values, value, ',');)
      row[name] = std::stod(value);
    rows.push_back(std::move(row));
  }
  return rows;
}

// A number of a plugin's summary section, integer or real.
inline double summary_number(const SummarySection& s, const std::string& key) {
  const auto it = s.find(key);
  if (it == s.end()) throw std::runtime_error("no summary key " + key);
  if (const auto* d = std::get_if<double>(&it->second)) return *d;
  return static_cast<double>(std::get<std::int64_t>(it->second));
}

// The width and height of a whole PNG (signature, IHDR first, IEND last), or {0, 0} for
// anything else.
inline std::pair<int, int> png_size(const std::string& bytes) {
  static const std::string kSignature("\x89PNG\r\n\x1a\n", 8);
  static const std::string kEnd("\0\0\0\0IEND\xae\x42\x60\x82", 12);
  if (bytes.size() < 45 || bytes.compare(0, 8, kSignature) != 0 ||
      bytes.compare(12, 4, "IHDR") != 0 || bytes.compare(bytes.size() - 12, 12, kEnd) != 0) {
    return {0, 0};
  }
  const auto big_endian = [&](std::size_t at) {
    int v = 0;
    for (std::size_t i = 0; i < 4; ++i) v = v * 256 + static_cast<unsigned char>(bytes[at + i]);
    return v;
  };
  return {big_endian(16), big_endian(20)};
}

}  // namespace gaitlab::test
