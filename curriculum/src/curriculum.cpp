#include "goalbench/curriculum/curriculum.hpp"

#include "goalbench/learner/serialize.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace goalbench::curriculum {
namespace {

using learner::RowMatrix;

// The state `at` repeated once per goal, as rows.
RowMatrix repeat_observation(const tasks::Observation& at, Eigen::Index n) {
  return at.observation.transpose().replicate(n, 1);
}

learner::OptionTable<CurriculumOptions> make_curriculum_option_table() {
  using O = CurriculumOptions;
  learner::OptionTable<O> t;
  t.add("method",
        "Goal curriculum: random (one uniform goal per episode; default), random-r (a new uniform goal every "
        "R steps; the paper's HER-R with --her), vds, vds-r, vdiff, vdiff-r (-r: continuous goal sampling with "
        "selective resampling)",
        &O::method);
  // 0 stands for the default; validate() also checks it against the episode length.
  t.add("resample_every", "R: steps between resampling points (default 0.2 x episode length)", &O::resample_every)
      .range(0, 1 << 20);
  t.add("candidates", "Goals scored per choice (default 1000)", &O::candidates).range(1, 1 << 20);
  t.add("fit_rate", "VDIFF: the lagged critics re-sync every F training episodes (default 10)", &O::fit_rate)
      .range(1, 1 << 30);
  t.add("alp_after", "VDIFF: max(LP, 0) for the first M episodes, then |LP| (default 500)", &O::alp_after)
      .range(0, 1 << 30);
  t.add("lp_values", "VDIFF: LP from the target critics (default) or the online ones (ablation)", &O::lp_values);
  t.add("ensemble", "VDS: Q-functions in the ensemble (default 3)", &O::ensemble).range(2, 64);
  t.add("ensemble_batch", "VDS: transitions per member and update", &O::ensemble_batch).json_only().at_least(1);
  t.add("ensemble_updates_per_update", "VDS: ensemble updates per SAC update", &O::ensemble_updates_per_update)
      .json_only()
      .at_least(0);
  return t;
}

}  // namespace

GoalScore goal_score_of(Method m) {
  switch (m) {
    case Method::Random:
    case Method::RandomR: return GoalScore::Uniform;
    case Method::Vds:
    case Method::VdsR: return GoalScore::ValueDisagreement;
    case Method::Vdiff:
    case Method::VdiffR: return GoalScore::LearningProgress;
  }
  throw std::invalid_argument("an unknown curriculum method");
}

bool resamples(Method m) { return m == Method::RandomR || m == Method::VdsR || m == Method::VdiffR; }

const learner::OptionTable<CurriculumOptions>& curriculum_option_table() {
  static const learner::OptionTable<CurriculumOptions> table = make_curriculum_option_table();
  return table;
}

void validate(const CurriculumOptions& o, int max_episode_steps) {
  curriculum_option_table().validate(o);
  if (o.resample_every > max_episode_steps)
    throw std::invalid_argument("--resample-every " + std::to_string(o.resample_every) + " is outside 1.." +
                                std::to_string(max_episode_steps) + " (0: 0.2 x the episode length)");
}

nlohmann::json to_json(const CurriculumOptions& o) { return curriculum_option_table().to_json(o); }

CurriculumOptions curriculum_options_from_json(const nlohmann::json& j) {
  CurriculumOptions o;
  curriculum_option_table().read_json(o, j, "curriculum");
  return o;
}

int sample_proportional(const Eigen::VectorXd& scores, std::mt19937_64& rng) {
  const auto n = static_cast<int>(scores.size());
  if (n == 0) throw std::invalid_argument("sampling a goal from no candidates");
  double total = 0;
  bool usable = true;
  for (int i = 0; i < n; ++i) {
    usable &= std::isfinite(scores[i]) && scores[i] >= 0;
    total += scores[i];
  }
  if (!usable || !(total > 0) || !std::isfinite(total)) return std::uniform_int_distribution<int>(0, n - 1)(rng);
  double u = std::uniform_real_distribution<double>(0.0, total)(rng);
  for (int i = 0; i < n; ++i) {
    u -= scores[i];
    if (u < 0) return i;
  }
  // u landed on the total through rounding: the last candidate with a score.
  for (int i = n - 1; i >= 0; --i)
    if (scores[i] > 0) return i;
  return n - 1;
}

double expected_score(const Eigen::VectorXd& scores) {
  const double total = scores.sum();
  return total > 0 ? scores.squaredNorm() / total : 0.0;
}

bool should_switch(const Eigen::VectorXd& candidate_scores, double current_score) {
  return expected_score(candidate_scores) > current_score;
}

