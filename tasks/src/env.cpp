#include "goalbench/tasks/env.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace goalbench::tasks {

Env::Env(TaskSpec spec, const EnvOptions& options)
    : spec_(std::move(spec)),
      options_(options),
      terminate_on_success_(options.terminate_on_success.value_or(spec_.terminate_on_success)) {}

void Env::build_world(const physics::Scene& scene) { world_ = physics::make_world(scene, options_.backend); }

Observation Env::reset(std::uint64_t seed) {
  rng_.seed(seed);
  elapsed_ = 0;
  initialize_episode(rng_);
  goal_ = sample_goal(rng_);
  return observe();
}

StepResult Env::step(const Vector& action) {
  if (action.size() != spec_.action_dim)
    throw std::invalid_argument(spec_.id + ": action has " + std::to_string(action.size()) +
                                " entries, the task takes " + std::to_string(spec_.action_dim));
  for (Eigen::Index i = 0; i < action.size(); ++i)
    if (!std::isfinite(action[i]))
      throw std::invalid_argument(spec_.id + ": action entry " + std::to_string(i) + " is not finite (" +
                                  std::to_string(action[i]) + ")");
  apply_action(action.cwiseMax(-1.0).cwiseMin(1.0));
  world_->step(spec_.substeps);
  after_physics();
  ++elapsed_;
  StepResult r;
  r.observation = observe();
  const double d = goal_distance(r.observation.achieved_goal.transpose(), goal_.transpose())[0];
  r.is_success = d < spec_.distance_threshold;
  r.reward = r.is_success ? 0.0 : -1.0;
  r.terminated = terminate_on_success_ && r.is_success;
  r.truncated = elapsed_ >= spec_.max_episode_steps;
  return r;
}

void Env::check_goal_batches(const GoalBatch& achieved, const GoalBatch& desired) const {
  if (achieved.rows() != desired.rows() || achieved.cols() != spec_.goal_dim || desired.cols() != spec_.goal_dim)
    throw std::invalid_argument(spec_.id + ": goal batches must both be N x " + std::to_string(spec_.goal_dim) +
                                " (got " + std::to_string(achieved.rows()) + "x" + std::to_string(achieved.cols()) +
                                " and " + std::to_string(desired.rows()) + "x" + std::to_string(desired.cols()) + ")");
}

Vector Env::goal_distance(const GoalBatch& achieved, const GoalBatch& desired) const {
  check_goal_batches(achieved, desired);
  return (achieved - desired).rowwise().norm();
}

Vector Env::compute_reward(const GoalBatch& achieved, const GoalBatch& desired) const {
  return (goal_distance(achieved, desired).array() < spec_.distance_threshold).cast<double>() - 1.0;
}

Vector Env::is_success(const GoalBatch& achieved, const GoalBatch& desired) const {
  return (goal_distance(achieved, desired).array() < spec_.distance_threshold).cast<double>();
}

void Env::set_goal(const Vector& goal) {
  if (goal.size() != spec_.goal_dim)
    throw std::invalid_argument(spec_.id + ": goal has " + std::to_string(goal.size()) + " entries, the task's goals have " +
                                std::to_string(spec_.goal_dim));
  if (!goal.allFinite()) throw std::invalid_argument(spec_.id + ": goal has a non-finite entry");
  goal_ = goal;
}

Observation Env::observe() const { return {observation_vector(), achieved_goal(), goal_}; }

std::vector<physics::Marker> Env::goal_markers() const {
  if (goal_.size() != 3) return {};
  physics::Marker marker;
  marker.pose.position = goal_;
  marker.shape.type = physics::ShapeType::Sphere;
  marker.shape.size = physics::Vec3(0.02, 0.0, 0.0);
  marker.shape.rgba = {1.0f, 0.0f, 0.0f, 0.5f};
  marker.shape.collides = false;
  marker.shape.name = "goal";
  return {marker};
}

EnvState Env::save_state() const { return {world_->save(), goal_, elapsed_, rng_, save_task_state()}; }

void Env::restore_state(const EnvState& state) {
  world_->restore(state.physics);
  goal_ = state.desired_goal;
  elapsed_ = state.elapsed_steps;
  rng_ = state.rng;
  restore_task_state(state.task);
}

}  // namespace goalbench::tasks
