// Playing whole episodes in the task tests: one episode, and a scripted expert's success rate.
#pragma once

#include "goalbench/tasks/registry.hpp"

#include <cstdint>
#include <iostream>
#include <string>

namespace goalbench::tasks::testing {

// One episode from env.reset(reset_seed) with policy.reset(policy_seed), until it ends (on success
// where the task says so, else at its step limit); the last step's result.
inline StepResult play_episode(Env& env, Policy& policy, std::uint64_t reset_seed, std::uint64_t policy_seed) {
  Observation o = env.reset(reset_seed);
  policy.reset(policy_seed);
  StepResult r;
  do {
    r = env.step(policy.act(o));
    o = r.observation;
  } while (!r.terminated && !r.truncated);
  return r;
}

// Success (at the last step, as the references evaluate) of the task's expert over episodes reset
// with seeds 1000.., as `goalbench rollout --policy scripted --seed 1000` runs them.
inline double expert_success_rate(const std::string& id, int episodes, const std::string& backend = "bullet") {
  EnvOptions options;
  options.backend = backend;
  auto env = make_env(id, options);
  auto expert = make_scripted_policy(id);
  int successes = 0;
  for (int e = 0; e < episodes; ++e) successes += play_episode(*env, *expert, 1000 + e, e).is_success;
  const double rate = static_cast<double>(successes) / episodes;
  std::cout << id << " on " << backend << ": " << rate << " over " << episodes << " episodes\n";
  return rate;
}

}  // namespace goalbench::tasks::testing
