// `gaitlab crosscheck CONFIG`: the config run on several engines over several terrain seeds
// (and for each value of a comparison), as a study with a `crosscheck:` section, so that its
// runs go through the study's executors (here or on Slurm) and its folder is a study folder
// (`gaitlab study --resume`, `gaitlab study collect`). Collecting it writes crosscheck.md and
// crosscheck.csv (gaitlab/study/crosscheck.hpp) and the figures of the flagged metrics.
#pragma once

#include <string>
#include <vector>

#include "study.hpp"

namespace gaitlab::cli {

struct CrosscheckOptions {
  std::string config;
  std::vector<std::string> backends;  // empty: every physics backend installed
  unsigned seeds = 3;                 // task.seed 1 .. seeds
  std::string vary;                   // "KEY=V1,V2,...": the compared values; empty: none
  double tolerance = 0.05;
  double alpha = 0.05;
  StudyOptions study;  // out, jobs, executor, overrides, plots, list_only
};

// The study file a crosscheck runs (YAML text), its base and output folder absolute.
std::string crosscheck_study_text(const CrosscheckOptions& options);

// Writes the study and runs it as `gaitlab study` does; returns its exit status.
int run_crosscheck(CrosscheckOptions options);

}  // namespace gaitlab::cli
