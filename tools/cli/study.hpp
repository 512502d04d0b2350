// `gaitlab study STUDY.yaml`: every run of a study's grid as its own `gaitlab run` process,
// up to `jobs` at a time, then the comparison table and plots (gaitlab/study/study.hpp).
#pragma once

#include <string>
#include <vector>

#include "gaitlab/config/pipeline_config.hpp"

namespace gaitlab::cli {

struct StudyOptions {
  std::string study_file;
  std::vector<Override> overrides;  // --set: applied to every run, after the study's
  std::string out_dir;              // empty: a new folder under the study's output.folder
  unsigned jobs = 0;                // 0: one per core
  bool plots = true;                // the runs' plots and the study's
  bool list_only = false;  // print the validated grid (run names and overrides), run nothing
};

// Returns the exit status: 0 when every run completed, 1 otherwise. Throws InputError when
// the study or any run's config is invalid, before anything runs.
int run_study(const StudyOptions& options);

}  // namespace gaitlab::cli
