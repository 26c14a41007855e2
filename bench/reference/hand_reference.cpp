#include "goalbench/reference/hand_reference.hpp"

#include "goalbench/tasks/rotations.hpp"
#include "mujoco_model.hpp"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace goalbench::reference {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kPi = std::numbers::pi;

// hand/reach.py DEFAULT_INITIAL_QPOS (tasks.md 5.2), full precision.
constexpr std::array<std::pair<const char*, double>, 24> kReachInitialQpos = {{
    {"robot0:WRJ1", -0.16514339750464327},  {"robot0:WRJ0", -0.31973286565062153},
    {"robot0:FFJ3", 0.14340512546557435},   {"robot0:FFJ2", 0.32028208333591573},
    {"robot0:FFJ1", 0.7126053607727917},    {"robot0:FFJ0", 0.6705281001412586},
    {"robot0:MFJ3", 0.000246444303701037},  {"robot0:MFJ2", 0.3152655251085491},
    {"robot0:MFJ1", 0.7659800313729842},    {"robot0:MFJ0", 0.7323156897425923},
    {"robot0:RFJ3", 0.00038520700007378114}, {"robot0:RFJ2", 0.36743546201985233},
    {"robot0:RFJ1", 0.7119514095008576},    {"robot0:RFJ0", 0.6699446327514138},
    {"robot0:LFJ4", 0.0525442258033891},    {"robot0:LFJ3", -0.13615534724474673},
    {"robot0:LFJ2", 0.39872030433433003},   {"robot0:LFJ1", 0.7415570009679252},
    {"robot0:LFJ0", 0.704096378652974},     {"robot0:THJ4", 0.003673823825070126},
    {"robot0:THJ3", 0.5506291436028695},    {"robot0:THJ2", -0.014515151997119306},
    {"robot0:THJ1", -0.0015229223564485414}, {"robot0:THJ0", -0.7894883021600622},
}};

constexpr std::array<const char*, HandReference::kFingertips> kFingertipSites = {
    "robot0:S_fftip", "robot0:S_mftip", "robot0:S_rftip", "robot0:S_lftip", "robot0:S_thtip"};

// gym/envs/__init__.py registrations (tasks.md 5.3 table) and the task classes' arguments.
std::vector<HandTaskParams> make_task_table() {
  using P = HandTargetPosition;
  using R = HandTargetRotation;
  std::vector<HandTaskParams> t;

  HandTaskParams reach;
  reach.id = "HandReach-v0";
  reach.model_file = "gymnasium-robotics/hand/reach.xml";
  reach.reach = true;
  reach.randomize_initial_position = false;
  reach.randomize_initial_rotation = false;
  reach.distance_threshold = 0.01;
  reach.episode_steps = 50;
  t.push_back(reach);

  Eigen::Matrix<double, 3, 2> range;
  range << -0.04, 0.04, -0.06, 0.02, 0.0, 0.06;
  auto manipulate = [&](const char* name, const char* object, P position, R rotation) {
    HandTaskParams p;
    p.id = name;
    p.model_file = std::string("gymnasium-robotics/hand/manipulate_") + object + ".xml";
    p.reach = false;
    p.target_position = position;
    p.target_rotation = rotation;
    p.target_position_range = range;
    p.randomize_initial_position = true;
    const bool pen = std::string_view(object) == "pen";
    p.randomize_initial_rotation = !pen;
    p.ignore_z_target_rotation = pen;
    // tasks.md 5.3: 0.01 for the block and the egg, 0.05 for the pen.
    p.distance_threshold = pen ? 0.05 : 0.01;
    p.rotation_threshold = 0.1;
    p.episode_steps = 100;
    t.push_back(p);
  };
  manipulate("HandManipulateBlock-v0", "block", P::kRandom, R::kXyz);
  manipulate("HandManipulateBlockRotateZ-v0", "block", P::kIgnore, R::kZ);
  manipulate("HandManipulateBlockRotateParallel-v0", "block", P::kIgnore, R::kParallel);
  manipulate("HandManipulateBlockRotateXYZ-v0", "block", P::kIgnore, R::kXyz);
  manipulate("HandManipulateEgg-v0", "egg", P::kRandom, R::kXyz);
  manipulate("HandManipulateEggRotate-v0", "egg", P::kIgnore, R::kXyz);
  manipulate("HandManipulatePen-v0", "pen", P::kRandom, R::kXyz);
  manipulate("HandManipulatePenRotate-v0", "pen", P::kIgnore, R::kXyz);
  return t;
}

