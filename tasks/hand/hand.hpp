// The Shadow Dexterous Hand tasks of gym robotics (HandReach-v0 and the eight HandManipulate
// tasks) rebuilt on the physics layer from the project's own hand URDF. Numbers: tasks.md §5 and
// docs/tasks.md.
#pragma once

#include "goalbench/tasks/env.hpp"
#include "goalbench/tasks/hand_goals.hpp"

#include <array>
#include <string>
#include <vector>

namespace goalbench::tasks::hand {

// What the 20 actions mean. Absolute (every registered task): ctrl = centre + a * half range of
// each actuator. Relative: the centre is the joint's current angle (plus the distal angle for the
// four coupled middle joints), the reference's relative_control.
enum class Control { Absolute, Relative };

// The hand as every hand task places it: the project's URDF at the reference mount pose.
const physics::Articulation& mounted_hand();

// The hand, its 20 position servos and its coupled distal joints, shared by every hand task.
class HandEnv : public Env {
 public:
  static constexpr int kJoints = 24;
  static constexpr int kActuators = 20;
  static constexpr int kTips = 5;  // ff, mf, rf, lf, th

  // Joint angles and velocities in the reference's qpos order (WRJ1, WRJ0, FFJ3 ... THJ0).
  Eigen::Matrix<double, kJoints, 1> joint_positions() const;
  Eigen::Matrix<double, kJoints, 1> joint_velocities() const;
  // Puts the joints at q at rest (a write for resets and tests; the servos keep their targets).
  void set_joint_positions(const Eigen::Matrix<double, kJoints, 1>& q);
  // Puts the joints at q moving at v (bench/hand_transplant.cpp starts a step from another
  // backend's state with it).
  void set_joint_state(const Eigen::Matrix<double, kJoints, 1>& q, const Eigen::Matrix<double, kJoints, 1>& v);
  // Fingertip positions (the reference's S_fftip ... S_thtip sites), world frame, in that order.
  std::array<physics::Vec3, kTips> tip_positions() const;
  physics::Vec3 palm_position() const;
  // The servo target of each actuator that the last action set.
  Eigen::Matrix<double, kActuators, 1> controls() const;

 protected:
  HandEnv(TaskSpec spec, GoalSpace goals, const EnvOptions& options, Control control);
  // The scene: the hand at the reference mount, its servos and tendons, a floor at `floor_z`.
  physics::Scene hand_scene(double floor_z) const;
  // Records the indices of the built world; call once after build_world().
  void bind_hand();

  void apply_action(const Vector& action) override;
  Vector hand_observation() const;  // qpos (24) then qvel (24)

  int robot_ = 0;

 private:
  Control control_;
  std::array<int, kJoints> joint_links_{};
  std::array<int, kActuators> actuator_joint_{};  // index into the 24 joints
  std::array<int, kTips> tip_links_{};
  int palm_link_ = 0;
};

// HandReach-v0's spec and goals, without a world: Euclidean over the 15-D goal, 1 cm.
TaskSpec hand_reach_spec();
GoalSpace hand_reach_goal_space();

class HandReachEnv final : public HandEnv {
 public:
  explicit HandReachEnv(const EnvOptions& options, Control control = Control::Absolute);

  Vector sample_goal(Rng& rng) const override;
  std::vector<physics::Marker> goal_markers() const override;
  // The tips' positions at the initial pose: the goal's "stay" part and its 10% "go back" goal.
  const std::array<physics::Vec3, kTips>& initial_tips() const { return initial_tips_; }

 protected:
  void initialize_episode(Rng& rng) override;
  Vector observation_vector() const override;
  Vector achieved_goal() const override;

 private:
  physics::State initial_state_;
  std::array<physics::Vec3, kTips> initial_tips_{};
  physics::Vec3 initial_palm_ = physics::Vec3::Zero();
};

enum class HandObject { Block, Egg, Pen };

struct ManipulateConfig {
  std::string id;
  std::string details;
  HandObject object = HandObject::Block;
  ManipulateGoalSpec goal;
  bool randomize_initial_rotation = true;
  Control control = Control::Absolute;
};

// The eight registered HandManipulate tasks.
std::vector<ManipulateConfig> manipulate_configs();

// The goal is the object's pose, 7-D: position, then quaternion (w, x, y, z). Success needs the
// position within distance_threshold (unless ignored) and the rotation within rotation_threshold,
// so the goal space's distance is the larger of the two distances, each over its threshold, and
// the spec's distance_threshold is 1: success is exactly distance < 1.
TaskSpec task_spec(const ManipulateConfig& config);
GoalSpace goal_space(const ManipulateConfig& config);

class HandManipulateEnv final : public HandEnv {
 public:
  HandManipulateEnv(const ManipulateConfig& config, const EnvOptions& options);

  Vector sample_goal(Rng& rng) const override;
  std::vector<physics::Marker> goal_markers() const override;
  const ManipulateConfig& config() const { return config_; }
  // The object's quaternion (w, x, y, z), continuous in time as MuJoCo's free joint keeps it: after
  // a full turn it has the opposite sign, which the reference's rotation distance sees.
  const Eigen::Vector4d& object_quaternion() const { return object_quat_; }
  // Where the object was after the reset's settling: the centre of the position goals.
  const physics::Vec3& start_position() const { return start_position_; }
  // Resets tried before one was accepted (object centre above z = 0.04), in the last reset.
  int reset_attempts() const { return reset_attempts_; }

 protected:
  void initialize_episode(Rng& rng) override;
  void after_physics() override;
  Vector observation_vector() const override;
  Vector achieved_goal() const override;
  std::vector<double> save_task_state() const override;
  void restore_task_state(const std::vector<double>& state) override;

 private:
  physics::Scene build_scene() const;
  physics::Shape object_shape() const;
  void track_object_quaternion();

  ManipulateConfig config_;
  int object_ = 0;
  physics::State initial_state_;
  Eigen::Vector4d object_quat_ = Eigen::Vector4d(1, 0, 0, 0);
  physics::Vec3 start_position_ = physics::Vec3::Zero();
  int reset_attempts_ = 0;
};

}  // namespace goalbench::tasks::hand
