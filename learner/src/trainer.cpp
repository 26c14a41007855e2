// The training loop, in cycles as the HER baselines run it: every environment plays one episode
// (in parallel threads), the episodes go into the replay buffer and the normalisers, then
// updates_per_step x (steps collected) gradient updates, then one Polyak step of the targets (or
// one every target_update_every updates).
// Evaluations fall on cycle boundaries, each followed by a checkpoint.
#include "goalbench/learner/trainer.hpp"

#include "goalbench/io/atomic_file.hpp"
#include "goalbench/io/file_lock.hpp"
#include "goalbench/learner/serialize.hpp"
#include "goalbench/tasks/episode.hpp"
#include "goalbench/tasks/registry.hpp"

#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <thread>

namespace goalbench::learner {
namespace fs = std::filesystem;
namespace {

constexpr char kCheckpointMagic[9] = "GBCKPT01";
constexpr char kPolicyMagic[9] = "GBPOLICY";
// 2: the buffer records goal switches. 3: VDIFF's lagged critics move from the agent's part to the
// goal selector's (version 2 still loads).
constexpr std::uint32_t kCheckpointVersion = 3;

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}
// Independent streams per (run seed, purpose, index), whatever the thread that uses them.
std::uint64_t derive_seed(std::uint64_t seed, std::uint64_t purpose, std::uint64_t index) {
  return splitmix64(splitmix64(splitmix64(seed) ^ purpose) ^ index);
}
constexpr std::uint64_t kResetStream = 1, kNoiseStream = 2, kAgentStream = 3, kSampleStream = 4, kGoalStream = 5;

SacDimensions dimensions_of(const tasks::TaskSpec& spec) { return {spec.observation_dim, spec.goal_dim, spec.action_dim}; }

struct EpisodeOutcome {
  Episode episode;
  double ret = 0;
  bool success = false;
  GoalStatistics goals;
};

// Applies a selector's decision and counts it.
void apply_decision(tasks::Env& env, const GoalDecision& d, const tasks::Vector& start, GoalStatistics& stats) {
  if (d.resample_step) ++stats.resample_steps;
  if (std::isfinite(d.mean_candidate_score)) {
    stats.candidate_score += d.mean_candidate_score;
    ++stats.scored;
  }
  if (!d.goal) return;
  if (d.resample_step) ++stats.switches;
  if (std::isfinite(d.chosen_score)) {
    stats.chosen_score += d.chosen_score;
    ++stats.chosen;
  }
  env.set_goal(*d.goal);
  stats.distance += (*d.goal - start).norm();
  ++stats.goals;
}

// The agent's sampled action (its mean when `deterministic`), or with probability
// random_action_prob a uniform random one (the HER baselines' random_eps), from its own stream.
class ExplorationPolicy final : public tasks::Policy {
 public:
  ExplorationPolicy(const Sac& agent, std::uint64_t noise_seed, bool deterministic, double random_action_prob)
      : agent_(agent), noise_(noise_seed), deterministic_(deterministic), random_action_prob_(random_action_prob) {}
  tasks::Vector act(const tasks::Observation& obs) override {
    const Eigen::MatrixXf& a =
        agent_.act(obs.observation.transpose(), obs.desired_goal.transpose(), deterministic_, noise_, scratch_);
    tasks::Vector action = a.col(0).cast<double>();
    if (random_action_prob_ > 0 && std::uniform_real_distribution<double>(0, 1)(noise_) < random_action_prob_)
      for (Eigen::Index i = 0; i < action.size(); ++i) action[i] = std::uniform_real_distribution<double>(-1, 1)(noise_);
    return action;
  }

