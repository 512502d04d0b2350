#include "study.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>
#include <thread>

#include "gaitlab/pipeline/interrupt.hpp"
#include "gaitlab/pipeline/output_files.hpp"
#include "gaitlab/plugin/loader.hpp"
#include "gaitlab/study/crosscheck.hpp"
#include "gaitlab/study/study.hpp"
#include "gaitlab/study/study_folder.hpp"
#include "plots.hpp"

extern char** environ;

namespace gaitlab::cli {
namespace fs = std::filesystem;
namespace {

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string run_folder_of(const std::string& dir, const std::string& name) {
  return (fs::path(dir) / "runs" / name).string();
}

// One `gaitlab run` of the grid, running as a child process. Its output goes to an unnamed
// file that becomes run.log when the run ends, so a killed study leaves no half log.
struct Child {
  pid_t pid = -1;
  std::size_t index = 0;
  std::string folder;
  std::unique_ptr<UnnamedFile> log;
  std::chrono::steady_clock::time_point start;
};

Child spawn_run(const PlannedRun& run, const std::string& folder, bool plots) {
  const std::string exe = fs::read_symlink("/proc/self/exe").string();
  fs::create_directories(folder);
  std::vector<std::string> args = {exe, "run", run.config, "--out", folder, "--log-level", "warn"};
  if (!plots) args.emplace_back("--no-plots");
  for (const Override& o : run.overrides) {
    args.emplace_back("--set");
    args.push_back(o.key_path + "=" + o.value);
  }
  std::vector<char*> argv;
  argv.reserve(args.size() + 1);
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);

  Child child;
  child.index = run.index;
  child.folder = folder;
  child.log = std::make_unique<UnnamedFile>((fs::path(folder) / "run.log").string());
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_adddup2(&actions, child.log->fd(), 1);
  posix_spawn_file_actions_adddup2(&actions, child.log->fd(), 2);
  // The run starts with this process's signal mask but for SIGCHLD, which run_locally holds
  // back while it waits for its runs.
  sigset_t mask;
  pthread_sigmask(SIG_BLOCK, nullptr, &mask);
  sigdelset(&mask, SIGCHLD);
  posix_spawnattr_t attributes;
  posix_spawnattr_init(&attributes);
  posix_spawnattr_setsigmask(&attributes, &mask);
  posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETSIGMASK);
  const int error =
      posix_spawn(&child.pid, exe.c_str(), &actions, &attributes, argv.data(), environ);
  posix_spawnattr_destroy(&attributes);
  posix_spawn_file_actions_destroy(&actions);
  if (error != 0) {
    throw std::runtime_error("cannot start " + exe + ": " + std::strerror(error));
  }
  child.start = std::chrono::steady_clock::now();
  return child;
}

std::string status_of(int wait_status) {
  if (WIFEXITED(wait_status)) {
    const int code = WEXITSTATUS(wait_status);
    if (code == 0) return "completed";
    if (code == 1) return "stopped early";  // diverged, or a plugin failed: see run.log
    // A signal stopped it; it wrote its record (`gaitlab study --resume` runs it again).
    if (code == 128 + SIGINT || code == 128 + SIGTERM || code == 128 + SIGHUP) return "interrupted";
    return "failed (exit " + std::to_string(code) + ")";
  }
  if (WIFSIGNALED(wait_status))
    return "killed (signal " + std::to_string(WTERMSIG(wait_status)) + ")";
  return "failed";
}

// The child has ended: its log and how it ended are published beside its results.
std::string finish_run(Child& child, int wait_status) {
  child.log->publish();
  std::string status = status_of(wait_status);
  write_run_status(child.folder, status);
  return status;
}

// Whether a process holds the run folder's claim (a `gaitlab run` writing into it now).
bool folder_is_claimed(const std::string& folder) {
  const int fd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return false;
  const bool claimed = ::flock(fd, LOCK_EX | LOCK_NB) != 0;
  ::close(fd);
  return claimed;
}

// The run a `study task` waits for, and the signals it passes on to it (a signal sent to
// the task alone, by kill or a scheduler, reaches its run too).
volatile sig_atomic_t task_child = 0;
void forward_to_task_child(int signal) {
  if (task_child > 0) ::kill(task_child, signal);
}

enum class Readiness { ready, complete, running };

