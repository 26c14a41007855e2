// The Fetch tasks of Gymnasium-Robotics (FetchReach, FetchPush, FetchSlide, FetchPickAndPlace, -v1)
// rebuilt on the physics layer: the reference numbers are in docs/tasks.md and tasks.md §3.
#pragma once

#include "goalbench/tasks/env.hpp"
#include "goalbench/tasks/fetch_params.hpp"

#include <string>

namespace goalbench::tasks::fetch {

// gym's parameters of the task (shared with the MuJoCo reference), and how we build it.
struct FetchConfig : FetchParams {
  std::string details;  // what the task asks, for `goalbench list --details`
  bool puck = false;    // Slide: a cylinder on a long low-friction table
  // How far below its resting height the object begins each episode (m). The reference puts its
  // block at initial_qpos' z = 0.4, half inside the table, and its ten settling steps leave it
  // 0.082 mm short of where it rests, still rising (Push, PickAndPlace; Slide's puck starts at
  // rest). So an episode the robot never touches has its block rise by that much, which is all the
  // energy-based replay of the suite's recipe sees of it: docs/results.md, "FetchPush's learning speed".
  double object_start_below_rest = 0.0;
};

FetchConfig reach_config();
FetchConfig push_config();
FetchConfig slide_config();
FetchConfig pick_and_place_config();

// The task's spec and goals, without a world.
TaskSpec task_spec(const FetchConfig& config);
GoalSpace goal_space(const FetchConfig& config);  // Euclidean, 5 cm

class FetchEnv final : public Env {
 public:
  FetchEnv(const FetchConfig& config, const EnvOptions& options);

  Vector sample_goal(Rng& rng) const override;
  const physics::Vec3& initial_gripper_position() const { return initial_gripper_; }
  double height_offset() const { return height_offset_; }
  // The grip frame's position, as observed (achieved goal of Reach).
  physics::Vec3 grip_position() const;

 protected:
  void initialize_episode(Rng& rng) override;
  void apply_action(const Vector& action) override;
  void after_physics() override;
  Vector observation_vector() const override;
  Vector achieved_goal() const override;

 private:
  physics::Scene build_scene() const;
  void settle_initial_state();

  FetchConfig config_;
  int robot_ = 0, object_ = -1;
  int gripper_link_ = 0, grip_link_ = 0, r_finger_ = 0, l_finger_ = 0;
  physics::Vec3 initial_gripper_ = physics::Vec3::Zero();
  double height_offset_ = 0.0;
  physics::State initial_state_;
};

}  // namespace goalbench::tasks::fetch