 private:
  const Sac& agent_;
  std::mt19937_64 noise_;
  Sac::ActingScratch scratch_;
  bool deterministic_;
  double random_action_prob_;
};

// Records a training episode for the replay buffer (the goal in force at each step) and, with a
// selector, lets it choose the goals from the reset state and from each state reached.
class EpisodeRecorder final : public tasks::EpisodeObserver {
 public:
  EpisodeRecorder(const tasks::TaskSpec& spec, const GoalSelector* selector, std::uint64_t goal_seed, bool count_goal,
                  EpisodeOutcome& out)
      : selector_(selector), goal_rng_(goal_seed), count_goal_(count_goal), out_(out) {
    Episode& e = out_.episode;
    const int T = spec.max_episode_steps;
    e.observations.resize(T + 1, spec.observation_dim);
    e.achieved_goals.resize(T + 1, spec.goal_dim);
    e.goals.resize(T, spec.goal_dim);
    e.actions.resize(T, spec.action_dim);
  }
  void episode_started(const tasks::Env& env, const tasks::Observation& obs) override {
    start_ = obs.achieved_goal;
    out_.episode.observations.row(0) = obs.observation.transpose();
    out_.episode.achieved_goals.row(0) = obs.achieved_goal.transpose();
    if (!selector_ && count_goal_) {
      out_.goals.distance += (env.desired_goal() - start_).norm();
      ++out_.goals.goals;
    }
  }
  bool choose_goal(tasks::Env& env, int t, const tasks::Observation& obs) override {
    if (!selector_) return false;
    const auto began = std::chrono::steady_clock::now();
    const GoalDecision d = selector_->choose(env, obs, t, goal_rng_);
    out_.goals.seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count();
    apply_decision(env, d, start_, out_.goals);
    return d.goal.has_value();
  }
  void before_step(const tasks::Env& env, int t, const tasks::Observation&, const tasks::Vector& action) override {
    out_.episode.goals.row(t) = env.desired_goal().transpose();
    out_.episode.actions.row(t) = action.transpose();
  }
  void after_step(const tasks::Env&, int t, const tasks::Vector&, const tasks::StepResult& r) override {
    out_.episode.observations.row(t + 1) = r.observation.observation.transpose();
    out_.episode.achieved_goals.row(t + 1) = r.observation.achieved_goal.transpose();
  }
  void episode_ended(const tasks::Env&, const tasks::EpisodeResult& result) override {
    Episode& e = out_.episode;
    const int L = result.length;
    e.observations.conservativeResize(L + 1, Eigen::NoChange);
    e.achieved_goals.conservativeResize(L + 1, Eigen::NoChange);
    e.goals.conservativeResize(L, Eigen::NoChange);
    e.actions.conservativeResize(L, Eigen::NoChange);
    out_.ret = result.ret;
    out_.success = result.success;
  }

 private:
  const GoalSelector* selector_;
  std::mt19937_64 goal_rng_;
  bool count_goal_;
  EpisodeOutcome& out_;
  tasks::Vector start_;
};

// A training episode: exploration, goals from the selector (if any), recorded for the buffer.
EpisodeOutcome play_training_episode(tasks::Env& env, const Sac& agent, std::uint64_t reset_seed, std::uint64_t noise_seed,
                                     const GoalSelector* selector, std::uint64_t goal_seed, double random_action_prob) {
  EpisodeOutcome r;
  ExplorationPolicy policy(agent, noise_seed, false, random_action_prob);
  EpisodeRecorder recorder(env.spec(), selector, goal_seed, true, r);
  tasks::run_episode(env, policy, reset_seed, &recorder, env.spec().max_episode_steps);
  return r;
}

// Runs f(i) for i in [0, n) on `threads` threads, each taking a fixed stride of indices.
template <typename F>
void parallel_for(int n, int threads, F&& f) {
  threads = std::max(1, std::min(threads, n));
  if (threads == 1) {
    for (int i = 0; i < n; ++i) f(i);
    return;
  }
  std::vector<std::exception_ptr> errors(threads);
  std::vector<std::thread> pool;
  for (int w = 0; w < threads; ++w)
    pool.emplace_back([&, w] {
      try {
        for (int i = w; i < n; i += threads) f(i);
      } catch (...) {
        errors[w] = std::current_exception();
      }
    });
  for (auto& th : pool) th.join();
  for (auto& e : errors)
    if (e) std::rethrow_exception(e);
}

std::string csv_row(const EvalRow& r) {
  std::ostringstream out;
  out << std::setprecision(10) << r.env_steps << ',' << r.updates << ',' << r.wall_seconds << ',' << r.success_rate << ','
      << r.mean_return << ',' << r.critic_loss << ',' << r.actor_loss << ',' << r.entropy_coef << ',' << r.env_steps_per_s
      << ',' << r.updates_per_s << ',' << r.episodes << ',' << r.train_success_rate << ',' << r.goal_score << ','
      << r.switch_fraction << ',' << r.candidate_score << ',' << r.goal_distance_from_start << ','
      << r.goal_selection_seconds << '\n';
  return out.str();
}

}  // namespace

