// The one episode loop: reset(seed) -> act -> step -> ... until terminated or truncated; an
// episode's success is is_success of its last step (Gymnasium-Robotics' evaluation). Traces,
// frames, replay storage and goal switches are observers of it; rollout, eval, compare, render
// and the trainer all run their episodes through run_episode.
#pragma once

#include "goalbench/tasks/env.hpp"

#include <cstdint>
#include <limits>
#include <vector>

namespace goalbench::tasks {

struct EpisodeResult {
  double ret = 0.0;      // sum of the step rewards
  int length = 0;        // steps taken
  bool success = false;  // is_success of the last step (false for an episode of no steps)
};

// Hooks, in the order of an episode. Every hook has a default that does nothing.
class EpisodeObserver {
 public:
  virtual ~EpisodeObserver() = default;
  // After env.reset(seed) and policy.reset(seed), before the first action.
  virtual void episode_started(const Env& env, const Observation& observation) { (void)env, (void)observation; }
  // Where the goal may change: at t = 0 (after episode_started) and at every state t > 0 from which
  // the episode goes on. An observer that calls env.set_goal returns true; the loop then acts on
  // env.observe() (the new desired goal) instead of `observation`.
  virtual bool choose_goal(Env& env, int t, const Observation& observation) {
    (void)env, (void)t, (void)observation;
    return false;
  }
  // Just before env.step(action) of step t (0-based), `observation` being what the policy saw.
  virtual void before_step(const Env& env, int t, const Observation& observation, const Vector& action) {
    (void)env, (void)t, (void)observation, (void)action;
  }
  // Just after it.
  virtual void after_step(const Env& env, int t, const Vector& action, const StepResult& result) {
    (void)env, (void)t, (void)action, (void)result;
  }
  virtual void episode_ended(const Env& env, const EpisodeResult& result) { (void)env, (void)result; }
};

// Plays one episode of `policy` on `env` from reset(seed) (the policy is reset with the same seed),
// for at most `max_steps` steps beyond the env's own ending (an open-loop replay stops when its
// actions run out).
EpisodeResult run_episode(Env& env, Policy& policy, std::uint64_t seed, EpisodeObserver* observer = nullptr,
                          int max_steps = std::numeric_limits<int>::max());

// Open loop: the episode from reset(seed) that takes `actions` in order, ending when they run out
// or when the env ends it (whichever comes first).
EpisodeResult replay_actions(Env& env, const std::vector<Vector>& actions, std::uint64_t seed,
                             EpisodeObserver* observer = nullptr);

}  // namespace goalbench::tasks
