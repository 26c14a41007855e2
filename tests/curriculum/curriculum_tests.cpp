// Curricula: eq. 6 sampling, the selective rule (eqs. 4-5), VDIFF's learning progress and its lag,
// VDS's disagreement, and continuous goal sampling inside training episodes.
#include "goalbench/curriculum/curriculum.hpp"
#include "goalbench/learner/sac.hpp"
#include "goalbench/learner/trainer.hpp"
#include "goalbench/tasks/registry.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

namespace goalbench::curriculum {
namespace {
namespace fs = std::filesystem;
using learner::RowMatrix;

TEST(Sampling, FrequenciesFollowTheScores) {
  Eigen::VectorXd f(5);
  f << 1, 2, 3, 4, 0;
  std::mt19937_64 rng(42);
  const int n = 200000;
  std::vector<int> counts(5);
  for (int i = 0; i < n; ++i) counts[sample_proportional(f, rng)]++;
  // Binomial standard deviation sqrt(p (1 - p) / n) <= 0.0011: 5 sigma = 0.0056.
  for (int i = 0; i < 5; ++i) EXPECT_NEAR(static_cast<double>(counts[i]) / n, f[i] / 10.0, 0.0056) << "candidate " << i;
  EXPECT_EQ(counts[4], 0) << "a zero score is never chosen";
}

TEST(Sampling, ZeroOrUnusableScoresFallBackToUniform) {
  std::mt19937_64 rng(1);
  for (const Eigen::VectorXd& f : {Eigen::VectorXd(Eigen::VectorXd::Zero(4)),
                                   Eigen::VectorXd((Eigen::VectorXd(4) << 1, NAN, 2, 3).finished()),
                                   Eigen::VectorXd((Eigen::VectorXd(4) << 1, INFINITY, 2, 3).finished())}) {
    std::vector<int> counts(4);
    const int n = 80000;
    for (int i = 0; i < n; ++i) counts[sample_proportional(f, rng)]++;
    for (int i = 0; i < 4; ++i) EXPECT_NEAR(static_cast<double>(counts[i]) / n, 0.25, 0.0077) << f.transpose();
  }
}

TEST(SelectiveRule, SwitchesExactlyWhenTheExpectedScoreIsHigher) {
  Eigen::VectorXd f(2);
  f << 1, 3;
  EXPECT_DOUBLE_EQ(expected_score(f), 2.5);  // (1 + 9) / (1 + 3)
  EXPECT_TRUE(should_switch(f, 2.4));
  EXPECT_FALSE(should_switch(f, 2.5));
  EXPECT_FALSE(should_switch(f, 2.6));
  EXPECT_FALSE(should_switch(Eigen::VectorXd::Zero(3), 0.0));
  EXPECT_TRUE(should_switch(Eigen::VectorXd::Ones(3), 0.0));
}

// f(s, g) = max(0, g_x - 1.2): a hand-set score on FetchReach goals.
class GoalXScorer final : public GoalScorer {
 public:
  Eigen::VectorXd score(const tasks::Observation&, const RowMatrix& goals) const override {
    return (goals.col(0).array() - 1.2).cwiseMax(0.0);
  }
};

TEST(SelectiveRule, TheSelectorKeepsOrSwitchesByEquations4And5) {
  const auto env = tasks::make_env("FetchReach-v1");
  tasks::Observation at = env->reset(3);
  const int N = 200;
  CurriculumSelector selector(std::make_unique<GoalXScorer>(), CurriculumSelector::Rule::Selective, 10, N);
  for (int trial = 0; trial < 40; ++trial) {
    std::mt19937_64 rng(trial), replay(trial);
    // The candidates the selector will draw, and E over them.
    RowMatrix candidates(N, 3);
    for (int i = 0; i < N; ++i) candidates.row(i) = env->sample_goal(replay).transpose();
    const Eigen::VectorXd f = GoalXScorer().score(at, candidates);
    const double E = expected_score(f);
    // A current goal just above or just below E.
    at.desired_goal = Eigen::Vector3d(1.2 + E + (trial % 2 ? 1e-3 : -1e-3), 0.7, 0.5);
    const learner::GoalDecision d = selector.choose(*env, at, 10, rng);
    EXPECT_TRUE(d.resample_step);
    EXPECT_EQ(d.goal.has_value(), trial % 2 == 0) << "E " << E << ", current " << at.desired_goal[0] - 1.2;
    if (d.goal) {
      EXPECT_GT((*d.goal)[0], 1.2) << "a goal of score 0 was chosen";
    }
    // Not a resampling step: nothing happens.
    EXPECT_FALSE(selector.choose(*env, at, 11, rng).goal.has_value());
  }
}

TEST(Resampling, GoalsChangeOnlyEveryRSteps) {
  const auto env = tasks::make_env("FetchReach-v1");
  const tasks::Observation at = env->reset(1);
  CurriculumSelector always(nullptr, CurriculumSelector::Rule::Always, 10, 1000);
  CurriculumSelector never(nullptr, CurriculumSelector::Rule::Never, 10, 1000);
  std::mt19937_64 rng(5);
  for (int t = 0; t < 50; ++t) {
    EXPECT_EQ(always.choose(*env, at, t, rng).goal.has_value(), t % 10 == 0) << t;
    EXPECT_EQ(never.choose(*env, at, t, rng).goal.has_value(), t == 0) << t;
  }
}

learner::SacOptions small_networks() {
  learner::SacOptions o;
  o.hidden = {32, 32};
  return o;
}

// A SAC agent whose target critics have moved away from the lagged ones.
void train_a_little(learner::Sac& agent, int updates) {
  std::mt19937_64 rng(3);
  for (int i = 0; i < updates; ++i) {
    learner::TransitionBatch batch = learner::random_transition_batch(agent.dimensions(), 32, i);
    batch.rewards = Eigen::VectorXd::NullaryExpr(32, [&] { return rng() % 2 ? 0.0 : -1.0; });
    agent.update(batch);
    agent.update_targets();
  }
}

TEST(Vdiff, LearningProgressIsTheTargetMinusTheLaggedValue) {
  learner::Sac agent({10, 3, 4}, small_networks(), 1);
  LearningProgressScorer vdiff(agent, 10, 100, learner::ValueSource::Target);
  const learner::CriticSnapshot at_start = agent.snapshot(learner::ValueSource::Target);
  train_a_little(agent, 30);
  tasks::Observation at;
  at.observation = Eigen::VectorXd::LinSpaced(10, -1, 1);
  const RowMatrix goals = RowMatrix::Random(64, 3);
  const Eigen::VectorXd lp = vdiff.learning_progress(at, goals);
  const RowMatrix obs = at.observation.transpose().replicate(64, 1);
  const auto [target, lagged] = agent.values(obs, goals, learner::ValueSource::Target, at_start);
  const Eigen::VectorXd expected = (target - lagged).cast<double>();
  EXPECT_EQ(lp, expected);
  EXPECT_GT(lp.cwiseAbs().maxCoeff(), 1e-4) << "the target critics moved";
  // Before M episodes: max(LP, 0). (Early on the values fall, so LP < 0 and the scores are 0:
  // the paper's reason for not using |LP| from the start.)
  ASSERT_LT(lp.minCoeff(), 0.0);
  EXPECT_EQ(vdiff.score(at, goals), Eigen::VectorXd(lp.cwiseMax(0.0)));
}

TEST(Vdiff, TheLagResyncsEveryFEpisodesAndAbsoluteLpFollowsM) {
  learner::Sac agent({10, 3, 4}, small_networks(), 2);
  LearningProgressScorer vdiff(agent, 10, 12, learner::ValueSource::Target);
  tasks::Observation at;
  at.observation = Eigen::VectorXd::Ones(10);
  const RowMatrix goals = RowMatrix::Random(32, 3);
  train_a_little(agent, 20);
  const Eigen::VectorXd before = vdiff.learning_progress(at, goals);
  ASSERT_GT(before.cwiseAbs().maxCoeff(), 0.0);
  vdiff.episodes_finished(4);  // cycles of 4 episodes
  vdiff.episodes_finished(8);
  EXPECT_EQ(vdiff.syncs(), 0);
  EXPECT_EQ(vdiff.learning_progress(at, goals), before) << "no sync before F episodes";
  EXPECT_FALSE(vdiff.absolute());
  vdiff.episodes_finished(12);  // past 10: re-sync
  EXPECT_EQ(vdiff.syncs(), 1);
  EXPECT_EQ(vdiff.learning_progress(at, goals).cwiseAbs().maxCoeff(), 0.0) << "lag = target right after a sync";
  EXPECT_TRUE(vdiff.absolute()) << "M = 12 episodes reached";
  train_a_little(agent, 20);
  vdiff.episodes_finished(16);
  EXPECT_EQ(vdiff.syncs(), 1);
  const Eigen::VectorXd lp = vdiff.learning_progress(at, goals);
  EXPECT_EQ(vdiff.score(at, goals), Eigen::VectorXd(lp.cwiseAbs()));
  vdiff.episodes_finished(20);
  EXPECT_EQ(vdiff.syncs(), 2);
  vdiff.episodes_finished(24);
  vdiff.episodes_finished(28);
  EXPECT_EQ(vdiff.syncs(), 2);
  vdiff.episodes_finished(32);
  EXPECT_EQ(vdiff.syncs(), 3);
}

TEST(Vds, DisagreementIsThePopulationStandardDeviation) {
  learner::Sac agent({10, 3, 4}, small_networks(), 3);
  ValueEnsemble vds(agent, 3, 32, 1.0, 7);
  // Hand-set members: constant outputs -1, -2 and -4.5 (zero weights, a bias), so the values and
  // their spread are known exactly.
  const float outputs[3] = {-1.0f, -2.0f, -4.5f};
  for (int k = 0; k < 3; ++k) {
    auto& net = vds.members()[k].q;
    for (auto& w : net.weights()) w.setZero();
    for (auto& b : net.biases()) b.setZero();
    net.biases().back()[0] = outputs[k];
  }
  tasks::Observation at;
  at.observation = Eigen::VectorXd::Random(10);
  const RowMatrix goals = RowMatrix::Random(5, 3);
  const Eigen::VectorXd f = vds.score(at, goals);
  const double mean = (-1.0 - 2.0 - 4.5) / 3;
  const double sd = std::sqrt((std::pow(-1.0 - mean, 2) + std::pow(-2.0 - mean, 2) + std::pow(-4.5 - mean, 2)) / 3);
  for (int i = 0; i < 5; ++i) EXPECT_NEAR(f[i], sd, 1e-6);
  // Values are clipped to [-1/(1-gamma), 0] before the spread: a member at +3 counts as 0.
  vds.members()[0].q.biases().back()[0] = 3.0f;
  const Eigen::MatrixXd v = vds.member_values(at, goals);
  EXPECT_EQ(v(0, 0), 0.0);
  // And on trained members the score is the std of member_values, column by column.
  train_a_little(agent, 5);
  ValueEnsemble trained(agent, 3, 32, 1.0, 8);
  const Eigen::MatrixXd tv = trained.member_values(at, goals);
  const Eigen::VectorXd tf = trained.score(at, goals);
  for (int i = 0; i < 5; ++i) {
    const double m = tv.col(i).mean();
    EXPECT_NEAR(tf[i], std::sqrt((tv.col(i).array() - m).square().mean()), 1e-9);
  }
  EXPECT_GT(tf.minCoeff(), 0.0) << "members of different initialisations disagree";
}

learner::TrainOptions small_run(const std::string& method, std::int64_t steps) {
  learner::TrainOptions o;
  o.task = "FetchReach-v1";
  o.steps = steps;
  o.seed = 4;
  o.envs = 2;
  o.batch_size = 32;
  o.eval_every = 100;
  o.eval_episodes = 2;
  o.sac.hidden = {32, 32};
  CurriculumOptions c;
  curriculum_option_table().set(c, "method", method);
  c.resample_every = 10;
  c.candidates = 50;
  c.fit_rate = 2;
  c.alp_after = 2;
  c.ensemble_batch = 32;
  o.curriculum = to_json(c);
  return o;
}

std::string fresh_dir(const std::string& name) {
  const fs::path p = fs::path(::testing::TempDir()) / ("goalbench_curriculum_" + name);
  fs::remove_all(p);
  return p.string();
}

TEST(ContinuousGoalSampling, StoredStepsKeepTheGoalInForceAndHerStaysInTheEpisode) {
  learner::Trainer trainer(small_run("random-r", 100), fresh_dir("r10"), selector_factory());
  trainer.run();
  const learner::ReplayBuffer& buffer = trainer.buffer();
  ASSERT_EQ(buffer.episodes(), 2);
  std::mt19937_64 rng(1);
  learner::TransitionBatch plain, relabelled;
  buffer.sample(6000, 0.0, rng, trainer.goal_space(), false, plain);
  // (episode, t) -> the goal of step t and ag_{t+1}.
  std::map<std::pair<int, int>, std::pair<Eigen::VectorXd, Eigen::VectorXd>> steps;
  for (int i = 0; i < 6000; ++i)
    steps[{plain.episodes[i], plain.steps[i]}] = {plain.goals.row(i).transpose(), plain.next_achieved_goals.row(i).transpose()};
  ASSERT_EQ(steps.size(), 100u) << "every stored step was drawn";
  for (int e : {0, 1})
    for (int t = 1; t < 50; ++t) {
      const bool same = steps[{e, t}].first == steps[{e, t - 1}].first;
      EXPECT_EQ(same, t % 10 != 0) << "episode " << e << ": the goal changes only at t = 10, 20, 30, 40 (t = " << t << ")";
    }
  buffer.sample(3000, 1.0, rng, trainer.goal_space(), false, relabelled);
  for (int i = 0; i < 3000; ++i) {
    const int e = relabelled.episodes[i], t = relabelled.steps[i];
    bool future = false;
    for (int u = t; u < 50; ++u) future |= steps[{e, u}].second == relabelled.goals.row(i).transpose();
    ASSERT_TRUE(future) << "a relabelled goal that is no later achieved goal of its own episode";
  }
}

TEST(ContinuousGoalSampling, TheAblationDropsExactlyTheStepsWhereANewGoalTookEffect) {
  learner::TrainOptions options = small_run("random-r", 100);
  options.drop_goal_switches = true;
  learner::Trainer trainer(options, fresh_dir("drop"), selector_factory());
  trainer.run();
  std::mt19937_64 rng(2);
  learner::TransitionBatch batch;
  trainer.buffer().sample(5000, 0.8, rng, trainer.goal_space(), false, batch);
  std::set<int> steps(batch.steps.begin(), batch.steps.end());
  for (int t : {10, 20, 30, 40}) EXPECT_EQ(steps.count(t), 0u) << "t = " << t;
  EXPECT_EQ(steps.size(), 46u) << "every other step is still drawn";
}

// The goals each stored episode pursued, read back from the replay buffer: its goal at t = 0 and the
// goal after each resampling point t = R, 2R, .. where it changed; and its resampling points.
struct PursuedGoals {
  std::vector<Eigen::VectorXd> goals;
  int resampling_points = 0, switches = 0;
};
std::vector<PursuedGoals> pursued_goals(const learner::Trainer& trainer, int length, int every) {
  const int episodes = trainer.buffer().episodes();
  std::mt19937_64 rng(3);
  learner::TransitionBatch all;
  trainer.buffer().sample(100 * episodes * length, 0.0, rng, trainer.goal_space(), false, all);
  std::map<std::pair<int, int>, Eigen::VectorXd> goal;
  for (std::size_t i = 0; i < all.steps.size(); ++i) goal[{all.episodes[i], all.steps[i]}] = all.goals.row(i).transpose();
  EXPECT_EQ(goal.size(), static_cast<std::size_t>(episodes * length)) << "every stored step was drawn";
  std::vector<PursuedGoals> out(episodes);
  for (int e = 0; e < episodes; ++e) {
    PursuedGoals& p = out[e];
    p.goals.push_back(goal[{e, 0}]);
    for (int t = every; t < length; t += every) {
      ++p.resampling_points;
      if (goal[{e, t}] != goal[{e, t - 1}]) {
        ++p.switches;
        p.goals.push_back(goal[{e, t}]);
      }
    }
  }
  return out;
}

// The curriculum's metrics against what they count, recounted from the goals the episodes stored
// (each 100-step row: two 50-step episodes, one per env): the switches per resampling point, the
// mean distance of the goals pursued from the start. With the uniform score (random-r) every
// resampling point switches, every score is 1, and FetchReach's goals are the start +
// U([-0.15, 0.15]^3), whose mean distance is 0.15 x 0.9603 (E|U([-1, 1]^3)|).
TEST(ContinuousGoalSampling, MetricsReportTheCurriculum) {
  const tasks::Vector start = tasks::make_env("FetchReach-v1")->reset(0).achieved_goal;  // the same every reset
  for (const std::string method : {"random-r", "vdiff-r"}) {
    SCOPED_TRACE(method);
    const std::string dir = fresh_dir("metrics_" + method);
    learner::Trainer trainer(small_run(method, 200), dir, selector_factory());
    trainer.run();
    ASSERT_EQ(trainer.rows().size(), 2u);
    ASSERT_EQ(trainer.buffer().episodes(), 4);
    const std::vector<PursuedGoals> episodes = pursued_goals(trainer, 50, 10);
    int all_switches = 0;
    for (int k = 0; k < 2; ++k) {
      const learner::EvalRow& row = trainer.rows()[k];
      int points = 0, switches = 0;
      double distance = 0;
      std::size_t goals = 0;
      for (int e = 2 * k; e < 2 * k + 2; ++e) {
        points += episodes[e].resampling_points;
        switches += episodes[e].switches;
        for (const Eigen::VectorXd& g : episodes[e].goals) distance += (g - start).norm();
        goals += episodes[e].goals.size();
      }
      all_switches += switches;
      EXPECT_EQ(points, 8);
      EXPECT_DOUBLE_EQ(row.switch_fraction, switches / 8.0) << "row " << k;
      EXPECT_NEAR(row.goal_distance_from_start, distance / goals, 1e-12) << "row " << k;
      EXPECT_GT(row.goal_selection_seconds, 0.0);
      if (method == "random-r") {
        EXPECT_EQ(row.goal_score, 1.0);
        EXPECT_EQ(row.candidate_score, 1.0);
        EXPECT_NEAR(row.goal_distance_from_start, 0.15 * 0.9603, 0.04);  // 10 goals: sd 0.013
      } else if (k == 1) {  // in the first row the ensemble has not been trained yet: all agree
        EXPECT_GT(row.candidate_score, 0.0) << "the ensemble's members disagree";
      }
    }
    if (method == "random-r") EXPECT_EQ(all_switches, 16);
    else EXPECT_LT(all_switches, 16) << "the selective rule kept some goals";
    std::ifstream config(fs::path(dir) / "config.json");
    const nlohmann::json j = nlohmann::json::parse(config);
    EXPECT_EQ(j["curriculum"]["method"], method);
    EXPECT_EQ(j["curriculum"]["resample_every"], 10);
  }
}

// Resume restores the curriculum's own state (VDS's ensemble, VDIFF's lag) with the agent's.
class CurriculumResume : public ::testing::TestWithParam<std::string> {};

TEST_P(CurriculumResume, ContinuesExactly) {
  const std::string whole = fresh_dir(GetParam() + "_whole"), part = fresh_dir(GetParam() + "_part");
  learner::Trainer(small_run(GetParam(), 300), whole, selector_factory()).run();
  learner::Trainer(small_run(GetParam(), 200), part, selector_factory()).run();
  auto resumed = learner::Trainer::resume(part, 300, selector_factory());
  resumed->run();
  auto read = [](const std::string& dir) {
    std::ifstream in(fs::path(dir) / "policy.bin", std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  EXPECT_EQ(read(whole), read(part));
}

INSTANTIATE_TEST_SUITE_P(Methods, CurriculumResume, ::testing::Values("vds-r", "vdiff-r"),
                         [](const auto& info) { return info.param == "vds-r" ? std::string("vds_r") : std::string("vdiff_r"); });

// data/vdiff-r-v2 is a vdiff-r run of version-2 checkpoints, written by the code in which the agent
// kept VDIFF's lagged critics (236fc8d, with the Bullet backend's armature on the joints' diagonal,
// implicit damping, Fetch's 20 solver iterations and its weld target from down's side of the
// gripper's quaternion applied to it, so that its physics is this
// build's; its default -march=native build: goalbench train --task FetchReach-v1 --steps 200 --seed 4
// --batch-size 32 --eval-every 100 --eval-episodes 2 --hidden 16 16 --buffer 1000 --method vdiff-r
// --resample-every 10 --candidates 50 --fit-rate 2 --alp-after 2; F = 2 synced the lag in the last
// cycle). It resumes with those critics handed to VDIFF and continues as a run of this build does,
// to float rounding: the runs' goal columns agree to ~1e-6 relative, where a lag not handed over
// would leave VDIFF's scores far off. (Not to the bit even in the writer's -march=native build: its
// fused multiply-adds follow the compiler's inlining, which any change to a file can move.)
TEST(CurriculumResume, AVersion2CheckpointHandsTheAgentsLaggedCriticsToVdiff) {
  const std::string old = fresh_dir("v2"), fresh = fresh_dir("v2_fresh");
  fs::copy(fs::path(GOALBENCH_TEST_DATA_DIR) / "vdiff-r-v2", old, fs::copy_options::recursive);
  learner::TrainOptions o = learner::read_run_config(old);
  ASSERT_EQ(o.curriculum.at("method"), "vdiff-r");
  o.steps = 300;
  learner::Trainer(o, fresh, selector_factory()).run();
  learner::Trainer::resume(old, 300, selector_factory())->run();
  // The goal columns (goal_score, switch_fraction, candidate_score), which read the lag.
  auto goal_columns = [](const fs::path& metrics) {
    std::ifstream in(metrics);
    std::vector<std::string> rows;
    std::string line;
    while (std::getline(in, line)) {
      std::vector<std::string> cells;
      std::stringstream s(line);
      std::string cell;
      while (std::getline(s, cell, ',')) cells.push_back(cell);
      if (cells.size() >= 15) rows.push_back(cells[12] + "," + cells[13] + "," + cells[14]);
    }
    return rows;
  };
  const auto rows = goal_columns(fs::path(old) / "metrics.csv");
  const auto fresh_rows = goal_columns(fs::path(fresh) / "metrics.csv");
  ASSERT_EQ(rows.size(), 4u);
  ASSERT_EQ(fresh_rows.size(), 4u);
  for (std::size_t r = 1; r < rows.size(); ++r) {
    std::stringstream a(rows[r]), b(fresh_rows[r]);
    std::string x, y;
    while (std::getline(a, x, ',') && std::getline(b, y, ','))
      EXPECT_NEAR(std::stod(y), std::stod(x), 1e-4 * std::abs(std::stod(x))) << "row " << r << ": " << fresh_rows[r] << " vs " << rows[r];
  }
}

TEST(Options, BadValuesAreNamed) {
  CurriculumOptions o;
  EXPECT_THROW(
      try { curriculum_option_table().set(o, "method", "goalgan"); } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("goalgan"), std::string::npos);
        throw;
      },
      std::invalid_argument);
  o.method = Method::VdiffR;
  o.resample_every = 60;
  EXPECT_THROW(validate(o, 50), std::invalid_argument);
  EXPECT_EQ(curriculum_options_from_json(to_json(o)).resample_every, 60);
}

TEST(Options, MethodsAreNamedOnceAndQueried) {
  EXPECT_EQ(learner::enum_name_list<Method>(),
            (std::vector<std::string>{"random", "random-r", "vds", "vds-r", "vdiff", "vdiff-r"}));
  EXPECT_EQ(goal_score_of(Method::RandomR), GoalScore::Uniform);
  EXPECT_EQ(goal_score_of(Method::Vds), GoalScore::ValueDisagreement);
  EXPECT_EQ(goal_score_of(Method::VdiffR), GoalScore::LearningProgress);
  EXPECT_TRUE(resamples(Method::VdsR));
  EXPECT_FALSE(resamples(Method::Vdiff));
  CurriculumOptions o;
  o.lp_values = LpValues::Online;
  EXPECT_EQ(to_json(o)["lp_values"], "online");
  EXPECT_EQ(curriculum_options_from_json(to_json(o)).lp_values, LpValues::Online);
  o.ensemble_batch = 0;  // no flag: the complaint goes by the option's name
  try {
    validate(o, 50);
    FAIL() << "an empty ensemble batch was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "ensemble_batch must be positive");
  }
}

}  // namespace
}  // namespace goalbench::curriculum