void GoalStatistics::add(const GoalStatistics& o) {
  chosen_score += o.chosen_score;
  candidate_score += o.candidate_score;
  distance += o.distance;
  seconds += o.seconds;
  chosen += o.chosen;
  scored += o.scored;
  resample_steps += o.resample_steps;
  switches += o.switches;
  goals += o.goals;
}

const char* metrics_header() {
  return "env_steps,updates,wall_seconds,success_rate,mean_return,critic_loss,actor_loss,entropy_coef,env_steps_per_s,"
         "updates_per_s,episodes,train_success_rate,goal_score,switch_fraction,candidate_score,goal_distance_from_start,"
         "goal_selection_seconds\n";
}

TrainOptions read_run_config(const std::string& run_dir) {
  const std::string path = (fs::path(run_dir) / "config.json").string();
  std::ifstream in(path);
  if (!in) throw std::runtime_error("'" + run_dir + "' is not a run directory: cannot read " + path);
  nlohmann::json j;
  try {
    in >> j;
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(path + ": not valid JSON (" + e.what() + ")");
  }
  try {
    return train_options_from_json(j);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
}

std::string format_duration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  const auto s = static_cast<long long>(seconds + 0.5);
  std::ostringstream out;
  out << s / 3600 << ':' << std::setw(2) << std::setfill('0') << (s / 60) % 60 << ':' << std::setw(2) << s % 60;
  return out.str();
}

struct Trainer::Collected {
  std::vector<EpisodeOutcome> outcomes;
};

EnvFactory env_factory(const TrainOptions& options) {
  tasks::EnvOptions env_options;
  env_options.backend = options.backend;
  env_options.terminate_on_success = options.terminate_on_success;
  return [task = options.task, env_options] { return tasks::make_env(task, env_options); };
}

Trainer::Trainer(TrainOptions options, std::string out_dir, const GoalSelectorFactory& selectors, const EnvFactory& make_env)
    : Trainer(std::move(options), std::move(out_dir), selectors, make_env, false) {}

Trainer::Trainer(TrainOptions options, std::string out_dir, const GoalSelectorFactory& selectors, const EnvFactory& make_env,
                 bool resuming)
    : options_(std::move(options)), dir_(std::move(out_dir)) {
  const TrainOptions& o = options_;
  validate(o);
  const EnvFactory make = make_env ? make_env : env_factory(o);
  for (int i = 0; i < o.envs; ++i) {
    envs_.push_back(make());
    if (!envs_.back()) throw std::invalid_argument("the environment factory returned no environment");
    if (envs_.back()->spec().id != o.task)
      throw std::invalid_argument("the environment factory made " + envs_.back()->spec().id + ", but the run's task is " +
                                  o.task);
  }
  spec_ = envs_.front()->spec();
  terminate_on_success_ = envs_.front()->terminate_on_success();
  options_.gamma = o.gamma.value_or(1.0 - 1.0 / spec_.max_episode_steps);
  options_.sac.gamma = *options_.gamma;
  agent_ = std::make_unique<Sac>(dimensions_of(spec_), options_.sac, derive_seed(o.seed, kAgentStream, 0));
  buffer_ = std::make_unique<ReplayBuffer>(
      ReplayBuffer::Dimensions{spec_.observation_dim, spec_.goal_dim, spec_.action_dim, spec_.max_episode_steps},
      std::max<std::int64_t>(o.buffer_capacity, spec_.max_episode_steps));
  buffer_->set_drop_goal_switches(o.drop_goal_switches);
  if (o.replay_priority == ReplayPriority::Energy) {
    if (spec_.goal_dim < 3)
      throw std::invalid_argument("--replay-priority energy needs a goal whose first three coordinates are a position; " +
                                  spec_.id + "'s goal has " + std::to_string(spec_.goal_dim));
    const double dt = spec_.control_dt;
    buffer_->set_episode_priority(
        [dt, clip = o.energy_clip](Eigen::Ref<const RowMatrix> ag) { return trajectory_energy(ag, dt, clip); });
  }
  sample_rng_.seed(derive_seed(o.seed, kSampleStream, 0));
  next_eval_at_ = o.eval_every;
  if (selectors) selector_ = selectors(options_.curriculum, options_.seed, *agent_, spec_);
  const fs::path dir(dir_);
  if (!resuming) {
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec) throw std::runtime_error("cannot create run directory '" + dir_ + "': " + ec.message());
  }
  lock_ = std::make_unique<io::FileLock>(dir / ".lock", "the run directory '" + dir_ + "'");
  io::remove_stale_temporaries(dir);  // checkpoints, metrics and policies a killed run was writing
  if (resuming) return;
  if (fs::exists(dir / "config.json"))
    throw std::runtime_error("'" + dir_ + "' already holds a run (config.json); resume it with --resume or choose another --out");
  io::atomic_write(dir / "config.json", to_json(options_).dump(2) + "\n");
  io::atomic_write(dir / "metrics.csv", metrics_header());
}