// ---- VDIFF ----

LearningProgressScorer::LearningProgressScorer(const learner::CriticView& critics, int fit_rate, int alp_after,
                                               learner::ValueSource values)
    : critics_(critics), fit_rate_(fit_rate), alp_after_(alp_after), values_(values), lagged_(critics.snapshot(values)) {
  absolute_ = alp_after_ == 0;
}

Eigen::VectorXd LearningProgressScorer::learning_progress(const tasks::Observation& at, const RowMatrix& goals) const {
  const auto [now, before] = critics_.values(repeat_observation(at, goals.rows()), goals, values_, lagged_);
  return (now - before).cast<double>();
}

Eigen::VectorXd LearningProgressScorer::score(const tasks::Observation& at, const RowMatrix& goals) const {
  const Eigen::VectorXd lp = learning_progress(at, goals);
  return absolute_ ? Eigen::VectorXd(lp.cwiseAbs()) : Eigen::VectorXd(lp.cwiseMax(0.0));
}

void LearningProgressScorer::episodes_finished(std::int64_t total) {
  // Re-sync at the first cycle boundary at or past every F episodes.
  if (total - last_sync_episode_ >= fit_rate_) {
    lagged_ = critics_.snapshot(values_);
    last_sync_episode_ = total - (total - last_sync_episode_) % fit_rate_;
    ++syncs_;
  }
  absolute_ = total >= alp_after_;
}

void LearningProgressScorer::save(learner::ByteWriter& out) const {
  out.put<std::int64_t>(last_sync_episode_);
  out.put<std::int64_t>(syncs_);
  out.put<std::uint8_t>(absolute_ ? 1 : 0);
  lagged_.save(out);
}

void LearningProgressScorer::load_counters(learner::ByteReader& in) {
  last_sync_episode_ = in.get<std::int64_t>();
  syncs_ = in.get<std::int64_t>();
  absolute_ = in.get<std::uint8_t>() != 0;
}

void LearningProgressScorer::load(learner::ByteReader& in) {
  load_counters(in);
  lagged_.load(in);
}

void LearningProgressScorer::load_version_2(learner::ByteReader& in, learner::CriticSnapshot lagged) {
  load_counters(in);
  lagged_ = std::move(lagged);
}

// ---- VDS ----

ValueEnsemble::ValueEnsemble(const learner::CriticView& critics, int members, int batch_size, double updates_per_update,
                             std::uint64_t seed)
    : critics_(critics), batch_size_(batch_size), updates_per_update_(updates_per_update) {
  std::mt19937_64 rng(seed);
  for (int k = 0; k < members; ++k) members_.push_back(critics.make_critic(rng));  // each its own initialisation
}

Eigen::MatrixXd ValueEnsemble::member_values(const tasks::Observation& at, const RowMatrix& goals) const {
  const float low = static_cast<float>(-1.0 / (1.0 - critics_.gamma()));
  return critics_.critic_values(repeat_observation(at, goals.rows()), goals, members_)
      .cwiseMax(low)
      .cwiseMin(0.0f)
      .cast<double>();
}

Eigen::VectorXd ValueEnsemble::score(const tasks::Observation& at, const RowMatrix& goals) const {
  const Eigen::MatrixXd v = member_values(at, goals);
  const Eigen::RowVectorXd mean = v.colwise().mean();
  // Population standard deviation over the members.
  return ((v.rowwise() - mean).array().square().colwise().sum() / static_cast<double>(v.rows())).sqrt().transpose();
}

void ValueEnsemble::after_updates(const learner::ReplayBuffer& buffer, std::int64_t updates, std::mt19937_64& rng,
                                  const tasks::GoalSpace& goal_space, bool terminate_on_success) {
  updates_due_ += updates_per_update_ * static_cast<double>(updates);
  const auto n = static_cast<std::int64_t>(std::floor(updates_due_));
  updates_due_ -= static_cast<double>(n);
  if (n == 0) return;
  for (std::int64_t u = 0; u < n; ++u)
    for (learner::OwnedCritic& member : members_) {
      // Without HER relabelling: the goals the episodes pursued (VDS's ve_replay_strategy = none).
      buffer.sample(batch_size_, 0.0, rng, goal_space, terminate_on_success, batch_);
      critics_.td_step(member, batch_);
    }
  for (learner::OwnedCritic& member : members_) critics_.update_target(member);
}

void ValueEnsemble::save(learner::ByteWriter& out) const {
  out.put<std::uint32_t>(static_cast<std::uint32_t>(members_.size()));
  out.put<double>(updates_due_);
  for (const learner::OwnedCritic& member : members_) member.save(out);
}

