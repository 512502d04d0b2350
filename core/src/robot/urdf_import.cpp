#include "gaitlab/robot/urdf_import.hpp"

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "gaitlab/common/diagnostics.hpp"
#include "gaitlab/common/yaml_source.hpp"
#include "gaitlab/robot/kinematics.hpp"
#include "stance_search.hpp"
#include "urdf_importer.hpp"

namespace gaitlab {

RobotModel robot_from_yaml(const YAML::Node& root, const std::string& path);

namespace {

namespace fs = std::filesystem;
using urdf_detail::ElementLines;
using urdf_detail::Importer;
using urdf_detail::Overlay;

bool ends_with(const std::string& s, const std::string& suffix) {
  if (s.size() < suffix.size()) return false;
  return std::equal(suffix.rbegin(), suffix.rend(), s.rbegin(),
                    [](char a, char b) { return std::tolower(a) == std::tolower(b); });
}

std::string read_whole_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(SourceLocation{path, 0, 0}, "", "cannot read the robot file");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// urdfdom reports through console_bridge; while it parses, its errors are kept here.
class CapturedLog : public console_bridge::OutputHandler {
 public:
  CapturedLog() { console_bridge::useOutputHandler(this); }
  ~CapturedLog() override { console_bridge::restorePreviousOutputHandler(); }
  CapturedLog(const CapturedLog&) = delete;
  CapturedLog& operator=(const CapturedLog&) = delete;
  void log(const std::string& text, console_bridge::LogLevel level, const char* /*file*/,
           int /*line*/) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) errors.push_back(text);
  }
  std::vector<std::string> errors;
};

// `path` names the text in messages and is where relative mesh paths start.
RobotModel urdf_from_text(const std::string& text, const std::string& path,
                          const YAML::Node& overlay_node, const std::string& overlay_file) {
  ElementLines lines = urdf_detail::check_xml(text, path);
  Diagnostics d;
  const std::string base_dir = fs::path(overlay_file.empty() ? path : overlay_file).parent_path();
  Overlay overlay = urdf_detail::read_overlay(overlay_node, overlay_file, base_dir, d);
  if (!d.empty()) throw InputError(std::move(d));
  urdf::ModelInterfaceSharedPtr model;
  {
    CapturedLog log;
    model = urdf::parseURDF(text);
    if (!model) {
      std::string why;
      for (const std::string& e : log.errors) why += (why.empty() ? "" : "; ") + e;
      throw InputError(SourceLocation{path, 0, 0}, "",
                       "liburdfdom refused the URDF: " + (why.empty() ? "no reason given" : why));
    }
  }
  return Importer(path, *model, std::move(lines), std::move(overlay)).build();
}

RobotModel load_urdf(const std::string& path, const YAML::Node& overlay_node,
                     const std::string& overlay_file) {
  return urdf_from_text(read_whole_file(path), path, overlay_node, overlay_file);
}

}  // namespace

RobotModel load_urdf_text(const std::string& text, const std::string& source_name) {
  return urdf_from_text(text, source_name, YAML::Node(), "");
}

std::string overlay_path_for(const std::string& urdf_path) {
  fs::path p(urdf_path);
  return (p.parent_path() / (p.stem().string() + ".overlay.yaml")).string();
}

RobotModel load_robot(const RobotSource& source) {
  if (!ends_with(source.file, ".urdf")) {
    if (source.overlay && !source.overlay->IsNull()) {
      throw InputError(location_of(source.overlay_file, *source.overlay), "robot",
                       "an overlay applies to a URDF; " + source.file + " is a gaitlab robot file");
    }
    return robot_from_yaml(load_yaml_file(source.file), source.file);
  }
  if (source.overlay && !source.overlay->IsNull()) {
    return load_urdf(source.file, *source.overlay, source.overlay_file);
  }
  const std::string beside = overlay_path_for(source.file);
  std::error_code ec;
  if (fs::is_regular_file(beside, ec))
    return load_urdf(source.file, load_yaml_file(beside), beside);
  return load_urdf(source.file, YAML::Node(), "");
}

LegVector derive_stance(const LegModel& leg, const Eigen::Vector3d& body_centre) {
  const double foot_z = leg.mount.z() - std::sqrt(0.75 * 0.75 - 0.25 * 0.25) * leg_reach(leg);
  return urdf_detail::derive_stance_at(leg, body_centre, foot_z);
}

}  // namespace gaitlab
