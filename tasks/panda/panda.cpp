#include "panda.hpp"

#include "goalbench/robots/urdf.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace goalbench::tasks::panda {

using physics::Body;
using physics::FrameRef;
using physics::Pose;
using physics::Quat;
using physics::Shape;
using physics::ShapeType;
using physics::Vec3;

namespace {

constexpr double kTimestep = 1.0 / 500.0;
constexpr int kSubsteps = 20;
constexpr double kActionScale = 0.05;  // m of end-effector target per unit action
constexpr double kFingerScale = 0.2;   // m of finger width target per unit action
constexpr double kCube = 0.04;         // edge of the cubes
const Vec3 kBasePosition(-0.6, 0.0, 0.0);
// panda-gym's neutral joint values and motor force limits (the last two: the fingers).
constexpr std::array<double, kArmJoints> kNeutral = {0.00, 0.41, 0.00, -1.85, 0.00, 2.26, 0.79};
constexpr std::array<double, kArmJoints + 2> kForce = {87, 87, 87, 87, 12, 120, 120, 170, 170};
// Position servos: force = kp (target - q) - kv qdot, clipped at the force limits, plus viscous
// joint damping. pybullet's POSITION_CONTROL is a velocity constraint that holds its target (its
// gains are not published); ours are springs, so (1) each target carries a gravity feed-forward
// (apply_action), (2) part of the damping is joint damping, which the backends integrate
// implicitly: as servo kv (explicit) above ~200 it excites the arm's self-motion (joints 1 and 3
// counter-rotating, a mode of very small inertia with these links' 0.1 kg m^2 inertias) at 2 ms.
// Under the force limits a 5 cm target step from rest is followed by ~2 cm in one 40 ms action
// and the rest in the next (measured); the arm moves like this on every backend.
constexpr std::array<double, kArmJoints + 2> kKp = {5000, 5000, 5000, 5000, 500, 500, 500, 2000, 2000};
constexpr std::array<double, kArmJoints + 2> kKv = {100, 100, 100, 100, 10, 10, 10, 30, 30};
constexpr std::array<double, kArmJoints + 2> kDamping = {40, 40, 40, 40, 4, 4, 4, 0, 0};
// Gripper down: (x, y, z, w) = (1, 0, 0, 0), a half turn about x.
const Quat kDown(0.0, 1.0, 0.0, 0.0);

const physics::Articulation& panda_robot() {
  static const physics::Articulation robot = robots::load_urdf(robots::asset_dir() / "robots/panda/panda.urdf");
  return robot;
}

Shape make_shape(ShapeType type, const Vec3& size, double friction, std::array<float, 4> rgba, const std::string& name) {
  Shape s;
  s.type = type;
  s.size = size;
  s.material.sliding_friction = friction;
  s.rgba = rgba;
  s.name = name;
  return s;
}

// pybullet's getEulerFromQuaternion: roll, pitch, yaw with R = Rz(yaw) Ry(pitch) Rx(roll).
Vec3 euler_from_quaternion(const Quat& q) {
  const double x = q.x(), y = q.y(), z = q.z(), w = q.w();
  const double roll = std::atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y));
  const double pitch = std::asin(std::clamp(2 * (w * y - z * x), -1.0, 1.0));
  const double yaw = std::atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z));
  return Vec3(roll, pitch, yaw);
}

}  // namespace

TaskSpec task_spec(const PandaConfig& c) {
  TaskSpec s;
  s.id = c.id;
  const int robot = c.block_gripper ? 6 : 7;
  int task = 0, goal = 3;
  switch (c.task) {
    case PandaTask::Reach: task = 0; break;
    case PandaTask::Push:
    case PandaTask::Slide:
    case PandaTask::PickAndPlace: task = 12; break;
    case PandaTask::Flip: task = 13; goal = 4; break;
    case PandaTask::Stack: task = 24; goal = 6; break;
  }
  s.observation_dim = robot + task;
  s.goal_dim = goal;
  s.action_dim = c.block_gripper ? 3 : 4;
  s.max_episode_steps = c.episode_steps;
  s.substeps = kSubsteps;
  s.control_dt = kTimestep * kSubsteps;
  s.distance_threshold = c.threshold;
  s.terminate_on_success = true;  // -v3: terminated = is_success
  s.details = c.details;
  return s;
}

