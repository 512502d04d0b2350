#include "gaitlab/common/yaml_source.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "gaitlab/common/format.hpp"

namespace gaitlab {
namespace {

// Config and robot files are small; anything larger is a mistake, not a config.
constexpr std::uintmax_t kMaxYamlFileBytes = 16u << 20;

// Depth of the deepest collection, walked iteratively (no recursion on hostile input).
int depth_of(const YAML::Node& root) {
  std::vector<std::pair<YAML::Node, int>> stack{{root, 1}};
  int deepest = 0;
  while (!stack.empty()) {
    auto [node, depth] = stack.back();
    stack.pop_back();
    deepest = std::max(deepest, depth);
    if (depth > kMaxYamlDepth) return depth;
    if (node.IsMap()) {
      for (const auto& kv : node) stack.emplace_back(kv.second, depth + 1);
    } else if (node.IsSequence()) {
      for (const auto& item : node) stack.emplace_back(item, depth + 1);
    }
  }
  return deepest;
}

}  // namespace

YAML::Node load_yaml_text(const std::string& text, const std::string& source_name) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError({source_name, e.mark.is_null() ? 0 : e.mark.line + 1,
                      e.mark.is_null() ? 0 : e.mark.column + 1},
                     "", "YAML syntax error: " + e.msg);
  }
  if (depth_of(root) > kMaxYamlDepth) {
    throw InputError({source_name, 0, 0}, "",
                     "nested deeper than " + std::to_string(kMaxYamlDepth) + " levels");
  }
  return root;
}

YAML::Node load_yaml_file(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw InputError(
        {path, 0, 0}, "",
        std::filesystem::exists(path, ec) ? "is not a regular file" : "file not found");
  }
  if (std::filesystem::file_size(path, ec) > kMaxYamlFileBytes) {
    throw InputError({path, 0, 0}, "", "file is larger than 16 MiB");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError({path, 0, 0}, "", "cannot be read");
  std::ostringstream text;
  text << in.rdbuf();
  return load_yaml_text(text.str(), path);
}

SourceLocation location_of(const std::string& file, const YAML::Node& node) {
  const YAML::Mark mark = node.Mark();
  if (mark.is_null()) return {file, 0, 0};
  return {file, mark.line + 1, mark.column + 1};
}

bool read_real(const YAML::Node& node, const std::string& file, const std::string& key_path,
               Diagnostics& diagnostics, double& out) {
  double value = 0;
  if (!node.IsScalar() || !YAML::convert<double>::decode(node, value)) {
    diagnostics.error(location_of(file, node), key_path, "expected a number");
    return false;
  }
  if (!std::isfinite(value)) {
    diagnostics.error(location_of(file, node), key_path, "must be a finite number");
    return false;
  }
  out = value;
  return true;
}

bool read_string(const YAML::Node& node, const std::string& file, const std::string& key_path,
                 Diagnostics& diagnostics, std::string& out) {
  if (!node.IsScalar()) {
    diagnostics.error(location_of(file, node), key_path, "expected a text value");
    return false;
  }
  out = node.Scalar();
  return true;
}

YamlMap::YamlMap(const YAML::Node& node, std::string file, std::string key_path,
                 Diagnostics& diagnostics)
    : node_(node),
      file_(std::move(file)),
      key_path_(std::move(key_path)),
      diagnostics_(diagnostics),
      is_map_(node.IsDefined() && node.IsMap()) {}

bool YamlMap::has(const std::string& key) const {
  return is_map_ && node_[key].IsDefined();
}

YAML::Node YamlMap::node(const std::string& key) const {
  return is_map_ ? node_[key] : YAML::Node(YAML::NodeType::Undefined);
}

std::string YamlMap::path_of(const std::string& key) const {
  return key_path_.empty() ? key : key_path_ + "." + key;
}

SourceLocation YamlMap::where(const std::string& key) const {
  if (has(key)) return location_of(file_, node_[key]);
  return location_of(file_, node_);
}

void YamlMap::missing(const std::string& key) {
  diagnostics_.error(location_of(file_, node_), path_of(key), "is required but missing");
}

std::optional<double> YamlMap::real(const std::string& key, std::optional<double> fallback,
                                    double min, double max) {
  used_.insert(key);
  if (!is_map_) return fallback;  // the parent reported the missing or malformed map
  if (!has(key)) {
    if (!fallback) missing(key);
    return fallback;
  }
  double value = 0;
  if (!read_real(node_[key], file_, path_of(key), diagnostics_, value)) return std::nullopt;
  if (value < min) {
    diagnostics_.error(where(key), path_of(key),
                       node_[key].Scalar() + " is below the minimum " + format_number(min));
    return std::nullopt;
  }
  if (value > max) {
    diagnostics_.error(where(key), path_of(key),
                       node_[key].Scalar() + " is above the maximum " + format_number(max));
    return std::nullopt;
  }
  return value;
}

std::optional<std::string> YamlMap::text(const std::string& key,
                                         std::optional<std::string> fallback) {
  used_.insert(key);
  if (!is_map_) return fallback;  // the parent reported the missing or malformed map
  if (!has(key)) {
    if (!fallback) missing(key);
    return fallback;
  }
  std::string value;
  if (!read_string(node_[key], file_, path_of(key), diagnostics_, value)) return std::nullopt;
  return value;
}

std::optional<Eigen::Vector3d> YamlMap::vector3(const std::string& key,
                                                std::optional<Eigen::Vector3d> fallback) {
  used_.insert(key);
  if (!is_map_) return fallback;  // the parent reported the missing or malformed map
  if (!has(key)) {
    if (!fallback) missing(key);
    return fallback;
  }
  const YAML::Node n = node_[key];
  if (!n.IsSequence() || n.size() != 3) {
    diagnostics_.error(where(key), path_of(key), "expected a list of 3 numbers");
    return std::nullopt;
  }
  Eigen::Vector3d v;
  bool ok = true;
  for (std::size_t i = 0; i < 3; ++i) {
    ok = read_real(n[i], file_, path_of(key) + "[" + std::to_string(i) + "]", diagnostics_, v[i]) &&
         ok;
  }
  return ok ? std::optional<Eigen::Vector3d>(v) : std::nullopt;
}

YamlMap YamlMap::map(const std::string& key, bool required) {
  used_.insert(key);
  if (!is_map_)
    return YamlMap(YAML::Node(YAML::NodeType::Undefined), file_, path_of(key), diagnostics_);
  if (!has(key)) {
    if (required) missing(key);
    return YamlMap(YAML::Node(YAML::NodeType::Undefined), file_, path_of(key), diagnostics_);
  }
  if (!node_[key].IsMap()) {
    diagnostics_.error(where(key), path_of(key), "expected a map of keys");
  }
  return YamlMap(node_[key], file_, path_of(key), diagnostics_);
}

void YamlMap::reject_unknown_keys() {
  if (!is_map_) return;
  std::string known;
  for (const std::string& k : used_) known += (known.empty() ? "" : ", ") + k;
  for (const auto& kv : node_) {
    if (!kv.first.IsScalar()) {
      diagnostics_.error(location_of(file_, kv.first), key_path_, "a key must be plain text");
    } else if (used_.count(kv.first.Scalar()) == 0) {
      diagnostics_.error(location_of(file_, kv.first), path_of(kv.first.Scalar()),
                         "unknown key (known: " + known + ")");
    }
  }
}

}  // namespace gaitlab