Trainer::~Trainer() = default;

std::unique_ptr<Trainer> Trainer::resume(const std::string& run_dir, std::optional<std::int64_t> steps,
                                         const GoalSelectorFactory& selectors, const EnvFactory& make_env) {
  const fs::path dir(run_dir);
  std::unique_ptr<Trainer> t(new Trainer(read_run_config(run_dir), run_dir, selectors, make_env, true));
  if (steps && *steps < t->options_.steps)
    throw std::invalid_argument("--steps " + std::to_string(*steps) + " is below the " +
                                std::to_string(t->options_.steps) + " steps of the run in '" + run_dir + "' (" +
                                (dir / "config.json").string() + "); a resumed run's total can only be raised");
  if (steps) {
    t->options_.steps = *steps;
    validate(t->options_);
  }
  const std::string checkpoint = (dir / "checkpoint.bin").string();
  const std::string metrics = (dir / "metrics.csv").string();
  if (fs::exists(checkpoint)) t->load_checkpoint(checkpoint);  // throws before anything is written
  std::ifstream in(metrics);
  if (!in && !t->rows_.empty()) throw std::runtime_error("cannot read " + metrics + " to resume");
  std::string header, line;
  std::getline(in, header);
  std::size_t rows = 0;
  while (std::getline(in, line))
    if (!line.empty()) ++rows;
  // A row is appended before its checkpoint is written: a kill between the two leaves one row past
  // the checkpoint, which is dropped and written again (the same numbers: no row is lost or
  // repeated). More rows than that would be lost: a missing or older checkpoint.bin is refused.
  if (rows > t->rows_.size() + 1) {
    const std::string what = fs::exists(checkpoint) ? checkpoint + " records " + std::to_string(t->rows_.size()) + " of them"
                                                    : checkpoint + " is missing";
    throw std::runtime_error("cannot resume '" + run_dir + "': " + metrics + " has " + std::to_string(rows) +
                             " evaluation rows but " + what + "; resuming would overwrite them (nothing was changed; " +
                             "train into another --out)");
  }
  if (rows < t->rows_.size())
    throw std::runtime_error(metrics + " has " + std::to_string(rows) + " rows but " + checkpoint + " records " +
                             std::to_string(t->rows_.size()) + "; the run directory was changed by hand");
  std::string text = metrics_header();
  for (const EvalRow& r : t->rows_) text += csv_row(r);
  io::atomic_write(metrics, text);
  if (steps) io::atomic_write(dir / "config.json", to_json(t->options_).dump(2) + "\n");
  return t;
}