const std::vector<HandTaskParams>& task_table() {
  static const std::vector<HandTaskParams> table = make_task_table();
  return table;
}

// ---- gym rotations.py, the parts the reset uses (quaternions are (w, x, y, z)) ----------------

using tasks::quat_from_angle_and_axis;
using tasks::quat_mul;

// manipulate.py's parallel_quats: euler2quat of each of rotations.py's parallel rotations.
std::vector<Eigen::Vector4d> make_parallel_quaternions() {
  std::vector<Eigen::Vector4d> quats;
  for (const Eigen::Vector3d& r : tasks::get_parallel_rotations()) quats.push_back(tasks::euler2quat(r));
  return quats;
}

}  // namespace

const std::vector<std::string>& hand_reference_tasks() {
  static const std::vector<std::string> names = detail::task_names(task_table());
  return names;
}

const HandTaskParams& hand_task_params(std::string_view task) {
  return detail::find_task(task_table(), task, "hand");
}

const std::vector<Eigen::Vector4d>& hand_parallel_quaternions() {
  static const std::vector<Eigen::Vector4d> quats = make_parallel_quaternions();
  return quats;
}

struct HandReference::Impl {
  const HandTaskParams* params = nullptr;
  std::filesystem::path model_path;
  detail::ModelPtr model;
  detail::DataPtr data;

  // Ids and addresses looked up once.
  std::array<int, kFingertips> fingertip_sites{};
  int palm_body = -1;
  int object_site = -1;  // object:center
  int object_qposadr = -1, object_dofadr = -1;
  std::vector<int> robot_qposadr, robot_dofadr;  // utils.robot_get_obs order
  std::vector<double> ctrl_centre, ctrl_half_range, ctrl_low, ctrl_high;

