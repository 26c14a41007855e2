// Soft Actor-Critic for goal-conditioned tasks with a sparse reward (Haarnoja et al. 2018, with
// automatic entropy tuning), on the networks of mlp.hpp in single precision.
#pragma once

#include "goalbench/learner/critic_view.hpp"
#include "goalbench/learner/mlp.hpp"
#include "goalbench/learner/normalizer.hpp"
#include "goalbench/learner/replay_buffer.hpp"

#include <Eigen/Core>

#include <functional>
#include <memory>
#include <optional>
#include <random>
#include <utility>
#include <vector>

namespace goalbench::learner {

class WorkPair;

struct SacOptions {
  std::vector<int> hidden = {256, 256, 256};
  double actor_learning_rate = 1e-3;
  double critic_learning_rate = 1e-3;
  double entropy_learning_rate = 1e-3;
  double gamma = 0.98;
  double polyak = 0.95;  // target <- polyak * target + (1 - polyak) * online, at each target update
  double initial_entropy_coef = 1.0;
  bool tune_entropy = true;   // false: the coefficient stays at initial_entropy_coef
  std::optional<double> target_entropy;  // unset: -action_dim
  bool clip_target = true;  // TD targets clipped to [-1 / (1 - gamma), 0], the sparse reward's range
  // The HER baselines' action_l2: the actor's loss gains action_l2 * mean(a^2) over the batch and the
  // action's components (of the policy's sampled action here), which keeps it from saturating.
  double action_l2 = 0.0;
  double log_std_min = -5.0, log_std_max = 2.0;
  Init init = Init::Xavier;
  // An update computes its batch in two halves; with parallel_update they run on two threads
  // (the same numbers as on one).
  bool parallel_update = true;
};

struct SacDimensions {
  int observation = 0, goal = 0, action = 0;
};

struct UpdateStats {
  double critic_loss = 0;  // 0.5 * (mean squared TD error of Q1 + of Q2)
  double actor_loss = 0;   // mean(alpha * log pi - min Q + action_l2 * mean_i a_i^2)
  double entropy_coef = 0;
};

// B transitions with observations, actions and goals uniform in [-1, 1], reward -1 and no
// termination, drawn from `seed`: the input of benchmarks, and of tests that need a batch of a shape.
TransitionBatch random_transition_batch(const SacDimensions& dims, int batch_size, std::uint64_t seed);

class Sac final : public CriticView {
 public:
  using Matrix = Eigen::MatrixXf;

  Sac(SacDimensions dims, SacOptions options, std::uint64_t seed);
  ~Sac() override;
  Sac(const Sac&) = delete;
  Sac& operator=(const Sac&) = delete;

  const SacDimensions& dimensions() const { return dims_; }
  const SacOptions& options() const { return options_; }

  // A squashed-Gaussian draw from the actor's output and the terms of its log-probability.
  struct PolicySample {
    Matrix noise, log_std, std, action;
    Eigen::RowVectorXf log_prob;
  };
  // Per-thread scratch for acting, so that several collectors can share one read-only agent; reused
  // from step to step without allocating.
  struct ActingScratch {
    Mlp<float>::Cache cache;
    Matrix input;
    PolicySample sample;
  };
  // An action in [-1, 1]^A for each row pair (observation, goal), as columns; the mean action when
  // `deterministic`, else a sample drawn with `rng`. The result lives in `scratch` until its next
  // use. Thread-safe for distinct scratches.
  const Matrix& act(const Eigen::Ref<const RowMatrix>& observations, const Eigen::Ref<const RowMatrix>& goals,
                    bool deterministic, std::mt19937_64& rng, ActingScratch& scratch) const;


  // One gradient step of the critics, the actor and the entropy coefficient on a batch.
  UpdateStats update(const TransitionBatch& batch);
  // The Polyak step of the target critics.
  void update_targets();
  // The actor's objective mean(alpha log pi(a|s) - min_i Q_i(s, a)) on a batch, for given standard
  // normal noise (action_dim x B); with `gradient`, its gradient in the actor's parameters is left
  // in the actor's gradient buffers (what update() steps on).
  double actor_objective(const TransitionBatch& batch, const Matrix& noise, bool gradient);
  Mlp<float>& actor() { return actor_; }

  // The critic interface (critic_view.hpp).
  double gamma() const override { return options_.gamma; }
  Eigen::VectorXf value(const RowMatrix& observations, const RowMatrix& goals, ValueSource source) const override;
  std::pair<Eigen::VectorXf, Eigen::VectorXf> values(const RowMatrix& observations, const RowMatrix& goals,
                                                     ValueSource source, const CriticSnapshot& snapshot) const override;
  CriticSnapshot snapshot(ValueSource source) const override;
  OwnedCritic make_critic(std::mt19937_64& rng) const override;
  Eigen::MatrixXf critic_values(const RowMatrix& observations, const RowMatrix& goals,
                                std::span<const OwnedCritic> critics) const override;
  void td_step(OwnedCritic& critic, const TransitionBatch& batch) const override;
  void update_target(OwnedCritic& critic) const override;
  // The mean actions mu(s, g): observations as columns (observation_dim x B), goals as rows.
  Matrix mean_actions(const Eigen::Ref<const Matrix>& observations, const RowMatrix& goals) const;

