#include "gaitlab/study/study.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "../common/xml_text.hpp"
#include "gaitlab/common/format.hpp"
#include "gaitlab/common/yaml_source.hpp"
#include "gaitlab/pipeline/output_files.hpp"
#include "gaitlab/study/crosscheck.hpp"
#include "markdown_table.hpp"

namespace gaitlab {
namespace fs = std::filesystem;
namespace {

// More runs than this is a typo in a grid, not a study for one machine.
constexpr std::size_t kMaxRuns = 10000;

void set_flow_style(YAML::Node node) {
  if (node.IsMap() || node.IsSequence()) node.SetStyle(YAML::EmitterStyle::Flow);
  if (node.IsSequence()) {
    for (YAML::Node child : node) set_flow_style(child);
  } else if (node.IsMap()) {
    for (auto it = node.begin(); it != node.end(); ++it) set_flow_style(it->second);
  }
}

// A value as one line of YAML: a node keeps the block style it was written in unless told.
std::string flow_text(const YAML::Node& node) {
  const YAML::Node copy = YAML::Clone(node);
  set_flow_style(copy);
  YAML::Emitter out;
  out << copy;
  return out.c_str();
}

// A folder name made of the labels: letters, digits, '.', '-', '_' kept; anything else is '-'.
std::string folder_safe(const std::string& s) {
  std::string out;
  for (const char c : s) {
    const bool keep =
        std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '.' || c == '-' || c == '_';
    out += keep ? c : '-';
  }
  return out.substr(0, 60);
}

// A map key's text; a key that is not a plain scalar (`? [a, b]: ...`) is an error.
std::string key_text(const YAML::Node& key, const std::string& file, Diagnostics& d) {
  if (key.IsScalar()) return key.Scalar();
  d.error(location_of(file, key), "", "a key must be plain text");
  return "?";
}

// The metrics a study shows when it names none: one or two per analyser.
std::vector<StudyMetric> default_metrics() {
  return {
      {"analyser.trajectory.mean_speed", "speed", "m/s"},
      {"analyser.trajectory.max_lateral_deviation", "max lateral", "m"},
      {"run.arrived", "arrived", ""},
      {"run.fell", "fell", ""},
      {"analyser.slip.slips", "slips", ""},
      {"analyser.slip.slip_distance", "slip distance", "m"},
      {"analyser.attitude.roll_rms", "roll RMS", "rad"},
      {"analyser.attitude.pitch_rms", "pitch RMS", "rad"},
      {"analyser.stability.min_margin", "min margin", "m"},
      {"analyser.tracking.rms_angle_error_all", "angle error RMS", "rad"},
      {"analyser.reaction_torques.model_vs_sensed.stance.rms_all", "model-sensed stance", "N m"},
      {"analyser.reaction_torques.reaction_vs_sensed.stance.rms_all", "reaction-sensed stance",
       "N m"}};
}

void flatten(const nlohmann::json& node, const std::string& prefix,
             std::vector<std::pair<std::string, double>>& out) {
  for (auto it = node.begin(); it != node.end(); ++it) {
    const std::string key = prefix.empty() ? it.key() : prefix + "." + it.key();
    const nlohmann::json& v = it.value();
    if (v.is_object()) {
      flatten(v, key, out);
    } else if (v.is_boolean()) {
      out.emplace_back(key, v.get<bool>() ? 1.0 : 0.0);
    } else if (v.is_number()) {
      out.emplace_back(key, v.get<double>());
    }
  }
}

const double* find_value(const StudyOutcome& o, const std::string& key) {
  for (const auto& [k, v] : o.values) {
    if (k == key) return &v;
  }
  return nullptr;
}

// Four significant digits.
std::string short_number(double v) {
  return table::significant(v, 4);
}

std::string header_of(const StudyMetric& m) {
  return m.unit.empty() ? m.label : m.label + " [" + m.unit + "]";
}

// Appends <TAG>text</TAG>.
void element(std::string& out, const char* tag, const std::string& text) {
  out += '<';
  out += tag;
  out += '>';
  out += text;
  out += "</";
  out += tag;
  out += '>';
}

// vary: each key.path with its values, a list or a {label: value} map.
std::vector<StudyAxis> read_axes(const YAML::Node& vary, const std::string& path, Diagnostics& d) {
  std::vector<StudyAxis> axes;
  for (auto it = vary.begin(); it != vary.end(); ++it) {
    StudyAxis axis;
    axis.key = key_text(it->first, path, d);
    const YAML::Node values = it->second;
    const std::string where = "vary." + axis.key;
    if (values.IsSequence()) {
      for (const YAML::Node& v : values) {
        axis.values.push_back(flow_text(v));
        axis.labels.push_back(v.IsScalar() ? v.Scalar() : flow_text(v));
        axis.places.push_back(location_of(path, v));
      }
    } else if (values.IsMap()) {
      for (auto v = values.begin(); v != values.end(); ++v) {
        axis.labels.push_back(key_text(v->first, path, d));
        axis.values.push_back(flow_text(v->second));
        axis.places.push_back(location_of(path, v->second));
      }
    }
    if (axis.values.empty()) {
      d.error(location_of(path, values), where, "must be a non-empty list or map of values");
    }
    const std::set<std::string> distinct(axis.labels.begin(), axis.labels.end());
    if (distinct.size() != axis.labels.size()) {
      d.error(location_of(path, values), where, "has a value twice");
    }
    axes.push_back(std::move(axis));
  }
  return axes;
}

// metrics: summary paths, or {key, label, unit}; none given: the default ones.
std::vector<StudyMetric> read_metrics(const YAML::Node& metrics, const std::string& path,
                                      Diagnostics& d) {
  if (!metrics) return default_metrics();
  if (!metrics.IsSequence()) d.error(location_of(path, metrics), "metrics", "must be a list");
  std::vector<StudyMetric> out;
  for (std::size_t i = 0; metrics.IsSequence() && i < metrics.size(); ++i) {
    const YAML::Node m = metrics[i];
    const std::string where = "metrics[" + std::to_string(i) + "]";
    StudyMetric metric;
    if (m.IsScalar()) {
      metric.key = m.Scalar();
    } else if (m.IsMap() && m["key"]) {
      YamlMap fields(m, path, where, d);
      metric.key = fields.text("key", std::string()).value_or("");
      metric.label = fields.text("label", std::string()).value_or("");
      metric.unit = fields.text("unit", std::string()).value_or("");
      fields.reject_unknown_keys();
    } else {
      d.error(location_of(path, m), where, "must be a summary path or {key, label, unit}");
      continue;
    }
    if (metric.label.empty()) metric.label = metric.key;
    out.push_back(metric);
  }
  return out;
}

// The `crosscheck:` section: its axes must be the study's, and the study's only ones.
CrosscheckSpec read_crosscheck(YamlMap& top, const std::vector<StudyAxis>& axes, Diagnostics& d) {
  YamlMap map = top.map("crosscheck", false);
  CrosscheckSpec spec;
  spec.engines = map.text("engines", spec.engines).value_or(spec.engines);
  spec.seeds = map.text("seeds", spec.seeds).value_or(spec.seeds);
  spec.compare = map.text("compare", std::string()).value_or("");
  spec.tolerance = map.real("tolerance", spec.tolerance, 0.0, 10.0).value_or(spec.tolerance);
  spec.alpha = map.real("alpha", spec.alpha, 0.0, 1.0).value_or(spec.alpha);
  std::vector<std::string> named = {spec.engines, spec.seeds};
  if (!spec.compare.empty()) named.push_back(spec.compare);
  for (const char* key : {"engines", "seeds", "compare"}) {
    const std::string& axis = key == std::string("engines") ? spec.engines
                              : key == std::string("seeds") ? spec.seeds
                                                            : spec.compare;
    if (axis.empty()) continue;
    if (std::none_of(axes.begin(), axes.end(), [&](const StudyAxis& a) { return a.key == axis; })) {
      d.error(map.where(key), map.path_of(key), "'" + axis + "' is not one of the keys under vary");
    }
  }
  for (const StudyAxis& a : axes) {
    if (std::find(named.begin(), named.end(), a.key) == named.end()) {
      d.error(top.where("crosscheck"), "crosscheck",
              "vary's '" + a.key +
                  "' is not the crosscheck's engines, seeds or compare: a crosscheck varies only "
                  "those");
    }
  }
  map.reject_unknown_keys();
  return spec;
}

}  // namespace

// Read through one YamlMap, as the pipeline config and robot files are: the reads are the
// table of known keys, and reject_unknown_keys names them.
StudyConfig load_study_config(const std::string& path) {
  const YAML::Node root = load_yaml_file(path);
  if (!root.IsMap()) throw InputError(location_of(path, root), "", "a study must be a map of keys");
  Diagnostics d;
  YamlMap top(root, path, "", d);
  StudyConfig study;
  study.file = path;
  const fs::path folder = fs::absolute(path).parent_path();
  study.name = fs::path(path).stem().string();
  if (top.has("name")) {
    // It names the study's folder: nothing in it may lead elsewhere ("../x").
    if (const auto name = top.text("name", std::nullopt)) study.name = folder_safe(*name);
  }
  if (!top.has("base")) {
    d.error(location_of(path, root), "base", "is missing: the pipeline config the study varies");
  } else if (const auto base = top.text("base", std::nullopt)) {
    study.base = (folder / *base).lexically_normal().string();
    if (!fs::is_regular_file(study.base)) {
      d.error(top.where("base"), "base", "'" + study.base + "' is not a file");
    }
  }
  top.mark_used("set");
  if (const YAML::Node set = top.node("set")) {
    if (!set.IsMap()) {
      d.error(location_of(path, set), "set", "must be a map of key.path: value");
    } else {
      for (auto it = set.begin(); it != set.end(); ++it) {
        study.fixed.push_back({key_text(it->first, path, d), flow_text(it->second)});
        study.fixed_places.push_back(location_of(path, it->second));
      }
    }
  }
  top.mark_used("vary");
  const YAML::Node vary = top.node("vary");
  if (!vary || !vary.IsMap() || vary.size() == 0) {
    d.error(location_of(path, vary ? vary : root), "vary",
            "must be a map of key.path: [values] (or key.path: {label: value})");
  } else {
    study.axes = read_axes(vary, path, d);
  }
  if (top.has("repeat_over")) {
    study.repeat_over = top.text("repeat_over", std::nullopt).value_or("");
    const bool found = std::any_of(study.axes.begin(), study.axes.end(),
                                   [&](const StudyAxis& a) { return a.key == study.repeat_over; });
    if (!study.repeat_over.empty() && !found) {
      d.error(top.where("repeat_over"), "repeat_over",
              "'" + study.repeat_over + "' is not one of the keys under vary");
    }
  }
  top.mark_used("metrics");
  study.metrics = read_metrics(top.node("metrics"), path, d);
  std::string output = "../../runs/studies";
  if (top.has("output")) {
    YamlMap out = top.map("output", false);
    output = out.text("folder", std::nullopt).value_or(output);
    out.reject_unknown_keys();
  }
  study.output_folder = (folder / output).lexically_normal().string();
  if (top.has("crosscheck")) study.crosscheck = read_crosscheck(top, study.axes, d);
  top.reject_unknown_keys();
  std::size_t runs = 1;
  // Saturated at the cap: a product of many axes must not wrap around below it.
  for (const StudyAxis& a : study.axes) {
    runs = std::min(runs * std::max<std::size_t>(1, a.values.size()), kMaxRuns + 1);
  }
  if (runs > kMaxRuns) {
    d.error(location_of(path, vary), "vary",
            "makes more than " + std::to_string(kMaxRuns) + " runs");
  }
  if (!d.empty()) throw InputError(d);
  return study;
}

std::vector<StudyRun> expand_study(const StudyConfig& study, const std::vector<Override>& extra) {
  std::size_t total = 1;
  for (const StudyAxis& a : study.axes) total *= a.values.size();
  const std::size_t width = std::to_string(total).size();
  std::vector<StudyRun> runs;
  std::vector<std::size_t> index(study.axes.size(), 0);
  for (std::size_t n = 0; n < total; ++n) {
    StudyRun run;
    run.overrides = study.fixed;
    std::string name = std::to_string(n + 1);
    name.insert(0, width - name.size(), '0');
    for (std::size_t a = 0; a < study.axes.size(); ++a) {
      const StudyAxis& axis = study.axes[a];
      run.labels.push_back(axis.labels[index[a]]);
      run.overrides.push_back({axis.key, axis.values[index[a]]});
      name += '_';
      name += folder_safe(axis.labels[index[a]]);
    }
    run.overrides.insert(run.overrides.end(), extra.begin(), extra.end());
    run.name = name;
    runs.push_back(std::move(run));
    // The last axis changes fastest.
    for (std::size_t a = study.axes.size(); a-- > 0;) {
      if (++index[a] < study.axes[a].values.size()) break;
      index[a] = 0;
    }
  }
  return runs;
}

void validate_study(const StudyConfig& study, const std::vector<StudyRun>& runs,
                    const std::vector<std::string>& plugin_folders) {
  // Where each value the study gave stands in the study file, by its --set spelling.
  std::map<std::string, SourceLocation> places;
  for (std::size_t i = 0; i < study.fixed.size(); ++i) {
    places["--set " + study.fixed[i].key_path + "=" + study.fixed[i].value] = study.fixed_places[i];
  }
  for (const StudyAxis& axis : study.axes) {
    for (std::size_t i = 0; i < axis.values.size(); ++i) {
      places["--set " + axis.key + "=" + axis.values[i]] = axis.places[i];
    }
  }
  Diagnostics all;
  std::set<std::string> seen;
  for (const StudyRun& run : runs) {
    try {
      load_pipeline_config(study.base, run.overrides, plugin_folders);
    } catch (const InputError& e) {
      for (Diagnostic diag : e.diagnostics().items()) {
        const auto place = places.find(diag.where.file);
        if (place != places.end()) diag.where = place->second;
        if (seen.insert(diag.str()).second) all.error(diag.where, diag.key_path, diag.message);
      }
    }
  }
  if (!all.empty()) throw InputError(all);
}

std::vector<std::pair<std::string, double>> flatten_summary(const std::string& json_text) {
  const nlohmann::json summary = nlohmann::json::parse(json_text, nullptr, false);
  if (summary.is_discarded() || !summary.is_object()) {
    throw std::runtime_error("summary.json is not a JSON object");
  }
  nlohmann::json kept = summary;
  kept.erase("plugins");  // file paths and version texts: in each run's own summary
  std::vector<std::pair<std::string, double>> out;
  flatten(kept, "", out);
  return out;
}

std::string study_csv(const StudyConfig& study, const std::vector<StudyOutcome>& outcomes) {
  std::vector<std::string> keys;
  std::set<std::string> known;
  for (const StudyOutcome& o : outcomes) {
    for (const auto& [k, v] : o.values) {
      if (known.insert(k).second) keys.push_back(k);
    }
  }
  std::string out = "run";
  for (const StudyAxis& a : study.axes) {
    out += ',';
    out += csv_cell(a.key);
  }
  out += ",status,ending";
  for (const std::string& k : keys) {
    out += ',';
    out += csv_cell(k);
  }
  out += "\n";
  for (const StudyOutcome& o : outcomes) {
    out += csv_cell(o.run.name);
    for (const std::string& label : o.run.labels) {
      out += ',';
      out += csv_cell(label);
    }
    out += ',';
    out += csv_cell(o.status);
    out += ',';
    out += csv_cell(o.ending);
    for (const std::string& k : keys) {
      const double* v = find_value(o, k);
      out += ",";
      // Counts, flags and whole numbers as integers (8, not 8.0): the same value read back.
      if (v && std::floor(*v) == *v && std::abs(*v) < 9.0e15) {
        out += std::to_string(static_cast<long long>(*v));
      } else if (v) {
        out += format_number(*v);
      }
    }
    out += "\n";
  }
  return out;
}

std::string study_markdown(const StudyConfig& study, const std::vector<StudyOutcome>& outcomes,
                           const std::string& command) {
  std::string out = "# Study " + study.name + "\n\n";
  out += "Base config `" + study.base + "`; ";
  std::string grid;
  for (const StudyAxis& a : study.axes) {
    // Labels, one per value: a plan read back from study.json keeps them and not the values.
    grid += (grid.empty() ? "" : " × ") + a.key + " (" + std::to_string(a.labels.size()) + ")";
  }
  out += "grid " + grid + " = " + std::to_string(outcomes.size()) + " runs.\n";
  out += "Made by `" + command + "`.\n\n## Runs\n\n| run |";
  for (const StudyAxis& a : study.axes) table::cell(out, a.key);
  out += " status |";
  for (const StudyMetric& m : study.metrics) table::cell(out, header_of(m));
  out += "\n|---|";
  for (std::size_t i = 0; i < study.axes.size() + 1 + study.metrics.size(); ++i) out += "---|";
  out += "\n";
  for (const StudyOutcome& o : outcomes) {
    out += "| " + o.run.name + " |";
    for (const std::string& label : o.run.labels) table::cell(out, label);
    table::cell(out, o.status);
    for (const StudyMetric& m : study.metrics) {
      const double* v = find_value(o, m.key);
      table::cell(out, v ? short_number(*v) : "–");
    }
    out += "\n";
  }
  if (study.repeat_over.empty()) return out;

  // Mean ± sample standard deviation over the repeated axis, per point of the others.
  std::size_t repeat_axis = 0;
  while (study.axes[repeat_axis].key != study.repeat_over) ++repeat_axis;
  std::vector<std::vector<std::string>> groups;
  std::map<std::vector<std::string>, std::vector<const StudyOutcome*>> members;
  for (const StudyOutcome& o : outcomes) {
    std::vector<std::string> group = o.run.labels;
    group.erase(group.begin() + static_cast<std::ptrdiff_t>(repeat_axis));
    if (members.count(group) == 0) groups.push_back(group);
    if (o.status == "completed") members[group].push_back(&o);
  }
  out += "\n## Mean ± sd over " + study.repeat_over + " (completed runs)\n\n|";
  for (std::size_t a = 0; a < study.axes.size(); ++a) {
    if (a != repeat_axis) table::cell(out, study.axes[a].key);
  }
  out += " n |";
  for (const StudyMetric& m : study.metrics) table::cell(out, header_of(m));
  out += "\n|";
  for (std::size_t i = 0; i < study.axes.size() + study.metrics.size(); ++i) out += "---|";
  out += "\n";
  for (const auto& group : groups) {
    const auto& runs = members[group];
    out += "|";
    for (const std::string& label : group) table::cell(out, label);
    table::cell(out, std::to_string(runs.size()));
    for (const StudyMetric& m : study.metrics) {
      std::vector<double> xs;
      for (const StudyOutcome* o : runs) {
        if (const double* v = find_value(*o, m.key)) xs.push_back(*v);
      }
      if (xs.empty()) {
        out += " – |";
        continue;
      }
      double mean = 0;
      for (const double x : xs) mean += x;
      mean /= static_cast<double>(xs.size());
      std::string text = short_number(mean);
      if (xs.size() > 1) {
        double ss = 0;
        for (const double x : xs) ss += (x - mean) * (x - mean);
        text += " ± ";
        text += short_number(std::sqrt(ss / static_cast<double>(xs.size() - 1)));
      }
      table::cell(out, text);
    }
    out += "\n";
  }
  return out;
}

std::string study_json(const StudyConfig& study, const std::vector<StudyOutcome>& outcomes,
                       const std::string& command) {
  nlohmann::json j;
  j["name"] = study.name;
  j["base"] = study.base;
  j["command"] = command;
  j["repeat_over"] = study.repeat_over;
  j["axes"] = nlohmann::json::array();
  for (const StudyAxis& a : study.axes) j["axes"].push_back({{"key", a.key}, {"labels", a.labels}});
  j["metrics"] = nlohmann::json::array();
  for (const StudyMetric& m : study.metrics) {
    j["metrics"].push_back({{"key", m.key}, {"label", m.label}, {"unit", m.unit}});
  }
  if (const auto& c = study.crosscheck) {
    j["crosscheck"] = {{"engines", c->engines},
                       {"seeds", c->seeds},
                       {"compare", c->compare},
                       {"tolerance", c->tolerance},
                       {"alpha", c->alpha}};
  }
  j["runs"] = nlohmann::json::array();
  for (const StudyOutcome& o : outcomes) {
    j["runs"].push_back({{"name", o.run.name},
                         {"folder", o.folder},
                         {"labels", o.run.labels},
                         {"status", o.status}});
  }
  return j.dump(2) + "\n";
}

std::string study_index_html(const StudyConfig& study, const std::vector<StudyOutcome>& outcomes,
                             const CrosscheckReport* crosscheck) {
  std::string out =
      "<!doctype html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>";
  out += xml::escaped(study.name);
  out +=
      "</title>\n<style>body{font:13px system-ui,sans-serif;margin:16px}"
      "table{border-collapse:collapse}td,th{border:1px solid #ccc;padding:3px 7px;"
      "text-align:right}td:first-child,th:first-child{text-align:left}</style>\n"
      "</head>\n<body>\n";
  element(out, "h1", "Study " + xml::escaped(study.name));
  out +=
      "\n<p>Each run's name opens its replay; study.md, study.csv and plots/ hold the rest.</p>\n";
  if (crosscheck != nullptr) {
    std::size_t flagged = 0;
    for (const MetricCrosscheck& m : crosscheck->metrics)
      flagged += m.verdict != CrosscheckVerdict::agree ? 1 : 0;
    out +=
        "<h2>Crosscheck</h2>\n<p><a href=\"crosscheck.md\">crosscheck.md</a> (and "
        "crosscheck.csv): " +
        std::to_string(crosscheck->metrics.size() - flagged) + " of " +
        std::to_string(crosscheck->metrics.size()) +
        " metrics agree in every engine. The others, a dot per seed:</p>\n<ul>\n";
    for (const MetricCrosscheck& m : crosscheck->metrics) {
      if (m.verdict == CrosscheckVerdict::agree) continue;
      out += "<li><a href=\"" + xml::escaped(crosscheck_figure(m.metric)) + "\">" +
             xml::escaped(m.metric) + "</a>: " + to_string(m.verdict) + "</li>\n";
    }
    out += "</ul>\n";
  }
  out += "<table>\n<tr>";
  element(out, "th", "run");
  for (const StudyAxis& a : study.axes) element(out, "th", xml::escaped(a.key));
  element(out, "th", "status");
  for (const StudyMetric& m : study.metrics) element(out, "th", xml::escaped(header_of(m)));
  out += "</tr>\n";
  for (const StudyOutcome& o : outcomes) {
    out += "<tr><td><a href=\"runs/";
    out += xml::escaped(o.run.name);
    out += "/replay.html\">";
    out += xml::escaped(o.run.name);
    out += "</a></td>";
    for (const std::string& label : o.run.labels) element(out, "td", xml::escaped(label));
    element(out, "td", xml::escaped(o.status));
    for (const StudyMetric& m : study.metrics) {
      const double* v = find_value(o, m.key);
      element(out, "td", v ? short_number(*v) : "–");
    }
    out += "</tr>\n";
  }
  out += "</table>\n</body>\n</html>\n";
  return out;
}

}  // namespace gaitlab
