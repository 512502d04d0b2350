// The crosscheck's statistics and verdicts on synthetic studies of known means and spreads,
// and on a synthetic study folder collected by the command line; then a real small one.
#include "gaitlab/study/crosscheck.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>

#include "gaitlab/common/format.hpp"
#include "test_util.hpp"

namespace gaitlab {
namespace {
namespace fs = std::filesystem;

const std::vector<std::string> kEngines = {"physics.a", "physics.b", "physics.c"};
const std::vector<std::string> kGaits = {"gait.wave", "gait.ripple"};

// The study of `seeds` seeds over kEngines, comparing kGaits.
StudyConfig study_of(std::size_t seeds) {
  StudyConfig study;
  study.name = "synthetic";
  study.axes.push_back({"gait.type", kGaits, kGaits, {}});
  study.axes.push_back({"physics.type", kEngines, kEngines, {}});
  StudyAxis seed{"task.seed", {}, {}, {}};
  for (std::size_t s = 1; s <= seeds; ++s) seed.labels.push_back(std::to_string(s));
  seed.values = seed.labels;
  study.axes.push_back(seed);
  study.crosscheck = CrosscheckSpec{"physics.type", "task.seed", "gait.type", 0.05, 0.05};
  return study;
}

// The metric analyser.m of each run: value(gait, engine, seed).
using Value = std::function<double(std::size_t, std::size_t, std::size_t)>;
std::vector<StudyOutcome> outcomes_of(std::size_t seeds, const Value& value) {
  std::vector<StudyOutcome> out;
  for (std::size_t g = 0; g < kGaits.size(); ++g) {
    for (std::size_t e = 0; e < kEngines.size(); ++e) {
      for (std::size_t s = 0; s < seeds; ++s) {
        StudyOutcome o;
        o.run.name = kGaits[g] + "_" + kEngines[e] + "_" + std::to_string(s + 1);
        o.run.labels = {kGaits[g], kEngines[e], std::to_string(s + 1)};
        o.status = "completed";
        o.values = {{"run.fell", 0.0}, {"analyser.m", value(g, e, s)}};
        out.push_back(o);
      }
    }
  }
  return out;
}

MetricCrosscheck judged(std::size_t seeds, const Value& value) {
  const CrosscheckReport r = crosscheck(study_of(seeds), outcomes_of(seeds, value), {"analyser"});
  EXPECT_EQ(r.metrics.size(), 1u);  // run.* is not an analyser's
  return r.metrics.at(0);
}

// Seeds scatter each engine's runs by -d, 0, +d around its mean.
double seed_offset(std::size_t s, double d) {
  return (static_cast<double>(s) - 1.0) * d;
}

TEST(Crosscheck, EnginesWithinTheToleranceAgree) {
  const auto m = judged(3, [](std::size_t g, std::size_t e, std::size_t s) {
    return (g == 0 ? 1.0 : 1.5) * (1.0 + 0.01 * static_cast<double>(e)) + seed_offset(s, 0.001);
  });
  EXPECT_EQ(m.verdict, CrosscheckVerdict::agree);
  EXPECT_NEAR(m.at[0].spread, 0.02 / 1.02, 1e-12);
  EXPECT_EQ(m.at[0].test, "anova");
  EXPECT_LT(m.at[0].p, 0.05);  // significant, but within the tolerance
}

TEST(Crosscheck, AnEngineLargerInSizeButOrderingAlikeDiffersInSize) {
  const auto m = judged(3, [](std::size_t g, std::size_t e, std::size_t s) {
    return (g == 0 ? 1.0 : 1.5) * (e == 2 ? 1.3 : 1.0) + seed_offset(s, 0.01);
  });
  EXPECT_EQ(m.verdict, CrosscheckVerdict::differ_in_size);
  ASSERT_EQ(m.directions.size(), 3u);
  for (const EngineDirection& d : m.directions) EXPECT_EQ(d.signs, std::vector<int>{1});
}

TEST(Crosscheck, AnEngineOrderingTheValuesTheOtherWayDisagrees) {
  const auto m = judged(3, [](std::size_t g, std::size_t e, std::size_t s) {
    const double wave = 1.0, ripple = e == 1 ? 0.8 : 1.5;
    return (g == 0 ? wave : ripple) + seed_offset(s, 0.01);
  });
  EXPECT_EQ(m.verdict, CrosscheckVerdict::disagree);
  EXPECT_EQ(m.directions[1].signs, std::vector<int>{-1});
}

TEST(Crosscheck, AGapInsideTheSeedsSpreadIsNotADifference) {
  const auto m = judged(3, [](std::size_t g, std::size_t e, std::size_t s) {
    return (g == 0 ? 1.0 : 1.5) * (1.0 + 0.1 * static_cast<double>(e)) + seed_offset(s, 0.5);
  });
  EXPECT_GT(m.at[0].spread, 0.05);
  EXPECT_GE(m.at[0].p, 0.05);
  EXPECT_EQ(m.verdict, CrosscheckVerdict::agree);
}

// ANOVA of {1, 2, 3}, {2, 3, 4}, {3, 4, 5}: between-groups mean square 6 / 2, within 6 / 6,
// F = 3; P(F(2, 6) > 3) = (1 + 2 F / 6)^-3 = 1/8. Kruskal-Wallis of {1, 2}, {3, 4}, {5, 6}:
// H = 12 / 42 (9 + 49 + 121) / 2 - 21 = 32 / 7, P(chi2(2) > H) = exp(-H / 2).
TEST(Crosscheck, TheTestsGiveTheTextbookStatistics) {
  const auto anova = judged(3, [](std::size_t g, std::size_t e, std::size_t s) {
    return g == 0 ? 1.0 + static_cast<double>(e + s) : 1.0;
  });
  EXPECT_EQ(anova.at[0].test, "anova");
  EXPECT_NEAR(anova.at[0].statistic, 3.0, 1e-12);
  EXPECT_NEAR(anova.at[0].p, 0.125, 1e-12);
  const auto ranks = judged(2, [](std::size_t g, std::size_t e, std::size_t s) {
    return g == 0 ? 1.0 + static_cast<double>(2 * e + s) : 1.0;
  });
  EXPECT_EQ(ranks.at[0].test, "kruskal-wallis");
  EXPECT_NEAR(ranks.at[0].statistic, 32.0 / 7.0, 1e-12);
  EXPECT_NEAR(ranks.at[0].p, std::exp(-16.0 / 7.0), 1e-12);
  EXPECT_NEAR(ranks.at[0].smallest_p, ranks.at[0].p, 1e-12);  // wholly separated already
}

// Two seeds an engine: the rank test can never reach p < 0.05, so a difference beyond the
// tolerance is one, whatever its p.
TEST(Crosscheck, WithTwoSeedsOnlyTheToleranceSaysEnginesAgree) {
  const auto m = judged(2, [](std::size_t g, std::size_t e, std::size_t s) {
    return (g == 0 ? 1.0 : 1.5) * (e == 2 ? 1.2 : 1.0) + seed_offset(s, 0.5);
  });
  EXPECT_GE(m.at[0].p, 0.05);
  EXPECT_GT(m.at[0].smallest_p, 0.05);
  EXPECT_EQ(m.verdict, CrosscheckVerdict::differ_in_size);
}

// A study folder written by hand (study.json with its crosscheck section, a summary.json per
// run) collected by `gaitlab study collect`: crosscheck.md and crosscheck.csv say each
// metric's verdict, and index.html links the flagged ones.
TEST(Crosscheck, CollectingASyntheticStudyFolderWritesTheVerdicts) {
  const fs::path dir = fs::path(::testing::TempDir()) / "crosscheck_folder";
  fs::remove_all(dir);
  fs::create_directories(dir / "runs");
  std::string runs;
  // agree: within 1 %; size: engine c 30 % larger; direction: engine b orders them back.
  const std::map<std::string, Value> metrics = {
      {"agree_metric",
       [](std::size_t g, std::size_t e, std::size_t) {
         return (g == 0 ? 1.0 : 2.0) + 0.01 * static_cast<double>(e);
       }},
      {"size_metric",
       [](std::size_t g, std::size_t e, std::size_t s) {
         return (g == 0 ? 1.0 : 2.0) * (e == 2 ? 1.3 : 1.0) + seed_offset(s, 0.01);
       }},
      {"direction_metric", [](std::size_t g, std::size_t e, std::size_t s) {
         return (g == 0 ? 1.0 : (e == 1 ? 0.5 : 2.0)) + seed_offset(s, 0.01);
       }}};
  for (const StudyOutcome& o :
       outcomes_of(3, [](std::size_t, std::size_t, std::size_t) { return 0.0; })) {
    const fs::path run = dir / "runs" / o.run.name;
    fs::create_directories(run);
    const std::size_t g = o.run.labels[0] == kGaits[0] ? 0 : 1;
    const std::size_t e = static_cast<std::size_t>(
        std::find(kEngines.begin(), kEngines.end(), o.run.labels[1]) - kEngines.begin());
    const std::size_t s = std::stoul(o.run.labels[2]) - 1;
    std::string section;
    for (const auto& [name, value] : metrics) {
      section +=
          (section.empty() ? "" : ", ") + ("\"" + name + "\": ") + format_number(value(g, e, s));
    }
    // analyser.slip's share flagged (engine b orders the gaits back), and the feet's speeds
    // behind it: engine a's stance feet still (1 mm/s), b's creeping (20), c's sliding (100);
    // a foot in swing and one barely loaded are not in stance.
    std::ofstream(run / "summary.json")
        << "{\"analyser.synthetic\": {" << section << "}, \"analyser.slip\": {\"slip_share\": "
        << format_number(metrics.at("direction_metric")(g, e, s))
        << "}, \"plugins\": {\"analysers\": [{\"type\": \"analyser.synthetic\"}, "
           "{\"type\": \"analyser.slip\"}]}, "
           "\"run\": {\"status\": \"completed\", \"fell\": false}}\n";
    const double speed = e == 0 ? 0.001 : (e == 1 ? 0.02 : 0.1);
    std::ofstream(run / "timeseries.csv")
        << "time[s],L1_swing[bool],L1_contact[bool],L1_normal_force[N],L1_slip_speed[m/s]\n"
        << "0.0,0.0,1.0,10.0," << format_number(speed) << "\n0.01,1.0,1.0,10.0,9.0\n"
        << "0.02,0.0,1.0,0.1,9.0\n0.03,0.0,1.0,10.0," << format_number(speed) << "\n";
    std::ofstream(run / "run.status") << "completed\n";
    runs += std::string(runs.empty() ? "" : ", ") + "{\"name\": \"" + o.run.name +
            "\", \"folder\": \"" + run.string() + "\", \"labels\": [\"" + o.run.labels[0] +
            "\", \"" + o.run.labels[1] + "\", \"" + o.run.labels[2] +
            "\"], \"status\": \"not run\"}";
  }
  std::ofstream(dir / "study.json")
      << "{\"name\": \"synthetic\", \"base\": \"/nowhere.yaml\", \"command\": \"by hand\", "
         "\"repeat_over\": \"task.seed\", \"metrics\": [], \"axes\": ["
         "{\"key\": \"gait.type\", \"labels\": [\"gait.wave\", \"gait.ripple\"]}, "
         "{\"key\": \"physics.type\", \"labels\": [\"physics.a\", \"physics.b\", \"physics.c\"]}, "
         "{\"key\": \"task.seed\", \"labels\": [\"1\", \"2\", \"3\"]}], "
         "\"crosscheck\": {\"engines\": \"physics.type\", \"seeds\": \"task.seed\", "
         "\"compare\": \"gait.type\", \"tolerance\": 0.05, \"alpha\": 0.05}, "
         "\"runs\": ["
      << runs << "]}\n";
  std::string output;
  ASSERT_EQ(test::run_cli("study collect " + dir.string(), &output), 0) << output;
  EXPECT_NE(output.find("agree                                analyser.synthetic.agree_metric"),
            std::string::npos)
      << output;
  const std::string csv = test::read_file((dir / "crosscheck.csv").string());
  EXPECT_NE(csv.find("analyser.synthetic.agree_metric,\"agree\",gait.wave,physics.a,3,1.0,0.0"),
            std::string::npos)
      << csv;
  EXPECT_NE(csv.find("analyser.synthetic.size_metric,\"differ in size, agree in direction\""),
            std::string::npos);
  EXPECT_NE(csv.find("analyser.synthetic.direction_metric,\"disagree\""), std::string::npos);
  EXPECT_EQ(csv.find("run.fell"), std::string::npos);
  const std::string md = test::read_file((dir / "crosscheck.md").string());
  EXPECT_NE(md.find("4 metrics: 1 agree, 1 differ in size but agree in direction, 2 disagree"),
            std::string::npos)
      << md;
  EXPECT_NE(
      md.find("| analyser.synthetic.direction_metric | gait.ripple < gait.wave | physics.b |"),
      std::string::npos)
      << md;
  EXPECT_NE(md.find("| gait.wave | physics.a | 6 | 1 | 1 | 1 | 0 % | 0 % |"), std::string::npos)
      << md;
  EXPECT_NE(md.find("| gait.ripple | physics.b | 6 | 20 | 20 | 20 | 100 % | 0 % |"),
            std::string::npos);
  EXPECT_NE(md.find("| gait.ripple | physics.c | 6 | 100 | 100 | 100 | 0 % | 100 % |"),
            std::string::npos);
  const std::string index = test::read_file((dir / "index.html").string());
  EXPECT_NE(index.find("plots/crosscheck_analyser.synthetic.size_metric.png"), std::string::npos);
  EXPECT_EQ(index.find("plots/crosscheck_analyser.synthetic.agree_metric.png"), std::string::npos);
  // tools/plot_crosscheck.py drew the flagged ones, and only those.
  EXPECT_TRUE(fs::is_regular_file(dir / "plots/crosscheck_analyser.synthetic.size_metric.png"));
  EXPECT_TRUE(fs::is_regular_file(dir / "plots/crosscheck_analyser.slip.slip_share.png"));
  EXPECT_FALSE(fs::exists(dir / "plots/crosscheck_analyser.synthetic.agree_metric.png"));
}

// A real crosscheck, small: the rough ripple and wave, 1 s on ODE and MuJoCo, two seeds.
TEST(Crosscheck, ARealCrosscheckRunsThroughTheStudyMachinery) {
  const fs::path dir = fs::path(::testing::TempDir()) / "crosscheck_real";
  fs::remove_all(dir);
  std::string output;
  ASSERT_EQ(
      test::run_cli("crosscheck " + test::source_path("configs/seed/test3_rough_ripple.yaml") +
                        " --backends physics.ode,physics.mujoco --seeds 2 --vary "
                        "gait.type=gait.wave,gait.ripple --set task.duration=1 -j 2 "
                        "--no-plots --out " +
                        dir.string(),
                    &output),
      0)
      << output;
  EXPECT_NE(output.find(" analyser.trajectory.mean_speed\n"), std::string::npos) << output;
  const std::string yaml = test::read_file((dir / "study.yaml").string());
  EXPECT_NE(yaml.find("# gaitlab crosscheck "), std::string::npos) << yaml;
  const std::string md = test::read_file((dir / "crosscheck.md").string());
  EXPECT_NE(md.find("on 2 engines (physics.type: physics.ode, physics.mujoco) over 2 seeds"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| analyser.trajectory.mean_speed |"), std::string::npos);
  // It is a study folder: its table has the eight runs.
  const std::string table = test::read_file((dir / "study.csv").string());
  EXPECT_EQ(std::count(table.begin(), table.end(), '\n'), 9);
}

// A study file's crosscheck section names the study's axes, and only those vary.
TEST(Crosscheck, AStudysCrosscheckSectionMustNameItsAxes) {
  const fs::path dir = fs::path(::testing::TempDir()) / "crosscheck_section";
  fs::create_directories(dir);
  const fs::path file = dir / "check.yaml";
  std::ofstream(file) << "base: " << test::source_path("configs/default.yaml")
                      << "\nvary:\n  physics.type: [physics.ode, physics.mujoco]\n"
                         "  task.seed: [1, 2]\n  task.duration: [1, 2]\n"
                         "crosscheck: {compare: gait.type}\n";
  try {
    load_study_config(file.string());
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    const std::string text = e.what();
    EXPECT_NE(text.find(":6:23: crosscheck.compare: 'gait.type' is not one of the keys under vary"),
              std::string::npos)
        << text;
    EXPECT_NE(text.find("crosscheck: vary's 'task.duration' is not the crosscheck's engines, "
                        "seeds or compare"),
              std::string::npos)
        << text;
  }
}

TEST(Crosscheck, ABadOptionIsAnErrorNamingIt) {
  const std::pair<const char*, const char*> cases[] = {
      {" --vary gait.type=gait.wave", "--vary: gait.type: a comparison needs two values or more"},
      {" --backends physics.ode,physics.nope",
       "--backends: physics.type: no plugin offers type 'physics.nope'"}};
  for (const auto& [options, message] : cases) {
    std::string output;
    EXPECT_NE(test::run_cli(
                  "crosscheck " + test::source_path("configs/default.yaml") + options + " --list",
                  &output),
              0)
        << options;
    EXPECT_NE(output.find(message), std::string::npos) << output;
  }
}

}  // namespace
}  // namespace gaitlab
