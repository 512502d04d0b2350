#include "gaitlab/plugin/schema.hpp"

#include <cmath>
#include <filesystem>
#include <set>
#include <sstream>

#include "gaitlab/common/format.hpp"
#include "gaitlab/common/yaml_source.hpp"

namespace gaitlab {
namespace {

std::vector<std::string> split_choices(const char* choices) {
  std::vector<std::string> out;
  if (choices == nullptr) return out;
  std::string all = choices;
  std::size_t start = 0;
  while (start <= all.size()) {
    const std::size_t end = std::min(all.find('|', start), all.size());
    out.push_back(all.substr(start, end - start));
    start = end + 1;
  }
  return out;
}

std::string range_text(const ParamSpec& spec) {
  std::string out;
  if (std::isfinite(spec.min)) out += "min " + format_number(spec.min);
  if (std::isfinite(spec.max))
    out += std::string(out.empty() ? "" : ", ") + "max " + format_number(spec.max);
  return out;
}

bool check_range(const ParamSpec& spec, double value, const std::string& text,
                 const SourceLocation& where, const std::string& path, Diagnostics& d) {
  if (value < spec.min) {
    d.error(where, path, text + " is below the minimum " + format_number(spec.min));
    return false;
  }
  if (value > spec.max) {
    d.error(where, path, text + " is above the maximum " + format_number(spec.max));
    return false;
  }
  return true;
}

// Reads one value of `spec`'s type from `node`; false (with an error) if it cannot.
bool read_value(const ParamSpec& spec, const YAML::Node& node, const ParamSource& source,
                const std::string& path, Diagnostics& d, ParamValue& out) {
  const SourceLocation where = location_of(source.file, node);
  switch (spec.type) {
    case ParamType::Real: {
      double v = 0;
      if (!read_real(node, source.file, path, d, v)) return false;
      if (!check_range(spec, v, node.Scalar(), where, path, d)) return false;
      out = v;
      return true;
    }
    case ParamType::Integer: {
      long long v = 0;
      if (!node.IsScalar() || !YAML::convert<long long>::decode(node, v)) {
        d.error(where, path, "expected a whole number");
        return false;
      }
      if (!check_range(spec, static_cast<double>(v), node.Scalar(), where, path, d)) return false;
      out = static_cast<std::int64_t>(v);
      return true;
    }
    case ParamType::Boolean: {
      bool v = false;
      if (!node.IsScalar() || !YAML::convert<bool>::decode(node, v)) {
        d.error(where, path, "expected true or false");
        return false;
      }
      out = v;
      return true;
    }
    case ParamType::String: {
      std::string v;
      if (!read_string(node, source.file, path, d, v)) return false;
      out = v;
      return true;
    }
    case ParamType::Choice: {
      std::string v;
      if (!read_string(node, source.file, path, d, v)) return false;
      const auto choices = split_choices(spec.choices);
      if (std::find(choices.begin(), choices.end(), v) == choices.end()) {
        d.error(where, path, "'" + v + "' is not one of " + std::string(spec.choices));
        return false;
      }
      out = v;
      return true;
    }
    case ParamType::RealList: {
      if (!node.IsSequence()) {
        d.error(where, path, "expected a list of numbers");
        return false;
      }
      std::vector<double> values;
      bool ok = true;
      for (std::size_t i = 0; i < node.size(); ++i) {
        const std::string item_path = path + "[" + std::to_string(i) + "]";
        double v = 0;
        if (!read_real(node[i], source.file, item_path, d, v) ||
            !check_range(spec, v, node[i].Scalar(), location_of(source.file, node[i]), item_path,
                         d)) {
          ok = false;
          continue;
        }
        values.push_back(v);
      }
      if (!ok) return false;
      out = values;
      return true;
    }
    case ParamType::Path: {
      std::string v;
      if (!read_string(node, source.file, path, d, v)) return false;
      if (v.empty()) {
        d.error(where, path, "expected a file path");
        return false;
      }
      std::filesystem::path p(v);
      if (p.is_relative() && !source.base_dir.empty())
        p = std::filesystem::path(source.base_dir) / p;
      p = p.lexically_normal();
      std::error_code ec;
      if (!std::filesystem::exists(p, ec)) {
        d.error(where, path, "file not found: " + p.string());
        return false;
      }
      out = p.string();
      return true;
    }
  }
  d.error(where, path, "parameter has an unknown type");
  return false;
}

}  // namespace

const char* to_string(ParamType type) {
  switch (type) {
    case ParamType::Real: return "real";
    case ParamType::Integer: return "integer";
    case ParamType::Boolean: return "boolean";
    case ParamType::String: return "string";
    case ParamType::Choice: return "choice";
    case ParamType::RealList: return "real list";
    case ParamType::Path: return "path";
  }
  return "unknown";
}

std::optional<ParamType> param_type_named(const std::string& name) {
  for (auto t : {ParamType::Real, ParamType::Integer, ParamType::Boolean, ParamType::String,
                 ParamType::Choice, ParamType::RealList, ParamType::Path}) {
    if (name == to_string(t)) return t;
  }
  return std::nullopt;
}

std::string check_schema(const PluginDescriptor& descriptor) {
  std::set<std::string> names;
  for (const ParamSpec& spec : schema_of(descriptor)) {
    if (spec.name == nullptr || spec.name[0] == '\0') return "a parameter has no name";
    const std::string name = spec.name;
    if (!names.insert(name).second) return "parameter '" + name + "' is declared twice";
    const auto t = static_cast<std::uint32_t>(spec.type);
    if (t < 1 || t > 7) return "parameter '" + name + "' has an unknown type";
    if (spec.type == ParamType::Choice && spec.choices == nullptr) {
      return "choice parameter '" + name + "' lists no choices";
    }
    if (spec.default_value != nullptr && spec.type != ParamType::Path) {
      Diagnostics d;
      ParamValue value;
      YAML::Node node;
      try {
        node = YAML::Load(spec.default_value);
      } catch (const YAML::Exception&) {
        return "parameter '" + name + "' has a default that is not YAML";
      }
      if (!read_value(spec, node, {}, name, d, value)) {
        return "parameter '" + name + "' has an invalid default: " + d.items().front().message;
      }
    }
  }
  return "";
}

Params validate_params(Schema schema, const YAML::Node& node, const ParamSource& source,
                       Diagnostics& diagnostics) {
  Params params;
  const auto path_of = [&](const std::string& key) {
    return source.key_path.empty() ? key : source.key_path + "." + key;
  };
  const bool given = node.IsDefined() && !node.IsNull();
  if (given && !node.IsMap()) {
    diagnostics.error(location_of(source.file, node), source.key_path,
                      "expected a map of parameters");
    return params;
  }
  // Given values in the order they are written, so errors come in document order.
  if (given) {
    for (const auto& kv : node) {
      const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : "<complex key>";
      const ParamSpec* spec = nullptr;
      for (const ParamSpec& s : schema) {
        if (key == s.name) spec = &s;
      }
      if (spec != nullptr) {
        ParamValue value;
        if (read_value(*spec, kv.second, source, path_of(key), diagnostics, value)) {
          params.set(key, std::move(value));
        }
        continue;
      }
      if (std::find(source.other_keys.begin(), source.other_keys.end(), key) !=
          source.other_keys.end()) {
        continue;
      }
      std::string names;
      for (const ParamSpec& s : schema) names += (names.empty() ? "" : ", ") + std::string(s.name);
      diagnostics.error(
          location_of(source.file, kv.first), path_of(key),
          "unknown parameter" + (names.empty() ? std::string(" (this plugin takes none)")
                                               : " (known: " + names + ")"));
    }
  }
  // Then the defaults of everything not given.
  for (const ParamSpec& spec : schema) {
    if (given && node[spec.name].IsDefined()) continue;
    const std::string path = path_of(spec.name);
    if (spec.default_value == nullptr) {
      diagnostics.error(location_of(source.file, given ? node : YAML::Node()), path,
                        "is required but missing");
      continue;
    }
    // Defaults were checked when the module was opened; a Path default resolves like a value.
    ParamValue value;
    if (read_value(spec, YAML::Load(spec.default_value), source, path, diagnostics, value)) {
      params.set(spec.name, std::move(value));
    }
  }
  return params;
}

YAML::Node params_to_yaml(Schema schema, const Params& params) {
  YAML::Node out(YAML::NodeType::Map);
  for (const ParamSpec& spec : schema) {
    if (!params.has(spec.name)) continue;
    const ParamValue& v = params.values().at(spec.name);
    if (const double* d = std::get_if<double>(&v)) {
      out[spec.name] = format_number(*d);
    } else if (const auto* i = std::get_if<std::int64_t>(&v)) {
      out[spec.name] = *i;
    } else if (const bool* b = std::get_if<bool>(&v)) {
      out[spec.name] = *b;
    } else if (const auto* s = std::get_if<std::string>(&v)) {
      out[spec.name] = *s;
    } else if (const auto* list = std::get_if<std::vector<double>>(&v)) {
      YAML::Node seq(YAML::NodeType::Sequence);
      for (double x : *list) seq.push_back(format_number(x));
      seq.SetStyle(YAML::EmitterStyle::Flow);
      out[spec.name] = seq;
    }
  }
  return out;
}

std::string describe_schema(Schema schema) {
  std::ostringstream out;
  if (schema.empty()) {
    out << "  (no parameters)\n";
    return out.str();
  }
  for (const ParamSpec& spec : schema) {
    out << "  " << spec.name << " (" << to_string(spec.type);
    if (spec.unit != nullptr && spec.unit[0] != '\0') out << ", " << spec.unit;
    out << ")";
    out << "  default: " << (spec.default_value != nullptr ? spec.default_value : "(required)");
    const std::string range = spec.type == ParamType::Real || spec.type == ParamType::Integer ||
                                      spec.type == ParamType::RealList
                                  ? range_text(spec)
                                  : "";
    if (!range.empty()) out << "  [" << range << "]";
    if (spec.type == ParamType::Choice) out << "  one of: " << spec.choices;
    out << "\n      " << (spec.doc != nullptr ? spec.doc : "") << "\n";
  }
  return out.str();
}

}  // namespace gaitlab