  Eigen::Matrix<double, 3, kFingertips> initial_fingertips =
      Eigen::Matrix<double, 3, kFingertips>::Constant(kNaN);
  Eigen::Vector3d initial_palm = Eigen::Vector3d::Constant(kNaN);
  detail::SavedState initial;
  int last_reset_attempts = 0;

  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error("HandReference(" + params->id + ", '" + model_path.string() + "'): " + what);
  }

  int require_id(mjtObj type, const char* name, const char* kind) const {
    return detail::require_id(model.get(), type, name, kind, [this](const std::string& what) { fail(what); });
  }

  // MuJoCo's per-warning counters, as last seen, and the total of all increments seen. (mj_step
  // clears the counters when it resets mjData after a bad qpos/qvel/qacc, so the total is kept
  // here rather than read from mjData.)
  std::array<int, mjNWARNING> warnings_seen{};
  int warnings_total = 0;

  // Folds the counters' changes since the last call into warnings_total; true if any changed.
  bool poll_warnings() {
    bool changed = false;
    for (int i = 0; i < mjNWARNING; ++i) {
      const int n = data->warning[i].number;
      int& seen = warnings_seen[static_cast<std::size_t>(i)];
      if (n == seen) continue;
      warnings_total += n > seen ? n - seen : n;
      seen = n;
      changed = true;
    }
    return changed;
  }

  // n mj_step; false if MuJoCo warned (checked after every mj_step), and then at once if
  // stop_on_warning.
  bool physics_steps(int n, bool stop_on_warning) {
    bool clean = true;
    for (int i = 0; i < n; ++i) {
      mj_step(model.get(), data.get());
      if (poll_warnings()) {
        clean = false;
        if (stop_on_warning) break;
      }
    }
    return clean;
  }

  // hand_env._set_action with relative_control = False; a is already clipped to [-1, 1].
  void set_action(const double* a) {
    for (int i = 0; i < model->nu; ++i) {
      const double c = ctrl_centre[static_cast<std::size_t>(i)] + a[i] * ctrl_half_range[static_cast<std::size_t>(i)];
      data->ctrl[i] = std::clamp(c, ctrl_low[static_cast<std::size_t>(i)], ctrl_high[static_cast<std::size_t>(i)]);
    }
  }



  Eigen::Vector3d site_pos(int site) const { return detail::site_position(data.get(), site); }

  Eigen::Matrix<double, 3, kFingertips> fingertips() const {
    Eigen::Matrix<double, 3, kFingertips> f;
    for (int k = 0; k < kFingertips; ++k) f.col(k) = site_pos(fingertip_sites[static_cast<std::size_t>(k)]);
    return f;
  }

  // One attempt of ManipulateEnv._reset_sim; true if accepted.
  bool manipulate_reset_attempt(std::mt19937& rng, const HandResetOptions& options) {
    const HandTaskParams& p = *params;
    initial.restore(data.get());
    mj_forward(model.get(), data.get());
    mjtNum* object_qpos = data->qpos + object_qposadr;
    Eigen::Vector3d pos(object_qpos[0], object_qpos[1], object_qpos[2]);
    Eigen::Vector4d quat(object_qpos[3], object_qpos[4], object_qpos[5], object_qpos[6]);

    std::uniform_real_distribution<double> angle_dist(-kPi, kPi);
    if (p.randomize_initial_rotation && options.randomize_rotation) {
      const Eigen::Vector3d z_axis(0.0, 0.0, 1.0);
      switch (p.target_rotation) {
        case HandTargetRotation::kZ:
          quat = quat_mul(quat, quat_from_angle_and_axis(angle_dist(rng), z_axis));
          break;
        case HandTargetRotation::kParallel: {
          const Eigen::Vector4d z_quat = quat_from_angle_and_axis(angle_dist(rng), z_axis);
          const auto& parallel = hand_parallel_quaternions();
          std::uniform_int_distribution<std::size_t> pick(0, parallel.size() - 1);
          quat = quat_mul(quat, quat_mul(z_quat, parallel[pick(rng)]));
          break;
        }
        case HandTargetRotation::kXyz:
        case HandTargetRotation::kIgnore: {
          const double angle = angle_dist(rng);
          std::uniform_real_distribution<double> axis_dist(-1.0, 1.0);
          Eigen::Vector3d axis = Eigen::Vector3d::Zero();
          while (!(axis.norm() > 1e-12)) axis = {axis_dist(rng), axis_dist(rng), axis_dist(rng)};  // numpy: NaN
          quat = quat_mul(quat, quat_from_angle_and_axis(angle, axis));
          break;
        }
        case HandTargetRotation::kFixed:
          break;
      }
    }
    if (p.randomize_initial_position && options.randomize_position && p.target_position != HandTargetPosition::kFixed) {
      std::normal_distribution<double> noise(0.0, 0.005);
      for (int k = 0; k < 3; ++k) pos[k] += noise(rng);
    }
    quat /= quat.norm();
    for (int k = 0; k < 3; ++k) object_qpos[k] = pos[k];
    for (int k = 0; k < 4; ++k) object_qpos[3 + k] = quat[k];

    const Action zero = Action::Zero();
    for (int i = 0; i < kSettleSteps; ++i) {
      set_action(zero.data());
      // mujoco-py's MjSim.step() (nsubsteps = 20); a warning is its MujocoException.
      if (!physics_steps(kSubsteps, /*stop_on_warning=*/true)) return false;
    }
    mj_forward(model.get(), data.get());  // is_on_palm
    poll_warnings();
    return site_pos(object_site).z() > kOnPalmMinZ;
  }
};

HandReference::HandReference(const HandReferenceConfig& config) : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  detail::open_reference(s, hand_task_params(config.task), config.reference_dir);
  const HandTaskParams& p = *s.params;
  const mjModel* m = s.model.get();

  // Names the env uses.
  for (std::size_t k = 0; k < kFingertipSites.size(); ++k)
    s.fingertip_sites[k] = s.require_id(mjOBJ_SITE, kFingertipSites[k], "site");
  s.palm_body = s.require_id(mjOBJ_BODY, "robot0:palm", "body");
  if (!p.reach) {
    s.object_site = s.require_id(mjOBJ_SITE, "object:center", "site");
    const int j = s.require_id(mjOBJ_JOINT, "object:joint", "joint");
    if (m->jnt_type[j] != mjJNT_FREE) s.fail("joint 'object:joint' is not a free joint");
    s.object_qposadr = m->jnt_qposadr[j];
    s.object_dofadr = m->jnt_dofadr[j];
  }
  // utils.robot_get_obs: the joints whose names start with "robot", in model order.
  for (int j = 0; j < m->njnt; ++j) {
    const char* name = mj_id2name(m, mjOBJ_JOINT, j);
    if (!name || !std::string_view(name).starts_with("robot")) continue;
    if (m->jnt_type[j] != mjJNT_HINGE && m->jnt_type[j] != mjJNT_SLIDE)
      s.fail(std::string("robot joint '") + name + "' is not a hinge or slide");
    s.robot_qposadr.push_back(m->jnt_qposadr[j]);
    s.robot_dofadr.push_back(m->jnt_dofadr[j]);
  }
  if (static_cast<int>(s.robot_qposadr.size()) != kRobotJoints)
    s.fail("expected " + std::to_string(kRobotJoints) + " joints named robot*, found " +
           std::to_string(s.robot_qposadr.size()));
  if (m->nu != kActionDim)
    s.fail("expected " + std::to_string(kActionDim) + " actuators, found " + std::to_string(m->nu));
  for (int i = 0; i < m->nu; ++i) {
    const double lo = m->actuator_ctrlrange[2 * i], hi = m->actuator_ctrlrange[2 * i + 1];
    s.ctrl_low.push_back(lo);
    s.ctrl_high.push_back(hi);
    s.ctrl_centre.push_back((hi + lo) / 2.0);
    s.ctrl_half_range.push_back((hi - lo) / 2.0);
  }

  // _env_setup.
  if (p.reach) {
    for (const auto& [name, value] : kReachInitialQpos) {
      const int j = s.require_id(mjOBJ_JOINT, name, "joint");
      s.data->qpos[m->jnt_qposadr[j]] = value;
    }
  }
  mj_forward(s.model.get(), s.data.get());
  s.initial_fingertips = s.fingertips();
  s.initial_palm = Eigen::Map<const Eigen::Vector3d>(s.data->xpos + 3 * s.palm_body);
  s.initial.save(s.model.get(), s.data.get());
}

