// A study: a grid of variations of one base pipeline config, each run in its own folder,
// compared in one table. The study file:
//
//   name: wave_vs_ripple                      (optional; default: the file's stem)
//   base: ../seed/test3_rough_wave.yaml       (relative to the study file)
//   set: {task.duration: 90}                  (optional: overrides for every run)
//   vary:                                     (the grid, first key slowest)
//     gait.type: [gait.wave, gait.ripple]     (a list of values: each labelled by its text)
//     task.seed: [1, 2, 3]
//     terrain:                                (or a map label -> value)
//       rubble: {type: terrain.pointcloud, params: {file: ../../terrains/rubble_field.pcd}}
//   repeat_over: task.seed                    (optional: the axis averaged over, mean ± sd)
//   metrics:                                  (optional: study.md's columns and the plots)
//     - {key: analyser.trajectory.mean_speed, label: speed, unit: m/s}
//   output: {folder: ../../runs/studies}      (optional; relative to the study file)
//   crosscheck:                               (optional: crosscheck.md and .csv; crosscheck.hpp)
//     engines: physics.type                   (the axis of engines; the default)
//     seeds: task.seed                        (the axis of repeats; the default)
//     compare: gait.type                      (optional: the axis of compared values)
//     tolerance: 0.05                         (engines' means this close, relatively, agree)
//     alpha: 0.05                             (or when their difference has p >= alpha)
//
// Keys of `set` and `vary` are `--set` key paths and their values are applied exactly as
// `gaitlab run BASE --set key=value` would, so paths inside them resolve against the base
// config's folder.
#pragma once

#include <yaml-cpp/yaml.h>

#include <optional>
#include <string>
#include <vector>

#include "gaitlab/common/diagnostics.hpp"
#include "gaitlab/config/pipeline_config.hpp"

namespace gaitlab {

struct StudyAxis {
  std::string key;                  // "gait.type"
  std::vector<std::string> labels;  // "gait.wave"; a label of a map entry as given
  std::vector<std::string> values;  // YAML text of each value
  std::vector<SourceLocation> places;
};

struct StudyMetric {
  std::string key;  // a summary.json path, objects joined by '.'
  std::string label;
  std::string unit;
};

// A study's `crosscheck:` section: which axis holds the engines, which the seeds, which (if
// any) the compared values, and when engines agree (crosscheck.hpp). Its axes are the study's
// only ones.
struct CrosscheckSpec {
  std::string engines = "physics.type";
  std::string seeds = "task.seed";
  std::string compare;  // empty: nothing compared
  double tolerance = 0.05;
  double alpha = 0.05;
};

struct StudyConfig {
  std::string file;  // the study file, as given
  std::string name;
  std::string base;  // absolute
  std::vector<Override> fixed;
  std::vector<SourceLocation> fixed_places;
  std::vector<StudyAxis> axes;
  std::string repeat_over;  // an axis key, or empty
  std::vector<StudyMetric> metrics;
  std::string output_folder;  // absolute
  std::optional<CrosscheckSpec> crosscheck;
};

// One point of the grid.
struct StudyRun {
  std::string name;                 // folder name: "03_gait.wave_physics.ode_2"
  std::vector<std::string> labels;  // one per axis
  std::vector<Override> overrides;  // the study's `set`, then this point's values
};

// Reads and checks a study file; throws InputError with every error, at its line:column.
StudyConfig load_study_config(const std::string& path);

// The grid, first axis slowest, each run after the study's and the command line's
// overrides (`extra`, applied last).
std::vector<StudyRun> expand_study(const StudyConfig& study, const std::vector<Override>& extra);

// Loads every run's pipeline config, so that no run starts before all are known good.
// Errors in a value the study gave point at that value in the study file.
void validate_study(const StudyConfig& study, const std::vector<StudyRun>& runs,
                    const std::vector<std::string>& plugin_folders);

// Every number and boolean leaf of a summary.json's text, keyed by its path ("run.fell",
// "analyser.slip.legs.L1.slips"), in the file's order; throws std::runtime_error when the
// text is not JSON.
std::vector<std::pair<std::string, double>> flatten_summary(const std::string& json_text);

// How one run ended, for the table.
struct StudyOutcome {
  StudyRun run;
  std::string folder;
  std::string status;  // "completed", "failed (exit N)", "no summary"
  std::vector<std::pair<std::string, double>> values;  // flatten_summary of its summary.json
  std::string ending;  // its summary's run.status (arrived, fell, ...); empty without one
};

// study.csv: a row per run: name, one column per axis, status, ending (the run's
// run.status), then every flattened value any run has (empty where a run lacks it).
std::string study_csv(const StudyConfig& study, const std::vector<StudyOutcome>& outcomes);
// study.md: the metrics per run, and with repeat_over their mean ± sd per other point.
std::string study_markdown(const StudyConfig& study, const std::vector<StudyOutcome>& outcomes,
                           const std::string& command);
struct CrosscheckReport;
// index.html: study.md's table of runs as a page, each run's name linking its replay.html
// (runs/NAME/replay.html, relative, so the folder can be moved or copied whole); for a
// crosscheck, its verdicts' counts and links to crosscheck.md and each flagged metric's figure.
std::string study_index_html(const StudyConfig& study, const std::vector<StudyOutcome>& outcomes,
                             const CrosscheckReport* crosscheck = nullptr);
// study.json: what tools/plot_study.py needs (axes, metrics, runs and their folders), and
// the command that made the study (read back by read_study_json, study_folder.hpp).
std::string study_json(const StudyConfig& study, const std::vector<StudyOutcome>& outcomes,
                       const std::string& command);

}  // namespace gaitlab
