// Sweeps: the file (keys, values, grid, families, scale, errors with file and line), the local
// executor (cells equal `goalbench train` runs, finished cells skipped, raised budgets resumed,
// changed cells refused, failures retried and reported) and the report's numbers.
#include "run_cli.hpp"

#include "../../apps/cli/sweep.hpp"
#include "goalbench/curriculum/curriculum.hpp"
#include "goalbench/reference/reference_env.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <signal.h>
#include <sys/wait.h>

#include <chrono>
#include <cstdlib>
#include <algorithm>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <thread>
#include <tuple>

namespace goalbench::cli {
namespace {
namespace fs = std::filesystem;
using testing::run;
using testing::TempDir;

// The reference backend, registered before anything builds the training options' table (which
// lists the backends), as run_cli does first; reading its cells needs no assets.
[[maybe_unused]] const bool kReferenceRegistered = (reference::register_reference_backend(), true);

void write(const fs::path& p, const std::string& text) {
  std::ofstream(p) << text;
}

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// metrics.csv without the wall-clock columns (wall_seconds, env_steps_per_s, updates_per_s,
// goal_selection_seconds: 3, 9, 10 and 17).
std::vector<std::vector<std::string>> metrics(const fs::path& run_dir) {
  std::ifstream in(run_dir / "metrics.csv");
  std::vector<std::vector<std::string>> rows;
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream s(line);
    std::string cell;
    for (int k = 1; std::getline(s, cell, ','); ++k)
      if (k != 3 && k != 9 && k != 10 && k != 17) cells.push_back(cell);
    rows.push_back(cells);
  }
  return rows;
}

// The executors start `goalbench sweep cell`: the built binary, not this test.
class Sweeps : public ::testing::Test {
 protected:
  void SetUp() override { ::setenv("GOALBENCH_EXE", GOALBENCH_TEST_EXE, 1); }
};

const char* kTiny = R"(name: tiny
defaults:
  eval_every: 250
  eval_episodes: 3
  hidden: [32, 32]
  batch_size: 32
  random_actions: 0.3
families:
  Fetch: {steps: 500}
  Maze: {steps: 300, her: false}
grid:
  task: [FetchReach-v1, MazeA-v0]
  method: [random, vdiff-r]
  seed: [1, 2]
)";

TEST_F(Sweeps, TheGridIsTheProductWithFamiliesAndDefaultsUnderEachCell) {
  TempDir dir("sweep_grid");
  write(dir / "s.yaml", kTiny);
  const Sweep s = read_sweep((dir / "s.yaml").string());
  EXPECT_EQ(s.name, "tiny");
  ASSERT_EQ(s.cells.size(), 8u);
  EXPECT_EQ(s.cells[0].name, "FetchReach-v1/method=random,seed=1");
  EXPECT_EQ(s.cells[7].name, "MazeA-v0/method=vdiff-r,seed=2");
  const nlohmann::json& maze = s.cells[7].params;
  EXPECT_EQ(maze["steps"], 300);
  EXPECT_EQ(maze["her"], false);
  EXPECT_EQ(maze["random_action_prob"], 0.3);  // written by its flag's name
  EXPECT_EQ(maze["curriculum.method"], "vdiff-r");
  EXPECT_EQ(maze["sac.hidden"], nlohmann::json::array({32, 32}));
  const learner::TrainOptions o = cell_options(maze);
  EXPECT_EQ(o.task, "MazeA-v0");
  EXPECT_FALSE(o.her);
  EXPECT_EQ(o.sac.hidden, (std::vector<int>{32, 32}));
  EXPECT_FALSE(o.gamma.has_value()) << "the discount follows the episode length, as without --gamma";
  // --scale multiplies the budgets, evaluations included.
  const Sweep small = read_sweep((dir / "s.yaml").string(), 0.1);
  EXPECT_EQ(small.cells[0].params["steps"], 50);
  EXPECT_EQ(small.cells[0].params["eval_every"], 25);
  EXPECT_EQ(small.cells[0].name, s.cells[0].name);
}

TEST_F(Sweeps, EpisodeLengthIsEachTasksOwn) {
  TempDir dir("sweep_episode_length");
  write(dir / "s.yaml", "grid:\n  task: [FetchPush-v1, HandManipulateBlock-v0]\n  method: [vdiff-r]\n"
                        "  resample_every: [10, episode_length]\n");
  const Sweep s = read_sweep((dir / "s.yaml").string());
  ASSERT_EQ(s.cells.size(), 4u);
  EXPECT_EQ(s.cells[1].name, "FetchPush-v1/resample_every=episode_length");
  const auto R = [](const SweepCell& c) {
    return curriculum::curriculum_options_from_json(cell_options(c.params).curriculum).resample_every;
  };
  EXPECT_EQ(R(s.cells[0]), 10);
  EXPECT_EQ(R(s.cells[1]), 50);   // FetchPush: 50 steps
  EXPECT_EQ(R(s.cells[3]), 100);  // the hand: 100 steps
}