HandReference::~HandReference() = default;
HandReference::HandReference(HandReference&&) noexcept = default;
HandReference& HandReference::operator=(HandReference&&) noexcept = default;

void HandReference::reset(std::mt19937& rng, const HandResetOptions& options) {
  Impl& s = *impl_;
  if (s.params->reach) {  // RobotEnv._reset_sim
    s.initial.restore(s.data.get());
    mj_forward(s.model.get(), s.data.get());
    s.last_reset_attempts = 1;
    return;
  }
  for (int attempt = 1; attempt <= kMaxResetAttempts; ++attempt) {
    if (s.manipulate_reset_attempt(rng, options)) {
      s.last_reset_attempts = attempt;
      return;
    }
  }
  s.last_reset_attempts = kMaxResetAttempts;
  s.fail("no reset attempt accepted in " + std::to_string(kMaxResetAttempts) + " (object:center z never above " +
         std::to_string(kOnPalmMinZ) + " after settling)");
}

void HandReference::reset(unsigned seed, const HandResetOptions& options) {
  std::mt19937 rng(seed);
  reset(rng, options);
}

void HandReference::step(const Action& action) {
  Impl& s = *impl_;
  if (!action.allFinite()) throw std::invalid_argument("HandReference::step: non-finite action");
  const Action a = action.cwiseMax(-1.0).cwiseMin(1.0);
  s.set_action(a.data());
  // A warning is counted (mujoco_warnings()) and does not stop the step; mujoco-py would raise.
  s.physics_steps(kSubsteps, /*stop_on_warning=*/false);
}

Eigen::VectorXd HandReference::observation() const {
  const Impl& s = *impl_;
  const mjData* d = s.data.get();
  const bool reach = s.params->reach;
  Eigen::VectorXd obs(reach ? 2 * kRobotJoints + 3 * kFingertips : 2 * kRobotJoints + 6 + 7);
  int at = 0;
  for (int adr : s.robot_qposadr) obs[at++] = d->qpos[adr];
  for (int adr : s.robot_dofadr) obs[at++] = d->qvel[adr];
  if (reach) {
    for (int site : s.fingertip_sites)
      for (int k = 0; k < 3; ++k) obs[at++] = d->site_xpos[3 * site + k];
  } else {
    for (int k = 0; k < 6; ++k) obs[at++] = d->qvel[s.object_dofadr + k];
    for (int k = 0; k < 7; ++k) obs[at++] = d->qpos[s.object_qposadr + k];
  }
  return obs;
}

Eigen::VectorXd HandReference::achieved_goal() const {
  const Impl& s = *impl_;
  if (s.params->reach) {
    const Eigen::Matrix<double, 3, kFingertips> f = s.fingertips();
    return Eigen::Map<const Eigen::VectorXd>(f.data(), 3 * kFingertips);
  }
  return Eigen::Map<const Eigen::VectorXd>(s.data->qpos + s.object_qposadr, 7);
}