void Trainer::collect_cycle(Collected& out) {
  const int K = static_cast<int>(envs_.size());
  out.outcomes.resize(K);
  const std::int64_t first = episodes_;
  parallel_for(K, K, [&](int k) {
    const auto e = static_cast<std::uint64_t>(first + k);
    out.outcomes[k] = play_training_episode(*envs_[k], *agent_, derive_seed(options_.seed, kResetStream, e),
                                            derive_seed(options_.seed, kNoiseStream, e), selector_.get(),
                                            derive_seed(options_.seed, kGoalStream, e), options_.random_action_prob);
  });
}

EvalRow Trainer::evaluate() {
  const int M = options_.eval_episodes;
  std::vector<tasks::EpisodeResult> results(M);
  const int K = static_cast<int>(envs_.size());
  parallel_for(K, K, [&](int k) {
    for (int i = k; i < M; i += K) {
      ExplorationPolicy policy(*agent_, 0, true, 0.0);
      results[i] = tasks::run_episode(*envs_[k], policy, options_.eval_seed + static_cast<std::uint64_t>(i), nullptr,
                                      envs_[k]->spec().max_episode_steps);
    }
  });
  EvalRow row;
  for (const auto& r : results) {
    row.success_rate += r.success ? 1.0 : 0.0;
    row.mean_return += r.ret;
  }
  row.success_rate /= M;
  row.mean_return /= M;
  return row;
}

void Trainer::append_metrics_row(const EvalRow& row) {
  const std::string path = (fs::path(dir_) / "metrics.csv").string();
  std::ofstream out(path, std::ios::app);
  out << csv_row(row);
  out.flush();
  if (!out) throw std::runtime_error("error appending to " + path);
}