GoalSpace goal_space(const PandaConfig& c) {
  const TaskSpec spec = task_spec(c);
  if (c.task != PandaTask::Flip) return GoalSpace(spec.id, spec.goal_dim, spec.distance_threshold);
  return GoalSpace(spec.id, spec.goal_dim, spec.distance_threshold, [](const GoalBatch& achieved, const GoalBatch& desired) {
    Vector d(achieved.rows());
    for (Eigen::Index i = 0; i < achieved.rows(); ++i) {
      const double dot = achieved.row(i).normalized().dot(desired.row(i).normalized());
      d[i] = 1.0 - dot * dot;
    }
    return d;
  });
}

PandaConfig reach_config() {
  return {"PandaReach-v3", "Panda arm, gripper blocked: move the end effector to a goal in the air (panda-gym PandaReach-v3)",
          PandaTask::Reach, true, 50, 0.05};
}
PandaConfig push_config() {
  return {"PandaPush-v3", "Panda arm, gripper blocked: push a 4 cm cube to a goal on the table (panda-gym PandaPush-v3)",
          PandaTask::Push, true, 50, 0.05};
}
PandaConfig slide_config() {
  return {"PandaSlide-v3",
          "Panda arm, gripper blocked: strike a low-friction puck to a goal out of reach (panda-gym PandaSlide-v3)",
          PandaTask::Slide, true, 50, 0.05};
}
PandaConfig pick_and_place_config() {
  return {"PandaPickAndPlace-v3",
          "Panda arm with fingers: carry a 4 cm cube to a goal on the table or up to 20 cm above it (PandaPickAndPlace-v3)",
          PandaTask::PickAndPlace, false, 50, 0.05};
}
PandaConfig flip_config() {
  return {"PandaFlip-v3",
          "Panda arm with fingers: turn a cube to a uniformly random orientation, within 53 degrees (PandaFlip-v3)",
          PandaTask::Flip, false, 50, 0.2};
}
PandaConfig stack_config() {
  return {"PandaStack-v3", "Panda arm with fingers: put two cubes at a goal, the second on the first (PandaStack-v3)",
          PandaTask::Stack, false, 100, 0.1};
}
std::vector<PandaConfig> all_configs() {
  return {reach_config(), push_config(), slide_config(), pick_and_place_config(), flip_config(), stack_config()};
}

PandaEnv::PandaEnv(const PandaConfig& config, const EnvOptions& options)
    : Env(task_spec(config), panda::goal_space(config), options), config_(config) {
  const physics::Scene scene = build_scene();
  const physics::Articulation& robot = scene.articulations[0];
  ee_link_ = robot.require_link("panda_grasptarget");
  left_finger_ = robot.require_link("panda_leftfinger");
  right_finger_ = robot.require_link("panda_rightfinger");
  for (int j = 1; j <= kArmJoints; ++j) arm_links_.push_back(robot.joint_index("panda_joint" + std::to_string(j)));
  IkOptions ik_options;
  ik_options.rest = Eigen::Map<const Eigen::VectorXd>(kNeutral.data(), kArmJoints);
  ik_ = std::make_unique<DlsIk>(robot, ee_link_, ik_options);
  if (ik_->joints() != arm_links_) throw std::logic_error("panda: the IK chain is not joints 1-7");
  for (const char* name : {"object", "object1", "object2"})
    if (const int b = scene.body_index(name); b >= 0) objects_.push_back(b);
  build_world(scene);
  // The neutral pose, written explicitly (pybullet's resetJointState): not every backend starts
  // its joints at Joint::initial_position.
  for (int j = 0; j < kArmJoints; ++j) world().set_joint_state(0, arm_links_[j], kNeutral[j], 0.0);
  world().set_joint_state(0, left_finger_, 0.0, 0.0);
  world().set_joint_state(0, right_finger_, 0.0, 0.0);
  const Eigen::VectorXd neutral = Eigen::Map<const Eigen::VectorXd>(kNeutral.data(), kArmJoints);
  const Eigen::VectorXd hold = ik_->gravity_torques(neutral, scene.gravity);
  for (int s = 0; s < kArmJoints; ++s) world().set_servo_control(s, kNeutral[s] - hold[s] / scene.servos[s].kp);
  world().set_servo_control(kArmJoints, 0.0);
  world().set_servo_control(kArmJoints + 1, 0.0);
  initial_state_ = world().save();
}