Eigen::Vector3d HandReference::object_position() const {
  if (impl_->object_qposadr < 0) return Eigen::Vector3d::Constant(kNaN);
  return Eigen::Map<const Eigen::Vector3d>(impl_->data->qpos + impl_->object_qposadr);
}

Eigen::Vector4d HandReference::object_quaternion() const {
  if (impl_->object_qposadr < 0) return Eigen::Vector4d::Constant(kNaN);
  return Eigen::Map<const Eigen::Vector4d>(impl_->data->qpos + impl_->object_qposadr + 3);
}

Eigen::Vector3d HandReference::object_center() const {
  if (impl_->object_site < 0) return Eigen::Vector3d::Constant(kNaN);
  return impl_->site_pos(impl_->object_site);
}

Eigen::Matrix<double, 3, HandReference::kFingertips> HandReference::fingertip_positions() const {
  return impl_->fingertips();
}

Eigen::Vector3d HandReference::palm_position() const {
  return Eigen::Map<const Eigen::Vector3d>(impl_->data->xpos + 3 * impl_->palm_body);
}

Eigen::Matrix<double, 3, HandReference::kFingertips> HandReference::initial_fingertip_positions() const {
  return impl_->initial_fingertips;
}
Eigen::Vector3d HandReference::initial_palm_position() const { return impl_->initial_palm; }

Eigen::VectorXd HandReference::robot_qpos() const {
  Eigen::VectorXd v(kRobotJoints);
  for (int i = 0; i < kRobotJoints; ++i) v[i] = impl_->data->qpos[impl_->robot_qposadr[static_cast<std::size_t>(i)]];
  return v;
}
Eigen::VectorXd HandReference::robot_qvel() const {
  Eigen::VectorXd v(kRobotJoints);
  for (int i = 0; i < kRobotJoints; ++i) v[i] = impl_->data->qvel[impl_->robot_dofadr[static_cast<std::size_t>(i)]];
  return v;
}
Eigen::VectorXd HandReference::qpos() const {
  return Eigen::Map<const Eigen::VectorXd>(impl_->data->qpos, impl_->model->nq);
}
Eigen::VectorXd HandReference::qvel() const {
  return Eigen::Map<const Eigen::VectorXd>(impl_->data->qvel, impl_->model->nv);
}
Eigen::VectorXd HandReference::controls() const {
  return Eigen::Map<const Eigen::VectorXd>(impl_->data->ctrl, impl_->model->nu);
}
Eigen::VectorXd HandReference::ctrl_low() const {
  return Eigen::Map<const Eigen::VectorXd>(impl_->ctrl_low.data(), impl_->model->nu);
}
Eigen::VectorXd HandReference::ctrl_high() const {
  return Eigen::Map<const Eigen::VectorXd>(impl_->ctrl_high.data(), impl_->model->nu);
}

int HandReference::last_reset_attempts() const { return impl_->last_reset_attempts; }
int HandReference::mujoco_warnings() const { return impl_->warnings_total; }

const HandTaskParams& HandReference::params() const { return *impl_->params; }
const std::string& HandReference::task() const { return impl_->params->id; }
const std::filesystem::path& HandReference::model_path() const { return impl_->model_path; }
int HandReference::nq() const { return impl_->model->nq; }
int HandReference::nv() const { return impl_->model->nv; }
int HandReference::nu() const { return impl_->model->nu; }
double HandReference::time() const { return impl_->data->time; }
double HandReference::dt() const { return kSubsteps * impl_->model->opt.timestep; }
double HandReference::timestep() const { return impl_->model->opt.timestep; }

double hand_reference_env_steps_per_second(const HandReferenceConfig& config, int steps, unsigned seed) {
  if (steps < 1) throw std::invalid_argument("hand_reference_env_steps_per_second: steps must be >= 1");
  HandReference env(config);
  const int episode_steps = std::max(1, env.params().episode_steps);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> action_dist(-1.0, 1.0);

  double checksum = 0.0;  // keeps the observations from being optimised away
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < steps; ++i) {
    if (i % episode_steps == 0) env.reset(rng);
    HandReference::Action a;
    for (int k = 0; k < HandReference::kActionDim; ++k) a[k] = action_dist(rng);
    env.step(a);
    checksum += env.observation()[0];
  }
  const auto t1 = std::chrono::steady_clock::now();
  volatile double sink = checksum;
  (void)sink;
  const double seconds = std::chrono::duration<double>(t1 - t0).count();
  return seconds > 0.0 ? steps / seconds : std::numeric_limits<double>::infinity();
}

}  // namespace goalbench::reference