void Trainer::run(std::ostream* progress, bool live) {
  const auto start = std::chrono::steady_clock::now();
  auto wall = [&] { return wall_offset_ + std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  const double future_p = options_.her ? 1.0 - 1.0 / (1.0 + options_.her_k) : 0.0;
  double last_wall = wall(), last_print = -1;
  std::int64_t last_steps = env_steps_, last_updates = updates_;
  Collected collected;
  std::ostringstream status;
  auto show = [&](bool force) {
    if (!progress || !live) return;
    const double now = wall();
    if (!force && now - last_print < 0.5) return;
    last_print = now;
    const double rate = (env_steps_ - last_steps) / std::max(1e-9, now - last_wall);
    std::ostringstream line;
    line << '\r' << spec_.id << "  steps " << env_steps_ << '/' << options_.steps << "  " << std::fixed << std::setprecision(0)
         << rate << " steps/s  success " << std::setprecision(2) << (rows_.empty() ? 0.0 : rows_.back().success_rate)
         << "  left " << format_duration((options_.steps - env_steps_) / std::max(1e-9, rate)) << "   ";
    *progress << line.str() << std::flush;
  };

  while (env_steps_ < options_.steps) {
    collect_cycle(collected);
    std::int64_t cycle_steps = 0;
    for (const EpisodeOutcome& r : collected.outcomes) {
      buffer_->store(r.episode);
      cycle_steps += r.episode.length();
      train_successes_ += r.success ? 1 : 0;
      ++train_episodes_;
      goal_stats_.add(r.goals);
    }
    episodes_ += static_cast<std::int64_t>(collected.outcomes.size());
    if (selector_) selector_->episodes_finished(episodes_);
    env_steps_ += cycle_steps;
    // Normaliser statistics from relabelled samples of the new episodes (as the HER baselines do).
    buffer_->sample(static_cast<int>(cycle_steps), future_p, sample_rng_, goal_space(), terminate_on_success_, batch_,
                    static_cast<int>(collected.outcomes.size()));
    agent_->observation_normalizer().update(batch_.observations.transpose().cast<double>());
    agent_->goal_normalizer().update(batch_.goals);

    updates_due_ += options_.updates_per_step * static_cast<double>(cycle_steps);
    const auto n = static_cast<std::int64_t>(std::floor(updates_due_));
    updates_due_ -= static_cast<double>(n);
    if (buffer_->transitions() >= options_.batch_size && n > 0) {
      for (std::int64_t u = 0; u < n; ++u) {
        buffer_->sample(options_.batch_size, future_p, sample_rng_, goal_space(), terminate_on_success_, batch_);
        const UpdateStats s = agent_->update(batch_);
        loss_critic_ += s.critic_loss;
        loss_actor_ += s.actor_loss;
        ++loss_count_;
        if (options_.target_update_every > 0 && (updates_ + u + 1) % options_.target_update_every == 0)
          agent_->update_targets();
      }
      updates_ += n;
      if (options_.target_update_every == 0) agent_->update_targets();
      if (selector_) selector_->after_updates(*buffer_, n, sample_rng_, goal_space(), terminate_on_success_);
    }
    show(false);

    if (env_steps_ >= next_eval_at_ || env_steps_ >= options_.steps) {
      while (next_eval_at_ <= env_steps_) next_eval_at_ += options_.eval_every;
      EvalRow row = evaluate();
      const double now = wall();
      row.env_steps = env_steps_;
      row.updates = updates_;
      row.episodes = episodes_;
      row.wall_seconds = now;
      row.critic_loss = loss_count_ ? loss_critic_ / loss_count_ : 0.0;
      row.actor_loss = loss_count_ ? loss_actor_ / loss_count_ : 0.0;
      row.entropy_coef = agent_->entropy_coef();
      row.env_steps_per_s = (env_steps_ - last_steps) / std::max(1e-9, now - last_wall);
      row.updates_per_s = (updates_ - last_updates) / std::max(1e-9, now - last_wall);
      row.train_success_rate = train_episodes_ ? static_cast<double>(train_successes_) / train_episodes_ : 0.0;
      const GoalStatistics& g = goal_stats_;
      if (g.chosen) row.goal_score = g.chosen_score / g.chosen;
      if (g.resample_steps) row.switch_fraction = static_cast<double>(g.switches) / g.resample_steps;
      if (g.scored) row.candidate_score = g.candidate_score / g.scored;
      if (g.goals) row.goal_distance_from_start = g.distance / g.goals;
      row.goal_selection_seconds = g.seconds;
      goal_stats_ = {};
      loss_critic_ = loss_actor_ = 0;
      loss_count_ = train_successes_ = train_episodes_ = 0;
      last_wall = now;
      last_steps = env_steps_;
      last_updates = updates_;
      rows_.push_back(row);
      append_metrics_row(row);
      write_checkpoint(now);
      if (evaluation_hook_) evaluation_hook_(row);
      if (progress && !live)
        *progress << spec_.id << "  steps " << env_steps_ << "  updates " << updates_ << "  success " << row.success_rate
                  << "  " << std::fixed << std::setprecision(0) << row.env_steps_per_s << " steps/s  "
                  << row.updates_per_s << " updates/s  " << std::setprecision(1) << now << " s" << std::defaultfloat
                  << std::setprecision(6) << '\n'
                  << std::flush;  // a sweep cell's log.txt is a file: a user tails it
      show(true);
    }
  }
  if (progress && live) *progress << '\n';
}

void Trainer::write_checkpoint(double wall_seconds) const {
  ByteWriter out;
  out.put<std::uint32_t>(kCheckpointVersion);
  out.put_string(to_json(options_).dump());
  out.put<std::int64_t>(env_steps_);
  out.put<std::int64_t>(updates_);
  out.put<std::int64_t>(episodes_);
  out.put<std::int64_t>(next_eval_at_);
  out.put<double>(updates_due_);
  out.put<double>(wall_seconds);
  out.put<std::uint64_t>(rows_.size());
  for (const EvalRow& r : rows_) out.put(r);
  std::ostringstream rng;
  rng << sample_rng_;
  out.put_string(rng.str());
  agent_->save(out);
  if (selector_) selector_->save(out);
  out.put<std::uint8_t>(options_.checkpoint_buffer ? 1 : 0);
  if (options_.checkpoint_buffer) buffer_->save(out);
  const fs::path dir(dir_);
  write_checked_file((dir / "checkpoint.bin").string(), kCheckpointMagic, out.bytes());
  ByteWriter policy;
  agent_->save_policy(policy);
  write_checked_file((dir / "policy.bin").string(), kPolicyMagic, policy.bytes());
}

void Trainer::load_checkpoint(const std::string& path) {
  const std::vector<unsigned char> bytes = read_checked_file(path, kCheckpointMagic);
  ByteReader in(bytes.data(), bytes.size(), path);
  const auto version = in.get<std::uint32_t>();
  if (version != kCheckpointVersion && version != 2)
    in.fail("checkpoint version " + std::to_string(version) + "; this build reads versions 2 and " +
            std::to_string(kCheckpointVersion));
  nlohmann::json saved;
  try {
    saved = nlohmann::json::parse(in.get_string());
  } catch (const nlohmann::json::exception&) {
    in.fail("an unreadable configuration");
  }
  // The configuration must be the run's own, apart from the total steps a resume may change. The
  // saved one is read as options first, so that a checkpoint written before an option existed
  // compares with the option at the default it then had.
  try {
    saved = to_json(train_options_from_json(saved));
  } catch (const std::exception&) {
    in.fail("an unreadable configuration");
  }
  nlohmann::json now = to_json(options_);
  saved.erase("steps");
  now.erase("steps");
  if (saved != now) in.fail("a checkpoint of another configuration than config.json");
  env_steps_ = in.get<std::int64_t>();
  updates_ = in.get<std::int64_t>();
  episodes_ = in.get<std::int64_t>();
  next_eval_at_ = in.get<std::int64_t>();
  updates_due_ = in.get<double>();
  wall_offset_ = in.get<double>();
  const auto n = in.get<std::uint64_t>();
  if (n > in.remaining() / sizeof(EvalRow)) in.fail("more metrics rows than the file holds");
  rows_.resize(n);
  for (auto& r : rows_) r = in.get<EvalRow>();
  std::istringstream rng(in.get_string());
  rng >> sample_rng_;
  if (!rng) in.fail("an unreadable random generator state");
  if (version == 2) {
    CriticSnapshot lagged = agent_->load_version_2(in);
    if (selector_) selector_->load_version_2(in, std::move(lagged));
  } else {
    agent_->load(in);
    if (selector_) selector_->load(in);
  }
  if (in.get<std::uint8_t>()) buffer_->load(in);
  if (in.remaining() != 0) in.fail(std::to_string(in.remaining()) + " unexpected trailing bytes");
}

namespace {

class TrainedPolicy final : public tasks::Policy {
 public:
  explicit TrainedPolicy(const Sac& agent, std::unique_ptr<Sac> owned = nullptr) : agent_(agent), owned_(std::move(owned)) {}
  tasks::Vector act(const tasks::Observation& o) override {
    const Eigen::MatrixXf& a = agent_.act(o.observation.transpose(), o.desired_goal.transpose(), true, rng_, scratch_);
    return a.col(0).cast<double>();
  }

 private:
  const Sac& agent_;
  std::unique_ptr<Sac> owned_;
  std::mt19937_64 rng_;
  Sac::ActingScratch scratch_;
};

}  // namespace

std::unique_ptr<tasks::Policy> agent_policy(const Sac& agent) { return std::make_unique<TrainedPolicy>(agent); }

std::unique_ptr<tasks::Policy> load_policy(const std::string& run_dir, const tasks::TaskSpec& spec) {
  const TrainOptions o = read_run_config(run_dir);
  if (o.task != spec.id)
    throw std::runtime_error("the policy in '" + run_dir + "' was trained on " + o.task + ", not on " + spec.id);
  const std::string path = (fs::path(run_dir) / "policy.bin").string();
  if (!fs::exists(path)) throw std::runtime_error("'" + run_dir + "' has no trained policy yet (" + path + " is missing)");
  const std::vector<unsigned char> bytes = read_checked_file(path, kPolicyMagic);
  ByteReader in(bytes.data(), bytes.size(), path);
  auto agent = std::make_unique<Sac>(dimensions_of(spec), o.sac, 0);
  agent->load_policy(in);
  if (in.remaining() != 0) in.fail(std::to_string(in.remaining()) + " unexpected trailing bytes");
  const Sac& ref = *agent;
  return std::make_unique<TrainedPolicy>(ref, std::move(agent));
}

}  // namespace goalbench::learner