physics::Scene PandaEnv::build_scene() const {
  physics::Scene scene;
  scene.timestep = kTimestep;
  scene.solver_iterations = 10;
  scene.friction_cone = physics::FrictionCone::Elliptic;  // Bullet's own, as pybullet solves it

  physics::Articulation robot = panda_robot();
  robot.name = "panda";
  robot.base_pose.position = kBasePosition;
  // Joint::initial_position stays 0: the neutral pose is written as a state at every reset, as
  // panda-gym's reset writes it.
  for (const char* finger : {"panda_leftfinger", "panda_rightfinger"})
    for (Shape& s : robot.links[robot.require_link(finger)].collision) s.material.contact_dims = 4;
  std::vector<int> driven;
  for (int j = 1; j <= kArmJoints; ++j) driven.push_back(robot.joint_index("panda_joint" + std::to_string(j)));
  driven.push_back(robot.require_link("panda_leftfinger"));
  driven.push_back(robot.require_link("panda_rightfinger"));
  for (std::size_t k = 0; k < driven.size(); ++k) {
    physics::PositionServo servo;
    servo.name = robot.links[driven[k]].joint.name;
    servo.articulation = 0;
    servo.link = driven[k];
    servo.kp = kKp[k];
    servo.kp = kKp[k];
    servo.kv = kKv[k];
    robot.links[driven[k]].joint.damping = kDamping[k];
    servo.force_range = std::array<double, 2>{-kForce[k], kForce[k]};
    if (k >= kArmJoints) servo.control_range = {0.0, 0.04};  // finger targets within the fingers' travel
    scene.servos.push_back(servo);
  }
  scene.articulations.push_back(robot);

  // pybullet's default lateral friction is 0.5; Slide's puck has 0.04 and pybullet multiplies the
  // two (0.02). Our contacts take the larger of two materials, so Slide's table and puck are 0.02.
  const bool slide = config_.task == PandaTask::Slide;
  const double table_friction = slide ? 0.02 : 0.5;
  // panda-gym's ground is a 2 cm box whose top is at z = -0.4. Here it is the half-space below that
  // top, drawn 6 m square: a puck that falls off the table lands the same on hard contacts, and on
  // MuJoCo's soft ones it cannot sink through a thin box and be thrown out of it.
  Body ground;
  ground.name = "ground";
  ground.is_static = true;
  ground.pose.position = Vec3(0, 0, -0.4);
  ground.collision.push_back(make_shape(ShapeType::Plane, Vec3(3, 3, 0), 0.5, {0.15f, 0.15f, 0.15f, 1.0f}, "ground"));
  ground.visual = ground.collision;
  scene.bodies.push_back(ground);
  Body table;
  table.name = "table";
  table.is_static = true;
  table.pose.position = slide ? Vec3(-0.1, 0, -0.2) : Vec3(-0.3, 0, -0.2);
  table.collision.push_back(make_shape(ShapeType::Box, slide ? Vec3(0.7, 0.35, 0.2) : Vec3(0.55, 0.35, 0.2),
                                       table_friction, {0.95f, 0.95f, 0.95f, 1.0f}, "table"));
  table.visual = table.collision;
  scene.bodies.push_back(table);

  auto cube = [&](const std::string& name, double mass, const Vec3& at, std::array<float, 4> rgba) {
    Body b;
    b.name = name;
    const double a = kCube / 2;
    b.collision.push_back(make_shape(ShapeType::Box, Vec3(a, a, a), 0.5, rgba, name));
    b.inertial.mass = mass;
    b.inertial.inertia = physics::Mat3::Identity() * (mass * kCube * kCube / 6);
    b.pose.position = at;
    b.visual = b.collision;
    scene.bodies.push_back(b);
  };
  switch (config_.task) {
    case PandaTask::Reach:
      break;
    case PandaTask::Push:
    case PandaTask::PickAndPlace:
    case PandaTask::Flip:
      cube("object", 1.0, Vec3(0, 0, kCube / 2), {0.1f, 0.9f, 0.1f, 1.0f});
      break;
    case PandaTask::Stack:
      cube("object1", 2.0, Vec3(0, -0.1, kCube / 2), {0.1f, 0.1f, 0.9f, 1.0f});
      cube("object2", 1.0, Vec3(0, 0.1, kCube / 2), {0.1f, 0.9f, 0.1f, 1.0f});
      break;
    case PandaTask::Slide: {
      Body puck;
      puck.name = "object";
      const double r = 0.03, h = 0.015;  // pybullet's cylinder: radius 0.03, height 0.03
      puck.collision.push_back(make_shape(ShapeType::Cylinder, Vec3(r, h, 0), 0.02, {0.1f, 0.9f, 0.1f, 1.0f}, "object"));
      puck.inertial.mass = 1.0;
      puck.inertial.inertia = Vec3((3 * r * r + 4 * h * h) / 12, (3 * r * r + 4 * h * h) / 12, r * r / 2).asDiagonal();
      puck.pose.position = Vec3(0, 0, h);
      puck.visual = puck.collision;
      scene.bodies.push_back(puck);
      break;
    }
  }

  // pybullet's contacts are hard: Bullet's own rows, and every shape as stiff as MuJoCo lets a
  // contact be (what the MuJoCo backend steps).
  scene.contact_law = physics::ContactLaw::Bullet;
  const physics::ContactSoftness hard{0.02, 1.0, 0.99, 0.99, 0.001};
  for (physics::Articulation& a : scene.articulations)
    for (physics::Link& link : a.links)
      for (Shape& shape : link.collision) shape.material.softness = hard;
  for (Body& body : scene.bodies)
    for (Shape& shape : body.collision) shape.material.softness = hard;

  physics::Camera view;  // panda-gym's render defaults: target (0, 0, 0), distance 1.4, yaw 45, pitch -30
  view.name = "default";
  view.distance = 1.4;
  view.azimuth = 135.0;  // pybullet yaw 45: its yaw 0 looks along +y, our azimuth 0 along +x
  view.elevation = -30.0;
  scene.cameras.push_back(view);
  return scene;
}

