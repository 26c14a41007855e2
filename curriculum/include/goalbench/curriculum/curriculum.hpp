// Goal curricula: uniform goals, VDS (value disagreement) and VDIFF (learning progress), each with
// one goal per episode or continuous goal sampling (a new goal every R steps, always or selectively).
// ../shared/design/method.md states the method; the paper's equation numbers are cited below.
#pragma once

#include "goalbench/learner/critic_view.hpp"
#include "goalbench/learner/goal_selector.hpp"
#include "goalbench/learner/options.hpp"
#include "goalbench/tasks/env.hpp"

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <memory>
#include <random>
#include <string>
#include <vector>

namespace goalbench::curriculum {

// The methods: what a goal is scored by (uniform: every goal alike; VDS; VDIFF), with one goal per
// episode or (-r) continuous goal sampling.
enum class Method { Random, RandomR, Vds, VdsR, Vdiff, VdiffR };
inline constexpr learner::EnumName<Method> kMethodNames[] = {{Method::Random, "random"}, {Method::RandomR, "random-r"},
                                                             {Method::Vds, "vds"},       {Method::VdsR, "vds-r"},
                                                             {Method::Vdiff, "vdiff"},   {Method::VdiffR, "vdiff-r"}};
constexpr std::span<const learner::EnumName<Method>> enum_names(Method) { return kMethodNames; }

enum class GoalScore { Uniform, ValueDisagreement, LearningProgress };
GoalScore goal_score_of(Method method);
// A new goal every R steps of an episode (the -r methods; selectively where goals are scored).
bool resamples(Method method);

// The critics VDIFF's learning progress is read from.
enum class LpValues { Target, Online };
inline constexpr learner::EnumName<LpValues> kLpValuesNames[] = {{LpValues::Target, "target"},
                                                                 {LpValues::Online, "online"}};
constexpr std::span<const learner::EnumName<LpValues>> enum_names(LpValues) { return kLpValuesNames; }

// curriculum_option_table() declares each option (its range, flag and help); the defaults are the
// initialisers here.
struct CurriculumOptions {
  Method method = Method::Random;
  int resample_every = 0;    // R in steps; 0: 0.2 x the episode length (the paper's default)
  int candidates = 1000;     // N goals scored per choice
  int fit_rate = 10;         // F: VDIFF's lagged critics re-sync every F training episodes
  int alp_after = 500;       // M: VDIFF scores max(LP, 0) for the first M episodes, then |LP|
  LpValues lp_values = LpValues::Target;  // the critics LP is read from (paper 4.6)
  int ensemble = 3;          // K: VDS's Q-functions
  int ensemble_batch = 256;  // transitions per member and update
  double ensemble_updates_per_update = 1.0;  // ensemble updates per SAC update
};

const learner::OptionTable<CurriculumOptions>& curriculum_option_table();
// Throws std::invalid_argument naming the option for an out-of-range value (resample_every also
// against the episode length).
void validate(const CurriculumOptions& options, int max_episode_steps);
nlohmann::json to_json(const CurriculumOptions& options);
// Throws std::runtime_error naming the field for a missing or mistyped one.
CurriculumOptions curriculum_options_from_json(const nlohmann::json& json);

// Eq. 6: index i with probability f_i / sum f. Uniform over the candidates when every score is zero
// or any is negative or not finite.
int sample_proportional(const Eigen::VectorXd& scores, std::mt19937_64& rng);
// Eqs. 4-5: the expected score of a fresh draw, E = sum p_i f_i = sum f_i^2 / sum f_i (0 when sum f is 0).
double expected_score(const Eigen::VectorXd& scores);
// Selective resampling switches to a fresh goal only when E > f(s_t, g_current).
bool should_switch(const Eigen::VectorXd& candidate_scores, double current_score);

// f(s, g) for a batch of goals at one state.
class GoalScorer {
 public:
  virtual ~GoalScorer() = default;
  virtual Eigen::VectorXd score(const tasks::Observation& at, const learner::RowMatrix& goals) const = 0;
  virtual void after_updates(const learner::ReplayBuffer&, std::int64_t, std::mt19937_64&, const tasks::GoalSpace&, bool) {}
  virtual void episodes_finished(std::int64_t) {}
  virtual void save(learner::ByteWriter&) const {}
  virtual void load(learner::ByteReader&) {}
  // As learner::GoalSelector::load_version_2.
  virtual void load_version_2(learner::ByteReader& in, learner::CriticSnapshot) { load(in); }
};

// VDIFF: LP(s, g) = V_T(s, g) - V_T'(s, g) from the agent's target critics and a lagged copy of
// them that the scorer keeps (or the online critics and theirs), max(LP, 0) for the first M episodes
// and |LP| after (eqs. 2, 7).
class LearningProgressScorer final : public GoalScorer {
 public:
  LearningProgressScorer(const learner::CriticView& critics, int fit_rate, int alp_after, learner::ValueSource values);
  Eigen::VectorXd score(const tasks::Observation& at, const learner::RowMatrix& goals) const override;
  // The raw LP, before clipping or the absolute value.
  Eigen::VectorXd learning_progress(const tasks::Observation& at, const learner::RowMatrix& goals) const;
  void episodes_finished(std::int64_t total) override;
  bool absolute() const { return absolute_; }
  std::int64_t syncs() const { return syncs_; }
  void save(learner::ByteWriter& out) const override;
  void load(learner::ByteReader& in) override;
  // The counters, and the lagged critics the agent kept then.
  void load_version_2(learner::ByteReader& in, learner::CriticSnapshot lagged) override;

