#include "goalbench/reference/fetch_reference.hpp"

#include "mujoco_model.hpp"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <random>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace goalbench::reference {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The four tasks: our tasks' parameters (gym fetch/{reach,push,slide,pick_and_place}.py, tasks.md
// 3.1 and 3.6), each with its model.
std::vector<FetchTaskParams> make_task_table() {
  const std::pair<const char*, const char*> models[] = {{"FetchReach-v1", "reach.xml"},
                                                        {"FetchPush-v1", "push.xml"},
                                                        {"FetchSlide-v1", "slide.xml"},
                                                        {"FetchPickAndPlace-v1", "pick_and_place.xml"}};
  std::vector<FetchTaskParams> t;
  for (const tasks::fetch::FetchParams& params : tasks::fetch::fetch_params()) {
    FetchTaskParams p;
    static_cast<tasks::fetch::FetchParams&>(p) = params;
    for (const auto& [id, model] : models)
      if (p.id == id) p.model_file = std::string("gymnasium-robotics/fetch/") + model;
    if (p.model_file.empty()) throw std::logic_error("FetchReference: no model for " + p.id);
    t.push_back(std::move(p));
  }
  return t;
}

const std::vector<FetchTaskParams>& task_table() {
  static const std::vector<FetchTaskParams> table = make_task_table();
  return table;
}

// Appends v to obs at *at. (Eigen's comma initialiser of fixed 3-vectors into a VectorXd trips a
// false -Warray-bounds in GCC 12 with AVX-512.)
template <class V>
void put(Eigen::VectorXd& obs, int& at, const V& v) {
  for (Eigen::Index i = 0; i < v.size(); ++i) obs[at++] = v[i];
}

}  // namespace

const std::vector<std::string>& fetch_reference_tasks() {
  static const std::vector<std::string> names = detail::task_names(task_table());
  return names;
}

const FetchTaskParams& fetch_task_params(std::string_view task) {
  return detail::find_task(task_table(), task, "Fetch");
}

struct FetchReference::Impl {
  const FetchTaskParams* params = nullptr;
  std::filesystem::path model_path;
  detail::ModelPtr model;
  detail::DataPtr data;

  // Ids and addresses looked up once.
  int grip_site = -1, object_site = -1;
  int gripper_body = -1, mocap_body = -1, mocap_id = -1;
  int object_qposadr = -1;
  std::array<int, 2> finger_qposadr{-1, -1};  // the last two "robot*" joints: right, left
  std::array<int, 2> finger_dofadr{-1, -1};
  struct Weld {
    int mocap_id;
    int body;
  };
  std::vector<Weld> welds;  // (mocap, welded body) pairs, reset_mocap2body_xpos

