// Parameter schemas: checking a plugin's own declaration, validating a config's params
// against it (every error at once, with file:line:column and key path), and printing it.
#pragma once

#include <yaml-cpp/yaml.h>

#include <optional>
#include <span>
#include <string>
#include <vector>

#include "gaitlab/common/diagnostics.hpp"
#include "gaitlab/plugin/abi.hpp"
#include "gaitlab/plugin/params.hpp"

namespace gaitlab {

using Schema = std::span<const ParamSpec>;
inline Schema schema_of(const PluginDescriptor& d) {
  return {d.params, d.param_count};
}

// "" if the schema is well formed (names unique, types known, defaults valid), else the reason.
std::string check_schema(const PluginDescriptor& descriptor);

struct ParamSource {
  std::string file;                          // for locations
  std::string key_path;                      // e.g. "gait.params"
  std::string base_dir;                      // Path parameters resolve against this folder
  std::vector<std::string> other_keys = {};  // keys of the map read elsewhere, not unknown
};

// Validates `node` (a map, or undefined for all defaults) against `schema`. Missing
// parameters take their defaults. Errors go to `diagnostics`; the returned Params holds
// every parameter that could be read.
Params validate_params(Schema schema, const YAML::Node& node, const ParamSource& source,
                       Diagnostics& diagnostics);

// The params as YAML, in schema order (for config.resolved.yaml).
YAML::Node params_to_yaml(Schema schema, const Params& params);

// A human-readable table of the schema, for `gaitlab plugins describe`.
std::string describe_schema(Schema schema);
const char* to_string(ParamType type);
// The type to_string names so ("real list"); none for another name.
std::optional<ParamType> param_type_named(const std::string& name);

}  // namespace gaitlab
