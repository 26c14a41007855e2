#include "goalbench/learner/replay_buffer.hpp"

#include "goalbench/learner/serialize.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace goalbench::learner {

double trajectory_energy(Eigen::Ref<const RowMatrix> ag, double dt, double clip) {
  if (ag.cols() < 3)
    throw std::invalid_argument("the trajectory energy needs an achieved goal whose first three coordinates are a "
                                "position; this one has " + std::to_string(ag.cols()));
  constexpr double gravity = 9.81;
  double energy = 0, previous = 0;
  for (Eigen::Index t = 1; t < ag.rows(); ++t) {
    const double kinetic = (ag.row(t).head<3>() - ag.row(t - 1).head<3>()).squaredNorm() / (2 * dt * dt);
    const double current = gravity * (ag(t, 2) - ag(0, 2)) + kinetic;
    energy += std::clamp(current - previous, 0.0, clip);
    previous = current;
  }
  return energy;
}

ReplayBuffer::ReplayBuffer(Dimensions dims, std::int64_t capacity_transitions) : dims_(dims) {
  if (dims.observation <= 0 || dims.goal <= 0 || dims.action <= 0 || dims.max_episode_steps <= 0)
    throw std::invalid_argument("replay buffer dimensions must be positive");
  if (capacity_transitions < dims.max_episode_steps)
    throw std::invalid_argument("replay buffer capacity " + std::to_string(capacity_transitions) +
                                " is less than one episode of " + std::to_string(dims.max_episode_steps) + " steps");
  slots_ = static_cast<int>(capacity_transitions / dims.max_episode_steps);
  const std::size_t states = static_cast<std::size_t>(slots_) * (dims.max_episode_steps + 1);
  const std::size_t steps = static_cast<std::size_t>(slots_) * dims.max_episode_steps;
  lengths_.assign(slots_, 0);
  observations_.resize(states * dims.observation);
  achieved_goals_.resize(states * dims.goal);
  goals_.resize(steps * dims.goal);
  goal_switched_.resize(steps);
  actions_.resize(steps * dims.action);
}

void ReplayBuffer::set_episode_priority(EpisodePriority priority) {
  if (stored_slots_ > 0) throw std::logic_error("the episode priority is set before any episode is stored");
  priority_ = std::move(priority);
  leaves_ = 1;
  while (leaves_ < slots_) leaves_ *= 2;
  priority_tree_.assign(priority_ ? 2 * static_cast<std::size_t>(leaves_) : 0, 0.0);
}

double ReplayBuffer::episode_priority(int slot) const {
  return priority_ ? priority_tree_[static_cast<std::size_t>(leaves_) + slot] : 0.0;
}

double ReplayBuffer::checked_priority(double priority) {
  if (!(priority >= 0) || !std::isfinite(priority))
    throw std::invalid_argument("episode priority " + std::to_string(priority) + " is not a finite number >= 0");
  return priority;
}

void ReplayBuffer::set_slot_priority(int slot, double priority) {
  std::size_t i = static_cast<std::size_t>(leaves_) + slot;
  priority_tree_[i] = priority;
  for (i /= 2; i >= 1; i /= 2) priority_tree_[i] = priority_tree_[2 * i] + priority_tree_[2 * i + 1];
}

int ReplayBuffer::draw_prioritised_slot(std::mt19937_64& rng) const {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (;;) {
    double mass = unit(rng) * priority_tree_[1];
    std::size_t i = 1;
    while (i < static_cast<std::size_t>(leaves_)) {
      if (mass < priority_tree_[2 * i]) {
        i = 2 * i;
      } else {
        mass -= priority_tree_[2 * i];
        i = 2 * i + 1;
      }
    }
    // Rounding can carry a draw at the very top past the last nonzero leaf; such a draw is redone.
    if (priority_tree_[i] > 0) return static_cast<int>(i - leaves_);
  }
}

