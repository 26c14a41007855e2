// The gym / Gymnasium-Robotics Shadow-hand tasks (HandReach-v0 and the eight HandManipulate*-v0),
// run on their ORIGINAL MJCF models in MuJoCo (Debian libmujoco 2.2.2), with the Python
// environment's physics-facing logic rewritten in C++.
//
// The companion of fetch_reference.hpp: `goalbench bench physics` times it beside our own hand
// tasks, and the parity tests compare initial fingertip positions, settled object poses and the
// zero-action drop rate against it. Only the physics-facing part of the env is here (set-up,
// reset, action, observation); goal sampling and rewards live in our own tasks (the parameters
// they need are in HandTaskParams, for reference).
//
// What the Python env does, and what this class does in the same order (gym/envs/robotics,
// hand_env.py + hand/reach.py + hand/manipulate.py + robot_env.py + utils.py + rotations.py;
// /work/shared/reference/tasks.md section 5):
//
//   construction (robot_env.__init__ + _env_setup), once:
//     HandReach:  qpos of the 24 robot0:* joints <- reach.py's DEFAULT_INITIAL_QPOS (tasks.md
//                 5.2), mj_forward. No settling steps. initial_goal <- the five fingertip sites,
//                 palm_xpos <- body robot0:palm (kept as initial_fingertip_positions() and
//                 initial_palm_position()).
//     manipulate: initial_qpos is {} -> mj_forward only; the hand is flat (all joints 0) and the
//                 object at its XML pose.
//     then the whole mjData state is saved as the initial state (sim.get_state()).
//   reset (robot_env.reset -> _reset_sim, repeated until it returns True):
//     HandReach (RobotEnv._reset_sim): restore the initial state, mj_forward. Always accepted.
//     manipulate (ManipulateEnv._reset_sim), one attempt:
//       1. restore the initial state, mj_forward; (p, q) <- object:joint qpos
//       2. if randomize_initial_rotation (false for the pen), by target_rotation:
//            z:        offset = quat(U(-pi, pi) about z)
//            parallel: offset = quat_mul(quat(U(-pi, pi) about z), one of the 24 parallel
//                      rotations drawn uniformly). The 24 are gym's get_parallel_rotations()
//                      reproduced exactly (Euler multiples of pi/2 -> matrix -> canonical Euler,
//                      rounded, de-duplicated, in itertools.product order) -> euler2quat.
//            xyz:      offset = quat(U(-pi, pi) about a U(-1, 1)^3 axis, normalised) (not
//                      uniform on SO(3); gym even draws this axis from the global np.random)
//          q <- quat_mul(q, offset)   (the offset is applied in the object's own frame)
//       3. if randomize_initial_position and target_position != fixed: p += N(0, 0.005^2)^3
//       4. q /= |q|, object:joint qpos <- (p, q)   (no mj_forward here, as gym)
//       5. 10 times: _set_action(zeros(20)) (every servo at mid-range), sim.step() = 20 mj_step;
//          a MuJoCo warning during these steps (mujoco-py raises MujocoException) -> attempt
//          fails at once
//       6. is_on_palm: mj_forward, accept iff site object:center z > 0.04
//     gym retries forever; this class gives up with std::runtime_error after kMaxResetAttempts.
//   step (robot_env.step):
//     a = clip(action, -1, 1)
//     hand_env._set_action (relative_control = False for every task here):
//       ctrl = centre + a * half_range of actuator_ctrlrange, then clipped to the ctrlrange
//     sim.step() = 20 mj_step. No _step_callback for the hand. (A MuJoCo warning, which would
//     raise in mujoco-py, is only counted here: mujoco_warnings().)
//   observation (_get_obs), read from mjData as it is after the last mj_step:
//     utils.robot_get_obs: qpos and qvel of the joints whose names start with "robot", in model
//       order (24 hinges here; raw velocities, not multiplied by dt)
//     HandReach:  qpos (24) + qvel (24) + sites S_fftip, S_mftip, S_rftip, S_lftip, S_thtip = 63
//     manipulate: qpos (24) + qvel (24) + object:joint qvel (6) + object:joint qpos (7) = 61
//     achieved_goal: the 15 fingertip coordinates (reach), object:joint qpos (manipulate).
//
// Random numbers: numpy's stream (np_random, seeded through gym's seeding) cannot be matched, so
// the reset draws from a caller's std::mt19937 with std::uniform_real_distribution /
// std::normal_distribution / std::uniform_int_distribution, in gym's order (angle, parallel
// index, axis, position noise). Same seed -> the same reset, bit for bit; not gym's numbers.
//
// Deliberate differences from mujoco-py's MjSim.get_state/set_state: reset() also restores ctrl,
// act, qacc_warmstart and applied forces, so that a reset is exact (bit for bit). ctrl is
// overwritten by every step and every settling step anyway; qacc_warmstart only changes the
// solver's starting point (last-bit differences).
#pragma once