void ValueEnsemble::load(learner::ByteReader& in) {
  if (in.get<std::uint32_t>() != members_.size()) in.fail("a value ensemble of another size");
  updates_due_ = in.get<double>();
  for (learner::OwnedCritic& member : members_) member.load(in);
}

// ---- Resampling rules ----

CurriculumSelector::CurriculumSelector(std::unique_ptr<GoalScorer> scorer, Rule rule, int resample_every, int candidates)
    : scorer_(std::move(scorer)), rule_(rule), resample_every_(resample_every), candidates_(candidates) {
  if (rule != Rule::Never && resample_every < 1) throw std::invalid_argument("resampling needs R >= 1");
}

learner::GoalDecision CurriculumSelector::choose(const tasks::Env& env, const tasks::Observation& at, int t,
                                                 std::mt19937_64& rng) const {
  learner::GoalDecision d;
  if (t > 0 && (rule_ == Rule::Never || t % resample_every_ != 0)) return d;
  d.resample_step = t > 0;
  if (!scorer_) {  // uniform: f = 1 everywhere, one draw is a draw from p
    d.goal = env.sample_goal(rng);
    d.chosen_score = d.mean_candidate_score = 1.0;
    return d;
  }
  RowMatrix goals(candidates_ + 1, env.spec().goal_dim);
  for (int i = 0; i < candidates_; ++i) goals.row(i) = env.sample_goal(rng).transpose();
  goals.row(candidates_) = at.desired_goal.transpose();  // scored in the same pass, for the selective rule
  const Eigen::VectorXd all = scorer_->score(at, goals);
  const Eigen::VectorXd scores = all.head(candidates_);
  d.mean_candidate_score = scores.mean();
  if (d.resample_step && rule_ == Rule::Selective && !should_switch(scores, all[candidates_])) return d;
  const int chosen = sample_proportional(scores, rng);
  d.goal = goals.row(chosen).transpose();
  d.chosen_score = scores[chosen];
  return d;
}

void CurriculumSelector::after_updates(const learner::ReplayBuffer& buffer, std::int64_t updates, std::mt19937_64& rng,
                                       const tasks::GoalSpace& goal_space, bool terminate_on_success) {
  if (scorer_) scorer_->after_updates(buffer, updates, rng, goal_space, terminate_on_success);
}

void CurriculumSelector::episodes_finished(std::int64_t total) {
  if (scorer_) scorer_->episodes_finished(total);
}

void CurriculumSelector::save(learner::ByteWriter& out) const {
  if (scorer_) scorer_->save(out);
}

void CurriculumSelector::load(learner::ByteReader& in) {
  if (scorer_) scorer_->load(in);
}

void CurriculumSelector::load_version_2(learner::ByteReader& in, learner::CriticSnapshot lagged) {
  if (scorer_) scorer_->load_version_2(in, std::move(lagged));
}

std::unique_ptr<CurriculumSelector> make_selector(const CurriculumOptions& o, const learner::CriticView& critics,
                                                  const tasks::TaskSpec& spec, std::uint64_t seed) {
  validate(o, spec.max_episode_steps);
  const bool resampling = resamples(o.method);
  const int R = o.resample_every > 0 ? o.resample_every
                                     : std::max(1, static_cast<int>(std::lround(0.2 * spec.max_episode_steps)));
  std::unique_ptr<GoalScorer> scorer;
  if (goal_score_of(o.method) == GoalScore::LearningProgress)
    scorer = std::make_unique<LearningProgressScorer>(
        critics, o.fit_rate, o.alp_after,
        o.lp_values == LpValues::Online ? learner::ValueSource::Online : learner::ValueSource::Target);
  else if (goal_score_of(o.method) == GoalScore::ValueDisagreement)
    scorer = std::make_unique<ValueEnsemble>(critics, o.ensemble, o.ensemble_batch, o.ensemble_updates_per_update, seed);
  using Rule = CurriculumSelector::Rule;
  const Rule rule = !resampling ? Rule::Never : (scorer ? Rule::Selective : Rule::Always);
  return std::make_unique<CurriculumSelector>(std::move(scorer), rule, R, o.candidates);
}

learner::GoalSelectorFactory selector_factory() {
  return [](const nlohmann::json& options, std::uint64_t run_seed, const learner::CriticView& critics,
            const tasks::TaskSpec& spec) -> std::unique_ptr<learner::GoalSelector> {
    if (options.is_null()) return nullptr;
    // The ensemble's initialisation gets its own stream of the run's seed.
    return make_selector(curriculum_options_from_json(options), critics, spec, run_seed ^ 0x5653445f454e534bull);
  };
}

}  // namespace goalbench::curriculum