// The error names the file and the line of what is wrong.
std::string error_of(const fs::path& file, const std::string& text) {
  write(file, text);
  try {
    read_sweep(file.string());
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "no error";
}

TEST_F(Sweeps, BadFilesNameTheFileTheLineAndTheKey) {
  TempDir dir("sweep_errors");
  const fs::path f = dir / "bad.yaml";
  const std::string p = f.string();
  std::string e = error_of(f, "defaults:\n  task: FetchReach-v1\n  learning_rate_of_doom: 3\n");
  EXPECT_NE(e.find(p + ":3"), std::string::npos) << e;
  EXPECT_NE(e.find("learning_rate_of_doom"), std::string::npos) << e;
  e = error_of(f, "defaults:\n  task: FetchReach-v1\n  seed: minus one\n");
  EXPECT_NE(e.find(p + ":3"), std::string::npos) << e;
  EXPECT_NE(e.find("seed"), std::string::npos) << e;
  e = error_of(f, "defaults:\n  task: FetchReach-v1\n  seed: -1\n");
  EXPECT_NE(e.find("negative"), std::string::npos) << e;
  e = error_of(f, "grid:\n  task: [FetchReach-v1]\n  method: [random, goalgan]\n");
  EXPECT_NE(e.find(p + ":"), std::string::npos) << e;
  EXPECT_NE(e.find("goalgan"), std::string::npos) << e;
  e = error_of(f, "grid:\n  task: [FetchReach-v1, FetchTeleport-v1]\n");
  EXPECT_NE(e.find("FetchTeleport-v1"), std::string::npos) << e;
  e = error_of(f, "grdi:\n  task: [FetchReach-v1]\n");
  EXPECT_NE(e.find(p + ":1"), std::string::npos) << e;
  EXPECT_NE(e.find("grdi"), std::string::npos) << e;
  e = error_of(f, "defaults:\n  task: FetchReach-v1\n  envs: 0\n");
  EXPECT_NE(e.find("--envs"), std::string::npos) << e;
  e = error_of(f, "defaults: {task: FetchReach-v1}\ncells:\n  - {seed: 1}\n  - {seed: 1}\n");
  EXPECT_NE(e.find("already declared"), std::string::npos) << e;
  e = error_of(f, "grid: [1, 2\n");
  EXPECT_NE(e.find("not valid YAML"), std::string::npos) << e;
  EXPECT_NE(error_of(f, "grid:\n  seed: [1]\n").find("without a task"), std::string::npos);
}

// `base: FILE` takes another file's defaults and families (relative to this file, bases of bases
// too), this file's own on top option by option; its grid, cells and name stay its own.
TEST_F(Sweeps, ABaseFileGivesItsDefaultsAndFamilies) {
  TempDir dir("sweep_base");
  fs::create_directories(dir / "sub");
  write(dir / "recipe.yaml", "name: recipe\ndefaults: {her: false, batch_size: 32, eval_episodes: 3}\n"
                             "families:\n  Fetch: {steps: 500, eval_every: 250}\n  Maze: {steps: 300}\n"
                             "grid:\n  task: [MazeB-v0]\n");
  write(dir / "sub" / "middle.yaml", "base: ../recipe.yaml\ndefaults: {batch_size: 64}\n");
  write(dir / "sub" / "top.yaml", "base: middle.yaml\ndefaults: {her: true}\nfamilies:\n  Fetch: {steps: 400}\n"
                                  "grid:\n  task: [FetchReach-v1, MazeA-v0]\n  seed: [1]\n");
  const Sweep s = read_sweep((dir / "sub" / "top.yaml").string());
  EXPECT_EQ(s.name, "top");
  ASSERT_EQ(s.cells.size(), 2u);
  const nlohmann::json& fetch = s.cells[0].params;
  EXPECT_EQ(fetch["task"], "FetchReach-v1");
  EXPECT_EQ(fetch["her"], true);            // this file's over the base's
  EXPECT_EQ(fetch["batch_size"], 64);       // the middle file's over its base's
  EXPECT_EQ(fetch["eval_episodes"], 3);     // the first base's
  EXPECT_EQ(fetch["steps"], 400);           // the family merged: its steps from this file,
  EXPECT_EQ(fetch["eval_every"], 250);      // its evaluations from the base's
  EXPECT_EQ(s.cells[1].params["steps"], 300);
  // Errors: a base that is missing, not a file name, or a cycle.
  const fs::path f = dir / "bad.yaml";
  std::string e = error_of(f, "base: nowhere.yaml\ngrid:\n  task: [FetchReach-v1]\n");
  EXPECT_NE(e.find("nowhere.yaml"), std::string::npos) << e;
  e = error_of(f, "base: [a, b]\ngrid:\n  task: [FetchReach-v1]\n");
  EXPECT_NE(e.find(f.string() + ":1"), std::string::npos) << e;
  write(dir / "loop.yaml", "base: bad.yaml\n");
  e = error_of(f, "base: loop.yaml\ngrid:\n  task: [FetchReach-v1]\n");
  EXPECT_NE(e.find("one of its bases"), std::string::npos) << e;
}

TEST_F(Sweeps, ACellIsTheRunGoalbenchTrainMakesWithTheSameOptions) {
  TempDir dir("sweep_local");
  write(dir / "s.yaml", kTiny);
  const fs::path out = dir / "out";
  const auto r = run({"sweep", "run", (dir / "s.yaml").string(), "--out", out.string(), "--jobs", "2"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("8 done, 0 failed, 0 pending"), std::string::npos) << r.out;
  const fs::path cell = out / "FetchReach-v1" / "method=vdiff-r,seed=2";
  const auto t = run({"train", "--quiet", "--task", "FetchReach-v1", "--steps", "500", "--eval-every", "250",
                      "--eval-episodes", "3", "--hidden", "32", "32", "--batch-size", "32", "--random-actions", "0.3",
                      "--method", "vdiff-r", "--seed", "2", "--out", (dir / "by_train").string()});
  ASSERT_EQ(t.code, 0) << t.err;
  EXPECT_EQ(read(cell / "config.json"), read(dir / "by_train" / "config.json"));
  EXPECT_EQ(metrics(cell), metrics(dir / "by_train"));
  EXPECT_EQ(metrics(cell).size(), 3u);  // the header and the evaluations at 250 and 500
  EXPECT_EQ(read(cell / "policy.bin"), read(dir / "by_train" / "policy.bin"));
  const nlohmann::json sweep = nlohmann::json::parse(read(out / "sweep.json"));
  ASSERT_EQ(sweep["cells"].size(), 8u);
  for (const auto& c : sweep["cells"]) EXPECT_EQ(c["state"], "done") << c["name"];
  EXPECT_NE(read(cell / "log.txt").find("done at 500 environment steps"), std::string::npos);

  // Again: nothing to run, nothing rewritten.
  const std::string before = read(cell / "metrics.csv");
  const auto again = run({"sweep", "run", (dir / "s.yaml").string(), "--out", out.string()});
  EXPECT_EQ(again.code, 0) << again.err;
  EXPECT_NE(again.err.find("0 of 8 cells to run"), std::string::npos) << again.err;
  EXPECT_EQ(read(cell / "metrics.csv"), before);
  const auto status = run({"sweep", "status", out.string()});
  EXPECT_EQ(status.code, 0);
  EXPECT_NE(status.out.find("8 done, 0 running, 0 failed, 0 pending"), std::string::npos) << status.out;
}

// A cell runs through the same Trainer as `goalbench train`, so it takes the same lock on its run
// directory: while another process trains in it, the cell is refused naming that process.
TEST_F(Sweeps, ACellWhoseRunDirectoryIsInUseIsRefusedWithTheHoldersPid) {
  TempDir dir("sweep_local");
  write(dir / "s.yaml", kTiny);
  const fs::path out = dir / "out";
  const std::string name = "FetchReach-v1/method=random,seed=1";
  ASSERT_EQ(run({"sweep", "run", (dir / "s.yaml").string(), "--out", out.string(), "--only",
                 "task=FetchReach-v1,method=random,seed=1"})
                .code,
            0);
  const fs::path cell = out / "FetchReach-v1" / "method=random,seed=1";
  ASSERT_TRUE(fs::exists(cell / "checkpoint.bin"));
  const pid_t holder =
      testing::start_process({"train", "--resume", "--steps", "100000000", "--out", cell.string(), "--quiet"});
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (std::chrono::steady_clock::now() < until && read(cell / ".lock") != std::to_string(holder) + "\n")
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  const auto r = run({"sweep", "cell", out.string(), "--cell", name});
  ::kill(holder, SIGKILL);
  ::waitpid(holder, nullptr, 0);
  EXPECT_EQ(r.code, 1);
  const nlohmann::json record = nlohmann::json::parse(read(out / ".sweep" / "cells" / "FetchReach-v1@method=random,seed=1.json"));
  EXPECT_EQ(record["state"], "failed");
  EXPECT_NE(record["message"].get<std::string>().find("the run directory '" + cell.string() + "' is in use by process " +
                                                      std::to_string(holder)),
            std::string::npos)
      << record["message"];
}

TEST_F(Sweeps, ARaisedBudgetResumesEachCellFromItsCheckpointExactly) {
  TempDir dir("sweep_resume");
  const auto file = [](int steps) {
    return "name: resume\ndefaults: {task: FetchReach-v1, steps: " + std::to_string(steps) +
           ", eval_every: 250, eval_episodes: 3, hidden: [32, 32], batch_size: 32}\ngrid:\n  seed: [4]\n";
  };
  write(dir / "whole.yaml", file(750));
  ASSERT_EQ(run({"sweep", "run", (dir / "whole.yaml").string(), "--out", (dir / "b").string()}).code, 0);
  // A third of the budget first (as if stopped there), then the whole: the second run resumes.
  write(dir / "s.yaml", file(250));
  ASSERT_EQ(run({"sweep", "run", (dir / "s.yaml").string(), "--out", (dir / "a").string()}).code, 0);
  const fs::path cell = dir / "a" / "FetchReach-v1" / "default";
  ASSERT_EQ(metrics(cell).size(), 2u);
  write(dir / "s.yaml", file(750));
  const auto r = run({"sweep", "run", (dir / "s.yaml").string(), "--out", (dir / "a").string()});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(read(cell / "log.txt").find("resuming FetchReach-v1/default at 300 of 750"), std::string::npos)
      << read(cell / "log.txt");
  EXPECT_EQ(metrics(cell), metrics(dir / "b" / "FetchReach-v1" / "default"));
  EXPECT_EQ(read(cell / "policy.bin"), read(dir / "b" / "FetchReach-v1" / "default" / "policy.bin"));
  // Committed results (config.json and metrics.csv, no checkpoint, no record): the finished cell
  // is done, not run again; one short of its budget is refused, its metrics kept.
  fs::copy(dir / "b", dir / "clone", fs::copy_options::recursive);
  fs::remove_all(dir / "clone" / ".sweep");
  fs::remove(dir / "clone" / "FetchReach-v1" / "default" / "checkpoint.bin");
  const std::string kept = read(dir / "clone" / "FetchReach-v1" / "default" / "metrics.csv");
  EXPECT_EQ(run({"sweep", "run", (dir / "whole.yaml").string(), "--out", (dir / "clone").string()}).code, 0);
  EXPECT_EQ(read(dir / "clone" / "FetchReach-v1" / "default" / "metrics.csv"), kept);
  write(dir / "more.yaml", file(1000));
  const auto more = run({"sweep", "run", (dir / "more.yaml").string(), "--out", (dir / "clone").string(),
                         "--retries", "0"});
  EXPECT_EQ(more.code, 1) << more.err;
  EXPECT_NE(read(dir / "clone" / "FetchReach-v1" / "default" / "log.txt").find("no checkpoint.bin"), std::string::npos)
      << read(dir / "clone" / "FetchReach-v1" / "default" / "log.txt") << more.err;
  EXPECT_EQ(read(dir / "clone" / "FetchReach-v1" / "default" / "metrics.csv"), kept);
  // A cell left "running" by a killed process (no lock held) counts as interrupted: pending.
  CellRecord stale = *read_cell_record(dir / "a", "FetchReach-v1/default");
  stale.state = CellState::Running;
  write_cell_record(dir / "a", stale);
  write(dir / "s.yaml", file(1000));
  const auto status = run({"sweep", "status", (dir / "a").string()});
  EXPECT_NE(status.out.find("0 running, 0 failed, 1 pending"), std::string::npos) << status.out;
}

TEST_F(Sweeps, ACellWhoseRunDirectoryWasRemovedRunsAgain) {
  // Removing a finished cell's directory is how a user reruns it (after a physics fix, say): its
  // record still says done, but nothing on disk is, so the next run starts it afresh.
  TempDir dir("sweep_removed");
  write(dir / "s.yaml", "name: removed\ndefaults: {task: FetchReach-v1, steps: 250, eval_every: 250, eval_episodes: 2, "
                        "hidden: [16], batch_size: 16}\ngrid:\n  seed: [1, 2]\n");
  ASSERT_EQ(run({"sweep", "run", (dir / "s.yaml").string(), "--out", (dir / "out").string()}).code, 0);
  const fs::path removed = dir / "out" / "FetchReach-v1" / "seed=1";
  const auto before = metrics(removed);
  ASSERT_EQ(before.size(), 2u);
  fs::remove_all(removed);
  EXPECT_NE(run({"sweep", "status", (dir / "out").string()}).out.find("1 done, 0 running, 0 failed, 1 pending"),
            std::string::npos);
  const auto r = run({"sweep", "run", (dir / "s.yaml").string(), "--out", (dir / "out").string()});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(metrics(removed), before);
  EXPECT_NE(read(removed / "log.txt").find("starting FetchReach-v1/seed=1"), std::string::npos) << read(removed / "log.txt");
  const std::string other = read(dir / "out" / "FetchReach-v1" / "seed=2" / "log.txt");
  EXPECT_EQ(other.find("starting", other.find("starting") + 1), std::string::npos) << "the other cell ran again:\n" << other;
}

TEST_F(Sweeps, AChangedCellIsRefusedNamingItAndNothingIsWritten) {
  TempDir dir("sweep_changed");
  const std::string head = "defaults: {task: FetchReach-v1, steps: 250, eval_every: 250, eval_episodes: 2, "
                           "hidden: [16], batch_size: 16";
  write(dir / "s.yaml", head + "}\ngrid:\n  seed: [1, 2]\n");
  ASSERT_EQ(run({"sweep", "run", (dir / "s.yaml").string(), "--out", (dir / "out").string()}).code, 0);
  const std::string before = read(dir / "out" / "sweep.json");
  write(dir / "s.yaml", head + ", batch_size: 17}\ngrid:\n  seed: [1, 2]\n");
  const auto r = run({"sweep", "run", (dir / "s.yaml").string(), "--out", (dir / "out").string()});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("FetchReach-v1/seed=1"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("other options"), std::string::npos) << r.err;
  EXPECT_EQ(read(dir / "out" / "sweep.json"), before);
}

TEST_F(Sweeps, AFailingCellIsRetriedThenReportedWithItsError) {
  TempDir dir("sweep_failing");
  // Energy-prioritised replay needs a 3-D position in the goal; the maze's is 2-D: every run fails.
  write(dir / "s.yaml", "defaults: {task: MazeA-v0, steps: 100, eval_every: 100, eval_episodes: 1, "
                        "replay_priority: energy, her: false}\ngrid:\n  seed: [1]\n");
  const auto r = run({"sweep", "run", (dir / "s.yaml").string(), "--out", (dir / "out").string(), "--retries", "1"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("failed 2 times"), std::string::npos) << r.err;
  const auto record = read_cell_record(dir / "out", "MazeA-v0/default");
  ASSERT_TRUE(record);
  EXPECT_EQ(record->state, CellState::Failed);
  EXPECT_EQ(record->attempts, 2);
  EXPECT_NE(record->message.find("MazeA-v0"), std::string::npos) << record->message;
  EXPECT_NE(read(dir / "out" / "MazeA-v0" / "default" / "log.txt").find("goalbench: error"), std::string::npos);
}

TEST_F(Sweeps, TheReportGivesEachConfigurationsMeanOverSeedsAndNamesTheMissingCells) {
  TempDir dir("sweep_report");
  write(dir / "s.yaml", kTiny);
  const fs::path out = dir / "out";
  // Only the Fetch cells run: the mazes are missing from the report.
  ASSERT_EQ(run({"sweep", "run", (dir / "s.yaml").string(), "--out", out.string(), "--only", "task=FetchReach-v1"}).code, 0);
  const auto r = run({"report", out.string(), "--out", (dir / "report").string(), "--title", "tiny"});
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* f : {"index.html", "grid.png", "grid.svg", "summary.md", "summary.csv", "comparisons.md"})
    EXPECT_TRUE(fs::exists(dir / "report" / f)) << f;
  // The mean of the two seeds' last success rates, computed here from their metrics.csv.
  double sum = 0;
  for (const char* seed : {"1", "2"}) {
    const auto rows = metrics(out / "FetchReach-v1" / (std::string("method=vdiff-r,seed=") + seed));
    sum += std::stod(rows.back()[2]);  // success_rate (the third column left)
  }
  std::ostringstream expected;
  expected.setf(std::ios::fixed);
  expected.precision(2);
  expected << sum / 2;
  const std::string summary = read(dir / "report" / "summary.md");
  const auto line = summary.find("| FetchReach-v1 | vdiff-r |");
  ASSERT_NE(line, std::string::npos) << summary;
  EXPECT_NE(summary.substr(line, summary.find('\n', line) - line).find("| " + expected.str() + " ± "), std::string::npos)
      << summary;
  // The table names the sweep file that made the runs.
  EXPECT_NE(summary.find("Runs: " + out.string() + " of " + (dir / "s.yaml").string() + "."), std::string::npos) << summary;
  EXPECT_NE(read(dir / "report" / "comparisons.md").find("vdiff-r"), std::string::npos);
  const std::string page = read(dir / "report" / "index.html");
  EXPECT_NE(page.find("data:image/png;base64,"), std::string::npos);
  EXPECT_NE(page.find("MazeA-v0/method=random,seed=1: pending, not started"), std::string::npos) << page;
  EXPECT_NE(r.out.find("MazeA-v0/method=vdiff-r,seed=2: pending, not started"), std::string::npos) << r.out;
}

TEST_F(Sweeps, ThePlanIsTheBudgetsOverTheMeasuredSpeeds) {
  TempDir dir("sweep_plan");
  write(dir / "s.yaml", "grid:\n  task: [FetchPush-v1, MazeA-v0]\n  method: [random, vdiff-r]\n  steps: [360000]\n");
  write(dir / "costs.yaml", "machine: test\nthreads_per_run: 2\nenv_steps_per_second: {Fetch: 100, Maze: 200}\n"
                            "method_cost: {vdiff-r: 1.5}\n");
  const auto r = run({"sweep", "plan", (dir / "s.yaml").string(), "--costs", (dir / "costs.yaml").string(), "--nodes",
                      "1", "--cores-per-node", "4"});
  ASSERT_EQ(r.code, 0) << r.err;
  // Fetch: 360000 / 100 s = 1 h, x 2 threads, x (1 + 1.5) for the two methods = 5 core-hours;
  // the maze half of that: 2.5. In all 7.5 core-hours, 3.75 h on 2 cores; on 4 cores 1.9 h, but
  // the longest cell (Fetch vdiff-r) takes 1.5 h alone.
  EXPECT_NE(r.out.find("Fetch       2    7.2e+05         5.0"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("Maze        2    7.2e+05         2.5"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("4 cells, 1.44e+06 env steps, 7.5 core-hours; on this machine (2 cores): 3.8 hours; on 1 "
                       "nodes of 4 cores: 1.9 hours (the longest cell: 1.5)"),
            std::string::npos)
      << r.out;
  write(dir / "bad.yaml", "machine: test\nenv_steps_per_second: {Panda: 100}\n");
  const auto bad = run({"sweep", "plan", (dir / "s.yaml").string(), "--costs", (dir / "bad.yaml").string()});
  EXPECT_EQ(bad.code, 1);
  EXPECT_NE(bad.err.find("no speed for FetchPush-v1"), std::string::npos) << bad.err;
}

// The shipped sweeps read, and are the paper's grids: 17 tasks x 6 methods x 6 seeds (Figures 4
// and 6), 12 tasks x 5 values of R x 3 seeds (Figure 7), 17 tasks x 2 value sources x 6 seeds
// (Figure 8); the suite: 17 tasks x 3 seeds.
TEST_F(Sweeps, TheShippedSweepsAreThePapersGrids) {
  const fs::path configs = fs::path(GOALBENCH_TEST_SOURCE_DIR) / "configs";
  const std::vector<std::pair<std::string, std::size_t>> expected = {{"paper/fig4-her.yaml", 612},
                                                                     {"paper/fig6-no-her.yaml", 612},
                                                                     {"paper/fig7-resample-R.yaml", 180},
                                                                     {"paper/fig8-target-values.yaml", 204},
                                                                     {"suite.yaml", 51}};
  for (const auto& [file, cells] : expected) {
    const Sweep s = read_sweep((configs / file).string());
    EXPECT_EQ(s.cells.size(), cells) << file;
    std::set<std::string> tasks;
    for (const SweepCell& c : s.cells) {
      tasks.insert(c.params["task"].get<std::string>());
      const learner::TrainOptions o = cell_options(c.params);
      EXPECT_TRUE(o.terminate_on_success.value_or(false)) << file << " " << c.name << ": the paper's episodes end on success";
      EXPECT_EQ(o.her, file != "paper/fig6-no-her.yaml") << c.name;
    }
    EXPECT_EQ(tasks.size(), file == "paper/fig7-resample-R.yaml" ? 12u : 17u) << file;
    EXPECT_FALSE(tasks.count("FetchReach-v1")) << "FetchReach is not one of the paper's 17";
  }
  // The hand's budgets are the paper's (Figure 7's axes): 1M, the pens 4M; Fetch 0.5M.
  const Sweep fig4 = read_sweep((configs / "paper/fig4-her.yaml").string());
  for (const SweepCell& c : fig4.cells) {
    const std::string task = c.params["task"];
    const std::int64_t steps = c.params["steps"];
    std::int64_t want = 0;
    if (task.starts_with("Fetch")) want = 500000;
    if (task.starts_with("Hand")) want = task.starts_with("HandManipulatePen") ? 4000000 : 1000000;
    if (want) {
      EXPECT_EQ(steps, want) << c.name;
    }
  }
}

// The backend-parity sweep is the suite's recipe on three backends: each of its cells has the
// options of the suite's cell of the same task and seed, but for the backend.
TEST_F(Sweeps, TheBackendSweepIsTheSuitesRecipeOnEachBackend) {
  const fs::path configs = fs::path(GOALBENCH_TEST_SOURCE_DIR) / "configs";
  const Sweep suite = read_sweep((configs / "suite.yaml").string());
  const Sweep backends = read_sweep((configs / "suite-backends.yaml").string());
  EXPECT_EQ(backends.name, "suite-backends");
  ASSERT_EQ(backends.cells.size(), 4u * 3u * 3u);
  std::map<std::string, int> per_backend;
  for (const SweepCell& c : backends.cells) {
    nlohmann::json params = c.params;
    per_backend[params["backend"].get<std::string>()] += 1;
    params.erase("backend");
    const auto same = std::find_if(suite.cells.begin(), suite.cells.end(), [&](const SweepCell& s) {
      return s.params["task"] == params["task"] && s.params["seed"] == params["seed"];
    });
    ASSERT_NE(same, suite.cells.end()) << c.name;
    EXPECT_EQ(params, same->params) << c.name;
  }
  EXPECT_EQ(per_backend, (std::map<std::string, int>{{"bullet", 12}, {"mujoco", 12}, {"reference", 12}}));
}

// The headline comparison (issue 22, item 5): HER against VDIFF-R on three hand Block variants, 3
// seeds, 1M steps, in the suite's recipe. A cell is the suite's cell of its task and seed with the
// budget at 1M and the method set, and nothing else changed, so the random cells continue the
// suite's runs and the comparison is the method's alone.
TEST_F(Sweeps, TheHeadlineIsTheSuitesRecipeWithHerAgainstVdiffRAtOneMillionSteps) {
  const fs::path configs = fs::path(GOALBENCH_TEST_SOURCE_DIR) / "configs";
  const Sweep suite = read_sweep((configs / "suite.yaml").string());
  const Sweep headline = read_sweep((configs / "suite-headline.yaml").string());
  ASSERT_EQ(headline.cells.size(), 3u * 2u * 3u);
  std::map<std::string, int> per_method;
  for (const SweepCell& c : headline.cells) {
    const learner::TrainOptions o = cell_options(c.params);
    EXPECT_EQ(o.task.rfind("HandManipulateBlock", 0), 0u) << c.name;
    EXPECT_EQ(o.steps, 1000000) << c.name;
    const std::string method = o.curriculum.value("method", "random");
    per_method[method] += 1;
    const auto same = std::find_if(suite.cells.begin(), suite.cells.end(), [&](const SweepCell& s) {
      return s.params["task"] == c.params["task"] && s.params["seed"] == c.params["seed"];
    });
    ASSERT_NE(same, suite.cells.end()) << c.name;
    learner::TrainOptions expected = cell_options(same->params);
    expected.steps = 1000000;
    expected.curriculum["method"] = method;
    EXPECT_EQ(learner::to_json(o), learner::to_json(expected)) << c.name;
  }
  EXPECT_EQ(per_method, (std::map<std::string, int>{{"random", 9}, {"vdiff-r", 9}}));
}

// The recipe ablation takes the suite's FetchPush seed-1 cell and puts one fixed recipe option at a
// time back at the learner's default (what the option is when no one sets it): the action penalty,
// the random actions and energy replay (configs/suite.yaml's comment names these three), and
// nothing else differs, so each cell measures one option.
TEST_F(Sweeps, TheAblationPutsEachRecipeOptionBackAtItsDefaultAlone) {
  const fs::path configs = fs::path(GOALBENCH_TEST_SOURCE_DIR) / "configs";
  const Sweep suite = read_sweep((configs / "suite.yaml").string());
  const Sweep ablation = read_sweep((configs / "suite-ablation.yaml").string());
  const auto full = std::find_if(suite.cells.begin(), suite.cells.end(), [](const SweepCell& s) {
    return s.params["task"] == "FetchPush-v1" && s.params["seed"] == 1;
  });
  ASSERT_NE(full, suite.cells.end());
  const nlohmann::json full_options = learner::to_json(cell_options(full->params));
  const nlohmann::json nothing_set = learner::to_json(learner::TrainOptions{});  // no option given
  std::set<std::string> ablated;
  for (const SweepCell& c : ablation.cells) {
    const nlohmann::json options = learner::to_json(cell_options(c.params));
    std::vector<std::string> changed;
    for (const auto& [key, value] : full_options.items())
      if (options[key] != value) changed.push_back(key);
    // A nested option (sac.action_l2) differs inside its group: compare the groups' members.
    std::vector<std::string> leaves;
    for (const std::string& key : changed) {
      if (!full_options[key].is_object()) {
        leaves.push_back(key);
        continue;
      }
      for (const auto& [member, value] : full_options[key].items())
        if (options[key][member] != value) leaves.push_back(key + "." + member);
    }
    ASSERT_EQ(leaves.size(), 1u) << c.name << " changes " << nlohmann::json(leaves).dump();
    ablated.insert(leaves[0]);
    // ... and puts it at the value a run gets when the option is not given.
    std::string path = "/" + leaves[0];
    std::replace(path.begin(), path.end(), '.', '/');
    const nlohmann::json::json_pointer at(path);
    EXPECT_EQ(options[at], nothing_set[at]) << c.name;
    EXPECT_NE(full_options[at], nothing_set[at]) << c.name << ": the suite's recipe sets it away from the default";
  }
  EXPECT_EQ(ablated, (std::set<std::string>{"random_action_prob", "replay_priority", "sac.action_l2"}));
}

// Every paper sweep runs end to end at --scale 0.002 and its report renders, on a slice of each
// grid (the whole grids at this scale take hours here: each of their cells still evaluates 50
// times, 50 episodes each): a task of each family with VDIFF-R (Figure 4), every method without
// HER on one maze (Figure 6), every R of Figure 7 on one task, both value sources of Figure 8.
TEST_F(Sweeps, ThePapersSweepsRunTinyAndTheirReportRenders) {
  TempDir dir("sweep_paper_smoke");
  const fs::path configs = fs::path(GOALBENCH_TEST_SOURCE_DIR) / "configs" / "paper";
  const std::vector<std::tuple<std::string, std::string, std::size_t>> slices = {
      {"fig4-her.yaml", "seed=1,method=vdiff-r,task=FetchPush-v1|HandReach-v0|PandaStack-v3|MazeA-v0", 4},
      {"fig6-no-her.yaml", "seed=1,task=MazeB-v0", 6},
      {"fig7-resample-R.yaml", "seed=1,task=FetchSlide-v1", 5},
      {"fig8-target-values.yaml", "seed=1,task=PandaFlip-v3", 2}};
  std::vector<std::string> report = {"report"};
  for (const auto& [file, only, cells] : slices) {
    const fs::path out = dir / file;
    const auto r = run({"sweep", "run", (configs / file).string(), "--out", out.string(), "--scale", "0.002", "--only",
                        only, "--jobs", "2"});
    ASSERT_EQ(r.code, 0) << file << ": " << r.err;
    EXPECT_NE(r.out.find(std::to_string(cells) + " done, 0 failed, 0 pending"), std::string::npos) << file << r.out;
    report.push_back(out.string());
  }
  report.insert(report.end(), {"--out", (dir / "report").string()});
  const auto r = run(report);
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string summary = read(dir / "report" / "summary.md");
  for (const char* task : {"FetchPush-v1", "FetchSlide-v1", "HandReach-v0", "PandaStack-v3", "PandaFlip-v3", "MazeB-v0"})
    EXPECT_NE(summary.find("| " + std::string(task) + " |"), std::string::npos) << task;
  EXPECT_GT(fs::file_size(dir / "report" / "grid.png"), 10000u);
}

}  // namespace
}  // namespace goalbench::cli
