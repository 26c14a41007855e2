#include "goalbench/tasks/episode.hpp"

#include <limits>
#include <stdexcept>

namespace goalbench::tasks {
namespace {

class OpenLoopPolicy final : public Policy {
 public:
  explicit OpenLoopPolicy(const std::vector<Vector>& actions) : actions_(actions) {}
  void reset(std::uint64_t) override { next_ = 0; }
  Vector act(const Observation&) override {
    if (next_ >= actions_.size()) throw std::logic_error("open-loop replay: asked for more actions than it has");
    return actions_[next_++];
  }

 private:
  const std::vector<Vector>& actions_;
  std::size_t next_ = 0;
};

}  // namespace

EpisodeResult run_episode(Env& env, Policy& policy, std::uint64_t seed, EpisodeObserver* observer, int max_steps) {
  EpisodeObserver none;
  EpisodeObserver& o = observer ? *observer : none;
  Observation observation = env.reset(seed);
  policy.reset(seed);
  o.episode_started(env, observation);
  if (o.choose_goal(env, 0, observation)) observation = env.observe();
  EpisodeResult result;
  for (int t = 0; t < max_steps; ++t) {
    const Vector action = policy.act(observation);
    o.before_step(env, t, observation, action);
    StepResult r = env.step(action);
    result.ret += r.reward;
    result.length = t + 1;
    result.success = r.is_success;
    o.after_step(env, t, action, r);
    if (r.terminated || r.truncated || t + 1 == max_steps) break;
    observation = std::move(r.observation);
    if (o.choose_goal(env, t + 1, observation)) observation = env.observe();
  }
  o.episode_ended(env, result);
  return result;
}

EpisodeResult replay_actions(Env& env, const std::vector<Vector>& actions, std::uint64_t seed, EpisodeObserver* observer) {
  OpenLoopPolicy policy(actions);
  const int steps = actions.size() > static_cast<std::size_t>(std::numeric_limits<int>::max())
                        ? std::numeric_limits<int>::max()
                        : static_cast<int>(actions.size());
  return run_episode(env, policy, seed, observer, steps);
}

}  // namespace goalbench::tasks
