// The panda-gym tasks (-v3: PandaReach, PandaPush, PandaSlide, PandaPickAndPlace, PandaFlip,
// PandaStack) on the physics layer, with our own Panda URDF. Numbers: tasks.md §4 and docs/tasks.md.
#pragma once

#include "goalbench/tasks/env.hpp"
#include "panda_ik.hpp"

#include <memory>
#include <string>

namespace goalbench::tasks::panda {

enum class PandaTask { Reach, Push, Slide, PickAndPlace, Flip, Stack };

struct PandaConfig {
  std::string id;
  std::string details;
  PandaTask task = PandaTask::Reach;
  bool block_gripper = true;  // 3-D action and a 6-D robot observation (no finger width)
  int episode_steps = 50;
  double threshold = 0.05;
};

PandaConfig reach_config();
PandaConfig push_config();
PandaConfig slide_config();
PandaConfig pick_and_place_config();
PandaConfig flip_config();
PandaConfig stack_config();
std::vector<PandaConfig> all_configs();

// The task's spec and goals, without a world. Flip: 1 - <q_a, q_g>^2 per row (rows normalised
// first), sign-invariant; the others Euclidean.
TaskSpec task_spec(const PandaConfig& config);
GoalSpace goal_space(const PandaConfig& config);

// The arm: 7 revolute joints and two fingers; servos in that order.
constexpr int kArmJoints = 7;

class PandaEnv final : public Env {
 public:
  PandaEnv(const PandaConfig& config, const EnvOptions& options);

  Vector sample_goal(Rng& rng) const override;
  // Reach: a sphere of 2 cm; Push, PickAndPlace: a ghost cube; Slide: a ghost puck; Flip: a ghost
  // cube in the goal orientation, drawn where the cube is; Stack: two ghost cubes.
  std::vector<physics::Marker> goal_markers() const override;

  const PandaConfig& config() const { return config_; }
  physics::Vec3 ee_position() const;
  const DlsIk& ik() const { return *ik_; }
  // The arm joints' current values.
  Eigen::VectorXd arm_joints() const;

 protected:
  void initialize_episode(Rng& rng) override;
  void apply_action(const Vector& action) override;
  Vector observation_vector() const override;
  Vector achieved_goal() const override;

 private:
  physics::Scene build_scene() const;

  PandaConfig config_;
  int ee_link_ = 0, left_finger_ = 0, right_finger_ = 0;
  std::vector<int> arm_links_;
  std::vector<int> objects_;  // body indices of the task's objects
  std::unique_ptr<DlsIk> ik_;
  physics::State initial_state_;
};

// Scripted experts for the six tasks, written against the observation layout only. Null if `id`
// is not a Panda task.
std::unique_ptr<Policy> make_panda_expert(const std::string& id);

}  // namespace goalbench::tasks::panda
