// `gaitlab study`: a study's grid written as a study folder (gaitlab/study/study_folder.hpp),
// its runs carried out by an executor (each run its own `gaitlab run` process), then
// collected into the comparison tables and plots.
// - local (the default): `jobs` runs at a time on this machine, then the tables;
// - slurm: one Slurm job array task per run and a collect job after them (study_slurm.hpp).
// Both write the same study folder: the same runs.tsv, the same run folders, the same tables.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "gaitlab/config/pipeline_config.hpp"
#include "study_slurm.hpp"

namespace gaitlab::cli {

enum class Executor { local, slurm };

struct StudyOptions {
  std::string study_file;           // a new study from this file; or
  std::string resume_dir;           // the runs of this study folder with no complete result
  std::vector<Override> overrides;  // --set: applied to every run, after the study's
  std::string out_dir;              // empty: a new folder under the study's output.folder
  unsigned jobs = 0;                // local: runs at a time; 0: one per core
  bool plots = true;                // the runs' plots and the study's
  bool list_only = false;  // print the validated grid (run names and overrides), run nothing
  Executor executor = Executor::local;
  SlurmOptions slurm;
  std::string command;  // what study.json says made it; empty: `gaitlab study FILE --set ...`
};

// Returns the exit status: 0 when every run completed (local) or the jobs were submitted
// (slurm), 1 otherwise. Throws InputError when the study or any run's config is invalid,
// before anything runs.
int run_study(const StudyOptions& options);

// `gaitlab study task DIR INDEX`: the run INDEX of runs.tsv, as its own `gaitlab run`
// process, its output to runs/NAME/run.log, how it ended to runs/NAME/run.status. A run
// already complete is not run again; the leftovers of an incomplete one are cleared first.
// Returns 0 when the run completed (or had), 1 otherwise.
int run_study_task(const std::string& dir, std::size_t index, bool plots);

// `gaitlab study collect DIR`: study.csv, study.md, study.json, index.html and the plots
// from the run folders as they are; returns 0 when every run completed, 1 otherwise.
int collect_study(const std::string& dir, bool plots);

// `gaitlab study status DIR`: how many runs are done, failed, running, pending and not run,
// from the run folders and squeue; returns 0.
int print_study_status(const std::string& dir);

}  // namespace gaitlab::cli
