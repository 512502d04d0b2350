// Reading YAML files with their source positions kept, for error messages.
#pragma once

#include <yaml-cpp/yaml.h>

#include <string>

#include "gaitlab/common/diagnostics.hpp"

namespace gaitlab {

// Deeper nesting than this in any gaitlab YAML file is refused: no config needs it and
// deeply nested input has overflowed yaml-cpp's recursive parser.
inline constexpr int kMaxYamlDepth = 32;

// Loads a YAML document from a file. Throws InputError naming the file (and line:column
// for a syntax error) when the file is missing, unreadable, malformed or nested too deep.
YAML::Node load_yaml_file(const std::string& path);
// The same for YAML text held in memory; `source_name` stands in for the file name.
YAML::Node load_yaml_text(const std::string& text, const std::string& source_name);

// The location of a node (yaml-cpp marks are 0-based; this adds 1).
SourceLocation location_of(const std::string& file, const YAML::Node& node);

// Typed reads that report a clear error instead of throwing yaml-cpp's exceptions.
// Each returns false (and adds to `diagnostics`) when the node is not of the type.
bool read_real(const YAML::Node& node, const std::string& file, const std::string& key_path,
               Diagnostics& diagnostics, double& out);
bool read_string(const YAML::Node& node, const std::string& file, const std::string& key_path,
                 Diagnostics& diagnostics, std::string& out);

}  // namespace gaitlab

#include <Eigen/Core>
#include <optional>
#include <set>

namespace gaitlab {

// Reads the fields of one YAML map, reporting each problem (missing key, wrong type, out of
// range, unknown key) with its place, and never throwing. Used for robot files and for the
// core's own config sections.
class YamlMap {
 public:
  YamlMap(const YAML::Node& node, std::string file, std::string key_path, Diagnostics& diagnostics);

  bool is_map() const { return is_map_; }
  bool has(const std::string& key) const;
  YAML::Node node(const std::string& key) const;  // undefined when absent
  std::string path_of(const std::string& key) const;
  SourceLocation where(const std::string& key) const;  // the value's place, else the map's

  // Reads a required real (or one with a default) in [min, max].
  std::optional<double> real(const std::string& key, std::optional<double> fallback, double min,
                             double max);
  std::optional<std::string> text(const std::string& key, std::optional<std::string> fallback);
  std::optional<Eigen::Vector3d> vector3(const std::string& key,
                                         std::optional<Eigen::Vector3d> fallback);
  // A sub-map; `required` reports its absence.
  YamlMap map(const std::string& key, bool required);
  // Marks a key as known without reading it (its value is checked elsewhere).
  void mark_used(const std::string& key) { used_.insert(key); }
  // Reports every key of the map that was never asked for (naming those that were: the
  // reads are the table of known keys), and any key that is not plain text.
  void reject_unknown_keys();
  Diagnostics& diagnostics() { return diagnostics_; }
  const std::string& file() const { return file_; }

 private:
  void missing(const std::string& key);
  YAML::Node node_;
  std::string file_;
  std::string key_path_;
  Diagnostics& diagnostics_;
  bool is_map_ = false;
  std::set<std::string> used_;
};

}  // namespace gaitlab
