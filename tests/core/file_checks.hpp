// Checks on the files a run or a study leaves, for the tests that kill them.
#pragma once

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "test_util.hpp"

namespace gaitlab::test {

namespace fs = std::filesystem;

// Whether `path` holds a whole file of its kind.
inline ::testing::AssertionResult complete(const fs::path& path) {
  const std::string name = path.filename().string();
  const std::string text = read_file(path);
  if (name == "summary.json") {
    if (nlohmann::json::parse(text, nullptr, false).is_discarded())
      return ::testing::AssertionFailure() << path << " is not whole JSON";
  } else if (name == "config.resolved.yaml") {
    try {
      if (!YAML::Load(text).IsMap()) return ::testing::AssertionFailure() << path << " not a map";
    } catch (const YAML::Exception& e) {
      return ::testing::AssertionFailure() << path << ": " << e.what();
    }
  } else if (name == "timeseries.csv" || name == "events.csv") {
    if (text.empty() || text.back() != '\n')
      return ::testing::AssertionFailure() << path << " does not end a line";
    std::stringstream lines(text);
    std::string line;
    std::getline(lines, line);
    const auto commas = std::count(line.begin(), line.end(), ',');
    for (int n = 2; std::getline(lines, line); ++n) {
      if (name == "timeseries.csv" && std::count(line.begin(), line.end(), ',') != commas)
        return ::testing::AssertionFailure() << path << ":" << n << " is a short row";
    }
  } else if (name == "timeseries.partial.csv") {
    // What a run killed outright leaves: its header and the rows written, each whole but
    // perhaps the last (which the readers leave out).
    std::stringstream lines(text);
    std::string line;
    if (!std::getline(lines, line) || lines.eof())
      return ::testing::AssertionFailure() << path << " has no whole header";
    const auto commas = std::count(line.begin(), line.end(), ',');
    for (int n = 2; std::getline(lines, line); ++n) {
      if (!lines.eof() && std::count(line.begin(), line.end(), ',') != commas)
        return ::testing::AssertionFailure() << path << ":" << n << " is a short row";
    }
  } else if (name == "run.log" || name == "run.status" || name == "study.md" ||
             name == "study.csv" || name == "runs.tsv") {
    if (text.empty()) return ::testing::AssertionFailure() << path << " is empty";
    if (text.back() != '\n') return ::testing::AssertionFailure() << path << " does not end a line";
  } else if (name == "study.json") {
    if (nlohmann::json::parse(text, nullptr, false).is_discarded())
      return ::testing::AssertionFailure() << path << " is not whole JSON";
  } else if (name == "study.yaml") {
    if (text.empty()) return ::testing::AssertionFailure() << path << " is empty";
  } else if (name == "replay.html" || name == "index.html") {
    static const std::string kEnd = "</html>\n";
    if (text.size() < kEnd.size() ||
        text.compare(text.size() - kEnd.size(), kEnd.size(), kEnd) != 0)
      return ::testing::AssertionFailure() << path << " is not a whole page";
  } else if (path.extension() == ".png") {
    static const std::string kEnd("\0\0\0\0IEND\xae\x42\x60\x82", 12);
    if (text.size() < 20 || text.substr(1, 3) != "PNG" || text.substr(text.size() - 12) != kEnd)
      return ::testing::AssertionFailure() << path << " is not a whole PNG";
  } else {
    return ::testing::AssertionFailure() << path << " is no file a run writes";
  }
  return ::testing::AssertionSuccess();
}

// Starts the gaitlab command with `args` in a process group of its own (so that a kill of
// the group takes its children, the plotting script and a study's runs, with it), its
// output thrown away; returns its pid, which is also the group's id.
inline pid_t start_in_own_group(std::vector<std::string> args) {
  args.insert(args.begin(), GAITLAB_CLI);
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {
    setpgid(0, 0);
    const int null = ::open("/dev/null", O_WRONLY);
    dup2(null, 1);
    dup2(null, 2);
    execv(GAITLAB_CLI, argv.data());
    _exit(127);
  }
  setpgid(pid, pid);
  return pid;
}

// Every regular file under `folder` is complete.
inline void expect_only_complete_files(const fs::path& folder) {
  if (!fs::exists(folder)) return;
  for (const auto& entry : fs::recursive_directory_iterator(folder)) {
    if (entry.is_regular_file()) {
      EXPECT_TRUE(complete(entry.path())) << "in " << folder;
    }
  }
}

// Every regular file under `folder`, as paths relative to it, in the order they were
// written (by modification time).
inline std::vector<fs::path> files_in_writing_order(const fs::path& folder) {
  std::vector<std::pair<fs::file_time_type, fs::path>> files;
  for (const auto& entry : fs::recursive_directory_iterator(folder)) {
    if (entry.is_regular_file())
      files.emplace_back(entry.last_write_time(), fs::relative(entry.path(), folder));
  }
  std::sort(files.begin(), files.end());
  std::vector<fs::path> order;
  for (auto& f : files) order.push_back(f.second);
  return order;
}

// Runs the gaitlab command `args` + `--out base/whole` to its end (it must succeed and write
// `last_file`, written last), then `kills` times more, into base/killed_K, each killed with
// SIGKILL (its whole process group) at a moment observed, not timed: the moment the K-th
// of `kills` files spread over the whole run's writing order appears (polled every 0.2 ms),
// so the kill lands while the files after it are being written however loaded the machine
// is. Files written within 0.2 s of `last_file` are not used as moments (a kill after them
// could come too late). Checks that every file each killed run leaves is complete; returns
// how many of them lack `last_file`, which is all of them when every kill cut a run short.
inline int kill_at_moments(const std::vector<std::string>& args, const fs::path& base, int kills,
                           const std::string& last_file) {
  const auto with_out = [&](const fs::path& out) {
    std::vector<std::string> a = args;
    a.insert(a.end(), {"--out", out.string()});
    return a;
  };
  int status = 0;
  waitpid(start_in_own_group(with_out(base / "whole")), &status, 0);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  EXPECT_TRUE(fs::exists(base / "whole" / last_file)) << "the whole run wrote no " << last_file;
  expect_only_complete_files(base / "whole");
  std::vector<fs::path> order = files_in_writing_order(base / "whole");
  if (fs::exists(base / "whole" / last_file)) {
    const auto last_time = fs::last_write_time(base / "whole" / last_file);
    std::erase_if(order, [&](const fs::path& f) {
      return fs::last_write_time(base / "whole" / f) > last_time - std::chrono::milliseconds(200);
    });
  }
  EXPECT_GE(order.size(), static_cast<std::size_t>(kills)) << "too few files to kill between";
  if (order.empty()) return 0;
  int cut_short = 0;
  for (int k = 0; k < kills; ++k) {
    const fs::path moment =
        order[std::min(order.size() - 1, static_cast<std::size_t>(k) * order.size() / kills)];
    const fs::path out = base / ("killed_" + std::to_string(k));
    std::cout << "kill " << k << ": when " << moment.string() << " appears\n";
    const pid_t pid = start_in_own_group(with_out(out));
    std::error_code ec;
    while (!fs::exists(out / moment, ec) && waitpid(pid, &status, WNOHANG) == 0)
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    killpg(pid, SIGKILL);
    waitpid(pid, &status, 0);
    EXPECT_TRUE(fs::exists(out / moment)) << "killed at " << moment;
    if (!fs::exists(out / last_file)) ++cut_short;
    expect_only_complete_files(out);
  }
  return cut_short;
}

}  // namespace gaitlab::test