void ReplayBuffer::store(const Episode& e) {
  const int L = e.length();
  const int T = dims_.max_episode_steps;
  if (L < 1 || L > T)
    throw std::invalid_argument("episode of " + std::to_string(L) + " steps, expected 1.." + std::to_string(T));
  if (e.observations.rows() != L + 1 || e.observations.cols() != dims_.observation || e.achieved_goals.rows() != L + 1 ||
      e.achieved_goals.cols() != dims_.goal || e.goals.rows() != L || e.goals.cols() != dims_.goal ||
      e.actions.cols() != dims_.action)
    throw std::invalid_argument("episode arrays do not match the replay buffer's dimensions");
  // Checked before anything is written, so a refused episode leaves the buffer as it was.
  const double priority = priority_ ? checked_priority(priority_(e.achieved_goals)) : 0.0;
  const int s = next_slot_;
  const std::size_t state0 = static_cast<std::size_t>(s) * (T + 1), step0 = static_cast<std::size_t>(s) * T;
  for (int t = 0; t <= L; ++t) {
    for (int i = 0; i < dims_.observation; ++i)
      observations_[(state0 + t) * dims_.observation + i] = static_cast<float>(e.observations(t, i));
    for (int i = 0; i < dims_.goal; ++i) achieved_goals_[(state0 + t) * dims_.goal + i] = e.achieved_goals(t, i);
  }
  for (int t = 0; t < L; ++t) {
    goal_switched_[step0 + t] = t > 0 && e.goals.row(t) != e.goals.row(t - 1);
    for (int i = 0; i < dims_.goal; ++i) goals_[(step0 + t) * dims_.goal + i] = e.goals(t, i);
    for (int i = 0; i < dims_.action; ++i) actions_[(step0 + t) * dims_.action + i] = static_cast<float>(e.actions(t, i));
  }
  if (priority_) set_slot_priority(s, priority);
  transitions_ += L - lengths_[s];
  lengths_[s] = L;
  next_slot_ = (next_slot_ + 1) % slots_;
  if (stored_slots_ < slots_) ++stored_slots_;
}

void ReplayBuffer::sample(int batch_size, double future_p, std::mt19937_64& rng, const tasks::GoalSpace& goal_space,
                          bool terminate_on_success, TransitionBatch& out, int recent_episodes) const {
  if (transitions_ == 0) throw std::logic_error("sampling from an empty replay buffer");
  const int T = dims_.max_episode_steps;
  const int pool = recent_episodes > 0 ? std::min(recent_episodes, stored_slots_) : stored_slots_;
  out.observations.resize(dims_.observation, batch_size);
  out.next_observations.resize(dims_.observation, batch_size);
  out.actions.resize(dims_.action, batch_size);
  out.goals.resize(batch_size, dims_.goal);
  out.next_achieved_goals.resize(batch_size, dims_.goal);
  out.relabelled.resize(batch_size);
  out.steps.resize(batch_size);
  out.episodes.resize(batch_size);
  std::uniform_int_distribution<int> pick_slot(0, pool - 1), pick_step(0, T - 1);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const bool prioritised = priority_ && recent_episodes <= 0 && priority_tree_[1] > 0;
  for (int b = 0; b < batch_size; ++b) {
    // Uniform over stored steps: a uniform (episode, step) pair, redrawn past the episode's end (and
    // at goal switches when they are dropped; t = 0 never is one, so a draw always exists).
    // Prioritised: the episode by priority, then a step of it drawn the same way.
    int s = 0, t = 0;
    if (prioritised) s = draw_prioritised_slot(rng);
    do {
      // The pool counts back from the newest episode.
      if (!prioritised) s = (next_slot_ - 1 - pick_slot(rng) + slots_) % slots_;
      t = pick_step(rng);
    } while (t >= lengths_[s] || (drop_goal_switches_ && goal_switched_[static_cast<std::size_t>(s) * T + t]));
    const std::size_t state = static_cast<std::size_t>(s) * (T + 1) + t, step = static_cast<std::size_t>(s) * T + t;
    for (int i = 0; i < dims_.observation; ++i) {
      out.observations(i, b) = observations_[state * dims_.observation + i];
      out.next_observations(i, b) = observations_[(state + 1) * dims_.observation + i];
    }
    for (int i = 0; i < dims_.action; ++i) out.actions(i, b) = actions_[step * dims_.action + i];
    for (int i = 0; i < dims_.goal; ++i) out.next_achieved_goals(b, i) = achieved_goals_[(state + 1) * dims_.goal + i];
    const bool relabel = future_p > 0 && unit(rng) < future_p;
    out.relabelled[b] = relabel;
    out.steps[b] = t;
    out.episodes[b] = s;
    if (relabel) {
      // HER "future": the achieved goal of a state t' in t+1 .. L of the same episode.
      const int future = std::uniform_int_distribution<int>(t + 1, lengths_[s])(rng);
      const std::size_t f = static_cast<std::size_t>(s) * (T + 1) + future;
      for (int i = 0; i < dims_.goal; ++i) out.goals(b, i) = achieved_goals_[f * dims_.goal + i];
    } else {
      for (int i = 0; i < dims_.goal; ++i) out.goals(b, i) = goals_[step * dims_.goal + i];
    }
  }
  out.rewards = goal_space.compute_reward(out.next_achieved_goals, out.goals);
  out.terminals = terminate_on_success ? Eigen::VectorXd((out.rewards.array() == 0.0).cast<double>())
                                       : Eigen::VectorXd::Zero(batch_size);
}

