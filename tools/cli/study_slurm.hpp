// `gaitlab study --executor slurm`: a study folder's runs handed to Slurm as job arrays (one
// array task per run, each `gaitlab study task DIR INDEX`), then a collect job that depends
// on them (`--dependency=afterany`, `gaitlab study collect DIR`). Slurm's own commands
// (sbatch, scontrol, squeue) are run from PATH; accounting (sacct) is never needed.
#pragma once

#include <cstddef>
#include <map>
#include <string>
#include <vector>

namespace gaitlab::cli {

struct SlurmOptions {
  std::string partition;                 // sbatch --partition; empty: the cluster's default
  std::string time;                      // --time per run (HH:MM:SS, or Slurm's other forms)
  unsigned cpus = 1;                     // --cpus-per-task
  std::string mem;                       // --mem per run (e.g. 2G)
  unsigned array_parallelism = 0;        // the array's %K: runs at a time; 0: no limit
  std::vector<std::string> sbatch_args;  // given to every sbatch as they are
};

// Submits the runs `indices` (ascending) of the study folder `dir` (its runs.tsv and
// study.json written) and a collect job after them; writes DIR/array.sbatch,
// DIR/collect.sbatch and appends the jobs to DIR/slurm/jobs.tsv. Checks first that the
// gaitlab command and every plugin folder exist. Throws std::runtime_error naming what
// failed (a Slurm command's own message with it).
void submit_to_slurm(const std::string& dir, const std::string& study_name,
                     const std::vector<std::size_t>& indices, const SlurmOptions& options,
                     bool plots);

// The study's runs Slurm still holds, by run index, with squeue's state code ("PD" pending,
// "R" running, "CG" completing...): from DIR/slurm/jobs.tsv and `squeue`. Empty when the
// study was never submitted to Slurm. Throws std::runtime_error when squeue fails.
std::map<std::size_t, std::string> slurm_queued_runs(const std::string& dir);

}  // namespace gaitlab::cli
