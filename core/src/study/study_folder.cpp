#include "gaitlab/study/study_folder.hpp"

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "gaitlab/common/diagnostics.hpp"
#include "gaitlab/pipeline/output_files.hpp"

namespace gaitlab {
namespace fs = std::filesystem;
namespace {

constexpr const char* kRunsHeader = "index\tname\tconfig\toverrides";

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

void append_escaped(std::string& out, const std::string& cell) {
  for (const char c : cell) {
    switch (c) {
      case '\t': out += "\\t"; break;
      case '\n': out += "\\n"; break;
      case '\r': out += "\\r"; break;
      case '\\': out += "\\\\"; break;
      default: out += c;
    }
  }
}

// One row's cells, unescaped; false (with `why`) on an escape runs.tsv never writes.
bool split_row(const std::string& line, std::vector<std::string>& cells, std::string& why) {
  cells.assign(1, "");
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (c == '\t') {
      cells.emplace_back();
    } else if (c != '\\') {
      cells.back() += c;
    } else if (i + 1 < line.size() && std::string("tnr\\").find(line[i + 1]) != std::string::npos) {
      const char e = line[++i];
      cells.back() += e == 't' ? '\t' : e == 'n' ? '\n' : e == 'r' ? '\r' : '\\';
    } else {
      why = "a backslash must start \\t, \\n, \\r or \\\\";
      return false;
    }
  }
  return true;
}

// A run's folder name must stay a single folder under runs/.
bool plain_name(const std::string& name) {
  return !name.empty() && name != "." && name != ".." && name.find('/') == std::string::npos;
}

std::vector<std::string> labels_of(const nlohmann::json& node) {
  std::vector<std::string> out;
  for (const auto& label : node) out.push_back(label.get<std::string>());
  return out;
}

}  // namespace

std::string runs_tsv(const std::string& config, const std::vector<StudyRun>& runs) {
  std::string out = kRunsHeader;
  out += '\n';
  for (std::size_t i = 0; i < runs.size(); ++i) {
    out += std::to_string(i);
    out += '\t';
    append_escaped(out, runs[i].name);
    out += '\t';
    append_escaped(out, config);
    for (const Override& o : runs[i].overrides) {
      out += '\t';
      append_escaped(out, o.key_path + "=" + o.value);
    }
    out += '\n';
  }
  return out;
}

std::vector<PlannedRun> read_runs_tsv(const std::string& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) {
    throw InputError({path, 0, 0}, "", "no such file: not a study folder's runs.tsv");
  }
  std::istringstream in(read_text(path));
  std::string line;
  if (!std::getline(in, line) || line != kRunsHeader) {
    throw InputError({path, 1, 1}, "",
                     "not a runs.tsv: its first line must be the header index, name, config, "
                     "overrides (tab-separated)");
  }
  std::vector<PlannedRun> runs;
  for (int number = 2; std::getline(in, line); ++number) {
    const auto refuse = [&](const std::string& why) {
      throw InputError({path, number, 1}, "", why);
    };
    std::vector<std::string> cells;
    std::string why;
    if (!split_row(line, cells, why)) refuse(why);
    if (cells.size() < 3) refuse("a row needs an index, a name and a config");
    if (cells[0] != std::to_string(runs.size())) {
      refuse("index '" + cells[0] + "' where " + std::to_string(runs.size()) +
             " comes next: rows are numbered from 0, in order");
    }
    if (!plain_name(cells[1])) refuse("run name '" + cells[1] + "' is not a plain folder name");
    PlannedRun run{runs.size(), cells[1], cells[2], {}};
    for (std::size_t c = 3; c < cells.size(); ++c) {
      const std::size_t eq = cells[c].find('=');
      if (eq == std::string::npos || eq == 0)
        refuse("override '" + cells[c] + "' is not key=value");
      run.overrides.push_back({cells[c].substr(0, eq), cells[c].substr(eq + 1)});
    }
    runs.push_back(std::move(run));
  }
  return runs;
}