  Eigen::Vector3d initial_gripper_xpos = Eigen::Vector3d::Constant(kNaN);
  double height_offset = kNaN;
  detail::SavedState initial;

  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error("FetchReference(" + params->id + ", '" + model_path.string() +
                             "'): " + what);
  }

  int require_id(mjtObj type, const char* name, const char* kind) const {
    return detail::require_id(model.get(), type, name, kind, [this](const std::string& what) { fail(what); });
  }

  void set_joint_qpos(const char* name, const double* values, int n) {
    const int j = require_id(mjOBJ_JOINT, name, "joint");
    const int width = model->jnt_type[j] == mjJNT_FREE ? 7 : model->jnt_type[j] == mjJNT_BALL ? 4 : 1;
    if (width != n) fail(std::string("joint '") + name + "' has an unexpected type");
    std::copy(values, values + n, data->qpos + model->jnt_qposadr[j]);
  }

  // gym utils.reset_mocap_welds: every weld's relative pose becomes the identity. In MuJoCo
  // 2.2.2 a weld's eq_data is anchor(3), relpose pos(3), relpose quat(4), torquescale(1);
  // Gymnasium-Robotics writes eq_data[0:7] = (0,0,0, 0,0,0, 1), which leaves quat[1:4] at the
  // compiled (0,0,0) and torquescale at 1. We write all of anchor, relpos and relquat.
  void reset_mocap_welds() {
    for (int i = 0; i < model->neq; ++i) {
      if (model->eq_type[i] != mjEQ_WELD) continue;
      mjtNum* e = model->eq_data + static_cast<std::ptrdiff_t>(i) * mjNEQDATA;
      const mjtNum identity[10] = {0, 0, 0, 0, 0, 0, 1, 0, 0, 0};
      std::copy(identity, identity + 10, e);
    }
    mj_forward(model.get(), data.get());
  }

  // gym utils.reset_mocap2body_xpos: mocap pose <- the welded body's pose as it is in mjData.
  void reset_mocap2body_xpos() {
    for (const Weld& w : welds) {
      std::copy(data->xpos + 3 * w.body, data->xpos + 3 * w.body + 3, data->mocap_pos + 3 * w.mocap_id);
      std::copy(data->xquat + 4 * w.body, data->xquat + 4 * w.body + 4,
                data->mocap_quat + 4 * w.mocap_id);
    }
  }

  void physics_steps(int n) {
    for (int i = 0; i < n; ++i) mj_step(model.get(), data.get());
  }


  Eigen::Vector3d site_pos(int site) const { return detail::site_position(data.get(), site); }

  // mujoco-py's get_site_xvelp / get_site_xvelr: the site Jacobian times qvel.
  void site_velocity(int site, Eigen::Vector3d* linear, Eigen::Vector3d* angular) const {
    const int nv = model->nv;
    std::vector<mjtNum> jacp(static_cast<std::size_t>(3 * nv)), jacr(static_cast<std::size_t>(3 * nv));
    mj_jacSite(model.get(), data.get(), jacp.data(), jacr.data(), site);
    if (linear) mju_mulMatVec(linear->data(), jacp.data(), data->qvel, 3, nv);
    if (angular) mju_mulMatVec(angular->data(), jacr.data(), data->qvel, 3, nv);
  }
};

