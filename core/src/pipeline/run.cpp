#include "gaitlab/pipeline/run.hpp"

#include <spdlog/spdlog.h>

#include <cctype>
#include <filesystem>

#include "built_run.hpp"
#include "gaitlab/pipeline/output_files.hpp"
#include "run_writer.hpp"
#include "simulation.hpp"
#include "stage_clock.hpp"

namespace gaitlab {
namespace fs = std::filesystem;

namespace {

// A run folder is named after its config file; a config given in memory ("<dict>") gives
// the letters of its source name.
std::string folder_stem(const std::string& config_file) {
  std::string stem;
  for (const char c : fs::path(config_file).stem().string()) {
    if (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.') stem += c;
  }
  return stem.empty() ? "run" : stem;
}

}  // namespace

RunResult run_pipeline(const PipelineConfig& config, const RunOptions& options) {
  StageClock stage_clock(options.profile);
  // Built before the folder is claimed: a plugin that cannot be set up leaves no folder.
  const std::unique_ptr<BuiltRun> run = [&] {
    const auto timing = stage_clock.time(stage_clock.stage("build run", false));
    return build_run(config);
  }();
  const ResultFolder claimed(options.out_dir, config.output.folder, folder_stem(config.file));
  RunResult result;
  result.folder = claimed.path();
  write_file_atomically((fs::path(result.folder) / "config.resolved.yaml").string(),
                        to_yaml_text(config.resolved));
  RunRecord record((fs::path(result.folder) / "timeseries.csv").string());
  simulate(*run, record, options.progress, options.profile);
  write_run_folder(result.folder, *run, record, stage_clock);
  result.completed = record.error.empty();
  result.error = record.error;
  result.status = record.ending.status;
  result.status_detail = record.ending.detail;
  if (result.completed) {
    spdlog::info("run {} ({}); written to {}", result.status, result.status_detail, result.folder);
  } else {
    spdlog::error("{}; what was recorded until then is in {}", result.error, result.folder);
  }
  return result;
}

}  // namespace gaitlab