void ReplayBuffer::save(ByteWriter& out) const {
  out.put(dims_);
  out.put<std::int32_t>(slots_);
  out.put<std::int32_t>(next_slot_);
  out.put<std::int32_t>(stored_slots_);
  out.put<std::int64_t>(transitions_);
  out.put_bytes(lengths_.data(), lengths_.size() * sizeof(int));
  // Only the slots in use: the buffer is filled from slot 0 upwards until it wraps.
  const std::size_t used = static_cast<std::size_t>(stored_slots_);
  const int T = dims_.max_episode_steps;
  out.put_bytes(observations_.data(), used * (T + 1) * dims_.observation * sizeof(float));
  out.put_bytes(achieved_goals_.data(), used * (T + 1) * dims_.goal * sizeof(double));
  out.put_bytes(goals_.data(), used * T * dims_.goal * sizeof(double));
  out.put_bytes(actions_.data(), used * T * dims_.action * sizeof(float));
  out.put_bytes(goal_switched_.data(), used * T);
}

void ReplayBuffer::load(ByteReader& in) {
  const auto dims = in.get<Dimensions>();
  if (dims.observation != dims_.observation || dims.goal != dims_.goal || dims.action != dims_.action ||
      dims.max_episode_steps != dims_.max_episode_steps)
    in.fail("a replay buffer of other dimensions");
  if (in.get<std::int32_t>() != slots_) in.fail("a replay buffer of another capacity");
  const int next = in.get<std::int32_t>(), stored = in.get<std::int32_t>();
  const auto transitions = in.get<std::int64_t>();
  if (next < 0 || next >= slots_ || stored < 0 || stored > slots_) in.fail("replay buffer positions out of range");
  std::vector<int> lengths(slots_);
  in.get_bytes(lengths.data(), lengths.size() * sizeof(int));
  std::int64_t total = 0;
  for (int s = 0; s < slots_; ++s) {
    if (lengths[s] < 0 || lengths[s] > dims_.max_episode_steps || (s >= stored && lengths[s] != 0))
      in.fail("replay buffer episode " + std::to_string(s) + " has length " + std::to_string(lengths[s]));
    total += lengths[s];
  }
  if (total != transitions) in.fail("replay buffer lengths do not add up to its transition count");
  const std::size_t used = static_cast<std::size_t>(stored);
  const int T = dims_.max_episode_steps;
  in.get_bytes(observations_.data(), used * (T + 1) * dims_.observation * sizeof(float));
  in.get_bytes(achieved_goals_.data(), used * (T + 1) * dims_.goal * sizeof(double));
  in.get_bytes(goals_.data(), used * T * dims_.goal * sizeof(double));
  in.get_bytes(actions_.data(), used * T * dims_.action * sizeof(float));
  in.get_bytes(goal_switched_.data(), used * T);
  next_slot_ = next;
  stored_slots_ = stored;
  transitions_ = transitions;
  lengths_ = std::move(lengths);
  if (priority_) {
    std::fill(priority_tree_.begin(), priority_tree_.end(), 0.0);
    for (int slot = 0; slot < stored_slots_; ++slot) {
      const Eigen::Map<const RowMatrix> ag(achieved_goals_.data() + static_cast<std::size_t>(slot) * (T + 1) * dims_.goal,
                                           lengths_[slot] + 1, dims_.goal);
      set_slot_priority(slot, checked_priority(priority_(ag)));
    }
  }
}

}  // namespace goalbench::learner