#include <Eigen/Core>

#include <filesystem>
#include <memory>
#include <random>
#include <string>
#include <string_view>
#include <vector>

namespace goalbench::reference {

// manipulate.py's target_position / target_rotation options.
enum class HandTargetPosition { kIgnore, kFixed, kRandom };
enum class HandTargetRotation { kIgnore, kFixed, kXyz, kZ, kParallel };

// The fixed parameters of one hand task, as in gym's registrations (gym/envs/__init__.py) and
// task classes (hand/reach.py, hand/manipulate.py); tasks.md 5.2 and 5.3.
struct HandTaskParams {
  std::string id;          // "HandReach-v0", "HandManipulateBlock-v0", ...
  std::string model_file;  // relative to the reference-assets folder
  bool reach = false;      // HandReach (no object) or a manipulate task
  HandTargetPosition target_position = HandTargetPosition::kIgnore;  // manipulate only
  HandTargetRotation target_rotation = HandTargetRotation::kIgnore;  // manipulate only
  bool randomize_initial_position = true;  // manipulate only
  bool randomize_initial_rotation = true;  // manipulate only (false for the pen)
  double distance_threshold = 0.01;
  double rotation_threshold = 0.1;  // manipulate only
  bool ignore_z_target_rotation = false;
  // Rows x, y, z: (low, high) of target_position = random's offset; manipulate only.
  Eigen::Matrix<double, 3, 2> target_position_range = Eigen::Matrix<double, 3, 2>::Zero();
  int episode_steps = 100;  // the TimeLimit of the registration: 50 for reach, 100 for manipulate
};

// "HandReach-v0", then the eight HandManipulate*-v0, in tasks.md's order.
const std::vector<std::string>& hand_reference_tasks();
// Throws std::invalid_argument (listing the known names) for an unknown task.
const HandTaskParams& hand_task_params(std::string_view task);

// The 24 axis-aligned rotations of gym's rotations.get_parallel_rotations() as quaternions
// (w, x, y, z), in gym's order (manipulate.py's parallel_quats).
const std::vector<Eigen::Vector4d>& hand_parallel_quaternions();

struct HandReferenceConfig {
  std::string task;                     // one of hand_reference_tasks()
  std::filesystem::path reference_dir;  // the reference-assets folder (holds gymnasium-robotics/)
};

// Switches for a manipulate reset, ANDed with the task's own randomize_initial_* flags. Turning
// both off gives the deterministic settled pose of tasks.md 5.3.
struct HandResetOptions {
  bool randomize_rotation = true;
  bool randomize_position = true;
};

// One MuJoCo model + data running one hand task the way the Python env does (see above).
// Not thread-safe; distinct objects may be used from distinct threads.
class HandReference {
 public:
  static constexpr int kSubsteps = 20;           // mj_step per env step (n_substeps)
  static constexpr int kActionDim = 20;          // actuators
  static constexpr int kRobotJoints = 24;        // robot0:* joints in the observation
  static constexpr int kSettleSteps = 10;        // zero-action env steps in a manipulate reset
  static constexpr double kOnPalmMinZ = 0.04;    // is_on_palm: object:center z must exceed this
  static constexpr int kMaxResetAttempts = 1000;  // gym: unbounded
  static constexpr int kFingertips = 5;          // ff, mf, rf, lf, th
  using Action = Eigen::Matrix<double, kActionDim, 1>;

