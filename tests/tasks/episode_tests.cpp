// The one episode loop: success is the last step's, the hooks come in episode order, goal
// switches reach the policy, and an open-loop replay is the closed-loop episode again.
#include "goalbench/tasks/episode.hpp"
#include "goalbench/tasks/registry.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

namespace goalbench::tasks {
namespace {

// Sets the goal at chosen decision points: on the gripper (reached at once: FetchReach's zero
// action holds it still, well within 5 cm) or 1 m away from it (never reached).
class GoalSetter final : public EpisodeObserver {
 public:
  std::vector<std::pair<int, bool>> plan;  // (t, reachable)
  bool choose_goal(Env& env, int t, const Observation& obs) override {
    for (const auto& [at, reachable] : plan)
      if (at == t) {
        Vector g = obs.achieved_goal;
        if (!reachable) g[0] += 1.0;
        env.set_goal(g);
        return true;
      }
    return false;
  }
};

TEST(RunEpisode, SuccessIsTheLastStepsNotAnyEarlierOne) {
  auto env = make_env("FetchReach-v1");
  auto zero = make_zero_policy(env->spec().action_dim);
  const int T = env->spec().max_episode_steps;
  GoalSetter setter;
  // Reached for the first T - 1 steps, then moved away before the last one.
  setter.plan = {{0, true}, {T - 1, false}};
  EpisodeResult r = run_episode(*env, *zero, 7, &setter);
  EXPECT_EQ(r.length, T);
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.ret, -1.0);
  // Out of reach throughout, reached only for the last step.
  setter.plan = {{0, false}, {T - 1, true}};
  r = run_episode(*env, *zero, 7, &setter);
  EXPECT_TRUE(r.success);
  EXPECT_EQ(r.ret, -(T - 1.0));
}

// Records the order of the hooks and what the policy was shown.
class HookLog final : public EpisodeObserver {
 public:
  std::vector<std::string> calls;
  void episode_started(const Env& env, const Observation&) override {
    calls.push_back("started@" + std::to_string(env.elapsed_steps()));
  }
  bool choose_goal(Env& env, int t, const Observation&) override {
    calls.push_back("choose" + std::to_string(t) + "@" + std::to_string(env.elapsed_steps()));
    return false;
  }
  void before_step(const Env& env, int t, const Observation&, const Vector&) override {
    calls.push_back("before" + std::to_string(t) + "@" + std::to_string(env.elapsed_steps()));
  }
  void after_step(const Env& env, int t, const Vector&, const StepResult&) override {
    calls.push_back("after" + std::to_string(t) + "@" + std::to_string(env.elapsed_steps()));
  }
  void episode_ended(const Env&, const EpisodeResult& r) override { calls.push_back("ended" + std::to_string(r.length)); }
};

TEST(RunEpisode, HooksComeInEpisodeOrderAndMaxStepsEndsIt) {
  auto env = make_env("FetchReach-v1");
  auto policy = make_random_policy(env->spec().action_dim);
  HookLog log;
  const EpisodeResult r = run_episode(*env, *policy, 3, &log, 2);
  EXPECT_EQ(r.length, 2);
  const std::vector<std::string> expected = {"started@0", "choose0@0", "before0@0", "after0@1", "choose1@1",
                                             "before1@1", "after1@2",  "ended2"};
  EXPECT_EQ(log.calls, expected);
  // Without a limit the episode runs to the task's length, and no goal is chosen after the last step.
  log.calls.clear();
  EXPECT_EQ(run_episode(*env, *policy, 3, &log).length, env->spec().max_episode_steps);
  EXPECT_EQ(log.calls.back(), "ended" + std::to_string(env->spec().max_episode_steps));
  EXPECT_EQ(std::count(log.calls.begin(), log.calls.end(), "choose50@50"), 0);
}

// A policy that remembers the desired goals it was shown and the seed it was reset with.
class GoalWatcher final : public Policy {
 public:
  std::vector<Vector> seen;
  std::uint64_t reset_seed = 0;
  void reset(std::uint64_t seed) override { reset_seed = seed; }
  Vector act(const Observation& o) override {
    seen.push_back(o.desired_goal);
    return Vector::Zero(4);
  }
};

TEST(RunEpisode, TheChosenGoalIsWhatThePolicySeesAtOnce) {
  auto env = make_env("FetchReach-v1");
  GoalWatcher watcher;
  GoalSetter setter;
  setter.plan = {{5, false}};
  run_episode(*env, watcher, 11, &setter);
  EXPECT_EQ(watcher.reset_seed, 11u);
  ASSERT_EQ(watcher.seen.size(), 50u);
  EXPECT_EQ(watcher.seen[4], watcher.seen[0]);  // the reset's goal until step 5
  EXPECT_NE(watcher.seen[5], watcher.seen[4]);
  EXPECT_EQ(watcher.seen[5], env->desired_goal());
}

// Records the actions and the observations after each step.
class Recorder final : public EpisodeObserver {
 public:
  std::vector<Vector> actions, observations;
  void after_step(const Env&, int, const Vector& action, const StepResult& r) override {
    actions.push_back(action);
    observations.push_back(r.observation.observation);
  }
};

TEST(ReplayActions, TheRecordedActionsReplayTheEpisodeBitForBitAndStopWhenTheyRunOut) {
  auto env = make_env("FetchPush-v1");
  auto expert = make_scripted_policy("FetchPush-v1");
  Recorder closed, open;
  const EpisodeResult a = run_episode(*env, *expert, 21, &closed);
  const EpisodeResult b = replay_actions(*env, closed.actions, 21, &open);
  EXPECT_EQ(b.length, a.length);
  EXPECT_EQ(b.success, a.success);
  EXPECT_EQ(b.ret, a.ret);
  EXPECT_EQ(open.observations, closed.observations);
  const std::vector<Vector> first(closed.actions.begin(), closed.actions.begin() + 7);
  EXPECT_EQ(replay_actions(*env, first, 21).length, 7);
}

}  // namespace
}  // namespace goalbench::tasks
