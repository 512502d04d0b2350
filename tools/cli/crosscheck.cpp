#include "crosscheck.hpp"

#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "gaitlab/common/diagnostics.hpp"
#include "gaitlab/common/format.hpp"
#include "gaitlab/plugin/loader.hpp"

namespace gaitlab::cli {
namespace fs = std::filesystem;
namespace {

// Every physics backend the loader finds, by type name.
std::vector<std::string> installed_backends() {
  std::vector<std::string> types;
  const PluginRegistry registry = PluginRegistry::scan(default_plugin_folders());
  for (const PluginEntry& e : registry.entries()) {
    if (e.kind == PluginKind::Physics) types.push_back(e.type);
  }
  std::sort(types.begin(), types.end());
  return types;
}

struct Comparison {
  std::string key;
  std::vector<std::string> values;
};

Comparison comparison_of(const std::string& vary) {
  Comparison c;
  if (vary.empty()) return c;
  const std::size_t eq = vary.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw InputError({"--vary", 0, 0}, "", "'" + vary + "' is not of the form key.path=V1,V2");
  }
  c.key = vary.substr(0, eq);
  std::size_t start = eq + 1;
  while (start <= vary.size()) {
    const std::size_t end = std::min(vary.find(',', start), vary.size());
    if (end > start) c.values.push_back(vary.substr(start, end - start));
    start = end + 1;
  }
  if (c.values.size() < 2) {
    throw InputError({"--vary", 0, 0}, c.key, "a comparison needs two values or more");
  }
  if (c.key == "physics.type" || c.key == "task.seed") {
    throw InputError({"--vary", 0, 0}, c.key,
                     "the engines and the seeds are the crosscheck's own axes (--backends, "
                     "--seeds); --vary compares something else");
  }
  return c;
}

// A value as YAML reads it (a number stays a number), as --set would give it.
YAML::Node value_node(const std::string& text) {
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception&) {
    return YAML::Node(text);
  }
}

std::string command_of(const CrosscheckOptions& o, const std::vector<std::string>& backends) {
  std::string command = "gaitlab crosscheck " + o.config + " --backends ";
  for (std::size_t i = 0; i < backends.size(); ++i) command += (i ? "," : "") + backends[i];
  command += " --seeds " + std::to_string(o.seeds);
  if (!o.vary.empty()) command += " --vary " + o.vary;
  for (const Override& s : o.study.overrides) command += " --set " + s.key_path + "=" + s.value;
  return command;
}

// The study file exists while the study is planned and validated: removed after.
struct TemporaryFile {
  fs::path path;
  ~TemporaryFile() {
    std::error_code ec;
    fs::remove(path, ec);
  }
};

// An error in a value the generated study gave names the option it came from.
InputError in_option_words(const InputError& e, const std::string& study_file, bool compares) {
  Diagnostics d;
  for (Diagnostic item : e.diagnostics().items()) {
    if (item.where.file == study_file) {
      const std::string option = item.key_path == "physics.type" ? "--backends"
                                 : item.key_path == "task.seed"  ? "--seeds"
                                 : compares                      ? "--vary"
                                                                 : "gaitlab crosscheck";
      item.where = {option, 0, 0};
    }
    d.error(item.where, item.key_path, item.message);
  }
  return InputError(d);
}

}  // namespace

std::string crosscheck_study_text(const CrosscheckOptions& options) {
  const std::vector<std::string> backends =
      options.backends.empty() ? installed_backends() : options.backends;
  if (backends.size() < 2) {
    throw InputError(
        {"--backends", 0, 0}, "physics.type",
        "a crosscheck needs two engines or more (found: " + std::to_string(backends.size()) + ")");
  }
  if (options.seeds < 1) throw InputError({"--seeds", 0, 0}, "task.seed", "give one seed or more");
  const Comparison compared = comparison_of(options.vary);
  // The config's own output folder (its runs' place), checked as a run would check it.
  const PipelineConfig config =
      load_pipeline_config(options.config, options.study.overrides, default_plugin_folders());

  YAML::Node study(YAML::NodeType::Map);
  study["name"] = "crosscheck_" + fs::path(options.config).stem().string();
  study["base"] = fs::absolute(options.config).lexically_normal().string();
  YAML::Node vary(YAML::NodeType::Map);
  if (!compared.key.empty()) {
    for (const std::string& v : compared.values) vary[compared.key].push_back(value_node(v));
  }
  for (const std::string& b : backends) vary["physics.type"].push_back(b);
  for (unsigned s = 1; s <= options.seeds; ++s) vary["task.seed"].push_back(s);
  study["vary"] = vary;
  study["repeat_over"] = "task.seed";
  YAML::Node check(YAML::NodeType::Map);
  check["engines"] = "physics.type";
  check["seeds"] = "task.seed";
  if (!compared.key.empty()) check["compare"] = compared.key;
  check["tolerance"] = options.tolerance;
  check["alpha"] = options.alpha;
  study["crosscheck"] = check;
  study["output"]["folder"] = (fs::path(config.output.folder) / "crosschecks").string();
  YAML::Emitter out;
  out << study;
  return "# " + command_of(options, backends) + "\n" + out.c_str() + "\n";
}

int run_crosscheck(CrosscheckOptions options) {
  const std::string text = crosscheck_study_text(options);
  const TemporaryFile file{fs::temp_directory_path() /
                           ("gaitlab-crosscheck-" + std::to_string(::getpid()) + ".yaml")};
  {
    std::ofstream written(file.path);
    written << text;
    if (!written) {
      throw std::runtime_error(file.path.string() + ": cannot write the crosscheck's study");
    }
  }
  options.study.study_file = file.path.string();
  options.study.command = text.substr(2, text.find('\n') - 2);
  try {
    return run_study(options.study);
  } catch (const InputError& e) {
    throw in_option_words(e, file.path.string(), !options.vary.empty());
  }
}

}  // namespace gaitlab::cli