FetchReference::FetchReference(const FetchReferenceConfig& config) : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  detail::open_reference(s, fetch_task_params(config.task), config.reference_dir);
  const FetchTaskParams& p = *s.params;
  const mjModel* m = s.model.get();

  // Names the env uses.
  s.grip_site = s.require_id(mjOBJ_SITE, "robot0:grip", "site");
  s.gripper_body = s.require_id(mjOBJ_BODY, "robot0:gripper_link", "body");
  s.mocap_body = s.require_id(mjOBJ_BODY, "robot0:mocap", "body");
  s.mocap_id = m->body_mocapid[s.mocap_body];
  if (s.mocap_id < 0) s.fail("body 'robot0:mocap' is not a mocap body");
  if (p.has_object) {
    s.object_site = s.require_id(mjOBJ_SITE, "object0", "site");
    const int j = s.require_id(mjOBJ_JOINT, "object0:joint", "joint");
    if (m->jnt_type[j] != mjJNT_FREE) s.fail("joint 'object0:joint' is not a free joint");
    s.object_qposadr = m->jnt_qposadr[j];
  }
  // utils.robot_get_obs: the joints whose names start with "robot", in model order; the
  // observation's finger entries are the last two of them.
  std::vector<int> robot_joints;
  for (int j = 0; j < m->njnt; ++j) {
    const char* name = mj_id2name(m, mjOBJ_JOINT, j);
    if (name && std::string_view(name).starts_with("robot")) robot_joints.push_back(j);
  }
  if (robot_joints.size() < 2) s.fail("fewer than two joints named robot*");
  for (int k = 0; k < 2; ++k) {
    const int j = robot_joints[robot_joints.size() - 2 + static_cast<std::size_t>(k)];
    s.finger_qposadr[static_cast<std::size_t>(k)] = m->jnt_qposadr[j];
    s.finger_dofadr[static_cast<std::size_t>(k)] = m->jnt_dofadr[j];
  }
  for (int i = 0; i < m->neq; ++i) {
    if (m->eq_type[i] != mjEQ_WELD) continue;
    const int b1 = m->eq_obj1id[i], b2 = m->eq_obj2id[i];
    if (m->body_mocapid[b1] >= 0)
      s.welds.push_back({m->body_mocapid[b1], b2});
    else if (m->body_mocapid[b2] >= 0)
      s.welds.push_back({m->body_mocapid[b2], b1});
    else
      s.fail("a weld joins two bodies that are not mocap bodies");
  }
  if (s.welds.empty()) s.fail("no mocap weld");

  // _env_setup.
  // A model without the base's slides (a copy with the base fixed, for experiments on the model,
  // docs/results.md "FetchPush's learning speed") keeps its base where the model puts it.
  if (mj_name2id(m, mjOBJ_JOINT, "robot0:slide0") >= 0) {
    const double slides[3] = {p.base_slide_x, tasks::fetch::kBaseSlideY, 0.0};
    s.set_joint_qpos("robot0:slide0", &slides[0], 1);
    s.set_joint_qpos("robot0:slide1", &slides[1], 1);
    s.set_joint_qpos("robot0:slide2", &slides[2], 1);
  }
  if (p.has_object) {
    Eigen::Matrix<double, 7, 1> object_qpos;  // upright at its start
    object_qpos << p.object_start, 1.0, 0.0, 0.0, 0.0;
    s.set_joint_qpos("object0:joint", object_qpos.data(), 7);
  }
  s.reset_mocap_welds();                     // includes mj_forward
  mj_forward(s.model.get(), s.data.get());  // _env_setup's own forward

  const Eigen::Vector3d target =
      (tasks::fetch::kSettleOffset + Eigen::Vector3d(0.0, 0.0, p.gripper_extra_height)) + s.site_pos(s.grip_site);
  std::copy(target.data(), target.data() + 3, s.data->mocap_pos + 3 * s.mocap_id);
  const Eigen::Quaterniond& down = tasks::fetch::kGripperDown;
  const mjtNum rotation[4] = {down.w(), down.x(), down.y(), down.z()};
  std::copy(rotation, rotation + 4, s.data->mocap_quat + 4 * s.mocap_id);
  s.physics_steps(10 * kSubsteps);

  s.initial_gripper_xpos = s.site_pos(s.grip_site);
  if (p.has_object) s.height_offset = s.site_pos(s.object_site).z();
  s.initial.save(s.model.get(), s.data.get());
  reset();
}

FetchReference::~FetchReference() = default;
FetchReference::FetchReference(FetchReference&&) noexcept = default;
FetchReference& FetchReference::operator=(FetchReference&&) noexcept = default;

void FetchReference::reset(const Eigen::Vector3d* object_xy_or_null) {
  Impl& s = *impl_;
  if (object_xy_or_null && !s.params->has_object)
    throw std::logic_error("FetchReference::reset: " + s.params->id + " has no object to place");
  s.initial.restore(s.data.get());
  if (object_xy_or_null) {
    s.data->qpos[s.object_qposadr + 0] = (*object_xy_or_null)[0];
    s.data->qpos[s.object_qposadr + 1] = (*object_xy_or_null)[1];
  }
  mj_forward(s.model.get(), s.data.get());
}

void FetchReference::set_object_orientation(const Eigen::Vector4d& quat_wxyz) {
  Impl& s = *impl_;
  if (!s.params->has_object)
    throw std::logic_error("FetchReference::set_object_orientation: " + s.params->id + " has no object");
  for (int i = 0; i < 4; ++i) s.data->qpos[s.object_qposadr + 3 + i] = quat_wxyz[i];
  mj_forward(s.model.get(), s.data.get());
}