StudyPlan read_study_json(const std::string& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) {
    throw InputError({path, 0, 0}, "", "no such file: not a study folder's study.json");
  }
  const nlohmann::json j = nlohmann::json::parse(read_text(path), nullptr, false);
  StudyPlan plan;
  try {
    if (j.is_discarded() || !j.is_object()) throw std::runtime_error("not a JSON object");
    plan.study.file = path;
    plan.study.name = j.at("name").get<std::string>();
    plan.study.base = j.at("base").get<std::string>();
    plan.study.repeat_over = j.at("repeat_over").get<std::string>();
    plan.command = j.value("command", std::string());
    for (const auto& axis : j.at("axes")) {
      StudyAxis a;
      a.key = axis.at("key").get<std::string>();
      a.labels = labels_of(axis.at("labels"));
      plan.study.axes.push_back(std::move(a));
    }
    for (const auto& m : j.at("metrics")) {
      plan.study.metrics.push_back({m.at("key").get<std::string>(),
                                    m.at("label").get<std::string>(),
                                    m.at("unit").get<std::string>()});
    }
    if (j.contains("crosscheck")) {
      const auto& c = j.at("crosscheck");
      plan.study.crosscheck =
          CrosscheckSpec{c.at("engines").get<std::string>(), c.at("seeds").get<std::string>(),
                         c.at("compare").get<std::string>(), c.at("tolerance").get<double>(),
                         c.at("alpha").get<double>()};
    }
    for (const auto& r : j.at("runs")) {
      StudyRun run;
      run.name = r.at("name").get<std::string>();
      run.labels = labels_of(r.at("labels"));
      if (!plain_name(run.name)) throw std::runtime_error("run name '" + run.name + "'");
      if (run.labels.size() != plan.study.axes.size()) {
        throw std::runtime_error("run '" + run.name + "' has not one label per axis");
      }
      plan.runs.push_back(std::move(run));
    }
  } catch (const std::exception& e) {
    throw InputError({path, 0, 0}, "",
                     std::string("not a study folder's study.json (") + e.what() + ")");
  }
  return plan;
}

void write_run_status(const std::string& run_folder, const std::string& status) {
  write_file_atomically((fs::path(run_folder) / "run.status").string(), status + "\n");
}

bool run_is_complete(const std::string& run_folder) {
  const std::string summary = (fs::path(run_folder) / "summary.json").string();
  std::error_code ec;
  if (!fs::is_regular_file(summary, ec)) return false;
  try {
    const std::string text = read_text(summary);
    flatten_summary(text);
    // A run a signal stopped kept its record, but did not run its course.
    const nlohmann::json parsed = nlohmann::json::parse(text);
    return parsed.value("/run/status"_json_pointer, std::string()) != "interrupted";
  } catch (const std::exception&) {
    return false;
  }
}

StudyOutcome outcome_of(const StudyRun& run, const std::string& run_folder) {
  StudyOutcome outcome{run, run_folder, "not run", {}, ""};
  const fs::path folder(run_folder);
  std::error_code ec;
  const bool has_status = fs::is_regular_file(folder / "run.status", ec);
  if (has_status) {
    outcome.status = read_text((folder / "run.status").string());
    while (!outcome.status.empty() &&
           (outcome.status.back() == '\n' || outcome.status.back() == '\r'))
      outcome.status.pop_back();
  }
  const fs::path summary = folder / "summary.json";
  if (!fs::is_regular_file(summary, ec)) {
    if (outcome.status == "completed") outcome.status = "no summary";
    // Started (it wrote its resolved config), then killed or cancelled with its process;
    // killed while stepping, it left the rows it had flushed (timeseries.partial.csv).
    if (!has_status && fs::is_directory(folder, ec) && !fs::is_empty(folder, ec)) {
      outcome.status = fs::is_regular_file(folder / "timeseries.partial.csv", ec)
                           ? "interrupted (killed)"
                           : "did not finish";
    }
    return outcome;
  }
  try {
    const std::string text = read_text(summary.string());
    outcome.values = flatten_summary(text);
    outcome.ending = nlohmann::json::parse(text).value("/run/status"_json_pointer, std::string());
  } catch (const std::exception&) {
    outcome.status = "unreadable summary";
    return outcome;
  }
  if (!has_status) {
    // Its process ended between writing the summary and the status: the summary says how.
    bool completed = false;
    for (const auto& [key, value] : outcome.values)
      completed |= key == "run.completed" && value != 0;
    outcome.status = completed ? "completed" : "stopped early";
  }
  return outcome;
}

std::vector<JobArray> job_arrays(const std::vector<std::size_t>& indices,
                                 std::size_t max_array_size) {
  std::vector<JobArray> arrays;
  std::size_t i = 0;
  while (i < indices.size()) {
    JobArray array;
    array.offset = indices[i];
    while (i < indices.size() && indices[i] - array.offset < max_array_size) {
      // A run of consecutive indices: one "a-b" (or "a") entry of the list.
      std::size_t last = i;
      while (last + 1 < indices.size() && indices[last + 1] == indices[last] + 1 &&
             indices[last + 1] - array.offset < max_array_size) {
        ++last;
      }
      if (!array.tasks.empty()) array.tasks += ',';
      array.tasks += std::to_string(indices[i] - array.offset);
      if (last > i) {
        array.tasks += '-';
        array.tasks += std::to_string(indices[last] - array.offset);
      }
      array.count += last - i + 1;
      i = last + 1;
    }
    arrays.push_back(std::move(array));
  }
  return arrays;
}

}  // namespace gaitlab
