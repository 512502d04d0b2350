#include "gaitlab/study/crosscheck.hpp"

#include <algorithm>
#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/distributions/fisher_f.hpp>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <numeric>
#include <set>

#include <nlohmann/json.hpp>

#include "gaitlab/common/format.hpp"
#include "markdown_table.hpp"

namespace gaitlab {
namespace fs = std::filesystem;

const char* to_string(CrosscheckVerdict verdict) {
  switch (verdict) {
    case CrosscheckVerdict::agree: return "agree";
    case CrosscheckVerdict::differ_in_size: return "differ in size, agree in direction";
    case CrosscheckVerdict::disagree: return "disagree";
  }
  return "unknown";
}

std::vector<std::string> analyser_sections(const std::string& summary_json) {
  const nlohmann::json j = nlohmann::json::parse(summary_json, nullptr, false);
  std::vector<std::string> types;
  if (j.is_discarded() || !j.is_object()) throw std::runtime_error("not a summary.json");
  const auto plugins = j.find("plugins");
  if (plugins == j.end() || !plugins->contains("analysers")) return types;
  for (const auto& a : plugins->at("analysers")) {
    if (a.contains("type") && a.at("type").is_string()) types.push_back(a.at("type"));
  }
  return types;
}

std::string crosscheck_figure(const std::string& metric) {
  return "plots/crosscheck_" + metric + ".png";
}

namespace {

std::size_t axis_index(const StudyConfig& study, const std::string& key) {
  for (std::size_t i = 0; i < study.axes.size(); ++i) {
    if (study.axes[i].key == key) return i;
  }
  return study.axes.size();
}

void describe(EngineSample& s) {
  const double n = static_cast<double>(s.values.size());
  s.mean = n > 0 ? std::accumulate(s.values.begin(), s.values.end(), 0.0) / n : 0.0;
  double squares = 0;
  for (const double v : s.values) squares += (v - s.mean) * (v - s.mean);
  s.sd = n > 1 ? std::sqrt(squares / (n - 1)) : 0.0;
}

// One-way ANOVA of the engines (groups): F = between-group over within-group mean square,
// p from the F distribution with (k - 1, N - k) degrees of freedom (Boost.Math). With no
// spread within the groups, any spread between them is certain (p = 0) and none is none.
void anova(EngineComparison& c) {
  std::size_t total = 0;
  double sum = 0;
  for (const EngineSample& s : c.engines) {
    total += s.values.size();
    sum += s.mean * static_cast<double>(s.values.size());
  }
  const double grand = sum / static_cast<double>(total);
  double between = 0, within = 0;
  for (const EngineSample& s : c.engines) {
    between += static_cast<double>(s.values.size()) * (s.mean - grand) * (s.mean - grand);
    for (const double v : s.values) within += (v - s.mean) * (v - s.mean);
  }
  const double df1 = static_cast<double>(c.engines.size() - 1);
  const double df2 = static_cast<double>(total - c.engines.size());
  c.test = "anova";
  if (within <= 0) {
    c.statistic = between > 0 ? std::numeric_limits<double>::infinity() : 0.0;
    c.p = between > 0 ? 0.0 : 1.0;
    return;
  }
  c.statistic = (between / df1) / (within / df2);
  c.p = boost::math::cdf(boost::math::complement(boost::math::fisher_f(df1, df2), c.statistic));
}

// Kruskal-Wallis: the engines' mean ranks of the pooled values (ties share their mean rank,
// and H is corrected for them), p from the chi-squared distribution with k - 1 degrees of
// freedom (Boost.Math).
// H of ranks 1..n dealt to groups of `sizes` in order: the largest H those sizes allow.
double separated_h(const std::vector<std::size_t>& sizes) {
  double n = 0, sum = 0, next = 1;
  for (const std::size_t s : sizes) n += static_cast<double>(s);
  for (const std::size_t s : sizes) {
    const auto size = static_cast<double>(s);
    const double rank_sum = size * (2 * next + size - 1) / 2;
    sum += rank_sum * rank_sum / size;
    next += size;
  }
  return 12.0 / (n * (n + 1)) * sum - 3.0 * (n + 1);
}

void kruskal_wallis(EngineComparison& c) {
  std::vector<std::pair<double, std::size_t>> pooled;  // value, engine
  for (std::size_t e = 0; e < c.engines.size(); ++e) {
    for (const double v : c.engines[e].values) pooled.emplace_back(v, e);
  }
  std::sort(pooled.begin(), pooled.end());
  const auto n = static_cast<double>(pooled.size());
  std::vector<double> rank_sum(c.engines.size(), 0.0);
  double ties = 0;
  for (std::size_t i = 0; i < pooled.size();) {
    std::size_t j = i;
    while (j < pooled.size() && pooled[j].first == pooled[i].first) ++j;
    const double rank = (static_cast<double>(i + 1) + static_cast<double>(j)) / 2.0;
    const auto t = static_cast<double>(j - i);
    ties += t * t * t - t;
    for (std::size_t k = i; k < j; ++k) rank_sum[pooled[k].second] += rank;
    i = j;
  }
  double h = 0;
  for (std::size_t e = 0; e < c.engines.size(); ++e) {
    const auto size = static_cast<double>(c.engines[e].values.size());
    h += rank_sum[e] * rank_sum[e] / size;
  }
  h = 12.0 / (n * (n + 1)) * h - 3.0 * (n + 1);
  const double correction = 1.0 - ties / (n * n * n - n);
  c.test = "kruskal-wallis";
  if (correction <= 0) {  // every value the same
    c.statistic = 0;
    c.p = 1;
    return;
  }
  c.statistic = std::max(0.0, h / correction);
  const boost::math::chi_squared chi(static_cast<double>(c.engines.size() - 1));
  c.p = boost::math::cdf(boost::math::complement(chi, c.statistic));
  // The smallest p these group sizes can give: wholly separated groups.
  std::vector<std::size_t> sizes;
  for (const EngineSample& s : c.engines) sizes.push_back(s.values.size());
  c.smallest_p = boost::math::cdf(boost::math::complement(chi, separated_h(sizes)));
}

double largest_magnitude(const std::vector<double>& means) {
  double m = 0;
  for (const double v : means) m = std::max(m, std::abs(v));
  return m;
}

void judge(EngineComparison& c, const CrosscheckSpec& spec) {
  std::vector<double> means;
  std::size_t fewest = std::numeric_limits<std::size_t>::max();
  for (const EngineSample& s : c.engines) {
    means.push_back(s.mean);
    fewest = std::min(fewest, s.values.size());
  }
  const double scale = largest_magnitude(means);
  const auto [lo, hi] = std::minmax_element(means.begin(), means.end());
  c.spread = scale > 0 ? (*hi - *lo) / scale : 0.0;
  if (c.engines.size() < 2 || fewest < 2) {
    c.test = "none";
  } else if (fewest >= 3) {
    anova(c);
  } else {
    kruskal_wallis(c);
  }
  // Not significant counts only for a test that could have been: two seeds an engine can
  // never reach p < 0.05 on ranks, and then only the tolerance says the engines agree.
  const bool could_differ = c.test != "none" && c.smallest_p < spec.alpha;
  c.agree = c.spread <= spec.tolerance || (could_differ && c.p >= spec.alpha);
}

// The stance slip speeds of a run's timeseries.csv (empty when it has none).
std::vector<double> stance_speeds(const std::string& run_folder) {
  std::ifstream in(fs::path(run_folder) / "timeseries.csv");
  std::string line;
  if (!in || !std::getline(in, line)) return {};
  std::vector<std::string> header;
  for (std::size_t start = 0; start <= line.size();) {
    const std::size_t end = std::min(line.find(',', start), line.size());
    header.push_back(line.substr(start, end - start));
    start = end + 1;
  }
  auto column = [&](const std::string& name) {
    const auto it = std::find(header.begin(), header.end(), name);
    return it == header.end() ? header.size() : static_cast<std::size_t>(it - header.begin());
  };
  struct Foot {
    std::size_t speed, contact, force, swing;
  };
  std::vector<Foot> feet;
  const std::string suffix = "_slip_speed[m/s]";
  for (const std::string& h : header) {
    if (h.size() <= suffix.size() ||
        h.compare(h.size() - suffix.size(), suffix.size(), suffix) != 0)
      continue;
    const std::string leg = h.substr(0, h.size() - suffix.size());
    const Foot f{column(h), column(leg + "_contact[bool]"), column(leg + "_normal_force[N]"),
                 column(leg + "_swing[bool]")};
    if (f.contact < header.size() && f.force < header.size()) feet.push_back(f);
  }
  std::vector<double> speeds;
  std::vector<double> row;
  while (std::getline(in, line)) {
    row.clear();
    for (const char* p = line.c_str();;) {
      char* end = nullptr;
      const double v = std::strtod(p, &end);
      if (end == p) break;  // an empty or unreadable cell: the row is left out
      row.push_back(v);
      if (*end != ',') break;
      p = end + 1;
    }
    if (row.size() != header.size()) continue;
    for (const Foot& f : feet) {
      const bool swing = f.swing < header.size() && row[f.swing] != 0;
      if (row[f.contact] != 0 && row[f.force] >= 0.5 && !swing) speeds.push_back(row[f.speed]);
    }
  }
  return speeds;
}

// The sample nearest the q-quantile's place in sorted values.
double quantile(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return 0;
  const auto at = static_cast<std::size_t>(std::lround(q * static_cast<double>(sorted.size() - 1)));
  return sorted[std::min(at, sorted.size() - 1)];
}

int direction(double from, double to, double tolerance) {
  const double scale = std::max(std::abs(from), std::abs(to));
  if (std::abs(to - from) <= tolerance * scale) return 0;
  return to > from ? 1 : -1;
}

}  // namespace

CrosscheckReport crosscheck(const StudyConfig& study, const std::vector<StudyOutcome>& outcomes,
                            const std::vector<std::string>& analyser_types) {
  CrosscheckReport report;
  report.spec = study.crosscheck.value_or(CrosscheckSpec{});
  const CrosscheckSpec& spec = report.spec;
  const std::size_t engine_axis = axis_index(study, spec.engines);
  const std::size_t seed_axis = axis_index(study, spec.seeds);
  const std::size_t compare_axis =
      spec.compare.empty() ? study.axes.size() : axis_index(study, spec.compare);
  if (engine_axis == study.axes.size() || seed_axis == study.axes.size()) return report;
  report.engines = study.axes[engine_axis].labels;
  report.seeds = study.axes[seed_axis].labels;
  if (compare_axis < study.axes.size()) report.values = study.axes[compare_axis].labels;
  for (std::size_t i = 0; i < report.values.size(); ++i) {
    for (std::size_t j = i + 1; j < report.values.size(); ++j) report.pairs.emplace_back(i, j);
  }
  const std::vector<std::string> values =
      report.values.empty() ? std::vector<std::string>{""} : report.values;

  // metric -> value index -> engine index -> the seeds' values.
  std::map<std::string, std::vector<std::vector<std::vector<double>>>> samples;
  std::vector<std::string> order;  // metrics in the order the runs give them
  auto is_metric = [&](const std::string& key) {
    return std::any_of(analyser_types.begin(), analyser_types.end(),
                       [&](const std::string& t) { return key.rfind(t + ".", 0) == 0; });
  };
  for (const StudyOutcome& o : outcomes) {
    if (o.values.empty()) {
      report.not_completed.push_back(o.run.name);
      continue;
    }
    const auto& labels = o.run.labels;
    const auto engine = static_cast<std::size_t>(
        std::find(report.engines.begin(), report.engines.end(), labels[engine_axis]) -
        report.engines.begin());
    std::size_t value = 0;
    if (compare_axis < study.axes.size()) {
      value = static_cast<std::size_t>(
          std::find(values.begin(), values.end(), labels[compare_axis]) - values.begin());
    }
    for (const auto& [key, number] : o.values) {
      if (!is_metric(key) || !std::isfinite(number)) continue;
      auto [it, added] = samples.try_emplace(key);
      if (added) {
        order.push_back(key);
        it->second.assign(values.size(), std::vector<std::vector<double>>(report.engines.size()));
      }
      it->second[value][engine].push_back(number);
    }
  }

  for (const std::string& key : order) {
    MetricCrosscheck m;
    m.metric = key;
    bool all_agree = true;
    for (std::size_t v = 0; v < values.size(); ++v) {
      EngineComparison c;
      c.value = values[v];
      for (std::size_t e = 0; e < report.engines.size(); ++e) {
        const auto& seeds = samples[key][v][e];
        if (seeds.empty()) continue;
        EngineSample s{report.engines[e], seeds};
        describe(s);
        c.engines.push_back(std::move(s));
      }
      judge(c, spec);
      all_agree = all_agree && c.agree;
      m.at.push_back(std::move(c));
    }
    // Each engine's ordering of the compared values, where it ran them all.
    for (std::size_t e = 0; e < report.engines.size() && !report.pairs.empty(); ++e) {
      EngineDirection d{report.engines[e], {}};
      bool complete = true;
      for (const auto& [i, j] : report.pairs) {
        const auto find = [&](std::size_t v) -> const EngineSample* {
          for (const EngineSample& s : m.at[v].engines) {
            if (s.engine == report.engines[e]) return &s;
          }
          return nullptr;
        };
        const EngineSample* a = find(i);
        const EngineSample* b = find(j);
        if (a == nullptr || b == nullptr) {
          complete = false;
          break;
        }
        d.signs.push_back(direction(a->mean, b->mean, spec.tolerance));
      }
      if (complete) m.directions.push_back(std::move(d));
    }
    if (all_agree) {
      m.verdict = CrosscheckVerdict::agree;
    } else {
      const bool same_direction =
          m.directions.size() == report.engines.size() && !m.directions.empty() &&
          std::all_of(m.directions.begin(), m.directions.end(), [&](const EngineDirection& d) {
            return d.signs == m.directions.front().signs;
          });
      m.verdict = same_direction ? CrosscheckVerdict::differ_in_size : CrosscheckVerdict::disagree;
    }
    report.metrics.push_back(std::move(m));
  }
  const bool slip_flagged =
      std::any_of(report.metrics.begin(), report.metrics.end(), [](const MetricCrosscheck& m) {
        return m.verdict != CrosscheckVerdict::agree && m.metric.rfind("analyser.slip.", 0) == 0;
      });
  if (slip_flagged) {
    for (const std::string& value : values) {
      for (const std::string& engine : report.engines) {
        std::vector<double> speeds;
        for (const StudyOutcome& o : outcomes) {
          const auto& labels = o.run.labels;
          if (o.values.empty() || labels[engine_axis] != engine) continue;
          if (compare_axis < study.axes.size() && labels[compare_axis] != value) continue;
          const std::vector<double> run = stance_speeds(o.folder);
          speeds.insert(speeds.end(), run.begin(), run.end());
        }
        if (speeds.empty()) continue;
        std::sort(speeds.begin(), speeds.end());
        StanceSlipSpeeds d{engine, value, speeds.size()};
        d.p50 = quantile(speeds, 0.5);
        d.p90 = quantile(speeds, 0.9);
        d.p99 = quantile(speeds, 0.99);
        const double t = report.slip_threshold;
        const auto above = [&](double limit) {
          return static_cast<double>(speeds.end() -
                                     std::upper_bound(speeds.begin(), speeds.end(), limit)) /
                 static_cast<double>(speeds.size());
        };
        d.sliding = above(10 * t);
        d.creeping = above(t) - d.sliding;
        report.stance_slip.push_back(d);
      }
    }
  }
  return report;
}

namespace {

std::string mean_sd(const EngineSample& s) {
  return table::significant(s.mean, 4) + " ± " + table::significant(s.sd, 2);
}

std::string p_text(const EngineComparison& c) {
  if (c.test == "none") return "-";
  return (c.test == "anova" ? "F " : "H ") + table::significant(c.statistic, 3) + ", p " +
         table::significant(c.p, 2);
}

// "gait.ripple > gait.wave" for a pair's sign.
std::string conclusion(const CrosscheckReport& r, std::size_t pair, int sign) {
  const auto& [i, j] = r.pairs[pair];
  const char* relation = sign > 0 ? " > " : (sign < 0 ? " < " : " ≈ ");
  return r.values[j] + relation + r.values[i];
}

}  // namespace

std::string crosscheck_markdown(const StudyConfig& study, const CrosscheckReport& r) {
  std::string out = "# Crosscheck: " + study.name + "\n\n";
  out += "`" + study.base + "` on " + std::to_string(r.engines.size()) + " engines (" +
         r.spec.engines + ": ";
  for (std::size_t e = 0; e < r.engines.size(); ++e) out += (e ? ", " : "") + r.engines[e];
  out += ") over " + std::to_string(r.seeds.size()) + " seeds (" + r.spec.seeds + ")";
  if (!r.values.empty()) {
    out += ", comparing " + r.spec.compare + ": ";
    for (std::size_t v = 0; v < r.values.size(); ++v) out += (v ? ", " : "") + r.values[v];
  }
  out +=
      ".\n\nEngines **agree** on a metric where, at every compared value, their means differ "
      "by at most " +
      format_number(100 * r.spec.tolerance) +
      " % of the largest or not significantly (p >= " + format_number(r.spec.alpha) +
      "; one-way ANOVA over the seeds, Kruskal-Wallis with two seeds an engine; a test counts "
      "only where these seeds could reach that level); they **differ in size, agree in "
      "direction** where they differ but every engine orders the compared values the same way; "
      "else they **disagree**.\n\n";
  if (!r.not_completed.empty()) {
    out += "Left out (no summary): ";
    for (std::size_t i = 0; i < r.not_completed.size(); ++i)
      out += (i ? ", " : "") + r.not_completed[i];
    out += ".\n\n";
  }
  std::size_t counts[3] = {0, 0, 0};
  for (const MetricCrosscheck& m : r.metrics) ++counts[static_cast<int>(m.verdict)];
  out += std::to_string(r.metrics.size()) + " metrics: " + std::to_string(counts[0]) + " agree, " +
         std::to_string(counts[1]) + " differ in size but agree in direction, " +
         std::to_string(counts[2]) + " disagree.\n\n## Verdicts\n\n| metric | verdict |";
  const std::vector<std::string> values =
      r.values.empty() ? std::vector<std::string>{""} : r.values;
  for (const std::string& v : values) {
    for (const std::string& e : r.engines) out += " " + (v.empty() ? "" : v + ", ") + e + " |";
    out += " test" + (v.empty() ? std::string() : " (" + v + ")") + " |";
  }
  out += "\n|---|---|";
  for (std::size_t v = 0; v < values.size(); ++v) {
    for (std::size_t e = 0; e <= r.engines.size(); ++e) out += "---|";
  }
  out += "\n";
  // Flagged metrics first (disagree, then differ in size), each group in the runs' order.
  for (const CrosscheckVerdict verdict :
       {CrosscheckVerdict::disagree, CrosscheckVerdict::differ_in_size, CrosscheckVerdict::agree}) {
    for (const MetricCrosscheck& m : r.metrics) {
      if (m.verdict != verdict) continue;
      out += "| " + m.metric + " | " + to_string(m.verdict) + " |";
      for (const EngineComparison& c : m.at) {
        for (const std::string& e : r.engines) {
          const auto s = std::find_if(c.engines.begin(), c.engines.end(),
                                      [&](const EngineSample& x) { return x.engine == e; });
          table::cell(out, s == c.engines.end() ? std::string("-") : mean_sd(*s));
        }
        table::cell(out, p_text(c));
      }
      out += "\n";
    }
  }
  if (!r.pairs.empty()) {
    out +=
        "\n## The comparison's conclusions\n\nPer metric, what each engine says of the "
        "compared values (≈: within the tolerance), and which engines say it.\n\n"
        "| metric | conclusion | engines |\n|---|---|---|\n";
    for (const MetricCrosscheck& m : r.metrics) {
      for (std::size_t p = 0; p < r.pairs.size(); ++p) {
        std::map<int, std::vector<std::string>> by_sign;
        for (const EngineDirection& d : m.directions) by_sign[d.signs[p]].push_back(d.engine);
        for (auto it = by_sign.rbegin(); it != by_sign.rend(); ++it) {
          out += "| " + m.metric + " | " + conclusion(r, p, it->first) + " | ";
          for (std::size_t k = 0; k < it->second.size(); ++k)
            out += (k ? ", " : "") + it->second[k];
          out += (it->second.size() == r.engines.size() ? " (all)" : "") + std::string(" |\n");
        }
      }
    }
  }
  if (!r.stance_slip.empty()) {
    out +=
        "\n## What the feet do in stance\n\nThe slip metrics are flagged. Each foot's "
        "tangential speed while loaded in its planned stance (timeseries.csv, every record), "
        "pooled over an engine's runs: a soft contact's creep is many samples a little above "
        "the slip threshold (" +
        format_number(r.slip_threshold * 1000) +
        " mm/s), sliding a tail far above it.\n\n| value | engine | samples | p50 [mm/s] | "
        "p90 [mm/s] | p99 [mm/s] | creeping (1-10x threshold) | sliding (> 10x) |\n"
        "|---|---|---|---|---|---|---|---|\n";
    for (const StanceSlipSpeeds& d : r.stance_slip) {
      out += "| " + d.value + " | " + d.engine + " | " + std::to_string(d.samples) + " | " +
             table::significant(1000 * d.p50, 3) + " | " + table::significant(1000 * d.p90, 3) +
             " | " + table::significant(1000 * d.p99, 3) + " | " +
             table::significant(100 * d.creeping, 3) + " % | " +
             table::significant(100 * d.sliding, 3) + " % |\n";
    }
  }
  return out;
}

std::string crosscheck_csv(const CrosscheckReport& r) {
  std::string out = "metric,verdict,value,engine,seeds,mean,sd,test,statistic,p,spread\n";
  for (const MetricCrosscheck& m : r.metrics) {
    for (const EngineComparison& c : m.at) {
      for (const EngineSample& s : c.engines) {
        out += m.metric + ",\"" + to_string(m.verdict) + "\"," + c.value + "," + s.engine + "," +
               std::to_string(s.values.size()) + "," + format_number(s.mean) + "," +
               format_number(s.sd) + "," + c.test + "," + format_number(c.statistic) + "," +
               format_number(c.p) + "," + format_number(c.spread) + "\n";
      }
    }
  }
  return out;
}

}  // namespace gaitlab
