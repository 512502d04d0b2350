#include "gaitlab/pipeline/run.hpp"

#include <spdlog/spdlog.h>

#include <cctype>
#include <filesystem>
#include <limits>
#include <stdexcept>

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

// The run folder, once its config.resolved.yaml is written: what a run's folder holds first.
std::string with_resolved_config(const std::string& folder, const PipelineConfig& config) {
  write_file_atomically((fs::path(folder) / "config.resolved.yaml").string(),
                        to_yaml_text(config.resolved));
  return folder;
}

}  // namespace

struct RunSession::Parts {
  Parts(const PipelineConfig& config, const RunOptions& options)
      : stage_clock(options.profile),
        // Built before the folder is claimed: a plugin that cannot be set up leaves no folder.
        run([&] {
          const auto timing = stage_clock.time(stage_clock.stage("build run", false));
          return build_run(config);
        }()),
        claimed(options.out_dir, config.output.folder, folder_stem(config.file)),
        folder(with_resolved_config(claimed.path(), config)),
        record((fs::path(folder) / "timeseries.csv").string()),
        progress(options.progress),
        simulation(*run, record, progress, options.profile) {}

  StageClock stage_clock;
  const std::unique_ptr<BuiltRun> run;
  const ResultFolder claimed;
  const std::string folder;
  RunRecord record;
  const ProgressCallback progress;  // the loop holds it by reference: the session's own copy
  Simulation simulation;
  std::optional<RunResult> result;
};

RunSession::RunSession(const PipelineConfig& config, const RunOptions& options)
    : parts_(std::make_unique<Parts>(config, options)) {}

RunSession::~RunSession() {
  if (!parts_ || parts_->result) return;
  try {
    close();
  } catch (const std::exception& e) {  // a destructor must not throw: said, not lost silently
    spdlog::error("{}: the run could not be written: {}", parts_->folder, e.what());
  }
}

bool RunSession::advance(std::size_t steps) {
  return !parts_->result && parts_->simulation.advance(steps);
}

bool RunSession::running() const {
  return !parts_->result && !parts_->simulation.ended();
}

std::size_t RunSession::steps_taken() const {
  return parts_->simulation.steps_taken();
}

const RobotState& RunSession::state() const {
  return parts_->simulation.state();
}

const RobotModel& RunSession::robot() const {
  return *parts_->run->robot;
}

const std::string& RunSession::folder() const {
  return parts_->folder;
}

void RunSession::set_command(std::optional<JointCommand> command) {
  if (command) {
    const auto joints = static_cast<Eigen::Index>(robot().joint_count());
    if (!parts_->run->config.physics) {
      throw std::invalid_argument("a kinematic run (no physics stage) takes no joint commands");
    }
    const bool torque = command->mode == JointCommand::Mode::Torque;
    if (!torque && command->mode != JointCommand::Mode::PositionServo) {
      throw std::invalid_argument("a joint command is in torque or position-servo mode");
    }
    const Eigen::VectorXd& main = torque ? command->torque : command->target_position;
    if (main.size() != joints || (!torque && command->target_velocity.size() != 0 &&
                                  command->target_velocity.size() != joints)) {
      throw std::invalid_argument("a joint command has one value per joint: the robot has " +
                                  std::to_string(joints));
    }
    try {
      check_command(robot(), *command);
    } catch (const std::runtime_error& e) {
      throw std::invalid_argument(std::string("a joint command's values must be numbers: ") +
                                  e.what());
    }
  }
  parts_->simulation.override_command(std::move(command));
}

const RunResult& RunSession::close() {
  Parts& p = *parts_;
  if (p.result) return *p.result;
  p.simulation.finish();
  write_run_folder(p.folder, *p.run, p.record, p.stage_clock);
  RunResult& result = p.result.emplace();
  result.folder = p.folder;
  result.completed = p.record.error.empty();
  result.error = p.record.error;
  result.status = p.record.ending.status;
  result.status_detail = p.record.ending.detail;
  if (result.completed) {
    spdlog::info("run {} ({}); written to {}", result.status, result.status_detail, result.folder);
  } else {
    spdlog::error("{}; what was recorded until then is in {}", result.error, result.folder);
  }
  return result;
}

RunResult run_pipeline(const PipelineConfig& config, const RunOptions& options) {
  RunSession session(config, options);
  while (session.advance(std::numeric_limits<std::size_t>::max())) {
  }
  return session.close();
}

}  // namespace gaitlab
