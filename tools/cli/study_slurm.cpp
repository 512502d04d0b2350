#include "study_slurm.hpp"

#include <fcntl.h>
#include <poll.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string_view>

#include "gaitlab/pipeline/output_files.hpp"
#include "gaitlab/plugin/loader.hpp"
#include "gaitlab/study/study_folder.hpp"

extern char** environ;

namespace gaitlab::cli {
namespace fs = std::filesystem;
namespace {

constexpr const char* kJobsHeader = "job\tkind\toffset\ttasks";

// The pieces as one string (appended one by one: GCC 12 warns falsely on "literal" + string).
std::string cat(std::initializer_list<std::string_view> parts) {
  std::string out;
  for (const std::string_view p : parts) out += p;
  return out;
}

struct CommandResult {
  int exit_code = -1;  // 127: not found
  std::string out, err;
};

// Runs a command found on PATH (never through a shell), its stdout and stderr captured apart.
CommandResult run_command(const std::vector<std::string>& args) {
  int out_pipe[2], err_pipe[2];
  if (::pipe2(out_pipe, O_CLOEXEC) != 0)
    throw std::runtime_error(cat({"pipe: ", std::strerror(errno)}));
  if (::pipe2(err_pipe, O_CLOEXEC) != 0) {
    ::close(out_pipe[0]);
    ::close(out_pipe[1]);
    throw std::runtime_error(cat({"pipe: ", std::strerror(errno)}));
  }
  std::vector<std::string> copy = args;
  std::vector<char*> argv;
  argv.reserve(copy.size() + 1);
  for (std::string& a : copy) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_adddup2(&actions, out_pipe[1], 1);
  posix_spawn_file_actions_adddup2(&actions, err_pipe[1], 2);
  pid_t pid = -1;
  const int error = posix_spawnp(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(out_pipe[1]);
  ::close(err_pipe[1]);
  CommandResult result;
  if (error == 0) {
    pollfd fds[2] = {{out_pipe[0], POLLIN, 0}, {err_pipe[0], POLLIN, 0}};
    std::string* texts[2] = {&result.out, &result.err};
    int open_ends = 2;
    while (open_ends > 0) {
      if (::poll(fds, 2, -1) < 0) {
        if (errno == EINTR) continue;
        break;
      }
      for (int i = 0; i < 2; ++i) {
        if (fds[i].fd < 0 || fds[i].revents == 0) continue;
        char buffer[4096];
        const ssize_t n = ::read(fds[i].fd, buffer, sizeof buffer);
        if (n > 0) {
          texts[i]->append(buffer, static_cast<std::size_t>(n));
        } else if (n == 0 || errno != EINTR) {
          fds[i].fd = -1;
          --open_ends;
        }
      }
    }
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  } else {
    result.exit_code = 127;
    result.err = cat({args[0], ": ", std::strerror(error)});
  }
  ::close(out_pipe[0]);
  ::close(err_pipe[0]);
  return result;
}

std::string trimmed(std::string s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.pop_back();
  std::size_t first = 0;
  while (first < s.size() && std::isspace(static_cast<unsigned char>(s[first]))) ++first;
  return s.substr(first);
}

std::string joined(const std::vector<std::string>& args) {
  std::string text;
  for (const std::string& a : args) {
    if (!text.empty()) text += ' ';
    text += a;
  }
  return text;
}

// What a Slurm command printed when it failed, for one error message.
std::string failure_of(const std::vector<std::string>& args, const CommandResult& r) {
  std::string why = trimmed(r.err.empty() ? r.out : r.err);
  if (r.exit_code == 127 && why.find("No such file") != std::string::npos) {
    why += " (is this a Slurm login node? sbatch, scontrol and squeue must be on PATH)";
  }
  return cat({"`", joined(args), "` failed (exit ", std::to_string(r.exit_code), "): ", why});
}

// A word for a bash script, single-quoted.
std::string shell_quoted(const std::string& s) {
  std::string out = "'";
  for (const char c : s) {
    if (c == '\'') {
      out += "'\\''";
    } else {
      out += c;
    }
  }
  return out + "'";
}

// Slurm's MaxArraySize (its default is 1001): a job array's task ids must stay below it.
std::size_t max_array_size() {
  const std::vector<std::string> args = {"scontrol", "show", "config"};
  const CommandResult r = run_command(args);
  if (r.exit_code != 0) throw std::runtime_error(failure_of(args, r));
  std::istringstream lines(r.out);
  std::string line;
  while (std::getline(lines, line)) {
    if (line.rfind("MaxArraySize", 0) != 0) continue;
    const std::size_t eq = line.find('=');
    const std::string value = eq == std::string::npos ? "" : trimmed(line.substr(eq + 1));
    char* end = nullptr;
    const unsigned long n = std::strtoul(value.c_str(), &end, 10);
    if (value.empty() || *end != '\0' || n == 0) {
      throw std::runtime_error(
          cat({"scontrol show config: MaxArraySize is '", value, "', not a positive number"}));
    }
    return n;
  }
  return 1001;  // not printed: Slurm's default
}

// The checks every job makes on its node before running anything: the study folder, the
// gaitlab command and its plugin folders must be where every node sees them.
std::string preamble(const std::string& dir, const std::string& exe,
                     const std::vector<std::string>& plugin_folders) {
  std::string s = cat({"set -u\nstudy=", shell_quoted(dir), "\ngaitlab=", shell_quoted(exe), "\n"});
  s += "for needed in \"$study/runs.tsv\" \"$gaitlab\"";
  for (const std::string& f : plugin_folders) {
    s += ' ';
    s += shell_quoted(f);
  }
  s += "; do\n"
       "  if [ ! -e \"$needed\" ]; then\n"
       "    echo \"gaitlab: $needed is not on $(hostname): the study folder, the gaitlab "
       "command and its plugin folders must be on a filesystem every node shares\" >&2\n"
       "    exit 2\n"
       "  fi\n"
       "done\n";
  if (const char* path = std::getenv("GAITLAB_PLUGIN_PATH"); path != nullptr && *path != '\0') {
    s += cat({"export GAITLAB_PLUGIN_PATH=", shell_quoted(path), "\n"});
  }
  return s;
}

std::string array_script(const std::string& dir, const std::string& name, const std::string& exe,
                         const std::vector<std::string>& folders, bool plots) {
  std::string s = cat(
      {"#!/bin/bash\n# Study ", name,
       ": one run of runs.tsv per task of a Slurm job array, written by\n"
       "# `gaitlab study --executor slurm` (its sbatch options are on that command line). By "
       "hand:\n"
       "#   sbatch --array=0-9 array.sbatch 100     (tasks 0-9 run the runs 100-109)\n"
       "# The argument is the run index of task 0; a run already complete is not run again.\n"});
  s += preamble(dir, exe, folders);
  s += "index=$(( ${1:?the run index of array task 0} + SLURM_ARRAY_TASK_ID ))\n";
  s += "exec \"$gaitlab\" study task \"$study\" \"$index\"";
  s += plots ? "\n" : " --no-plots\n";
  return s;
}

std::string collect_script(const std::string& dir, const std::string& name, const std::string& exe,
                           const std::vector<std::string>& folders, bool plots) {
  std::string s = cat({"#!/bin/bash\n# Study ", name,
                       ": the tables and plots from whatever runs completed, after the job\n"
                       "# arrays (--dependency=afterany). By hand: gaitlab study collect DIR\n"});
  s += preamble(dir, exe, folders);
  s += "exec \"$gaitlab\" study collect \"$study\"";
  s += plots ? "\n" : " --no-plots\n";
  return s;
}

// sbatch --parsable prints "JOBID" or "JOBID;CLUSTER".
std::string submit(const std::vector<std::string>& args) {
  const CommandResult r = run_command(args);
  std::string id = trimmed(r.out.substr(0, r.out.find(';')));
  if (r.exit_code != 0 || id.empty() || id.find_first_not_of("0123456789") != std::string::npos) {
    throw std::runtime_error(failure_of(args, r));
  }
  return id;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::vector<std::string> common_options(const std::string& name, const SlurmOptions& o) {
  std::vector<std::string> args = {"sbatch", "--parsable", cat({"--job-name=gaitlab-", name})};
  if (!o.partition.empty()) args.push_back(cat({"--partition=", o.partition}));
  if (!o.time.empty()) args.push_back(cat({"--time=", o.time}));
  if (!o.mem.empty()) args.push_back(cat({"--mem=", o.mem}));
  args.insert(args.end(), o.sbatch_args.begin(), o.sbatch_args.end());
  return args;
}

}  // namespace

void submit_to_slurm(const std::string& dir, const std::string& study_name,
                     const std::vector<std::size_t>& indices, const SlurmOptions& options,
                     bool plots) {
  const std::string exe = fs::read_symlink("/proc/self/exe").string();
  const std::vector<std::string> folders = default_plugin_folders();
  for (const std::string& f : folders) {
    std::error_code ec;
    if (!fs::is_directory(f, ec)) {
      throw std::runtime_error(cat({"plugin folder '", f,
                                    "' (GAITLAB_PLUGIN_PATH or beside the core library) is not "
                                    "a folder: the jobs would not find their plugins"}));
    }
  }
  const std::size_t max_size = max_array_size();
  const fs::path out(dir);
  fs::create_directories(out / "slurm");
  const std::string array_file = (out / "array.sbatch").string();
  const std::string collect_file = (out / "collect.sbatch").string();
  write_file_atomically(array_file, array_script(dir, study_name, exe, folders, plots));
  write_file_atomically(collect_file, collect_script(dir, study_name, exe, folders, plots));

  const std::string jobs_file = (out / "slurm" / "jobs.tsv").string();
  std::string jobs = fs::exists(jobs_file) ? read_text(jobs_file) : std::string(kJobsHeader) + "\n";
  std::string dependency = "afterany";
  std::vector<std::string> submitted;
  const auto record = [&](const std::string& id, const std::string& kind, const std::string& offset,
                          const std::string& tasks) {
    jobs += cat({id, "\t", kind, "\t", offset, "\t", tasks, "\n"});
    write_file_atomically(jobs_file, jobs);
    submitted.push_back(id);
  };
  const std::vector<JobArray> arrays = job_arrays(indices, max_size);
  try {
    for (const JobArray& a : arrays) {
      std::vector<std::string> args = common_options(study_name, options);
      args.push_back(cat({"--cpus-per-task=", std::to_string(options.cpus)}));
      args.push_back(cat({"--chdir=", dir}));
      args.push_back(cat({"--output=", (out / "slurm" / "%A_%a.out").string()}));
      std::string tasks = a.tasks;
      if (options.array_parallelism > 0) {
        tasks += '%';
        tasks += std::to_string(options.array_parallelism);
      }
      args.push_back(cat({"--array=", tasks}));
      args.push_back(array_file);
      args.push_back(std::to_string(a.offset));
      const std::string id = submit(args);
      record(id, "array", std::to_string(a.offset), a.tasks);
      dependency += ':';
      dependency += id;
    }
    std::vector<std::string> args = common_options(cat({study_name, "-collect"}), options);
    args.push_back(cat({"--chdir=", dir}));
    args.push_back(cat({"--output=", (out / "slurm" / "collect_%j.out").string()}));
    args.push_back(cat({"--dependency=", dependency}));
    args.push_back(collect_file);
    record(submit(args), "collect", "", "");
  } catch (const std::runtime_error& e) {
    std::string message = e.what();
    if (!submitted.empty()) {
      const std::string resume = cat({"`gaitlab study --resume ", dir, " --executor slurm`"});
      message += cat({"\n(jobs ", joined(submitted), " were submitted and stay; once the problem ",
                      "is mended, ", resume, " submits the rest)"});
    }
    throw std::runtime_error(message);
  }
  std::fprintf(stderr,
               "study %s: %zu runs submitted to Slurm in %zu job array(s) (MaxArraySize %zu), "
               "jobs %s; the last collects the tables after them.\n"
               "  gaitlab study status %s\n",
               study_name.c_str(), indices.size(), arrays.size(), max_size,
               joined(submitted).c_str(), dir.c_str());
}

std::map<std::size_t, std::string> slurm_queued_runs(const std::string& dir) {
  std::map<std::size_t, std::string> queued;
  const std::string jobs_file = (fs::path(dir) / "slurm" / "jobs.tsv").string();
  std::error_code ec;
  if (!fs::is_regular_file(jobs_file, ec)) return queued;
  std::map<std::string, std::size_t> offsets;  // job array id -> run index of task 0
  std::istringstream rows(read_text(jobs_file));
  std::string row;
  std::getline(rows, row);  // the header
  while (std::getline(rows, row)) {
    std::istringstream cells(row);
    std::string id, kind, offset;
    std::getline(cells, id, '\t');
    std::getline(cells, kind, '\t');
    std::getline(cells, offset, '\t');
    if (kind == "array") offsets[id] = std::strtoull(offset.c_str(), nullptr, 10);
  }
  // Every job of this user, not --jobs: squeue refuses the ids of jobs it has forgotten.
  const std::vector<std::string> args = {"squeue", "--noheader", "--array", "--me",
                                         "--format=%i %t"};
  const CommandResult r = run_command(args);
  if (r.exit_code != 0) throw std::runtime_error(failure_of(args, r));
  std::istringstream lines(r.out);
  std::string line;
  while (std::getline(lines, line)) {
    std::istringstream words(line);
    std::string job, state;
    words >> job >> state;
    const std::size_t underscore = job.find('_');
    if (underscore == std::string::npos) continue;
    const auto offset = offsets.find(job.substr(0, underscore));
    if (offset == offsets.end()) continue;
    // "12_3", or a pending remainder "12_[4-9%2]" / "12_[1,3-5]".
    std::string tasks = job.substr(underscore + 1);
    if (!tasks.empty() && tasks.front() == '[') tasks = tasks.substr(1, tasks.find(']') - 1);
    tasks = tasks.substr(0, tasks.find('%'));
    std::istringstream ranges(tasks);
    std::string range;
    while (std::getline(ranges, range, ',')) {
      const std::size_t dash = range.find('-');
      const std::size_t first = std::strtoull(range.c_str(), nullptr, 10);
      const std::size_t last =
          dash == std::string::npos ? first : std::strtoull(range.c_str() + dash + 1, nullptr, 10);
      for (std::size_t t = first; t <= last; ++t) queued[offset->second + t] = state;
    }
  }
  return queued;
}

}  // namespace gaitlab::cli
