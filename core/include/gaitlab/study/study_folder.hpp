// A study folder as a plan that any process can carry out a piece of: `gaitlab study` writes
// runs.tsv (a row per run of the grid: what to run, where) and study.json (the axes, metrics
// and runs the tables are made of) before the first run starts, so a run can be made, and the
// tables collected, by another process on another machine (a Slurm array task, the collect
// job, `gaitlab study collect DIR` by hand), each reading only the folder.
//
//   DIR/study.yaml          the study file as given
//   DIR/runs.tsv            index, name, config, overrides: one row per run
//   DIR/study.json          the study and its runs (status "not run" until collected)
//   DIR/runs/NAME/          a run folder, plus run.log and run.status (how its process ended)
//   DIR/study.csv, study.md, index.html, plots/   written by collecting
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "gaitlab/study/study.hpp"

namespace gaitlab {

// runs.tsv: the header `index<TAB>name<TAB>config<TAB>overrides`, then a row per run: its index
// (from 0), its folder name under runs/, the base config (absolute) and one `key=value` cell
// per override, in order. A tab, newline, carriage return or backslash inside a cell is
// written \t, \n, \r or \\.
std::string runs_tsv(const std::string& config, const std::vector<StudyRun>& runs);

struct PlannedRun {
  std::size_t index = 0;
  std::string name;
  std::string config;
  std::vector<Override> overrides;
};

// Reads a runs.tsv; throws InputError at the line of anything malformed (rows out of order, a
// name that leaves runs/, a cell without '=').
std::vector<PlannedRun> read_runs_tsv(const std::string& path);

// What a study folder's study.json says: the study (name, base, axes' keys and labels,
// repeat_over, metrics), its runs (name, labels) and the command that made it. Throws
// InputError naming the file when it is not a study.json.
struct StudyPlan {
  StudyConfig study;
  std::vector<StudyRun> runs;
  std::string command;
};
StudyPlan read_study_json(const std::string& path);

// How the process that made a run ended, kept beside it as run.status ("completed", "stopped
// early", "failed (exit 3)", "killed (signal 9)").
void write_run_status(const std::string& run_folder, const std::string& status);

// A run is complete when its folder has its summary.json (written last, atomically, by a run
// that completed or stopped early), readable: it is never run again.
bool run_is_complete(const std::string& run_folder);

// A run's row of the tables, from its folder alone: its run.status and its summary's numbers.
// Without either, a run is "not run" (no folder, or an empty one) or "did not finish" (its
// process was killed or cancelled: Slurm's scancel, a study killed with its runs).
StudyOutcome outcome_of(const StudyRun& run, const std::string& run_folder);

// Slurm job arrays for a set of run indices (ascending): a job array's task ids must stay
// below MaxArraySize, so the indices are split into arrays each covering at most
// max_array_size consecutive indices from an offset; task id = index - offset.
struct JobArray {
  std::size_t offset = 0;
  std::string tasks;  // sbatch's --array list: "0-1000", "0-3,5,7-9"
  std::size_t count = 0;
};
std::vector<JobArray> job_arrays(const std::vector<std::size_t>& indices,
                                 std::size_t max_array_size);

}  // namespace gaitlab
