// A study folder as a plan other processes carry out: runs.tsv read back as written, the
// outcome of a run from its folder alone, Slurm job arrays split at MaxArraySize; and the
// commands built on them: `gaitlab study --resume` and `study task` (locally), and
// `--executor slurm` against fake sbatch, scontrol and squeue on PATH that record what they
// were asked (the real Slurm test is tests/slurm).
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <set>

#include "gaitlab/common/diagnostics.hpp"
#include "gaitlab/study/study_folder.hpp"
#include "test_util.hpp"

namespace gaitlab {
namespace {
namespace fs = std::filesystem;

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

std::string refusal_of(const std::string& path) {
  try {
    read_runs_tsv(path);
  } catch (const InputError& e) {
    return e.diagnostics().str();
  }
  return "";
}

TEST(RunsTsv, ReadsBackWhatWasWrittenWhateverTheValuesHold) {
  std::vector<StudyRun> runs(2);
  runs[0].name = "1_a";
  runs[0].overrides = {{"terrain", "{type: terrain.flat, params: {note: \"a\\tb\"}}"},
                       {"task.note", "line\nbreak \\ back"}};
  runs[1].name = "2_b";
  const std::string text = runs_tsv("/configs/base config.yaml", runs);
  EXPECT_EQ(lines_of(text).size(), 3u) << text;  // header and one line per run
  const fs::path path = test::fresh_temp_folder("runs_tsv") / "runs.tsv";
  std::ofstream(path) << text;
  const std::vector<PlannedRun> back = read_runs_tsv(path.string());
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[0].index, 0u);
  EXPECT_EQ(back[1].index, 1u);
  EXPECT_EQ(back[0].name, "1_a");
  EXPECT_EQ(back[0].config, "/configs/base config.yaml");
  ASSERT_EQ(back[0].overrides.size(), 2u);
  EXPECT_EQ(back[0].overrides[0].key_path, "terrain");
  EXPECT_EQ(back[0].overrides[0].value, runs[0].overrides[0].value);
  EXPECT_EQ(back[0].overrides[1].value, runs[0].overrides[1].value);
  EXPECT_TRUE(back[1].overrides.empty());
}

TEST(RunsTsv, AMalformedRowIsRefusedAtItsLine) {
  const fs::path folder = test::fresh_temp_folder("runs_tsv_bad");
  const std::string header = "index\tname\tconfig\toverrides\n";
  const auto write = [&](const std::string& name, const std::string& body) {
    const fs::path path = folder / name;
    std::ofstream(path) << body;
    return path.string();
  };
  EXPECT_NE(refusal_of(write("no_header.tsv", "0\ta\t/c.yaml\n")).find("no_header.tsv:1:1: "),
            std::string::npos);
  EXPECT_NE(refusal_of(write("order.tsv", header + "0\ta\t/c.yaml\n2\tb\t/c.yaml\n"))
                .find("order.tsv:3:1: index '2' where 1 comes next"),
            std::string::npos);
  EXPECT_NE(refusal_of(write("escape.tsv", header + "0\ta\t/c.yaml\tx=a\\qb\n"))
                .find("escape.tsv:2:1: a backslash must start"),
            std::string::npos);
  EXPECT_NE(refusal_of(write("name.tsv", header + "0\t../up\t/c.yaml\n"))
                .find("name.tsv:2:1: run name '../up' is not a plain folder name"),
            std::string::npos);
  EXPECT_NE(refusal_of(write("set.tsv", header + "0\ta\t/c.yaml\tgait.type\n"))
                .find("set.tsv:2:1: override 'gait.type' is not key=value"),
            std::string::npos);
  EXPECT_NE(refusal_of((folder / "missing.tsv").string()).find("missing.tsv"), std::string::npos);
}

TEST(JobArrays, TaskIdsStayBelowMaxArraySizeAndCoverEveryIndexOnce) {
  std::vector<std::size_t> all(2500);
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  const std::vector<JobArray> arrays = job_arrays(all, 1001);
  ASSERT_EQ(arrays.size(), 3u);
  EXPECT_EQ(arrays[0].offset, 0u);
  EXPECT_EQ(arrays[0].tasks, "0-1000");
  EXPECT_EQ(arrays[1].offset, 1001u);
  EXPECT_EQ(arrays[1].tasks, "0-1000");
  EXPECT_EQ(arrays[2].offset, 2002u);
  EXPECT_EQ(arrays[2].tasks, "0-497");
  EXPECT_EQ(arrays[0].count + arrays[1].count + arrays[2].count, 2500u);

  // What a resume submits: the gaps of a grid, one list per array, the offset its first index.
  const std::vector<JobArray> gaps = job_arrays({3, 4, 5, 9, 12, 13, 14, 20}, 10);
  ASSERT_EQ(gaps.size(), 2u);
  EXPECT_EQ(gaps[0].offset, 3u);
  EXPECT_EQ(gaps[0].tasks, "0-2,6,9");  // 3-5, 9, 12: 12 - 3 = 9 is the last id below 10
  EXPECT_EQ(gaps[0].count, 5u);
  EXPECT_EQ(gaps[1].offset, 13u);
  EXPECT_EQ(gaps[1].tasks, "0-1,7");
  EXPECT_TRUE(job_arrays({}, 1001).empty());
  EXPECT_EQ(job_arrays({7}, 1)[0].tasks, "0");
}

TEST(RunOutcome, ARunFolderSaysHowItsRunEnded) {
  const fs::path folder = test::fresh_temp_folder("outcome");
  StudyRun run;
  run.name = "1_x";
  EXPECT_EQ(outcome_of(run, (folder / "absent").string()).status, "not run");
  fs::create_directories(folder / "empty");
  EXPECT_EQ(outcome_of(run, (folder / "empty").string()).status, "not run");
  // Killed after it began writing: its resolved config, nothing else.
  fs::create_directories(folder / "killed");
  std::ofstream(folder / "killed" / "config.resolved.yaml") << "task: {}\n";
  EXPECT_EQ(outcome_of(run, (folder / "killed").string()).status, "did not finish");
  EXPECT_FALSE(run_is_complete((folder / "killed").string()));
  // Its process failed: the status it left, no summary.
  fs::create_directories(folder / "failed");
  write_run_status((folder / "failed").string(), "killed (signal 9)");
  EXPECT_EQ(outcome_of(run, (folder / "failed").string()).status, "killed (signal 9)");
  // Completed: the status and the summary's numbers.
  fs::create_directories(folder / "done");
  std::ofstream(folder / "done" / "summary.json")
      << R"({"run": {"completed": true, "fell": false}})";
  write_run_status((folder / "done").string(), "completed");
  const StudyOutcome done = outcome_of(run, (folder / "done").string());
  EXPECT_EQ(done.status, "completed");
  ASSERT_EQ(done.values.size(), 2u);
  EXPECT_EQ(done.values[0].first, "run.completed");
  EXPECT_TRUE(run_is_complete((folder / "done").string()));
  // A summary but no status (its process ended between the two): the summary says how.
  fs::remove(folder / "done" / "run.status");
  EXPECT_EQ(outcome_of(run, (folder / "done").string()).status, "completed");
  std::ofstream(folder / "done" / "summary.json") << R"({"run": {"completed": false}})";
  EXPECT_EQ(outcome_of(run, (folder / "done").string()).status, "stopped early");
  // "completed" with no summary, and a summary that is not JSON.
  fs::remove(folder / "done" / "summary.json");
  write_run_status((folder / "done").string(), "completed");
  EXPECT_EQ(outcome_of(run, (folder / "done").string()).status, "no summary");
  std::ofstream(folder / "done" / "summary.json") << "{half";
  EXPECT_EQ(outcome_of(run, (folder / "done").string()).status, "unreadable summary");
  EXPECT_FALSE(run_is_complete((folder / "done").string()));
}

// study.csv without the columns that time a run (they differ between any two runs).
std::string without_timings(const std::string& csv) {
  const std::vector<std::string> lines = lines_of(csv);
  std::vector<std::vector<std::string>> table;
  for (const std::string& line : lines) {
    table.emplace_back();
    std::istringstream cells(line);
    for (std::string cell; std::getline(cells, cell, ',');) table.back().push_back(cell);
  }
  std::set<std::size_t> dropped;
  for (std::size_t c = 0; c < table[0].size(); ++c) {
    if (table[0][c] == "run.wall_time" || table[0][c] == "run.real_time_factor") dropped.insert(c);
  }
  EXPECT_EQ(dropped.size(), 2u) << table[0].size();
  std::string out;
  for (const auto& row : table) {
    for (std::size_t c = 0; c < row.size(); ++c) {
      if (dropped.count(c) == 0) out += row[c] + ",";
    }
    out += "\n";
  }
  return out;
}

std::string write_study_file(const fs::path& folder, const std::string& body) {
  const fs::path path = folder / "study.yaml";
  std::ofstream(path) << "base: " << test::source_path("configs/examples/walk_kinematic.yaml")
                      << "\n"
                      << body;
  return path.string();
}

// A study whose runs were interrupted: --resume runs only the one that did not finish, clears
// what it left, and the tables come out as an uninterrupted study's; a complete run is never
// run again.
TEST(StudyResume, RunsOnlyWhatIsMissingAndTheTablesAreTheUninterruptedStudys) {
  const fs::path folder = test::fresh_temp_folder("study_resume");
  const std::string study = write_study_file(folder,
                                             "set: {task.duration: 3}\n"
                                             "vary:\n"
                                             "  gait.type: [gait.wave, gait.tripod]\n");
  const fs::path out = folder / "out";
  std::string log;
  ASSERT_EQ(test::run_cli("study " + study + " -j 2 --no-plots --out " + out.string(), &log), 0)
      << log;
  const std::string whole = test::read_file(out / "study.csv");
  const fs::path kept = out / "runs" / "1_gait.wave";
  const fs::path lost = out / "runs" / "2_gait.tripod";
  const auto kept_time = fs::last_write_time(kept / "summary.json");
  // The second run as a kill leaves it: the files it had written, no summary, no status.
  fs::remove(lost / "summary.json");
  fs::remove(lost / "run.status");
  ASSERT_EQ(test::run_cli("study status " + out.string(), &log), 0) << log;
  EXPECT_NE(log.find("done     1\n"), std::string::npos) << log;
  EXPECT_NE(log.find("not run: 2_gait.tripod (did not finish)"), std::string::npos) << log;
  ASSERT_EQ(test::run_cli("study collect --no-plots " + out.string(), &log), 1) << log;
  EXPECT_NE(test::read_file(out / "study.csv").find("\n2_gait.tripod,gait.tripod,did not finish,"),
            std::string::npos);

  ASSERT_EQ(test::run_cli("study --resume " + out.string() + " --no-plots", &log), 0) << log;
  EXPECT_NE(log.find("1 of 2 runs complete, 0 still queued in Slurm, 1 to run"), std::string::npos)
      << log;
  EXPECT_EQ(without_timings(test::read_file(out / "study.csv")), without_timings(whole));
  EXPECT_EQ(fs::last_write_time(kept / "summary.json"), kept_time);
  // A task for a complete run does nothing.
  ASSERT_EQ(test::run_cli("study task " + out.string() + " 0", &log), 0) << log;
  EXPECT_NE(log.find("1_gait.wave: complete already, not run again"), std::string::npos) << log;
  EXPECT_EQ(fs::last_write_time(kept / "summary.json"), kept_time);
  EXPECT_NE(test::run_cli("study task " + out.string() + " 2", &log), 0);
  EXPECT_NE(log.find("run 2 is not in the study (2 runs: 0 to 1)"), std::string::npos) << log;
  EXPECT_EQ(test::run_cli("study --resume " + out.string() + " --set task.seed=3", &log), 2);
  EXPECT_NE(log.find("--set is not allowed with --resume"), std::string::npos) << log;
  EXPECT_EQ(test::run_cli("study --resume " + (folder / "nothing").string(), &log), 2);
  EXPECT_NE(log.find("nothing/study.json: no such file: not a study folder's study.json"),
            std::string::npos)
      << log;
}

// Fake Slurm commands: sbatch records its arguments and answers job ids 1, 2, 3, ...; scontrol
// reports MaxArraySize 1001; squeue prints fake/squeue.txt. Returns the PATH to run with.
std::string fake_slurm(const fs::path& folder) {
  const fs::path bin = folder / "fake";
  fs::create_directories(bin);
  const auto script = [&](const std::string& name, const std::string& body) {
    std::ofstream(bin / name) << "#!/bin/sh\nd=$(dirname \"$0\")\n" << body;
    fs::permissions(bin / name, fs::perms::owner_all);
  };
  script("sbatch",
         "case \"$*\" in *--partition=nope*) echo 'sbatch: error: invalid partition specified: "
         "nope' >&2; exit 1;; esac\n"
         "n=$(( $(cat \"$d/next\" 2>/dev/null || echo 0) + 1 ))\necho $n > \"$d/next\"\n"
         "echo \"$*\" >> \"$d/sbatch.log\"\necho \"$n;cluster\"\n");
  script("scontrol", "printf 'Configuration data as of now\\nMaxArraySize            = 1001\\n'\n");
  script("squeue", "cat \"$d/squeue.txt\" 2>/dev/null; exit 0\n");
  return "PATH=" + bin.string() + ":$PATH";
}

// A grid of 2,500 runs on a cluster whose MaxArraySize is 1001: three arrays (offsets 0, 1001,
// 2002) and a collect job after all three; an array task runs its run; --resume submits only
// what is neither complete nor still queued, and status counts from the folders and squeue.
TEST(StudySlurm, AGridLargerThanMaxArraySizeIsSplitAndResumedAroundWhatIsQueued) {
  const fs::path folder = test::fresh_temp_folder("study_slurm");
  // 50 seeds x 50 durations (1.00 to 1.49 s of the kinematic walk).
  std::string seeds, durations;
  for (int i = 1; i <= 50; ++i) {
    if (i > 1) {
      seeds += ", ";
      durations += ", ";
    }
    seeds += std::to_string(i);
    durations += i <= 10 ? "1.0" : "1.";
    durations += std::to_string(i - 1);
  }
  const std::string study = write_study_file(
      folder, "vary:\n  task.seed: [" + seeds + "]\n  task.duration: [" + durations + "]\n");
  const std::string path = fake_slurm(folder);
  const fs::path out = folder / "out";
  std::string log;
  ASSERT_EQ(test::run_cli("study " + study + " --executor slurm --no-plots --out " + out.string() +
                              " --array-parallelism 4 --partition debug --time 00:10:00 "
                              "--cpus 2 --mem 1G --sbatch-arg=--qos=short",
                          &log, path),
            0)
      << log;
  std::vector<std::string> calls = lines_of(test::read_file(folder / "fake" / "sbatch.log"));
  ASSERT_EQ(calls.size(), 4u) << log;
  const std::string array = (out / "array.sbatch").string();
  EXPECT_TRUE(calls[0].ends_with("--array=0-1000%4 " + array + " 0")) << calls[0];
  EXPECT_TRUE(calls[1].ends_with("--array=0-1000%4 " + array + " 1001")) << calls[1];
  EXPECT_TRUE(calls[2].ends_with("--array=0-497%4 " + array + " 2002")) << calls[2];
  EXPECT_TRUE(
      calls[3].ends_with("--dependency=afterany:1:2:3 " + (out / "collect.sbatch").string()))
      << calls[3];
  for (const std::string& call : calls) {
    for (const char* option : {"--parsable", "--partition=debug", "--time=00:10:00", "--mem=1G",
                               "--qos=short", "--chdir="}) {
      EXPECT_NE(call.find(option), std::string::npos) << option << " in " << call;
    }
  }
  EXPECT_NE(calls[0].find("--cpus-per-task=2"), std::string::npos) << calls[0];
  EXPECT_NE(calls[0].find("--output=" + (out / "slurm").string() + "/%A_%a.out"),
            std::string::npos);
  EXPECT_EQ(lines_of(test::read_file(out / "runs.tsv")).size(), 2501u);
  EXPECT_EQ(test::read_file(out / "slurm" / "jobs.tsv"),
            "job\tkind\toffset\ttasks\n1\tarray\t0\t0-1000\n2\tarray\t1001\t0-1000\n"
            "3\tarray\t2002\t0-497\n4\tcollect\t\t\n");

  // Task 3 of the third array, as Slurm would start it: run 2005 (seed 41, 1.05 s), into its
  // folder, with its log and status.
  ASSERT_EQ(std::system(("SLURM_ARRAY_TASK_ID=3 bash " + array + " 2002 > " +
                         (folder / "task.out").string() + " 2>&1")
                            .c_str()),
            0)
      << test::read_file(folder / "task.out");
  const fs::path task_run = out / "runs" / "2006_41_1.05";
  EXPECT_TRUE(run_is_complete(task_run.string())) << test::read_file(folder / "task.out");
  EXPECT_EQ(test::read_file(task_run / "run.status"), "completed\n");
  EXPECT_NE(test::read_file(task_run / "config.resolved.yaml").find("seed: 41"), std::string::npos);

  // Runs 0-9 complete; squeue holds run 1006 running and the third array's tasks pending.
  const std::vector<PlannedRun> runs = read_runs_tsv((out / "runs.tsv").string());
  for (std::size_t i = 0; i < 10; ++i) {
    fs::create_directories(out / "runs" / runs[i].name);
    std::ofstream(out / "runs" / runs[i].name / "summary.json")
        << R"({"run": {"completed": true}})";
  }
  std::ofstream(folder / "fake" / "squeue.txt") << "2_5 R\n3_[0-497%4] PD\n99_1 R\n4 PD\n";
  ASSERT_EQ(test::run_cli("study status " + out.string(), &log, path), 0) << log;
  // 2005 is complete and queued both: complete counts first.
  EXPECT_NE(log.find("  done     11\n  failed   0\n  stopped  0\n  running  1\n  pending  497\n"
                     "  not run  1991\n"),
            std::string::npos)
      << log;
  EXPECT_NE(log.find("... 1971 more not run"), std::string::npos) << log;
  ASSERT_EQ(
      test::run_cli("study --resume " + out.string() + " --executor slurm --no-plots", &log, path),
      0)
      << log;
  calls = lines_of(test::read_file(folder / "fake" / "sbatch.log"));
  ASSERT_EQ(calls.size(), 7u) << log;
  EXPECT_TRUE(calls[4].ends_with("--array=0-995,997-1000 " + array + " 10")) << calls[4];
  EXPECT_TRUE(calls[5].ends_with("--array=0-990 " + array + " 1011")) << calls[5];
  EXPECT_TRUE(calls[6].ends_with("--dependency=afterany:5:6 " + (out / "collect.sbatch").string()))
      << calls[6];
  EXPECT_NE(log.find("11 of 2500 runs complete, 498 still queued in Slurm, 1991 to run"),
            std::string::npos)
      << log;
}

// Slurm's refusal reaches the user with what sbatch said; no Slurm at all is named as such.
TEST(StudySlurm, ASlurmCommandsRefusalIsReportedWithItsOwnWords) {
  const fs::path folder = test::fresh_temp_folder("study_slurm_refused");
  const std::string study = write_study_file(folder, "vary:\n  task.seed: [1, 2]\n");
  const std::string path = fake_slurm(folder);
  std::string log;
  EXPECT_EQ(test::run_cli("study " + study + " --executor slurm --partition nope --out " +
                              (folder / "a").string(),
                          &log, path),
            1);
  EXPECT_NE(log.find("sbatch: error: invalid partition specified: nope"), std::string::npos) << log;
  EXPECT_NE(log.find("--resume " + (folder / "a").string() + " --executor slurm"),
            std::string::npos)
      << log;
  const fs::path empty = folder / "no_slurm";
  fs::create_directories(empty);
  EXPECT_EQ(test::run_cli("study " + study + " --executor slurm --out " + (folder / "b").string(),
                          &log, "PATH=" + empty.string()),
            1);
  EXPECT_NE(log.find("`scontrol show config` failed (exit 127)"), std::string::npos) << log;
  EXPECT_NE(log.find("sbatch, scontrol and squeue must be on PATH"), std::string::npos) << log;
  EXPECT_EQ(test::run_cli("study " + study + " --executor slurm -j 2", &log, path), 2);
  EXPECT_NE(log.find("-j is the local executor's"), std::string::npos) << log;
  EXPECT_EQ(test::run_cli("study " + study + " --partition short", &log, path), 2);
  EXPECT_NE(log.find("are for --executor slurm"), std::string::npos) << log;
}

}  // namespace
}  // namespace gaitlab
