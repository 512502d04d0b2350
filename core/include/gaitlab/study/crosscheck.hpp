// A crosscheck: which of a study's conclusions hold in every engine. A study with a
// `crosscheck:` section (gaitlab crosscheck writes one) runs one config on several engines
// (an axis of physics types) over several terrain seeds (an axis of seeds), and, where it
// names one, for each value of a comparison (an axis such as gait.type). Per metric (every
// number the analysers put in summary.json), the engines' means and spreads over the seeds,
// a test of the engines' difference against the spread within each (a one-way ANOVA; a
// Kruskal-Wallis rank test with two seeds an engine), and a verdict:
//   agree                            at every compared value, the engines' means differ by
//                                    no more than `tolerance` of the largest, or not
//                                    significantly (p >= alpha, from a test that could
//                                    have found them significant with these seeds);
//   differ in size, agree in direction  they differ, but every engine orders the compared
//                                    values the same way;
//   disagree                         otherwise.
#pragma once

#include <string>
#include <vector>

#include "gaitlab/study/study.hpp"

namespace gaitlab {

enum class CrosscheckVerdict { agree, differ_in_size, disagree };
const char* to_string(CrosscheckVerdict verdict);

// One engine's runs of one compared value: the metric over the seeds.
struct EngineSample {
  std::string engine;
  std::vector<double> values;  // one per seed that gave it
  double mean = 0;
  double sd = 0;  // sample standard deviation; 0 with one value
};

// The engines at one compared value (or the only one, without a comparison).
struct EngineComparison {
  std::string value;  // the compared axis' label; "" without one
  std::vector<EngineSample> engines;
  std::string test;      // "anova", "kruskal-wallis", or "none" (a seed an engine)
  double statistic = 0;  // F, or H
  double p = 1;
  double smallest_p = 0;  // the smallest p the test can give with these seeds (rank tests)
  double spread = 0;      // (max - min) of the engines' means over the largest |mean|
  bool agree = true;
};

// An engine's reading of the comparison: per pair of compared values (i < j), +1 when j's
// mean is above i's by more than the tolerance, -1 below, 0 within it.
struct EngineDirection {
  std::string engine;
  std::vector<int> signs;
};

struct MetricCrosscheck {
  std::string metric;  // "analyser.slip.slip_ratio"
  std::vector<EngineComparison> at;
  std::vector<EngineDirection> directions;  // with a comparison of two values or more
  CrosscheckVerdict verdict = CrosscheckVerdict::agree;
};

// The raw signal behind the slip metrics: each foot's tangential speed while it is loaded in
// its planned stance (timeseries.csv's NAME_slip_speed where NAME_contact, NAME_normal_force
// >= 0.5 N and not NAME_swing), pooled over an engine's runs of one compared value. A soft
// contact's creep shows as many samples a little above the slip threshold; sliding as a
// tail far above it.
struct StanceSlipSpeeds {
  std::string engine;
  std::string value;
  std::size_t samples = 0;
  double p50 = 0, p90 = 0, p99 = 0;  // m/s
  double creeping = 0;               // share of the samples above the threshold, up to ten times it
  double sliding = 0;                // share above ten times the threshold
};

struct CrosscheckReport {
  CrosscheckSpec spec;
  std::vector<std::string> engines;  // the engine axis' labels
  std::vector<std::string> seeds;
  std::vector<std::string> values;  // the comparison's labels; empty without one
  std::vector<std::pair<std::size_t, std::size_t>> pairs;  // (i, j) of values, i < j
  std::vector<MetricCrosscheck> metrics;
  std::vector<std::string> not_completed;  // runs left out: they gave no summary
  // Where a metric of analyser.slip is flagged: what the engines' feet do in stance.
  std::vector<StanceSlipSpeeds> stance_slip;
  double slip_threshold = 0.005;  // m/s, analyser.slip's speed_threshold default
};

// The report of a crosscheck study's outcomes. `analyser_types` are the sections that are
// metrics (summary.json's plugins.analysers); a key under none of them is left out.
CrosscheckReport crosscheck(const StudyConfig& study, const std::vector<StudyOutcome>& outcomes,
                            const std::vector<std::string>& analyser_types);

// The sections of a run's summary.json that are its analysers' (plugins.analysers' types):
// the metrics a crosscheck judges. Throws std::runtime_error when the text is not a summary.
std::vector<std::string> analyser_sections(const std::string& summary_json);

// The figure of a flagged metric (a dot per seed, a column per engine) that
// tools/plot_crosscheck.py draws, relative to the study folder.
std::string crosscheck_figure(const std::string& metric);

// crosscheck.md: the verdicts, flagged metrics first, and the comparison's conclusions with
// the engines that support each; crosscheck.csv: a row per metric, value and engine.
std::string crosscheck_markdown(const StudyConfig& study, const CrosscheckReport& report);
std::string crosscheck_csv(const CrosscheckReport& report);

}  // namespace gaitlab
