// A replay buffer of whole episodes with Hindsight Experience Replay ("future" relabelling).
//
// Each step stores the goal that was in force when its action was taken, so an episode whose goal
// changed in the middle (continuous goal sampling) still yields correct transitions: the reward and
// both sides of the TD target use that step's goal. Relabelled rewards and terminations are
// recomputed with the task's own batched compute_reward.
#pragma once

#include "goalbench/tasks/env.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <functional>
#include <random>
#include <vector>

namespace goalbench::learner {

class ByteWriter;
class ByteReader;

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// One finished episode of L steps, as collected.
struct Episode {
  RowMatrix observations;    // (L + 1) x observation_dim: o_0 .. o_L
  RowMatrix achieved_goals;  // (L + 1) x goal_dim: ag_0 .. ag_L
  RowMatrix goals;           // L x goal_dim: g_t, the goal in force when a_t was taken
  RowMatrix actions;         // L x action_dim
  int length() const { return static_cast<int>(actions.rows()); }
};

// A sampled batch. Observations and actions are columns (the networks' layout); goals are rows
// (compute_reward's layout).
struct TransitionBatch {
  Eigen::MatrixXf observations;       // observation_dim x B: o_t
  Eigen::MatrixXf next_observations;  // observation_dim x B: o_{t+1}
  Eigen::MatrixXf actions;            // action_dim x B
  RowMatrix goals;                    // B x goal_dim: g_t, or the relabelled goal
  RowMatrix next_achieved_goals;      // B x goal_dim: ag_{t+1}
  Eigen::VectorXd rewards;            // compute_reward(ag_{t+1}, goal)
  Eigen::VectorXd terminals;          // 1 where the episode would end there (success, when it ends on success)
  std::vector<std::uint8_t> relabelled;
  std::vector<int> steps;     // t of each transition within its episode
  std::vector<int> episodes;  // the buffer slot of its episode
};

// A stored episode's replay priority, from its achieved goals ((L + 1) x goal_dim); finite, >= 0.
using EpisodePriority = std::function<double(Eigen::Ref<const RowMatrix> achieved_goals)>;

// The trajectory energy of Zhao & Tresp's energy-based prioritisation (CoRL 2018) for an object of
// unit mass whose position is the achieved goal's first three coordinates (z up): with
// E_t = 9.81 (z_t - z_0) + |p_t - p_{t-1}|^2 / (2 dt^2) for t >= 1 and E_0 = 0, the sum over steps of
// the energy gained, each step's gain clipped to [0, clip]. An episode where the object never
// moves has energy 0. Throws std::invalid_argument for fewer than three goal coordinates.
double trajectory_energy(Eigen::Ref<const RowMatrix> achieved_goals, double dt, double clip);

class ReplayBuffer {
 public:
  struct Dimensions {
    int observation = 0, goal = 0, action = 0, max_episode_steps = 0;
  };

  // Room for capacity_transitions / max_episode_steps episodes; when full, the oldest episode is
  // overwritten by the next one.
  ReplayBuffer(Dimensions dims, std::int64_t capacity_transitions);

  void store(const Episode& episode);

  // Prioritised replay by episode: with a priority set, draws from the whole buffer pick an episode
  // with probability proportional to its priority (uniformly while every priority is 0), then a
  // uniform step of it; draws from the newest episodes stay uniform. Set it before storing.
  void set_episode_priority(EpisodePriority priority);
  double episode_priority(int slot) const;  // the priority of the episode in a slot (0 if none)

  // The ablation of method.md: never sample the step at which a new goal took effect (t > 0 with
  // g_t != g_{t-1}). Off by default: with the goal stored per step those transitions are correct.
  void set_drop_goal_switches(bool drop) { drop_goal_switches_ = drop; }

  // B transitions drawn uniformly from all stored steps (or from the `recent_episodes` newest
  // episodes when that is positive; by priority from all episodes when one is set). With
  // probability future_p a transition's goal is replaced by the achieved goal of a uniformly chosen
  // later step of its episode (t' in t+1 .. L), HER's "future" strategy. Rewards come from
  // the task's goal space (compute_reward) for every transition; terminals are the successes when
  // `terminate_on_success`. Reuses `out`'s storage.
  void sample(int batch_size, double future_p, std::mt19937_64& rng, const tasks::GoalSpace& goals,
              bool terminate_on_success, TransitionBatch& out, int recent_episodes = 0) const;

  std::int64_t transitions() const { return transitions_; }
  int episodes() const { return stored_slots_; }
  int capacity_episodes() const { return slots_; }
  const Dimensions& dimensions() const { return dims_; }

  void save(ByteWriter& out) const;
  // Refuses (through the reader's error) a buffer of other dimensions or inconsistent lengths.
  // Priorities are not stored: they are recomputed from the loaded achieved goals.
  void load(ByteReader& in);

 private:
  static double checked_priority(double priority);  // throws std::invalid_argument unless finite and >= 0
  void set_slot_priority(int slot, double priority);
  int draw_prioritised_slot(std::mt19937_64& rng) const;

  Dimensions dims_;
  int slots_ = 0;
  int next_slot_ = 0;
  int stored_slots_ = 0;
  std::int64_t transitions_ = 0;
  std::vector<int> lengths_;
  bool drop_goal_switches_ = false;
  std::vector<std::uint8_t> goal_switched_;  // per step: g_t != g_{t-1}
  // Slot s, step t: row (s * (T + 1) + t) of the per-state arrays, (s * T + t) of the per-step ones.
  std::vector<float> observations_;
  std::vector<double> achieved_goals_;
  std::vector<double> goals_;
  std::vector<float> actions_;
  EpisodePriority priority_;
  // A sum tree over the slots: leaf i at priority_tree_[leaves_ + i], each node the sum of its two
  // children, recomputed from them on every change so the sums depend only on the leaves (an exact
  // resume draws the same episodes).
  int leaves_ = 0;
  std::vector<double> priority_tree_;
};

}  // namespace goalbench::learner