Vec3 PandaEnv::ee_position() const { return world().frame_pose(FrameRef::of_link(0, ee_link_)).position; }

Eigen::VectorXd PandaEnv::arm_joints() const {
  Eigen::VectorXd q(kArmJoints);
  for (int j = 0; j < kArmJoints; ++j) q[j] = world().joint_position(0, arm_links_[j]);
  return q;
}

void PandaEnv::initialize_episode(Rng& rng) {
  world().restore(initial_state_);
  // The neutral pose, written as panda-gym's reset writes it (every backend then recomputes the
  // link frames it reads from).
  for (int j = 0; j < kArmJoints; ++j) world().set_joint_state(0, arm_links_[j], kNeutral[j], 0.0);
  std::uniform_real_distribution<double> u(-0.15, 0.15);
  auto place = [&](int body, double z) {
    Pose pose;
    pose.position = Vec3(u(rng), u(rng), z);
    world().set_body_state(body, pose);
  };
  switch (config_.task) {
    case PandaTask::Reach: break;
    case PandaTask::Push:
    case PandaTask::PickAndPlace:
    case PandaTask::Flip: place(objects_[0], kCube / 2); break;
    case PandaTask::Slide: place(objects_[0], 0.015); break;
    case PandaTask::Stack:
      // No overlap check, as the reference: the second cube starts 4 cm up and falls.
      place(objects_[0], kCube / 2);
      place(objects_[1], 3 * kCube / 2);
      break;
  }
}

Vector PandaEnv::sample_goal(Rng& rng) const {
  std::uniform_real_distribution<double> u(-0.15, 0.15), unit(0.0, 1.0);
  Vector g;
  switch (config_.task) {
    case PandaTask::Reach:
      g = Vector(3);
      g << u(rng), u(rng), std::uniform_real_distribution<double>(0.0, 0.3)(rng);
      break;
    case PandaTask::Push:
      g = Vector(3);
      g << u(rng), u(rng), kCube / 2;
      break;
    case PandaTask::Slide:
      g = Vector(3);
      g << 0.4 + u(rng), u(rng), 0.03;  // the reference's goal height is the puck's size / 2
      break;
    case PandaTask::PickAndPlace: {
      g = Vector(3);
      g << u(rng), u(rng), kCube / 2;
      const double lift = std::uniform_real_distribution<double>(0.0, 0.2)(rng);
      if (unit(rng) >= 0.3) g[2] += lift;  // 30 % of the goals on the table
      break;
    }
    case PandaTask::Flip: {
      // A uniform rotation (Shoemake), as (x, y, z, w).
      const double u1 = unit(rng), u2 = unit(rng), u3 = unit(rng);
      g = Vector(4);
      g << std::sqrt(1 - u1) * std::sin(2 * M_PI * u2), std::sqrt(1 - u1) * std::cos(2 * M_PI * u2),
          std::sqrt(u1) * std::sin(2 * M_PI * u3), std::sqrt(u1) * std::cos(2 * M_PI * u3);
      break;
    }
    case PandaTask::Stack: {
      const double x = u(rng), y = u(rng);
      g = Vector(6);
      g << x, y, kCube / 2, x, y, 3 * kCube / 2;
      break;
    }
  }
  return g;
}