  // Throws std::invalid_argument for an unknown task, std::runtime_error naming the file (and
  // MuJoCo's error text) if the model does not exist or does not load, or lacks a name the env
  // uses. Ends in the initial state (as after a reset without randomisation, but before any
  // settling: the manipulate object is still at its XML pose).
  explicit HandReference(const HandReferenceConfig& config);
  ~HandReference();
  // A moved-from object may only be destroyed or assigned to.
  HandReference(HandReference&&) noexcept;
  HandReference& operator=(HandReference&&) noexcept;
  HandReference(const HandReference&) = delete;
  HandReference& operator=(const HandReference&) = delete;

  // The env's reset (see above), drawing from `rng` (HandReach draws nothing). Throws
  // std::runtime_error if no attempt is accepted within kMaxResetAttempts.
  void reset(std::mt19937& rng, const HandResetOptions& options = {});
  // reset(std::mt19937(seed), options).
  void reset(unsigned seed, const HandResetOptions& options = {});

  // One env step (see above). Throws std::invalid_argument for a non-finite action.
  void step(const Action& action);

  // The task's `observation`: 63-D for HandReach, 61-D for manipulate (layout above).
  Eigen::VectorXd observation() const;
  // 15-D fingertip coordinates (reach) or the 7-D object:joint qpos (manipulate).
  Eigen::VectorXd achieved_goal() const;

  // object:joint qpos: position and quaternion (w, x, y, z), the current state; NaN for Reach.
  Eigen::Vector3d object_position() const;
  Eigen::Vector4d object_quaternion() const;
  // Site object:center (world) as mjData holds it (after mj_step: from the last sub-step's
  // kinematics); NaN for Reach.
  Eigen::Vector3d object_center() const;
  // Sites S_fftip, S_mftip, S_rftip, S_lftip, S_thtip (world), one column each.
  Eigen::Matrix<double, 3, kFingertips> fingertip_positions() const;
  Eigen::Vector3d palm_position() const;  // body robot0:palm
  // After _env_setup: reach.py's initial_goal (as 3x5) and palm_xpos.
  Eigen::Matrix<double, 3, kFingertips> initial_fingertip_positions() const;
  Eigen::Vector3d initial_palm_position() const;

  Eigen::VectorXd robot_qpos() const;  // 24, observation order
  Eigen::VectorXd robot_qvel() const;  // 24
  Eigen::VectorXd qpos() const;        // all of mjData qpos (nq)
  Eigen::VectorXd qvel() const;        // nv
  Eigen::VectorXd controls() const;    // mjData ctrl (20)
  Eigen::VectorXd ctrl_low() const;    // actuator_ctrlrange[:, 0]
  Eigen::VectorXd ctrl_high() const;   // actuator_ctrlrange[:, 1]

  // Attempts the last reset() needed (1 when the first was accepted; 1 for HandReach; 0 before
  // any reset).
  int last_reset_attempts() const;
  // Total number of MuJoCo warnings (bad qacc, solver, contact buffer ...) raised in this
  // object's mjData since construction, including rejected reset attempts; not reset by reset()
  // (kept by this class, since MuJoCo clears its counters when it resets mjData after bad qacc).
  int mujoco_warnings() const;

  const HandTaskParams& params() const;
  const std::string& task() const;
  const std::filesystem::path& model_path() const;
  int nq() const;
  int nv() const;
  int nu() const;
  double time() const;      // simulated seconds (restored by reset; a manipulate reset then settles)
  double dt() const;        // kSubsteps * timestep = 0.04
  double timestep() const;  // MuJoCo physics step, 0.002

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Times env steps: constructs the task (not timed), then runs `steps` env steps of uniform random
// actions in [-1, 1]^20 from std::mt19937(seed), resetting (from the same generator) every
// episode_steps (50 for reach, 100 for manipulate) as an episode does, and computing the
// observation after every step as the Python env does. As reference_env_steps_per_second does for
// Fetch, the resets are inside the timed loop: for manipulate each costs >= 10 env steps of
// physics (the settling), i.e. >= 10% on top of 100 steps. Returns env steps per second of wall
// time (std::chrono::steady_clock). Throws std::invalid_argument if steps < 1, and what
// HandReference's constructor throws.
double hand_reference_env_steps_per_second(const HandReferenceConfig& config, int steps,
                                           unsigned seed = 0);

}  // namespace goalbench::reference
