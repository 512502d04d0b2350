// What every run's summary.json must say consistently (docs/config.md, "How a run ends"): one
// status, `completed` and `arrived` only where it says so and never with a fall, the
// trajectory analyser's arrival the run's, and the status time within the simulated time.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

namespace gaitlab::test {

inline void expect_consistent_ending(const nlohmann::json& summary) {
  const auto& run = summary["run"];
  const std::string status = run["status"];
  EXPECT_EQ(run["completed"].get<bool>(), status == "completed" || status == "arrived") << run;
  EXPECT_EQ(run["arrived"].get<bool>(), status == "arrived") << run;
  if (run["fell"].get<bool>()) {
    EXPECT_EQ(status, "fell") << run;
  }
  EXPECT_LE(run["status_time"].get<double>(), run["sim_time"].get<double>() + 1e-12) << run;
  EXPECT_FALSE(run["status_detail"].get<std::string>().empty()) << run;
  EXPECT_EQ(run.contains("error"), status == "diverged" || status == "plugin_failed") << run;
  if (summary.contains("analyser.trajectory") &&
      summary["analyser.trajectory"].contains("arrived")) {
    // The analyser sees the planner's arrival; a fall takes it back in the run's.
    if (status != "fell") {
      EXPECT_EQ(summary["analyser.trajectory"]["arrived"], run["arrived"]) << summary;
    }
  }
}

// A run's summary.json, parsed, with its ending checked as above: the way the tests read a
// run's summary, so that every summary the suite makes is checked whatever the test asks.
inline nlohmann::json read_summary(const std::filesystem::path& run_folder) {
  std::ifstream in(run_folder / "summary.json");
  const nlohmann::json summary = nlohmann::json::parse(in);
  expect_consistent_ending(summary);
  return summary;
}

// Every run of a study folder that wrote a summary, checked as above.
inline void expect_consistent_study(const std::filesystem::path& study_folder) {
  for (const auto& run : std::filesystem::directory_iterator(study_folder / "runs")) {
    if (std::filesystem::exists(run.path() / "summary.json")) read_summary(run.path());
  }
}

}  // namespace gaitlab::test