 private:
  void load_counters(learner::ByteReader& in);
  const learner::CriticView& critics_;
  int fit_rate_, alp_after_;
  learner::ValueSource values_;
  learner::CriticSnapshot lagged_;  // the critics as they were at the last sync
  std::int64_t last_sync_episode_ = 0, syncs_ = 0;
  bool absolute_ = false;
};

// VDS: an ensemble of K Q-functions, each with its own initialisation, target network and
// normalisers, trained by the agent's TD step on the replay buffer without HER relabelling
// (bootstrapping with its current mean action). f = the population standard deviation of the
// members' Q(s, pi(s, g), g), each clipped to [-1 / (1 - gamma), 0].
class ValueEnsemble final : public GoalScorer {
 public:
  ValueEnsemble(const learner::CriticView& critics, int members, int batch_size, double updates_per_update,
                std::uint64_t seed);
  Eigen::VectorXd score(const tasks::Observation& at, const learner::RowMatrix& goals) const override;
  // Each member's clipped Q at (s, pi(s, g), g): members x goals.
  Eigen::MatrixXd member_values(const tasks::Observation& at, const learner::RowMatrix& goals) const;
  void after_updates(const learner::ReplayBuffer& buffer, std::int64_t updates, std::mt19937_64& rng,
                     const tasks::GoalSpace& goal_space, bool terminate_on_success) override;
  void save(learner::ByteWriter& out) const override;
  void load(learner::ByteReader& in) override;
  // The members, for tests that set their networks by hand.
  std::vector<learner::OwnedCritic>& members() { return members_; }

 private:
  const learner::CriticView& critics_;
  int batch_size_;
  double updates_per_update_, updates_due_ = 0;
  std::vector<learner::OwnedCritic> members_;
  learner::TransitionBatch batch_;
};

// A scorer with a resampling rule: the goal selector the trainer consults.
class CurriculumSelector final : public learner::GoalSelector {
 public:
  enum class Rule { Never, Always, Selective };
  // scorer null: uniform (f = 1). resample_every: R (ignored for Never).
  CurriculumSelector(std::unique_ptr<GoalScorer> scorer, Rule rule, int resample_every, int candidates);
  learner::GoalDecision choose(const tasks::Env& env, const tasks::Observation& at, int t,
                               std::mt19937_64& rng) const override;
  void after_updates(const learner::ReplayBuffer& buffer, std::int64_t updates, std::mt19937_64& rng,
                     const tasks::GoalSpace& goal_space, bool terminate_on_success) override;
  void episodes_finished(std::int64_t total) override;
  void save(learner::ByteWriter& out) const override;
  void load(learner::ByteReader& in) override;
  void load_version_2(learner::ByteReader& in, learner::CriticSnapshot lagged) override;
  GoalScorer* scorer() { return scorer_.get(); }

 private:
  std::unique_ptr<GoalScorer> scorer_;
  Rule rule_;
  int resample_every_, candidates_;
};

// The selector of a method for a run (the trainer's GoalSelectorFactory calls this).
std::unique_ptr<CurriculumSelector> make_selector(const CurriculumOptions& options, const learner::CriticView& critics,
                                                  const tasks::TaskSpec& spec, std::uint64_t seed);
// A factory for learner::Trainer that reads the options to_json writes (null: none).
learner::GoalSelectorFactory selector_factory();

}  // namespace goalbench::curriculum