void FetchReference::step(const Eigen::Vector4d& action) {
  Impl& s = *impl_;
  if (!action.allFinite()) throw std::invalid_argument("FetchReference::step: non-finite action");
  const Eigen::Vector4d a = action.cwiseMax(-1.0).cwiseMin(1.0);
  const mjModel* m = s.model.get();
  mjData* d = s.data.get();

  // fetch_env._set_action + utils.ctrl_set_action.
  const double gripper_ctrl = s.params->block_gripper ? 0.0 : a[3];
  for (int i = 0; i < m->nu; ++i) {
    if (m->actuator_biastype[i] == mjBIAS_NONE) {
      d->ctrl[i] = gripper_ctrl;
    } else {
      const int joint = m->actuator_trnid[2 * i];
      d->ctrl[i] = d->qpos[m->jnt_qposadr[joint]] + gripper_ctrl;
    }
  }
  // utils.mocap_set_action.
  s.reset_mocap2body_xpos();
  mjtNum* mp = d->mocap_pos + 3 * s.mocap_id;
  mjtNum* mq = d->mocap_quat + 4 * s.mocap_id;
  for (int k = 0; k < 3; ++k) mp[k] += a[k] * kActionScale;
  mq[0] += tasks::fetch::kGripperDown.w();  // its x and z are 0
  mq[2] += tasks::fetch::kGripperDown.y();

  s.physics_steps(kSubsteps);

  // fetch_env._step_callback (after the physics).
  if (s.params->block_gripper) {
    d->qpos[s.finger_qposadr[1]] = 0.0;  // l_gripper_finger_joint
    d->qpos[s.finger_qposadr[0]] = 0.0;  // r_gripper_finger_joint
    mj_forward(m, d);
  }
}

Eigen::Vector3d FetchReference::grip_position() const { return impl_->site_pos(impl_->grip_site); }

Eigen::Vector3d FetchReference::object_position() const {
  if (impl_->object_site < 0) return Eigen::Vector3d::Constant(kNaN);
  return impl_->site_pos(impl_->object_site);
}

Eigen::Vector3d FetchReference::gripper_link_position() const {
  return Eigen::Map<const Eigen::Vector3d>(impl_->data->xpos + 3 * impl_->gripper_body);
}

Eigen::Vector4d FetchReference::gripper_link_quaternion() const {
  return Eigen::Map<const Eigen::Vector4d>(impl_->data->xquat + 4 * impl_->gripper_body);
}

Eigen::Vector3d FetchReference::mocap_position() const {
  return Eigen::Map<const Eigen::Vector3d>(impl_->data->mocap_pos + 3 * impl_->mocap_id);
}

Eigen::Vector2d FetchReference::finger_qpos() const {
  const mjData* d = impl_->data.get();
  return {d->qpos[impl_->finger_qposadr[0]], d->qpos[impl_->finger_qposadr[1]]};
}