// Makes a run's folder ready to run into: an earlier attempt that never completed (killed,
// cancelled, crashed) leaves files that are no result (its run.log, its run.status, half of
// its plots); they are cleared, since `gaitlab run` writes only into an empty folder.
Readiness prepare_run_folder(const std::string& folder) {
  if (run_is_complete(folder)) return Readiness::complete;
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) return Readiness::ready;
  if (folder_is_claimed(folder)) return Readiness::running;
  for (const auto& entry : fs::directory_iterator(folder)) fs::remove_all(entry.path());
  return Readiness::ready;
}

std::string command_text(const StudyOptions& options) {
  if (!options.command.empty()) return options.command;
  std::string command = "gaitlab study " + options.study_file;
  for (const Override& o : options.overrides) command += " --set " + o.key_path + "=" + o.value;
  return command;
}

// SIGCHLD held back for as long as this lives, so that a run's end can be waited for with
// a timeout (sigtimedwait): a run that ends is collected at once, where polling every 50 ms
// left each of -j's slots idle for up to 50 ms per run.
class ChildSignalsHeld {
 public:
  ChildSignalsHeld() {
    sigemptyset(&child_);
    sigaddset(&child_, SIGCHLD);
    pthread_sigmask(SIG_BLOCK, &child_, &before_);
  }
  // A SIGCHLD still pending is dropped when unblocked: its default action is to ignore it.
  ~ChildSignalsHeld() { pthread_sigmask(SIG_SETMASK, &before_, nullptr); }
  ChildSignalsHeld(const ChildSignalsHeld&) = delete;
  ChildSignalsHeld& operator=(const ChildSignalsHeld&) = delete;
  // Until a child ends (or has ended since the last call), or `seconds` pass.
  void wait(long seconds) const {
    const timespec timeout{seconds, 0};
    sigtimedwait(&child_, nullptr, &timeout);
  }

 private:
  sigset_t child_{};
  sigset_t before_{};
};

// Carries out the runs `indices` of the study folder here, `jobs` at a time.
void carry_out_runs(const std::string& dir, const std::vector<PlannedRun>& runs,
                    const std::vector<std::size_t>& indices, unsigned jobs, bool plots) {
  const auto wall_start = std::chrono::steady_clock::now();
  const ChildSignalsHeld held;  // until the last run has ended: the plots start unmasked
  // SIGINT, SIGTERM, SIGHUP: no run is started after it, each running one is passed the
  // signal (it stops at its next step and writes its record), and the tables are written
  // with them marked interrupted; `--resume` completes them.
  const StopOnSignals stop_on_signals;
  bool passed_on = false;
  const bool tty = isatty(fileno(stderr)) != 0;
  std::vector<Child> running;
  std::size_t next = 0, done = 0, not_completed = 0;
  double last_progress = -1;
  while (done < indices.size()) {
    if (stop_requests() > 0) {
      if (!passed_on) {
        for (const Child& c : running) ::kill(c.pid, stop_signal());
        passed_on = true;
      }
      if (running.empty()) break;
    }
    while (stop_requests() == 0 && running.size() < jobs && next < indices.size()) {
      const PlannedRun& run = runs[indices[next++]];
      const std::string folder = run_folder_of(dir, run.name);
      const Readiness readiness = prepare_run_folder(folder);
      if (readiness != Readiness::ready) {
        ++done;
        std::fprintf(stderr, "  [%zu/%zu] %s: %s\n", done, indices.size(), run.name.c_str(),
                     readiness == Readiness::complete ? "complete already, not run again"
                                                      : "being run by another process, skipped");
        continue;
      }
      running.push_back(spawn_run(run, folder, plots));
    }
    if (running.empty()) continue;
    int wait_status = 0;
    const pid_t pid = waitpid(-1, &wait_status, WNOHANG);
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
    if (pid == 0 || (pid < 0 && errno == EINTR)) {
      if (tty && elapsed - last_progress >= 1.0) {
        last_progress = elapsed;
        const double eta = done > 0 ? elapsed / static_cast<double>(done) *
                                          static_cast<double>(indices.size() - done)
                                    : 0.0;
        std::fprintf(stderr, "\r  %zu/%zu done (%zu not completed), %zu running, %.0f s, ETA %s   ",
                     done, indices.size(), not_completed, running.size(), elapsed,
                     done > 0 ? (std::to_string(static_cast<int>(eta)) + " s").c_str() : "?");
      }
      held.wait(1);  // the progress line is refreshed every second
      continue;
    }
    if (pid < 0) throw std::runtime_error(std::string("waitpid: ") + std::strerror(errno));
    auto child =
        std::find_if(running.begin(), running.end(), [&](const Child& c) { return c.pid == pid; });
    if (child == running.end()) continue;
    const std::string status = finish_run(*child, wait_status);
    if (status != "completed") ++not_completed;
    ++done;
    const double run_wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - child->start).count();
    if (tty) std::fprintf(stderr, "\r%78s\r", "");
    std::fprintf(stderr, "  [%zu/%zu] %s: %s (%.1f s)\n", done, indices.size(),
                 runs[child->index].name.c_str(), status.c_str(), run_wall);
    running.erase(child);
  }
}

