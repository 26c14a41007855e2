#include "fetch.hpp"

#include "goalbench/robots/urdf.hpp"
#include "goalbench/tasks/rotations.hpp"

#include <cmath>
#include <limits>

namespace goalbench::tasks::fetch {

using physics::Body;
using physics::FrameRef;
using physics::Pose;
using physics::Quat;
using physics::Shape;
using physics::ShapeType;
using physics::Vec3;

namespace {

// The reference places its base body at (0.2869, 0.2641, 0) plus the slide joints (slide0 is the
// task's base_slide_x).
const Vec3 kBaseOffset(0.2869, 0.2641 + kBaseSlideY, 0.0);

const physics::Articulation& fetch_robot() {
  static const physics::Articulation robot = robots::load_urdf(robots::asset_dir() / "robots/fetch/fetch.urdf");
  return robot;
}

Shape make_shape(ShapeType type, const Vec3& size, const physics::Material& material,
                 std::array<float, 4> rgba, const std::string& name) {
  Shape s;
  s.type = type;
  s.size = size;
  s.material = material;
  s.rgba = rgba;
  s.name = name;
  return s;
}

Vector to_vector(const Vec3& v) { return Vector(v); }

FetchConfig config_of(std::string_view id, std::string details) {
  FetchConfig c;
  static_cast<FetchParams&>(c) = fetch_params(id);
  c.details = std::move(details);
  return c;
}

}  // namespace

FetchConfig reach_config() {
  return config_of("FetchReach-v1", "Fetch arm: move the gripper to a goal in the air (Gymnasium-Robotics FetchReach-v1)");
}

// The reference's block after its settling, 0.424702 m, against the 0.424784 where it comes to rest
// (FetchReference, 15 zero-action steps; the test Fetch.AnUntouchedBlockRisesByWhatTheReferencesSettlingLeft).
constexpr double kBlockStartBelowRest = 0.082e-3;

FetchConfig push_config() {
  FetchConfig c =
      config_of("FetchPush-v1", "Fetch arm, gripper blocked: push a 5 cm block to a goal on the table (FetchPush-v1)");
  c.object_start_below_rest = kBlockStartBelowRest;
  return c;
}

FetchConfig slide_config() {
  FetchConfig c = config_of(
      "FetchSlide-v1", "Fetch arm, gripper blocked: strike a puck to a goal out of reach on a low-friction table (FetchSlide-v1)");
  c.puck = true;
  return c;
}

FetchConfig pick_and_place_config() {
  FetchConfig c = config_of("FetchPickAndPlace-v1",
                            "Fetch arm with fingers: carry a 5 cm block to a goal on the table or up to 45 cm above it "
                            "(FetchPickAndPlace-v1)");
  c.object_start_below_rest = kBlockStartBelowRest;
  return c;
}

namespace {

// Views for renderers. "default" is the reference's _viewer_setup: looking at the gripper's start
// (the settling target) from 2.5 m, azimuth 132, elevation -14; the others frame the table top.
void add_cameras(physics::Scene& scene, const FetchConfig& config, const Vec3& table_top) {
  const physics::Articulation& robot = scene.articulations.front();
  std::vector<double> q;
  for (const physics::Link& link : robot.links) q.push_back(link.joint.initial_position);
  const Vec3 gripper_start = robots::forward_kinematics(robot, q)[robot.require_link("grip")].position +
                             kSettleOffset + Vec3(0, 0, config.gripper_extra_height);
  const double reach = config.puck ? 1.3 : 1.0;  // the Slide table is 2.5 times as long
  scene.cameras = {physics::Camera{"default", gripper_start, 2.5, 132.0, -14.0},
                   physics::Camera{"front", table_top, 1.5 * reach, 180.0, -40.0},
                   physics::Camera{"side", table_top, 1.6 * reach, 90.0, -30.0},
                   physics::Camera{"top", table_top, 1.6 * reach, 0.0, -90.0}};
}

}  // namespace

TaskSpec task_spec(const FetchConfig& c) {
  TaskSpec s;
  s.id = c.id;
  s.observation_dim = c.has_object ? 25 : 10;
  s.goal_dim = 3;
  s.action_dim = 4;
  s.max_episode_steps = kEpisodeSteps;
  s.substeps = kSubsteps;
  s.control_dt = kControlDt;
  s.distance_threshold = kDistanceThreshold;
  s.terminate_on_success = false;
  s.details = c.details;
  return s;
}

GoalSpace goal_space(const FetchConfig& c) { return GoalSpace(c.id, 3, kDistanceThreshold); }

FetchEnv::FetchEnv(const FetchConfig& config, const EnvOptions& options)
    : Env(task_spec(config), fetch::goal_space(config), options), config_(config) {
  const physics::Scene scene = build_scene();
  build_world(scene);
  settle_initial_state();
}

physics::Scene FetchEnv::build_scene() const {
  physics::Scene scene;
  scene.timestep = kTimestep;
  // With the arm's armature on its joints' own diagonal (as MuJoCo has it), 10 leave the reset's
  // gripper 1 cm from the reference's; 20 converge (docs/results.md, "The hand's armature").
  scene.solver_iterations = 20;
  // Bullet's own contact rows, their CFM calibrated on this gripper pressed into the table (it
  // settles within 5 mm of the reference's: FetchParity). MuJoCo's law needs ~500 of Bullet's
  // iterations to settle it so (2 cm off at these 20; docs/backends.md, "Contacts").
  scene.contact_law = physics::ContactLaw::Bullet;

  physics::Articulation robot = fetch_robot();
  robot.name = "robot0";
  robot.base_pose.position = kBaseOffset + Vec3(config_.base_slide_x, 0, 0);
  const int gripper = robot.require_link("gripper_link");
  // The reference's torso (damping 1e7) and head never move in these tasks and nothing observes
  // them: fixed joints here, at their model pose, save the solver their rows.
  for (const char* joint : {"torso_lift_joint", "head_pan_joint", "head_tilt_joint"})
    robot.links[robot.joint_index(joint)].joint.type = physics::JointType::Fixed;
  // The reference's gripper class: stiffer finger limits (solreflimit 0.01 1, solimplimit 0.99 ...).
  // Its finger pads also have condim 4: torsional friction.
  for (const char* finger : {"l_gripper_finger_link", "r_gripper_finger_link"}) {
    physics::Link& link = robot.links[robot.require_link(finger)];
    link.joint.limit_softness = {0.01, 1.0, 0.99};
    for (physics::Shape& shape : link.collision) shape.material.contact_dims = 4;
  }
  // The reference's robot geoms are stiffer than its table and objects (MuJoCo's defaults here).
  for (physics::Link& link : robot.links)
    for (physics::Shape& shape : link.collision) shape.material.softness = {0.01, 1.0, 0.99, 0.99, 0.01};
  scene.articulations.push_back(robot);

  const physics::Material plain;  // MuJoCo's default friction (1, 0.005, 0.0001)
  physics::Material slippery;
  slippery.sliding_friction = 0.1;
  const std::array<float, 4> floor_rgba{0.2f, 0.2f, 0.2f, 1.0f}, table_rgba{0.93f, 0.93f, 0.93f, 1.0f},
      object_rgba{0.2f, 0.2f, 0.2f, 1.0f};

  Body floor;
  floor.name = "floor0";
  floor.is_static = true;
  floor.pose.position = config_.puck ? Vec3(1.0, 0.75, 0) : Vec3(0.8, 0.75, 0);
  floor.collision.push_back(make_shape(ShapeType::Plane, config_.puck ? Vec3(1.05, 0.7, 1) : Vec3(0.85, 0.7, 1),
                                       plain, floor_rgba, "floor0"));
  floor.visual = floor.collision;
  scene.bodies.push_back(floor);

  Body table;
  table.name = "table0";
  table.is_static = true;
  table.pose.position = config_.puck ? Vec3(1.32441906, 0.75018422, 0.2) : Vec3(1.3, 0.75, 0.2);
  table.collision.push_back(make_shape(ShapeType::Box, config_.puck ? Vec3(0.625, 0.45, 0.2) : Vec3(0.25, 0.35, 0.2),
                                       config_.puck ? slippery : plain, table_rgba, "table0"));
  table.visual = table.collision;
  scene.bodies.push_back(table);

  if (config_.has_object) {
    Body object;
    object.name = "object0";
    const double mass = 2.0;
    object.inertial.mass = mass;
    // Placed resting on the table (the reference drops it from inside the table top and lets the
    // settling push it out, all but object_start_below_rest of the way, which settle_initial_state
    // puts back).
    if (config_.puck) {
      const double r = 0.025, h = 0.02;
      object.collision.push_back(make_shape(ShapeType::Cylinder, Vec3(r, h, 1), slippery, object_rgba, "object0"));
      object.inertial.inertia = Vec3(mass * (3 * r * r + 4 * h * h) / 12, mass * (3 * r * r + 4 * h * h) / 12,
                                     mass * r * r / 2)
                                    .asDiagonal();
      object.pose.position = Vec3(config_.object_start.x(), config_.object_start.y(), 0.4 + h);
    } else {
      const double a = 0.025;
      object.collision.push_back(make_shape(ShapeType::Box, Vec3(a, a, a), plain, object_rgba, "object0"));
      object.inertial.inertia = physics::Mat3::Identity() * (mass * (2 * a) * (2 * a) / 6);
      object.pose.position = Vec3(config_.object_start.x(), config_.object_start.y(), 0.4 + a);
    }
    object.visual = object.collision;
    object.linear_damping = 0.01;
    object.angular_damping = 0.01;
    scene.bodies.push_back(object);
  }

  physics::TargetWeld weld;
  weld.name = "robot0:mocap";
  weld.articulation = 0;
  weld.link = gripper;
  weld.softness = {0.02, 1.0, 0.95};  // solref 0.02 1, solimp 0.9 0.95 0.001
  scene.welds.push_back(weld);

  if (!config_.block_gripper) {
    for (const char* finger : {"l_gripper_finger_link", "r_gripper_finger_link"}) {
      physics::PositionServo servo;
      servo.name = finger;
      servo.articulation = 0;
      servo.link = robot.require_link(finger);
      servo.kp = 30000;
      servo.control_range = {0.0, 0.2};
      scene.servos.push_back(servo);
    }
  }
  add_cameras(scene, config_, table.pose.position + Vec3(0, 0, 0.4));
  return scene;
}

void FetchEnv::settle_initial_state() {
  const auto& robot = world().scene().articulations[robot_];
  gripper_link_ = robot.require_link("gripper_link");
  grip_link_ = robot.require_link("grip");
  r_finger_ = robot.require_link("r_gripper_finger_link");
  l_finger_ = robot.require_link("l_gripper_finger_link");
  object_ = world().scene().body_index("object0");

  // The weld holds the gripper where it is until the settling target is set.
  world().set_weld_target(0, world().frame_pose(FrameRef::of_link(robot_, gripper_link_)));
  const Vec3 target = grip_position() + kSettleOffset + Vec3(0, 0, config_.gripper_extra_height);
  world().set_weld_target(0, Pose{target, kGripperDown.normalized()});
  for (int i = 0; i < 10; ++i) {
    world().step(kSubsteps);
    after_physics();  // the reference's blocked fingers, with their armature of 100, never move
  }
  if (object_ >= 0 && config_.object_start_below_rest > 0) {
    // Settled at rest here; where the reference's settling leaves its block (FetchConfig).
    Pose pose = world().frame_pose(FrameRef::of_body(object_));
    pose.position.z() -= config_.object_start_below_rest;
    world().set_body_state(object_, pose, physics::Twist{});
  }
  initial_gripper_ = grip_position();
  if (object_ >= 0) height_offset_ = world().frame_pose(FrameRef::of_body(object_)).position.z();
  initial_state_ = world().save();
}

Vec3 FetchEnv::grip_position() const { return world().frame_pose(FrameRef::of_link(robot_, grip_link_)).position; }

void FetchEnv::initialize_episode(Rng& rng) {
  world().restore(initial_state_);
  if (object_ < 0) return;
  const Eigen::Vector2d xy = sample_object_xy(config_, initial_gripper_.head<2>(), rng);
  const FrameRef object = FrameRef::of_body(object_);
  Pose pose = world().frame_pose(object);
  pose.position.head<2>() = xy;
  world().set_body_state(object_, pose, world().frame_velocity(object));
}

Vector FetchEnv::sample_goal(Rng& rng) const {
  return to_vector(fetch::sample_goal(config_, initial_gripper_, height_offset_, rng));
}

void FetchEnv::apply_action(const Vector& action) {
  // The reference's mocap step: the target starts at the gripper's pose, moves by the action, and
  // its orientation is the gripper's plus (1, 0, 1, 0), normalised.
  // The sum is of quaternions, not rotations: it pulls the target part of the way towards down
  // only from the hemisphere MuJoCo's xquat of the gripper lies in (w > 0.7 under random actions),
  // and from the other (Bullet gives the same rotation as its negative) it overshoots down by 2.4
  // times the tilt. So the gripper's quaternion is taken on down's side, as MuJoCo has it.
  const Pose gripper = world().frame_pose(FrameRef::of_link(robot_, gripper_link_));
  const Quat::Coefficients current = gripper.orientation.coeffs().dot(kGripperDown.coeffs()) < 0
                                         ? Quat::Coefficients(-gripper.orientation.coeffs())
                                         : gripper.orientation.coeffs();
  Pose target;
  target.position = gripper.position + kActionScale * action.head<3>();
  target.orientation = Quat(current + kGripperDown.coeffs()).normalized();
  world().set_weld_target(0, target);
  if (!config_.block_gripper) {
    // Relative servo targets: each finger's position plus the fourth action.
    world().set_servo_control(0, world().joint_position(robot_, l_finger_) + action[3]);
    world().set_servo_control(1, world().joint_position(robot_, r_finger_) + action[3]);
  }
}

void FetchEnv::after_physics() {
  if (!config_.block_gripper) return;
  // The reference blocks the gripper by putting both fingers back at 0 after every step.
  for (int finger : {r_finger_, l_finger_})
    world().set_joint_state(robot_, finger, 0.0, world().joint_velocity(robot_, finger));
}

Vector FetchEnv::observation_vector() const {
  const FrameRef grip = FrameRef::of_link(robot_, grip_link_);
  const Vec3 grip_pos = world().frame_pose(grip).position;
  const Vec3 grip_vel = world().frame_velocity(grip).linear * kControlDt;
  const Eigen::Vector2d fingers(world().joint_position(robot_, r_finger_), world().joint_position(robot_, l_finger_));
  const Eigen::Vector2d finger_vel =
      Eigen::Vector2d(world().joint_velocity(robot_, r_finger_), world().joint_velocity(robot_, l_finger_)) * kControlDt;
  Vector obs(spec().observation_dim);
  if (object_ < 0) {
    obs << grip_pos, fingers, grip_vel, finger_vel;
    return obs;
  }
  const FrameRef object = FrameRef::of_body(object_);
  const Pose pose = world().frame_pose(object);
  const physics::Twist twist = world().frame_velocity(object);
  obs << grip_pos, pose.position, pose.position - grip_pos, fingers, mat2euler(pose.orientation.toRotationMatrix()),
      twist.linear * kControlDt - grip_vel, twist.angular * kControlDt, grip_vel, finger_vel;
  return obs;
}

Vector FetchEnv::achieved_goal() const {
  if (object_ < 0) return to_vector(grip_position());
  return to_vector(world().frame_pose(FrameRef::of_body(object_)).position);
}

}  // namespace goalbench::tasks::fetch
