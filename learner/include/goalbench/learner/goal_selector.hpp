// How the trainer lets a curriculum choose the goals of training episodes (the curriculum module
// implements it; the trainer knows only this interface).
#pragma once

#include "goalbench/learner/critic_view.hpp"
#include "goalbench/learner/replay_buffer.hpp"
#include "goalbench/tasks/env.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <random>

namespace goalbench::learner {

class ByteWriter;
class ByteReader;

// What a selector decided at one step of an episode.
struct GoalDecision {
  std::optional<tasks::Vector> goal;  // the goal to pursue from now on; none: keep the current one
  bool resample_step = false;         // t > 0 and a resampling step (whether or not it switched)
  double chosen_score = NAN;          // f of the goal chosen (when one was)
  double mean_candidate_score = NAN;  // mean f over the candidates scored
};

class GoalSelector {
 public:
  virtual ~GoalSelector() = default;
  // Called at t = 0 (after reset) and after every step t > 0 of a training episode, from the state
  // reached. Several episodes call it at once from their threads: it must only read shared state.
  virtual GoalDecision choose(const tasks::Env& env, const tasks::Observation& at, int t, std::mt19937_64& rng) const = 0;
  // After each cycle's SAC updates: train any models of the selector's own on the buffer.
  virtual void after_updates(const ReplayBuffer& buffer, std::int64_t updates, std::mt19937_64& rng,
                             const tasks::GoalSpace& goal_space, bool terminate_on_success) {
    (void)buffer, (void)updates, (void)rng, (void)goal_space, (void)terminate_on_success;
  }
  // The count of training episodes finished so far, after each cycle.
  virtual void episodes_finished(std::int64_t total) { (void)total; }
  // The selector's own learned state, for checkpoints.
  virtual void save(ByteWriter& out) const { (void)out; }
  virtual void load(ByteReader& in) { (void)in; }
  // The state a version-2 checkpoint saved, when the agent kept VDIFF's lagged critics (`lagged`,
  // read from the agent's part): a selector that uses them keeps them, others drop them.
  virtual void load_version_2(ByteReader& in, CriticSnapshot lagged) {
    (void)lagged;
    load(in);
  }
};

// Builds the goal selector of a run: from the run's curriculum options as the selector's module
// wrote them (TrainOptions::curriculum; null: none), the run's seed, the agent's critics and the task.
using GoalSelectorFactory = std::function<std::unique_ptr<GoalSelector>(
    const nlohmann::json& options, std::uint64_t run_seed, const CriticView& critics, const tasks::TaskSpec& spec)>;

}  // namespace goalbench::learner
