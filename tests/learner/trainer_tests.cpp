// Training runs: determinism, the run directory, checkpoints, resume, and learning FetchReach.
#include "goalbench/learner/serialize.hpp"
#include "goalbench/learner/trainer.hpp"
#include "goalbench/tasks/registry.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

namespace goalbench::learner {
namespace {
namespace fs = std::filesystem;

std::string fresh_dir(const std::string& name) {
  const fs::path p = fs::path(::testing::TempDir()) / ("goalbench_trainer_" + name);
  fs::remove_all(p);
  return p.string();
}

// A small, fast configuration on FetchReach.
TrainOptions small_run(std::int64_t steps) {
  TrainOptions o;
  o.task = "FetchReach-v1";
  o.steps = steps;
  o.seed = 3;
  o.envs = 2;
  o.batch_size = 64;
  o.eval_every = 200;
  o.eval_episodes = 4;
  o.sac.hidden = {64, 64};
  return o;
}

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::vector<std::string>> csv(const fs::path& p) {
  std::ifstream in(p);
  std::vector<std::vector<std::string>> rows;
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream s(line);
    std::string cell;
    while (std::getline(s, cell, ',')) cells.push_back(cell);
    rows.push_back(cells);
  }
  return rows;
}

// Every column but the wall-clock ones (wall_seconds, env_steps_per_s, updates_per_s,
// goal_selection_seconds).
std::vector<std::vector<std::string>> without_timing(std::vector<std::vector<std::string>> rows) {
  for (auto& r : rows) {
    if (r.size() < 17) continue;
    r.pop_back();
    r.erase(r.begin() + 8, r.begin() + 10);
    r.erase(r.begin() + 2);
  }
  return rows;
}

TEST(Trainer, WritesTheRunDirectory) {
  const std::string dir = fresh_dir("layout");
  Trainer t(small_run(400), dir);
  t.run();
  for (const char* f : {"config.json", "metrics.csv", "checkpoint.bin", "policy.bin"})
    EXPECT_TRUE(fs::is_regular_file(fs::path(dir) / f)) << f;
  const auto rows = csv(fs::path(dir) / "metrics.csv");
  ASSERT_EQ(rows.size(), 3u);  // header + evaluations at 200 and 400 steps
  EXPECT_EQ(rows[0][0], "env_steps");
  EXPECT_EQ(rows[0][3], "success_rate");
  EXPECT_EQ(rows[1][0], "200");
  EXPECT_EQ(rows[2][0], "400");
  // config.json holds every option and repeats the run.
  const TrainOptions read = read_run_config(dir);
  EXPECT_EQ(to_json(read), to_json(t.options()));
  EXPECT_DOUBLE_EQ(read.sac.gamma, 0.98);  // 1 - 1/50 for a 50-step task
  ASSERT_TRUE(read.gamma);
  EXPECT_DOUBLE_EQ(*read.gamma, 0.98);
  for (const auto& f : fs::directory_iterator(dir))
    EXPECT_EQ(f.path().string().find(".tmp"), std::string::npos) << f.path();
}

// A stream that records what it holds each time it is flushed.
class FlushRecorder : public std::stringbuf {
 public:
  std::vector<std::string> at_flush;