void PandaEnv::apply_action(const Vector& action) {
  Vec3 target = ee_position() + kActionScale * action.head<3>();
  target.z() = std::max(0.0, target.z());  // not below the table top
  const IkResult ik = ik_->solve(Pose{target, kDown}, arm_joints());
  // pybullet's position motors hold their target against gravity; ours are springs, so each aims
  // past its target by the gravity torque there over its stiffness (a static feed-forward).
  const Eigen::VectorXd tau = ik_->gravity_torques(ik.q, world().scene().gravity);
  const auto& servos = world().scene().servos;
  for (int j = 0; j < kArmJoints; ++j) world().set_servo_control(j, ik.q[j] - tau[j] / servos[j].kp);
  double half_width = 0.0;  // a blocked gripper is held closed
  if (!config_.block_gripper) {
    const double width = world().joint_position(0, left_finger_) + world().joint_position(0, right_finger_);
    half_width = (width + kFingerScale * action[3]) / 2;
  }
  world().set_servo_control(kArmJoints, half_width);
  world().set_servo_control(kArmJoints + 1, half_width);
}

Vector PandaEnv::observation_vector() const {
  const FrameRef ee = FrameRef::of_link(0, ee_link_);
  Vector obs(spec().observation_dim);
  obs.head<3>() = world().frame_pose(ee).position;
  obs.segment<3>(3) = world().frame_velocity(ee).linear;
  int at = 6;
  if (!config_.block_gripper)
    obs[at++] = world().joint_position(0, left_finger_) + world().joint_position(0, right_finger_);
  for (int body : objects_) {
    const FrameRef object = FrameRef::of_body(body);
    const Pose pose = world().frame_pose(object);
    const physics::Twist twist = world().frame_velocity(object);
    obs.segment<3>(at) = pose.position;
    at += 3;
    if (config_.task == PandaTask::Flip) {
      obs.segment<4>(at) = pose.orientation.normalized().coeffs();  // x, y, z, w
      at += 4;
    } else {
      obs.segment<3>(at) = euler_from_quaternion(pose.orientation.normalized());
      at += 3;
    }
    obs.segment<3>(at) = twist.linear;
    obs.segment<3>(at + 3) = twist.angular;
    at += 6;
  }
  return obs;
}

Vector PandaEnv::achieved_goal() const {
  switch (config_.task) {
    case PandaTask::Reach: return ee_position();
    case PandaTask::Flip: return world().frame_pose(FrameRef::of_body(objects_[0])).orientation.normalized().coeffs();
    case PandaTask::Stack: {
      Vector g(6);
      g << world().frame_pose(FrameRef::of_body(objects_[0])).position,
          world().frame_pose(FrameRef::of_body(objects_[1])).position;
      return g;
    }
    default: return world().frame_pose(FrameRef::of_body(objects_[0])).position;
  }
}

std::vector<physics::Marker> PandaEnv::goal_markers() const {
  const Vector& g = desired_goal();
  if (g.size() != spec().goal_dim) return {};
  auto ghost = [](ShapeType type, const Vec3& size, const Pose& pose, const std::string& name) {
    physics::Marker m;
    m.pose = pose;
    m.shape.type = type;
    m.shape.size = size;
    m.shape.rgba = {0.1f, 0.9f, 0.1f, 0.3f};  // panda-gym's ghost targets
    m.shape.collides = false;
    m.shape.name = name;
    return m;
  };
  const double a = kCube / 2;
  switch (config_.task) {
    case PandaTask::Reach: return {ghost(ShapeType::Sphere, Vec3(0.02, 0, 0), Pose{g, Quat::Identity()}, "goal")};
    case PandaTask::Push:
    case PandaTask::PickAndPlace: return {ghost(ShapeType::Box, Vec3(a, a, a), Pose{g, Quat::Identity()}, "goal")};
    case PandaTask::Slide: return {ghost(ShapeType::Cylinder, Vec3(0.03, 0.015, 0), Pose{g, Quat::Identity()}, "goal")};
    case PandaTask::Flip: {
      const Vec3 at = world().frame_pose(FrameRef::of_body(objects_[0])).position;
      return {ghost(ShapeType::Box, Vec3(a, a, a) * 1.25, Pose{at, Quat(g[3], g[0], g[1], g[2]).normalized()}, "goal")};
    }
    case PandaTask::Stack:
      return {ghost(ShapeType::Box, Vec3(a, a, a), Pose{g.head<3>(), Quat::Identity()}, "goal1"),
              ghost(ShapeType::Box, Vec3(a, a, a), Pose{g.tail<3>(), Quat::Identity()}, "goal2")};
  }
  return {};
}

}  // namespace goalbench::tasks::panda