// The runs `indices` carried out here, then the tables and plots of the whole folder.
int run_locally(const std::string& dir, const std::vector<PlannedRun>& runs,
                const std::vector<std::size_t>& indices, unsigned jobs, bool plots) {
  carry_out_runs(dir, runs, indices, jobs, plots);
  const int collected = collect_study(dir, plots);
  // Stopped by a signal: as shells expect, 128 + the signal, the tables written all the same.
  return stop_signal() != 0 ? 128 + stop_signal() : collected;
}

unsigned jobs_of(const StudyOptions& options) {
  return options.jobs > 0 ? options.jobs : std::max(1U, std::thread::hardware_concurrency());
}

int carry_out(const StudyOptions& options, const std::string& dir, const std::string& name,
              const std::vector<PlannedRun>& runs, const std::vector<std::size_t>& indices) {
  if (options.executor == Executor::slurm) {
    try {
      submit_to_slurm(dir, name, indices, options.slurm, options.plots);
    } catch (const std::runtime_error& e) {
      throw std::runtime_error(std::string(e.what()) + "\nThe study folder " + dir +
                               " is written; `gaitlab study --resume " + dir +
                               " --executor slurm` submits what it lacks.");
    }
    std::printf("%s\n", dir.c_str());
    return 0;
  }
  std::fprintf(stderr, "study %s: %zu runs, %u at a time, in %s\n", name.c_str(), indices.size(),
               jobs_of(options), dir.c_str());
  return run_locally(dir, runs, indices, jobs_of(options), options.plots);
}

// `--resume DIR`: the runs with no complete result and not in Slurm's queue, checked again
// against their configs (the base config may have been mended since).
int resume_study(const StudyOptions& options) {
  if (!options.overrides.empty()) {
    throw InputError({options.resume_dir, 0, 0}, "--set",
                     "a resumed study keeps its grid (runs.tsv): --set is not allowed with "
                     "--resume");
  }
  const std::string dir = fs::absolute(options.resume_dir).lexically_normal().string();
  const StudyPlan plan = read_study_json((fs::path(dir) / "study.json").string());
  const std::vector<PlannedRun> runs = read_runs_tsv((fs::path(dir) / "runs.tsv").string());
  const std::map<std::size_t, std::string> queued = slurm_queued_runs(dir);
  std::vector<std::size_t> indices;
  std::size_t complete = 0, still_queued = 0;
  Diagnostics errors;
  for (const PlannedRun& run : runs) {
    if (run_is_complete(run_folder_of(dir, run.name))) {
      ++complete;
    } else if (queued.count(run.index) != 0) {
      ++still_queued;
    } else {
      indices.push_back(run.index);
      try {
        load_pipeline_config(run.config, run.overrides, default_plugin_folders());
      } catch (const InputError& e) {
        for (const Diagnostic& d : e.diagnostics().items())
          errors.error(d.where, d.key_path, d.message);
      }
    }
  }
  if (!errors.empty()) throw InputError(errors);
  std::fprintf(stderr,
               "study %s: %zu of %zu runs complete, %zu still queued in Slurm, %zu to run\n",
               plan.study.name.c_str(), complete, runs.size(), still_queued, indices.size());
  if (indices.empty()) {
    if (still_queued > 0) return 0;  // the collect job queued after them writes the tables
    return collect_study(dir, options.plots);
  }
  return carry_out(options, dir, plan.study.name, runs, indices);
}

// crosscheck.md and crosscheck.csv from the runs that gave a summary, each metric's verdict
// printed; the metrics are the sections of the first summary's analysers.
CrosscheckReport write_crosscheck(const std::string& dir, const StudyConfig& study,
                                  const std::vector<StudyOutcome>& outcomes) {
  std::vector<std::string> analysers;
  for (const StudyOutcome& o : outcomes) {
    if (o.values.empty()) continue;
    analysers = analyser_sections(read_text((fs::path(o.folder) / "summary.json").string()));
    break;
  }
  CrosscheckReport report = crosscheck(study, outcomes, analysers);
  const fs::path out(dir);
  write_file_atomically((out / "crosscheck.md").string(), crosscheck_markdown(study, report));
  write_file_atomically((out / "crosscheck.csv").string(), crosscheck_csv(report));
  for (const MetricCrosscheck& m : report.metrics) {
    std::printf("%-36s %s\n", to_string(m.verdict), m.metric.c_str());
  }
  return report;
}

}  // namespace