 protected:
  int sync() override {
    at_flush.push_back(str());
    return 0;
  }
};

TEST(Trainer, EachEvaluationLineIsFlushedAsItIsWritten) {
  // A sweep cell's log.txt is a file, which buffers: without a flush a user tailing a 30-minute
  // run sees nothing until its end.
  const std::string dir = fresh_dir("flushed_log");
  FlushRecorder buffer;
  std::ostream log(&buffer);
  Trainer t(small_run(600), dir);
  t.run(&log, false);
  ASSERT_EQ(buffer.at_flush.size() >= 3, true) << buffer.str();
  for (int k = 1; k <= 3; ++k) {
    const std::string steps = "steps " + std::to_string(200 * k);
    const bool flushed = std::any_of(buffer.at_flush.begin(), buffer.at_flush.end(), [&](const std::string& held) {
      return held.find(steps) != std::string::npos && held.back() == '\n' &&
             held.find("steps " + std::to_string(200 * (k + 1))) == std::string::npos;
    });
    EXPECT_TRUE(flushed) << "the evaluation at " << 200 * k << " steps was not flushed on its own:\n" << buffer.str();
  }
}

// A configuration written before the update split its batch (the option then named
// parallel_critics) still reads, so old run directories plot, evaluate and resume.
TEST(Trainer, ReadsTheConfigurationOfEarlierRuns) {
  nlohmann::json j = to_json(small_run(200));
  auto& sac = j.at("sac");
  sac["parallel_critics"] = false;
  sac.erase("parallel_update");
  EXPECT_FALSE(train_options_from_json(j).sac.parallel_update);
  sac.erase("parallel_critics");
  EXPECT_THROW(train_options_from_json(j), std::runtime_error);
  // Before target_update_every existed, targets were updated once per cycle.
  j.at("sac")["parallel_update"] = true;
  j.erase("target_update_every");
  EXPECT_EQ(train_options_from_json(j).target_update_every, 0);
}

// With polyak 0 a target update copies the online critics, so the two value functions agree
// exactly when the run's last update was followed by a target update: every N updates, or at the
// end of each cycle when N = 0. Two cycles of 40 updates (80 in all) here.
TEST(Trainer, TargetsAreUpdatedEveryNUpdatesOrOncePerCycle) {
  auto targets_match_online = [](std::int64_t every) {
    TrainOptions o = small_run(200);
    o.sac.polyak = 0;
    o.target_update_every = every;
    Trainer t(o, fresh_dir("target_every_" + std::to_string(every)));
    t.run();
    EXPECT_EQ(t.agent().options().polyak, 0);
    const auto& dims = t.agent().dimensions();
    const RowMatrix obs = RowMatrix::Random(16, dims.observation), goals = RowMatrix::Random(16, dims.goal);
    const Eigen::VectorXf online = t.agent().value(obs, goals, ValueSource::Online);
    const Eigen::VectorXf target = t.agent().value(obs, goals, ValueSource::Target);
    return (online - target).cwiseAbs().maxCoeff() == 0.0f;
  };
  EXPECT_TRUE(targets_match_online(0));
  EXPECT_TRUE(targets_match_online(1));
  EXPECT_TRUE(targets_match_online(8));
  EXPECT_FALSE(targets_match_online(7));  // updates 78-80 came after the last target update (77)
}

TEST(Trainer, SameSeedGivesTheSameMetrics) {
  const std::string a = fresh_dir("same_a"), b = fresh_dir("same_b");
  Trainer(small_run(400), a).run();
  Trainer(small_run(400), b).run();
  EXPECT_EQ(without_timing(csv(fs::path(a) / "metrics.csv")), without_timing(csv(fs::path(b) / "metrics.csv")));
  EXPECT_EQ(read_file(fs::path(a) / "policy.bin"), read_file(fs::path(b) / "policy.bin"));
}

TEST(Trainer, TrainsOnTheEnvironmentsItsFactoryMakes) {
  // The factory's environments are the ones that collect and are evaluated: on another backend the
  // same seed gives other metrics, and the default factory gives the options' backend.
  int made = 0;
  const EnvFactory mujoco = [&made] {
    ++made;
    tasks::EnvOptions o;
    o.backend = "mujoco";
    return tasks::make_env("FetchReach-v1", o);
  };
  TrainOptions on_mujoco = small_run(200);
  on_mujoco.backend = "mujoco";
  const std::string a = fresh_dir("factory_a"), b = fresh_dir("factory_b"), c = fresh_dir("factory_c");
  Trainer(small_run(200), a, {}, mujoco).run();
  EXPECT_EQ(made, small_run(200).envs);
  Trainer(on_mujoco, b).run();
  Trainer(small_run(200), c).run();
  const auto rows = [](const std::string& d) { return without_timing(csv(fs::path(d) / "metrics.csv")); };
  EXPECT_EQ(rows(a), rows(b));
  EXPECT_NE(rows(a), rows(c));
}

TEST(Trainer, RefusesAFactoryOfAnotherTask) {
  const EnvFactory push = [] { return tasks::make_env("FetchPush-v1"); };
  const std::string dir = fresh_dir("factory_other");
  try {
    Trainer(small_run(200), dir, {}, push);
    FAIL() << "a FetchPush env for a FetchReach run was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("FetchPush-v1"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("FetchReach-v1"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(fs::path(dir) / "config.json"));
}

TEST(Trainer, RefusesToOverwriteARun) {
  const std::string dir = fresh_dir("overwrite");
  Trainer(small_run(200), dir).run();
  const std::string metrics = read_file(fs::path(dir) / "metrics.csv");
  EXPECT_THROW(Trainer(small_run(200), dir), std::runtime_error);
  EXPECT_EQ(read_file(fs::path(dir) / "metrics.csv"), metrics);
}

TEST(Trainer, ResumeContinuesAKilledRunExactly) {
  const std::string whole = fresh_dir("whole"), resumed = fresh_dir("resumed");
  Trainer(small_run(600), whole).run();
  Trainer(small_run(400), resumed).run();
  // A kill after a metrics row was appended but before its checkpoint: the row is on disk, the
  // checkpoint is the one before it.
  {
    std::ofstream extra(fs::path(resumed) / "metrics.csv", std::ios::app);
    extra << "600,999,1,0.5,-1,0,0,0,0,0,0,0\n";
  }
  auto t = Trainer::resume(resumed, 600);
  EXPECT_EQ(t->env_steps(), 400);
  t->run();
  const auto a = without_timing(csv(fs::path(whole) / "metrics.csv"));
  const auto b = without_timing(csv(fs::path(resumed) / "metrics.csv"));
  ASSERT_EQ(b.size(), 4u) << "no row lost or repeated";
  EXPECT_EQ(a, b);
  EXPECT_EQ(read_file(fs::path(whole) / "policy.bin"), read_file(fs::path(resumed) / "policy.bin"));
  EXPECT_EQ(read_run_config(resumed).steps, 600);
}

// A run directory written before an option existed (config.json and the checkpoint's copy of it
// both without it) resumes with the option at its default, and continues as the run would have.
TEST(Trainer, ResumesARunWrittenBeforeLaterOptions) {
  const std::string whole = fresh_dir("old_whole"), old = fresh_dir("old_resumed");
  Trainer(small_run(600), whole).run();
  Trainer(small_run(400), old).run();
  auto strip = [](nlohmann::json j) {
    j.erase("target_update_every");
    j.erase("replay_priority");
    j.erase("energy_clip");
    j.at("sac").erase("action_l2");
    return j;
  };
  const std::string config = strip(to_json(read_run_config(old))).dump(2);
  std::ofstream(fs::path(old) / "config.json") << config;
  const fs::path checkpoint = fs::path(old) / "checkpoint.bin";
  const std::vector<unsigned char> payload = read_checked_file(checkpoint.string(), "GBCKPT01");
  ByteReader in(payload.data(), payload.size(), checkpoint.string());
  ByteWriter out;
  out.put(in.get<std::uint32_t>());
  out.put_string(strip(nlohmann::json::parse(in.get_string())).dump());
  const std::size_t rest = in.remaining();
  std::vector<unsigned char> tail(rest);
  in.get_bytes(tail.data(), rest);
  out.put_bytes(tail.data(), rest);
  write_checked_file(checkpoint.string(), "GBCKPT01", out.bytes());
  Trainer::resume(old, 600)->run();
  EXPECT_EQ(without_timing(csv(fs::path(whole) / "metrics.csv")), without_timing(csv(fs::path(old) / "metrics.csv")));
  EXPECT_EQ(read_file(fs::path(whole) / "policy.bin"), read_file(fs::path(old) / "policy.bin"));
}

// Energy-prioritised replay on FetchReach (the gripper is the goal's point mass): it changes what
// is learned, and a resumed run still continues exactly (the priorities are rebuilt on load).
TEST(Trainer, EnergyPrioritisedReplayResumesExactly) {
  TrainOptions o = small_run(600);
  o.replay_priority = ReplayPriority::Energy;
  const std::string uniform = fresh_dir("uniform_replay"), whole = fresh_dir("energy_whole"),
                    resumed = fresh_dir("energy_resumed");
  Trainer(small_run(600), uniform).run();
  Trainer(o, whole).run();
  TrainOptions first = o;
  first.steps = 400;
  Trainer(first, resumed).run();
  Trainer::resume(resumed, 600)->run();
  const auto w = without_timing(csv(fs::path(whole) / "metrics.csv"));
  EXPECT_EQ(w, without_timing(csv(fs::path(resumed) / "metrics.csv")));
  EXPECT_EQ(read_file(fs::path(whole) / "policy.bin"), read_file(fs::path(resumed) / "policy.bin"));
  EXPECT_NE(read_file(fs::path(whole) / "policy.bin"), read_file(fs::path(uniform) / "policy.bin"));
  EXPECT_EQ(read_run_config(whole).replay_priority, ReplayPriority::Energy);
}

TEST(Trainer, RefusesEnergyReplayForAGoalWithoutAPosition) {
  TrainOptions o = small_run(200);
  o.task = "MazeA-v0";
  o.replay_priority = ReplayPriority::Energy;
  const std::string dir = fresh_dir("energy_maze");
  try {
    Trainer t(o, dir);
    FAIL() << "a 2-D goal was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("MazeA-v0"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(fs::path(dir) / "config.json")) << "nothing is written for a refused run";
  // An unknown priority is refused where a name becomes the enum.
  EXPECT_THROW(train_option_table().set(o, "replay_priority", "energetic"), std::invalid_argument);
}

TEST(Trainer, RefusesACorruptCheckpointAndLeavesTheRunIntact) {
  const std::string dir = fresh_dir("corrupt");
  Trainer(small_run(200), dir).run();
  const fs::path checkpoint = fs::path(dir) / "checkpoint.bin";
  auto snapshot = [&] {
    std::map<std::string, std::string> files;
    for (const auto& f : fs::directory_iterator(dir)) files[f.path().filename().string()] = read_file(f.path());
    return files;
  };
  auto expect_refused = [&](const std::string& problem) {
    const auto before = snapshot();
    try {
      Trainer::resume(dir, 400);
      FAIL() << "resumed from a bad checkpoint";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(checkpoint.string()), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(problem), std::string::npos) << e.what();
    }
    EXPECT_EQ(snapshot(), before) << "the run directory changed";
  };
  const std::string good = read_file(checkpoint);
  {
    std::string bad = good;
    bad[bad.size() / 2] ^= 0x5a;
    std::ofstream(checkpoint, std::ios::binary) << bad;
  }
  expect_refused("checksum");
  std::ofstream(checkpoint, std::ios::binary) << good.substr(0, good.size() / 3);
  expect_refused("truncated");
}

// A checkpoint of version 2, the layout in which the agent's part held VDIFF's lagged critics after
// its target critics in every run, written here from a run of this build. A run without a goal
// selector drops them and continues exactly (tests/curriculum reads one that the version-2 code wrote).
TEST(Trainer, ResumesAVersion2Checkpoint) {
  const std::string whole = fresh_dir("v2_whole"), old = fresh_dir("v2");
  Trainer(small_run(400), whole).run();
  Trainer(small_run(200), old).run();
  const fs::path checkpoint = fs::path(old) / "checkpoint.bin";
  const std::vector<unsigned char> payload = read_checked_file(checkpoint.string(), "GBCKPT01");
  ByteReader in(payload.data(), payload.size(), checkpoint.string());
  ASSERT_EQ(in.get<std::uint32_t>(), 3u);
  in.get_string();  // the configuration
  for (int i = 0; i < 4; ++i) in.get<std::int64_t>();
  for (int i = 0; i < 2; ++i) in.get<double>();
  const auto rows = in.get<std::uint64_t>();
  for (std::uint64_t i = 0; i < rows; ++i) in.get<EvalRow>();
  in.get_string();  // the batch generator
  // The agent: its policy (save_policy), then its critics and target critics.
  const auto dims = in.get<SacDimensions>();
  for (int i = 0; i < 2; ++i) in.get<double>();
  Mlp<float>::load(in);
  Normalizer observations(dims.observation), goals(dims.goal);
  observations.load(in);
  goals.load(in);
  Mlp<float> target;
  for (int i = 0; i < 4; ++i) target = Mlp<float>::load(in);
  const std::size_t lagged_at = payload.size() - in.remaining();
  ByteWriter out;
  out.put<std::uint32_t>(2);
  out.put_bytes(payload.data() + sizeof(std::uint32_t), lagged_at - sizeof(std::uint32_t));
  target.save(out);  // the two lagged critics
  target.save(out);
  out.put_bytes(payload.data() + lagged_at, payload.size() - lagged_at);
  write_checked_file(checkpoint.string(), "GBCKPT01", out.bytes());
  auto resumed = Trainer::resume(old, 400);
  EXPECT_EQ(resumed->env_steps(), 200);
  resumed->run();
  EXPECT_EQ(without_timing(csv(fs::path(whole) / "metrics.csv")), without_timing(csv(fs::path(old) / "metrics.csv")));
  EXPECT_EQ(read_file(fs::path(whole) / "policy.bin"), read_file(fs::path(old) / "policy.bin"));
}

TEST(Trainer, RefusesACheckpointOfAnUnknownVersionNamingTheVersions) {
  const std::string dir = fresh_dir("version");
  Trainer(small_run(200), dir).run();
  const fs::path checkpoint = fs::path(dir) / "checkpoint.bin";
  std::vector<unsigned char> payload = read_checked_file(checkpoint.string(), "GBCKPT01");
  for (const std::uint32_t version : {1u, 4u}) {
    std::memcpy(payload.data(), &version, sizeof version);
    write_checked_file(checkpoint.string(), "GBCKPT01", payload);
    try {
      Trainer::resume(dir, 400);
      FAIL() << "resumed from a checkpoint of version " << version;
    } catch (const std::runtime_error& e) {
      const std::string message = e.what();
      EXPECT_NE(message.find(checkpoint.string()), std::string::npos) << message;
      EXPECT_NE(message.find("checkpoint version " + std::to_string(version) + ";"), std::string::npos) << message;
      EXPECT_NE(message.find("reads versions 2 and 3"), std::string::npos) << message;
    }
  }
}

TEST(Trainer, ResumeRefusesAnEditedConfiguration) {
  const std::string dir = fresh_dir("edited");
  Trainer(small_run(200), dir).run();
  nlohmann::json j = to_json(read_run_config(dir));
  j["batch_size"] = 32;
  std::ofstream(fs::path(dir) / "config.json") << j.dump(2);
  try {
    Trainer::resume(dir);
    FAIL() << "resumed with another configuration";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("another configuration"), std::string::npos) << e.what();
  }
}

TEST(Trainer, TrainedPolicyLoadsForItsTaskOnly) {
  const std::string dir = fresh_dir("policy");
  Trainer t(small_run(200), dir);
  t.run();
  const auto env = tasks::make_env("FetchReach-v1");
  const auto policy = load_policy(dir, env->spec());
  const tasks::Observation o = env->reset(5);
  const tasks::Vector a = policy->act(o);
  ASSERT_EQ(a.size(), 4);
  EXPECT_LE(a.cwiseAbs().maxCoeff(), 1.0);
  EXPECT_EQ(policy->act(o), a);  // deterministic
  // The same as the agent's mean action.
  Sac::ActingScratch s;
  std::mt19937_64 rng;
  EXPECT_EQ(a, t.agent().act(o.observation.transpose(), o.desired_goal.transpose(), true, rng, s).col(0).cast<double>());
  const auto push = tasks::make_env("FetchPush-v1");
  EXPECT_THROW(load_policy(dir, push->spec()), std::runtime_error);
  fs::remove(fs::path(dir) / "policy.bin");
  EXPECT_THROW(load_policy(dir, env->spec()), std::runtime_error);
}

// Plays the run's final policy over the trainer's evaluation episodes (reset seeds eval_seed + i) in
// a loop of its own, and counts the successes of the last step and of any step.
struct Recount {
  int last = 0, any = 0;
};
Recount recount_evaluation(const std::string& dir, const TrainOptions& o) {
  const auto env = tasks::make_env(o.task);
  const auto policy = load_policy(dir, env->spec());
  Recount n;
  for (int i = 0; i < o.eval_episodes; ++i) {
    tasks::Observation obs = env->reset(o.eval_seed + static_cast<std::uint64_t>(i));
    policy->reset(o.eval_seed + static_cast<std::uint64_t>(i));
    bool any = false, last = false;
    for (int t = 0; t < env->spec().max_episode_steps; ++t) {
      const tasks::StepResult r = env->step(policy->act(obs));
      any |= r.is_success;
      last = r.is_success;
      obs = r.observation;
      if (r.terminated || r.truncated) break;
    }
    n.last += last;
    n.any += any;
  }
  return n;
}

// An evaluation episode succeeds if its last step does (docs/training.md; the references evaluate
// so), not if any step did: the trainer's rate is the recount's last-step rate, and on these seeds
// some episodes pass through the goal and leave it, so a rate of any step would differ.
TEST(Trainer, EvaluationCountsTheLastStepsSuccessOnly) {
  const std::string dir = fresh_dir("last_step");
  TrainOptions o = small_run(400);
  o.eval_every = 400;
  o.eval_episodes = 40;
  Trainer t(o, dir);
  t.run();
  const Recount n = recount_evaluation(dir, o);
  std::cout << "last-step successes " << n.last << ", any-step " << n.any << " of " << o.eval_episodes << "\n";
  EXPECT_GT(n.any, n.last) << "no episode reached the goal and left it: these seeds cannot tell the two apart";
  EXPECT_EQ(t.rows().back().success_rate, static_cast<double>(n.last) / o.eval_episodes);
}

// The learning test the issue asks for: SAC+HER with the default configuration reaches 0.9
// evaluation success on FetchReach-v1 within 10,000 environment steps.
TEST(Trainer, SacHerLearnsFetchReachWithin10kSteps) {
  TrainOptions o;
  o.task = "FetchReach-v1";
  o.steps = 10000;
  o.seed = 1;
  const std::string dir = fresh_dir("learn_reach");
  Trainer t(o, dir);
  t.run();
  double best = 0;
  for (const EvalRow& r : t.rows()) best = std::max(best, r.success_rate);
  EXPECT_GE(best, 0.9);
  EXPECT_GE(t.rows().back().success_rate, 0.9);
}

}  // namespace
}  // namespace goalbench::learner