Eigen::VectorXd FetchReference::observation() const {
  const Impl& s = *impl_;
  const mjData* d = s.data.get();
  const double dt_ = dt();
  const Eigen::Vector3d grip_pos = s.site_pos(s.grip_site);
  Eigen::Vector3d grip_velp;
  s.site_velocity(s.grip_site, &grip_velp, nullptr);
  grip_velp *= dt_;
  const Eigen::Vector2d gripper_state = finger_qpos();
  const Eigen::Vector2d gripper_vel =
      Eigen::Vector2d(d->qvel[s.finger_dofadr[0]], d->qvel[s.finger_dofadr[1]]) * dt_;

  if (!s.params->has_object) {
    Eigen::VectorXd obs(10);
    int at = 0;
    put(obs, at, grip_pos);
    put(obs, at, gripper_state);
    put(obs, at, grip_velp);
    put(obs, at, gripper_vel);
    return obs;
  }

  const Eigen::Vector3d object_pos = s.site_pos(s.object_site);
  // rotations.mat2euler on the site's (row-major) rotation matrix.
  const mjtNum* r = d->site_xmat + 9 * s.object_site;
  auto mat = [r](int i, int j) { return r[3 * i + j]; };
  const double eps4 = std::numeric_limits<double>::epsilon() * 4.0;
  const double cy = std::sqrt(mat(2, 2) * mat(2, 2) + mat(1, 2) * mat(1, 2));
  Eigen::Vector3d object_rot;
  if (cy > eps4) {
    object_rot << -std::atan2(mat(1, 2), mat(2, 2)), -std::atan2(-mat(0, 2), cy),
        -std::atan2(mat(0, 1), mat(0, 0));
  } else {
    object_rot << 0.0, -std::atan2(-mat(0, 2), cy), -std::atan2(-mat(1, 0), mat(1, 1));
  }
  Eigen::Vector3d object_velp, object_velr;
  s.site_velocity(s.object_site, &object_velp, &object_velr);
  object_velp *= dt_;
  object_velr *= dt_;
  const Eigen::Vector3d object_rel_pos = object_pos - grip_pos;
  object_velp -= grip_velp;

  Eigen::VectorXd obs(25);
  int at = 0;
  for (const Eigen::Vector3d* v : {&grip_pos, &object_pos, &object_rel_pos}) put(obs, at, *v);
  put(obs, at, gripper_state);
  for (const Eigen::Vector3d* v : {&object_rot, &object_velp, &object_velr, &grip_velp}) put(obs, at, *v);
  put(obs, at, gripper_vel);
  return obs;
}

Eigen::Vector3d FetchReference::achieved_goal() const {
  return impl_->params->has_object ? object_position() : grip_position();
}

Eigen::Vector3d FetchReference::initial_gripper_xpos() const { return impl_->initial_gripper_xpos; }
double FetchReference::height_offset() const { return impl_->height_offset; }
const FetchTaskParams& FetchReference::params() const { return *impl_->params; }
const std::string& FetchReference::task() const { return impl_->params->id; }
const std::filesystem::path& FetchReference::model_path() const { return impl_->model_path; }

int FetchReference::nq() const { return impl_->model->nq; }
int FetchReference::nv() const { return impl_->model->nv; }
int FetchReference::nu() const { return impl_->model->nu; }
double FetchReference::time() const { return impl_->data->time; }
double FetchReference::dt() const { return kSubsteps * impl_->model->opt.timestep; }
double FetchReference::timestep() const { return impl_->model->opt.timestep; }

Eigen::VectorXd FetchReference::qpos() const {
  return Eigen::Map<const Eigen::VectorXd>(impl_->data->qpos, impl_->model->nq);
}
Eigen::VectorXd FetchReference::qvel() const {
  return Eigen::Map<const Eigen::VectorXd>(impl_->data->qvel, impl_->model->nv);
}

int FetchReference::mujoco_warnings() const {
  int n = 0;
  for (int i = 0; i < mjNWARNING; ++i) n += impl_->data->warning[i].number;
  return n;
}

double FetchReference::initial_object_qpos_z() const {
  if (impl_->object_qposadr < 0) return kNaN;
  return impl_->initial.qpos[static_cast<std::size_t>(impl_->object_qposadr) + 2];
}

double reference_env_steps_per_second(const FetchReferenceConfig& config, int steps, unsigned seed) {
  if (steps < 1) throw std::invalid_argument("reference_env_steps_per_second: steps must be >= 1");
  FetchReference env(config);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> action_dist(-1.0, 1.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  auto uniform01 = [&] { return unit(rng); };
  const bool has_object = env.params().has_object;

  double checksum = 0.0;  // keeps the observations from being optimised away
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < steps; ++i) {
    if (i % tasks::fetch::kEpisodeSteps == 0) {
      if (has_object) {
        const Eigen::Vector3d xy = env.sample_object_position(uniform01);
        env.reset(&xy);
      } else {
        env.reset();
      }
    }
    Eigen::Vector4d a;
    for (int k = 0; k < 4; ++k) a[k] = action_dist(rng);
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