int run_study(const StudyOptions& options) {
  // An option of the other executor would be silently ignored: refused instead.
  const std::string& given = options.resume_dir.empty() ? options.study_file : options.resume_dir;
  if (options.executor == Executor::slurm && options.jobs > 0) {
    throw InputError({given, 0, 0}, "-j",
                     "-j is the local executor's; with Slurm, --array-parallelism K limits the "
                     "runs at a time");
  }
  const SlurmOptions& slurm = options.slurm;
  if (options.executor == Executor::local &&
      (!slurm.partition.empty() || !slurm.time.empty() || !slurm.mem.empty() || slurm.cpus != 1 ||
       slurm.array_parallelism > 0 || !slurm.sbatch_args.empty())) {
    throw InputError({given, 0, 0}, "--executor",
                     "--partition, --time, --cpus, --mem, --array-parallelism and --sbatch-arg "
                     "are for --executor slurm");
  }
  if (!options.resume_dir.empty()) return resume_study(options);
  const StudyConfig study = load_study_config(options.study_file);
  const std::vector<StudyRun> grid = expand_study(study, options.overrides);
  validate_study(study, grid, default_plugin_folders());
  if (options.list_only) {
    std::printf("study %s: %zu runs of %s\n", study.name.c_str(), grid.size(), study.base.c_str());
    for (const StudyRun& run : grid) {
      std::printf("%s\n", run.name.c_str());
      for (const Override& o : run.overrides) {
        std::printf("    --set %s=%s\n", o.key_path.c_str(), o.value.c_str());
      }
    }
    return 0;
  }

  // The plan first, whole, so that any process can carry out any run of it.
  const ResultFolder claimed(options.out_dir, study.output_folder, study.name);
  const std::string& dir = claimed.path();
  const fs::path out(dir);
  write_file_atomically((out / "study.yaml").string(), read_text(options.study_file));
  write_file_atomically((out / "runs.tsv").string(), runs_tsv(study.base, grid));
  std::vector<StudyOutcome> not_run;
  not_run.reserve(grid.size());
  for (const StudyRun& run : grid)
    not_run.push_back({run, run_folder_of(dir, run.name), "not run", {}, ""});
  write_file_atomically((out / "study.json").string(),
                        study_json(study, not_run, command_text(options)));
  const std::vector<PlannedRun> runs = read_runs_tsv((out / "runs.tsv").string());
  std::vector<std::size_t> indices(runs.size());
  for (std::size_t i = 0; i < indices.size(); ++i) indices[i] = i;
  return carry_out(options, dir, study.name, runs, indices);
}

int run_study_task(const std::string& dir_arg, std::size_t index, bool plots) {
  const std::string dir = fs::absolute(dir_arg).lexically_normal().string();
  const std::vector<PlannedRun> runs = read_runs_tsv((fs::path(dir) / "runs.tsv").string());
  if (index >= runs.size()) {
    throw InputError({(fs::path(dir) / "runs.tsv").string(), 0, 0}, "INDEX",
                     "run " + std::to_string(index) + " is not in the study (" +
                         std::to_string(runs.size()) + " runs: 0 to " +
                         std::to_string(runs.size() - 1) + ")");
  }
  const PlannedRun& run = runs[index];
  const std::string folder = run_folder_of(dir, run.name);
  switch (prepare_run_folder(folder)) {
    case Readiness::complete:
      std::printf("%s: complete already, not run again\n", run.name.c_str());
      return 0;
    case Readiness::running:
      std::printf("%s: being run by another process, not run twice\n", run.name.c_str());
      return 1;
    case Readiness::ready: break;
  }
  Child child = spawn_run(run, folder, plots);
  // Slurm ends a cancelled or timed-out task with SIGTERM (SIGKILL KillWait seconds later):
  // the run gets it, and this process lives on to say so in run.status and keep run.log.
  task_child = child.pid;
  struct sigaction forward {};
  forward.sa_handler = forward_to_task_child;
  sigemptyset(&forward.sa_mask);
  for (const int signal : {SIGTERM, SIGINT, SIGHUP}) sigaction(signal, &forward, nullptr);
  int wait_status = 0;
  while (waitpid(child.pid, &wait_status, 0) < 0) {
    if (errno != EINTR) throw std::runtime_error(std::string("waitpid: ") + std::strerror(errno));
  }
  task_child = 0;
  const std::string status = finish_run(child, wait_status);
  std::printf("%s: %s\n", run.name.c_str(), status.c_str());
  return status == "completed" ? 0 : 1;
}

