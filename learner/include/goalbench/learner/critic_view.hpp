// What a curriculum sees of the agent: values of (s, g) batches under its online or target
// critics, copies of those critics, and critics of the caller's own that the agent trains by TD on
// its current policy. Sac implements it; the curriculum module includes only this header.
#pragma once

#include "goalbench/learner/mlp.hpp"
#include "goalbench/learner/normalizer.hpp"
#include "goalbench/learner/replay_buffer.hpp"

#include <Eigen/Core>

#include <random>
#include <span>
#include <utility>

namespace goalbench::learner {

class ByteWriter;
class ByteReader;

// Which of the agent's critics a value is read from.
enum class ValueSource { Online, Target };

// A copy of the agent's twin critics as they were at one time (VDIFF's lagged critics).
struct CriticSnapshot {
  Mlp<float> q1, q2;
  void save(ByteWriter& out) const;
  // Throws (through the reader) if the saved networks are not of this snapshot's layer sizes.
  void load(ByteReader& in);
};

// A Q-function Q(s, g, a) of the caller's own, with its own target network, optimiser and input
// normalisers (one of VDS's ensemble members). The agent makes it and trains it; the caller keeps it.
struct OwnedCritic {
  Mlp<float> q, q_target;
  Adam<float> optimizer;
  Normalizer observation_normalizer, goal_normalizer;
  void save(ByteWriter& out) const;
  // Throws (through the reader) if the saved networks are not of this critic's layer sizes.
  void load(ByteReader& in);
};

class CriticView {
 public:
  virtual ~CriticView() = default;

  // The discount: values lie in [-1 / (1 - gamma), 0] for the sparse reward.
  virtual double gamma() const = 0;

  // V(s, g) = min_i Q_i(s, mu(s, g), g) under the agent's critics, mu its mean action (no entropy
  // term); observations and goals as rows.
  virtual Eigen::VectorXf value(const RowMatrix& observations, const RowMatrix& goals, ValueSource source) const = 0;
  // V(s, g) under the agent's critics and under a snapshot of them, sharing the actor's pass.
  virtual std::pair<Eigen::VectorXf, Eigen::VectorXf> values(const RowMatrix& observations, const RowMatrix& goals,
                                                             ValueSource source, const CriticSnapshot& snapshot) const = 0;
  // A copy of the agent's critics now.
  virtual CriticSnapshot snapshot(ValueSource source) const = 0;

  // A fresh critic of the agent's layer sizes, initialisation and critic learning rate, drawn from `rng`.
  virtual OwnedCritic make_critic(std::mt19937_64& rng) const = 0;
  // Q_k(s, mu(s, g), g) for each critic k (each on its own normalisers): critics x rows.
  virtual Eigen::MatrixXf critic_values(const RowMatrix& observations, const RowMatrix& goals,
                                        std::span<const OwnedCritic> critics) const = 0;
  // One TD step on a batch taken as it is (no relabelling here): the critic's normalisers take in the
  // batch, then one Adam step on 0.5 * mean (Q(s, a, g) - y)^2 with the target
  // y = clip(r + gamma (1 - done) Q'(s', mu(s', g), g), -1 / (1 - gamma), 0) from its target network.
  virtual void td_step(OwnedCritic& critic, const TransitionBatch& batch) const = 0;
  // The Polyak step of the critic's target network, at the agent's polyak.
  virtual void update_target(OwnedCritic& critic) const = 0;
};

}  // namespace goalbench::learner