  Normalizer& observation_normalizer() { return observation_normalizer_; }
  Normalizer& goal_normalizer() { return goal_normalizer_; }
  double entropy_coef() const;
  // Multiply-adds of one update per sample (forward and backward passes of all networks).
  std::int64_t update_macs_per_sample() const;

  void save(ByteWriter& out) const;
  // Restores a saved agent; throws (through the reader) if it was saved with other dimensions.
  void load(ByteReader& in);
  // Restores an agent from a version-2 checkpoint, which kept VDIFF's lagged critics after the
  // target critics (in every run): they are returned, for the goal selector to keep or drop.
  CriticSnapshot load_version_2(ByteReader& in);
  // Only the parts needed to act: the actor and the normalisers.
  void save_policy(ByteWriter& out) const;
  void load_policy(ByteReader& in);

 private:
  // [normalised observation; normalised goal], one column per sample.
  void actor_input(const Eigen::Ref<const Matrix>& observations, const RowMatrix& goals, Matrix& out) const;
  // Squashed Gaussian from the actor's output rows (mean, pre-log-std); writes the action, and the
  // log-probability with its intermediate terms when `noise` is given.
  void sample_policy(const Matrix& actor_output, std::mt19937_64* rng, PolicySample& out) const;
  static void draw_noise(Matrix& noise, Eigen::Index rows, Eigen::Index cols, std::mt19937_64& rng);
  // The action and log-probability for the noise already in `out`.
  void squash(const Matrix& actor_output, PolicySample& out) const;
  // One half of an update's batch: columns [begin, begin + size), with the scratch and the
  // gradients of its passes.
  struct Shard {
    Eigen::Index begin = 0, size = 0;
    Matrix critic_in_next, critic_in_policy, input_gradient_1, input_gradient_2;
    Eigen::RowVectorXf target;
    Mlp<float>::Cache actor_next_cache, q1_target_cache, q2_target_cache, q1_cache, q2_cache, actor_cache,
        q1_policy_cache, q2_policy_cache;
    PolicySample next_sample, sample;
    Mlp<float>::Gradients q1_gradients, q2_gradients, actor_gradients;
    double squared_error_1 = 0, squared_error_2 = 0, actor_loss = 0, log_prob = 0;  // sums over its columns
  };
  // Runs f on both halves of a batch of `batch_size`, on two threads when parallel_update.
  void on_shards(Eigen::Index batch_size, const std::function<void(Shard&)>& f);
  // The critic step's TD targets, errors and gradients on one half (reads the networks only).
  void critic_shard(const TransitionBatch& batch, float alpha, Shard& h) const;
  // The actor step's loss terms on one half at the given noise, and its gradients when `gradient`.
  void actor_shard(const Matrix& actor_in, const Matrix& noise, float alpha, bool gradient, Shard& h) const;
  // The actor's loss on a whole batch; with `gradient`, its gradient is left in actor_.gradients().
  // Returns mean(alpha log pi - min Q) and writes mean(log pi).
  double actor_loss(const Matrix& actor_in, const Matrix& noise, bool gradient, double* mean_log_prob);
  // Runs two independent pieces of work, in parallel when parallel_update.
  void both(const std::function<void()>& first, const std::function<void()>& second);
  // load(), reading the version-2 layout's lagged critics into `lagged` when given.
  void load(ByteReader& in, CriticSnapshot* lagged);
  // [actor input; mu(s, g)] for observations and goals as rows.
  Matrix critic_input_at_mean_action(const RowMatrix& observations, const RowMatrix& goals) const;

  SacDimensions dims_;
  SacOptions options_;
  Mlp<float> actor_, q1_, q2_, q1_target_, q2_target_;
  Adam<float> actor_optimizer_, q1_optimizer_, q2_optimizer_;
  double log_entropy_coef_ = 0;
  ScalarAdam entropy_optimizer_;
  Normalizer observation_normalizer_, goal_normalizer_;
  mutable std::mt19937_64 rng_;
  std::unique_ptr<WorkPair> pair_;  // started at the first update

  // Scratch of update(), kept to avoid allocating per step.
  struct UpdateScratch {
    Matrix actor_in, actor_in_next, critic_in, next_noise, noise;
    Shard shards[2];
  } scratch_;
};

}  // namespace goalbench::learner