int collect_study(const std::string& dir_arg, bool plots) {
  const std::string dir = fs::absolute(dir_arg).lexically_normal().string();
  const fs::path out(dir);
  const StudyPlan plan = read_study_json((out / "study.json").string());
  std::vector<StudyOutcome> outcomes;
  std::size_t not_completed = 0;
  for (const StudyRun& run : plan.runs) {
    outcomes.push_back(outcome_of(run, run_folder_of(dir, run.name)));
    if (outcomes.back().status != "completed") ++not_completed;
  }
  write_file_atomically((out / "study.csv").string(), study_csv(plan.study, outcomes));
  write_file_atomically((out / "study.json").string(),
                        study_json(plan.study, outcomes, plan.command));
  write_file_atomically((out / "study.md").string(),
                        study_markdown(plan.study, outcomes, plan.command));
  std::optional<CrosscheckReport> crosscheck;
  if (plan.study.crosscheck) crosscheck = write_crosscheck(dir, plan.study, outcomes);
  write_file_atomically(
      (out / "index.html").string(),
      study_index_html(plan.study, outcomes, crosscheck ? &*crosscheck : nullptr));
  if (plots) run_plot_script("plot_study.py", dir);
  if (plots && crosscheck) run_plot_script("plot_crosscheck.py", dir);
  if (not_completed > 0) {
    std::fprintf(stderr, "study %s: %zu of %zu runs did not complete (study.csv says how)\n",
                 plan.study.name.c_str(), not_completed, outcomes.size());
  }
  std::printf("%s\n", dir.c_str());
  return not_completed == 0 ? 0 : 1;
}

int print_study_status(const std::string& dir_arg) {
  const std::string dir = fs::absolute(dir_arg).lexically_normal().string();
  const std::vector<PlannedRun> runs = read_runs_tsv((fs::path(dir) / "runs.tsv").string());
  std::map<std::size_t, std::string> queued;
  std::string queue_note;
  try {
    queued = slurm_queued_runs(dir);
  } catch (const std::exception& e) {
    queue_note = std::string(" (Slurm's queue unread: ") + e.what() + ")";
  }
  std::size_t done = 0, running = 0, pending = 0;
  std::vector<std::string> failed, interrupted, not_run;
  for (const PlannedRun& run : runs) {
    const std::string folder = run_folder_of(dir, run.name);
    const auto in_queue = queued.find(run.index);
    std::error_code ec;
    if (run_is_complete(folder)) {
      ++done;
    } else if (in_queue != queued.end()) {
      ++(in_queue->second == "PD" ? pending : running);
    } else if (fs::is_directory(folder, ec) && folder_is_claimed(folder)) {
      ++running;  // a local study's run, writing now
    } else {
      StudyRun named;
      named.name = run.name;
      const std::string status = outcome_of(named, folder).status;
      if (status == "not run" || status == "did not finish") {
        not_run.push_back(status == "not run" ? run.name : run.name + " (" + status + ")");
      } else if (status == "interrupted") {
        interrupted.push_back(run.name);
      } else {
        failed.push_back(run.name + ": " + status);
      }
    }
  }
  std::printf("%s: %zu runs%s\n", dir.c_str(), runs.size(), queue_note.c_str());
  std::printf(
      "  done     %zu\n  failed   %zu\n  stopped  %zu\n  running  %zu\n  pending  %zu\n"
      "  not run  %zu\n",
      done, failed.size(), interrupted.size(), running, pending, not_run.size());
  // The first few of each by name: a grid of thousands would bury the counts.
  const auto list = [](const char* what, const std::vector<std::string>& names) {
    for (std::size_t i = 0; i < names.size() && i < 20; ++i) {
      std::printf("  %s: %s\n", what, names[i].c_str());
    }
    if (names.size() > 20) std::printf("  ... %zu more %s\n", names.size() - 20, what);
  };
  list("failed", failed);
  list("stopped", interrupted);
  list("not run", not_run);
  if (!failed.empty() || !interrupted.empty() || !not_run.empty()) {
    std::printf("`gaitlab study --resume %s` runs the failed, the stopped and the not run again\n",
                dir.c_str());
  }
  return 0;
}

}  // namespace gaitlab::cli
