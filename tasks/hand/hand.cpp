#include "hand.hpp"

#include "goalbench/robots/urdf.hpp"

#include <cmath>
#include <stdexcept>

namespace goalbench::tasks::hand {

using physics::Body;
using physics::FrameRef;
using physics::Pose;
using physics::Quat;
using physics::Shape;
using physics::ShapeType;
using physics::Vec3;

namespace {

constexpr double kTimestep = 0.002;
constexpr int kSubsteps = 20;
constexpr int kSettleSteps = 10;         // control steps of zero action after a manipulate reset
constexpr double kOnPalmHeight = 0.04;   // a reset is accepted when the object centre is above this
constexpr int kMaxResetAttempts = 100;

const std::array<const char*, HandEnv::kJoints> kJointNames = {
    "WRJ1", "WRJ0", "FFJ3", "FFJ2", "FFJ1", "FFJ0", "MFJ3", "MFJ2", "MFJ1", "MFJ0", "RFJ3", "RFJ2",
    "RFJ1", "RFJ0", "LFJ4", "LFJ3", "LFJ2", "LFJ1", "LFJ0", "THJ4", "THJ3", "THJ2", "THJ1", "THJ0"};
const std::array<const char*, HandEnv::kTips> kTipLinks = {"fftip", "mftip", "rftip", "lftip", "thtip"};

// The reference's position actuators (shared.xml), in action order. Their control ranges are the
// joint ranges.
struct Actuator {
  const char* joint;
  double kp;
  double force_limit;
};
const std::array<Actuator, HandEnv::kActuators> kActuatorTable = {{
    {"WRJ1", 5, 4.785}, {"WRJ0", 5, 2.175},  {"FFJ3", 1, 0.9},    {"FFJ2", 1, 0.9},   {"FFJ1", 1, 0.7245},
    {"MFJ3", 1, 0.9},   {"MFJ2", 1, 0.9},    {"MFJ1", 1, 0.7245}, {"RFJ3", 1, 0.9},   {"RFJ2", 1, 0.9},
    {"RFJ1", 1, 0.7245}, {"LFJ4", 1, 0.9},   {"LFJ3", 1, 0.9},    {"LFJ2", 1, 0.9},   {"LFJ1", 1, 0.7245},
    {"THJ4", 1, 2.3722}, {"THJ3", 1, 1.45},  {"THJ2", 1, 0.99},   {"THJ1", 1, 0.99},  {"THJ0", 1, 0.81}}};

// The reference mounts the hand at (1, 1.25, 0.15), MJCF euler (1.5708, 0, 3.14159) in MuJoCo's
// default intrinsic x-y-z sequence: the palm faces up, fingers towards -y.
Pose mount_pose() {
  const Quat q = Quat(Eigen::AngleAxisd(1.5708, Vec3::UnitX())) * Quat(Eigen::AngleAxisd(0.0, Vec3::UnitY())) *
                 Quat(Eigen::AngleAxisd(3.14159, Vec3::UnitZ()));
  return {Vec3(1.0, 1.25, 0.15), q.normalized()};
}


}  // namespace

const physics::Articulation& mounted_hand() {
  static const physics::Articulation robot = [] {
    physics::Articulation a = robots::load_urdf(robots::asset_dir() / "robots/shadow_hand/shadow_hand.urdf");
    a.name = "robot0";
    a.base_pose = mount_pose();
    return a;
  }();
  return robot;
}

namespace {

int joint_index(const char* name) {
  for (int i = 0; i < HandEnv::kJoints; ++i)
    if (std::string_view(kJointNames[i]) == name) return i;
  throw std::logic_error(std::string("hand: no joint ") + name);
}

// HandReach-v0's initial pose (the reference's initial_qpos), in qpos order.
const std::array<double, HandEnv::kJoints> kReachPose = {
    -0.16514, -0.31973, 0.14341, 0.32028, 0.71261, 0.67053, 0.00025, 0.31527, 0.76598, 0.73232, 0.00039, 0.36744,
    0.71195,  0.66994,  0.05254, -0.13616, 0.39872, 0.74156, 0.70410, 0.00367, 0.55063, -0.01452, -0.00152, -0.78949};

TaskSpec hand_spec(std::string id, std::string details, int observation_dim, int goal_dim, int steps,
                   double threshold) {
  TaskSpec s;
  s.id = std::move(id);
  s.observation_dim = observation_dim;
  s.goal_dim = goal_dim;
  s.action_dim = HandEnv::kActuators;
  s.max_episode_steps = steps;
  s.substeps = kSubsteps;
  s.control_dt = kTimestep * kSubsteps;
  s.distance_threshold = threshold;
  s.details = std::move(details);
  return s;
}

}  // namespace

// --- The hand ----------------------------------------------------------------------------------

TaskSpec hand_reach_spec() {
  return hand_spec("HandReach-v0",
                   "Shadow hand: bring the thumb and one finger together above the palm, the other tips "
                   "held (gym HandReach-v0; 15-D goal, threshold on the whole norm)",
                   63, 15, 50, 0.01);
}
GoalSpace hand_reach_goal_space() { return GoalSpace("HandReach-v0", 15, 0.01); }

TaskSpec task_spec(const ManipulateConfig& config) { return hand_spec(config.id, config.details, 61, 7, 100, 1.0); }
GoalSpace goal_space(const ManipulateConfig& config) {
  return GoalSpace(config.id, 7, 1.0, [goal = config.goal](const GoalBatch& achieved, const GoalBatch& desired) {
    const GoalDistances d = goal_distances(achieved, desired, goal);
    return Vector((d.position / goal.distance_threshold).cwiseMax(d.rotation / goal.rotation_threshold));
  });
}

HandEnv::HandEnv(TaskSpec spec, GoalSpace goals, const EnvOptions& options, Control control)
    : Env(std::move(spec), std::move(goals), options), control_(control) {}

physics::Scene HandEnv::hand_scene(double floor_z) const {
  physics::Scene scene;
  scene.timestep = kTimestep;
  // The reference asks MuJoCo's Newton solver for at most 20 iterations; Bullet's warm-started
  // PGS holds the tests' grasps and couplings with 10, at two thirds of the cost of 20.
  scene.solver_iterations = 10;

  physics::Articulation robot = mounted_hand();
  // The reference's distal capsules have condim 4: torsional friction at the fingertips.
  for (const char* distal : {"ffdistal", "mfdistal", "rfdistal", "lfdistal", "thdistal"})
    for (physics::Shape& shape : robot.links[robot.require_link(distal)].collision) shape.material.contact_dims = 4;
  scene.articulations.push_back(robot);

  for (const Actuator& a : kActuatorTable) {
    const physics::Link& link = robot.links[robot.joint_index(a.joint)];
    physics::PositionServo servo;
    servo.name = std::string("A_") + a.joint;
    servo.link = robot.joint_index(a.joint);
    servo.kp = a.kp;
    servo.control_range = *link.joint.limits;
    servo.force_range = std::array<double, 2>{-a.force_limit, a.force_limit};
    scene.servos.push_back(servo);
  }
  // Each finger's distal joint follows its middle joint through the reference's tendon
  // T_*J1c: 0.00705 J0 - 0.00805 J1 in [-0.001, 0.001], i.e. J0 = 1.14 J1 with +-0.14 rad of slack.
  for (const char* finger : {"FF", "MF", "RF", "LF"}) {
    physics::FixedTendon tendon;
    tendon.name = std::string("T_") + finger + "J1c";
    tendon.terms = {{robot.joint_index((std::string(finger) + "J0").c_str()), 0.00705},
                    {robot.joint_index((std::string(finger) + "J1").c_str()), -0.00805}};
    tendon.range = {-0.001, 0.001};
    scene.tendons.push_back(tendon);
  }

  // The reference's explicit contact pairs (shared.xml, condim 1): fingers against the thumb and
  // their neighbours; otherwise the hand does not collide with itself.
  static constexpr std::array<std::pair<const char*, const char*>, 18> kPairs = {{
      {"ffdistal", "thdistal"}, {"ffmiddle", "thdistal"}, {"ffproximal", "thdistal"}, {"mfproximal", "thdistal"},
      {"mfdistal", "thdistal"}, {"rfdistal", "thdistal"}, {"lfdistal", "thdistal"}, {"palm", "thdistal"},
      {"mfdistal", "ffdistal"}, {"rfdistal", "mfdistal"}, {"lfdistal", "rfdistal"}, {"mfproximal", "ffproximal"},
      {"rfproximal", "mfproximal"}, {"lfproximal", "rfproximal"}, {"lfdistal", "mfdistal"}, {"lfdistal", "rfmiddle"},
      {"lfmiddle", "rfdistal"}, {"lfmiddle", "rfmiddle"}}};
  for (const auto& [a, b] : kPairs) scene.collision_pairs.push_back({0, robot.require_link(a), robot.require_link(b), true});

  Body floor;
  floor.name = "floor0";
  floor.is_static = true;
  floor.pose.position = Vec3(1.0, 1.0, floor_z);
  Shape plane;
  plane.type = ShapeType::Plane;
  plane.size = Vec3(1, 1, 1);
  plane.rgba = {0.2f, 0.25f, 0.3f, 1.0f};
  plane.name = "floor0";
  floor.collision.push_back(plane);
  floor.visual = floor.collision;
  scene.bodies.push_back(floor);

  // The reference's _viewer_setup: looking at the palm from 0.5 m, azimuth 55, elevation -25.
  const std::vector<Pose> frames = robots::forward_kinematics(robot, std::vector<double>(robot.links.size(), 0.0));
  const Vec3 palm = frames[robot.require_link("palm")].position;
  scene.cameras = {physics::Camera{"default", palm, 0.5, 55.0, -25.0}, physics::Camera{"front", palm, 0.55, -90.0, -35.0},
                   physics::Camera{"top", palm + Vec3(0, -0.05, 0), 0.6, -90.0, -89.0}};
  return scene;
}

void HandEnv::bind_hand() {
  const physics::Articulation& robot = world().scene().articulations[robot_];
  for (int i = 0; i < kJoints; ++i) {
    joint_links_[i] = robot.joint_index(kJointNames[i]);
    if (joint_links_[i] < 0) throw std::invalid_argument(spec().id + ": the hand has no joint " + kJointNames[i]);
  }
  for (int i = 0; i < kActuators; ++i) actuator_joint_[i] = joint_index(kActuatorTable[i].joint);
  for (int i = 0; i < kTips; ++i) tip_links_[i] = robot.require_link(kTipLinks[i]);
  palm_link_ = robot.require_link("palm");
}

Eigen::Matrix<double, HandEnv::kJoints, 1> HandEnv::joint_positions() const {
  Eigen::Matrix<double, kJoints, 1> q;
  for (int i = 0; i < kJoints; ++i) q[i] = world().joint_position(robot_, joint_links_[i]);
  return q;
}

void HandEnv::set_joint_positions(const Eigen::Matrix<double, kJoints, 1>& q) {
  set_joint_state(q, Eigen::Matrix<double, kJoints, 1>::Zero());
}

void HandEnv::set_joint_state(const Eigen::Matrix<double, kJoints, 1>& q, const Eigen::Matrix<double, kJoints, 1>& v) {
  for (int i = 0; i < kJoints; ++i) world().set_joint_state(robot_, joint_links_[i], q[i], v[i]);
}

Eigen::Matrix<double, HandEnv::kJoints, 1> HandEnv::joint_velocities() const {
  Eigen::Matrix<double, kJoints, 1> v;
  for (int i = 0; i < kJoints; ++i) v[i] = world().joint_velocity(robot_, joint_links_[i]);
  return v;
}

std::array<Vec3, HandEnv::kTips> HandEnv::tip_positions() const {
  std::array<Vec3, kTips> tips;
  for (int i = 0; i < kTips; ++i) tips[i] = world().frame_pose(FrameRef::of_link(robot_, tip_links_[i])).position;
  return tips;
}

Vec3 HandEnv::palm_position() const { return world().frame_pose(FrameRef::of_link(robot_, palm_link_)).position; }

Eigen::Matrix<double, HandEnv::kActuators, 1> HandEnv::controls() const {
  Eigen::Matrix<double, kActuators, 1> c;
  for (int i = 0; i < kActuators; ++i) c[i] = world().servo_control(i);
  return c;
}

void HandEnv::apply_action(const Vector& action) {
  const auto& servos = world().scene().servos;
  for (int i = 0; i < kActuators; ++i) {
    const auto& range = servos[i].control_range;
    double centre = 0.5 * (range[0] + range[1]);
    if (control_ == Control::Relative) {
      const int joint = actuator_joint_[i];
      centre = world().joint_position(robot_, joint_links_[joint]);
      // The fingers' middle-joint actuators move the coupled pair: their centre adds the distal
      // angle, which follows J1 in qpos order.
      const std::string_view name = kJointNames[joint];
      if (name != "THJ1" && name != "WRJ1" && name.ends_with("J1"))
        centre += world().joint_position(robot_, joint_links_[joint + 1]);
    }
    // set_servo_control clips to the control range, as the reference clips ctrl.
    world().set_servo_control(i, centre + action[i] * 0.5 * (range[1] - range[0]));
  }
}

Vector HandEnv::hand_observation() const {
  Vector obs(2 * kJoints);
  obs << joint_positions(), joint_velocities();
  return obs;
}

// --- HandReach-v0 --------------------------------------------------------------------------------

HandReachEnv::HandReachEnv(const EnvOptions& options, Control control)
    : HandEnv(hand_reach_spec(), hand_reach_goal_space(), options, control) {
  build_world(hand_scene(0.0));
  bind_hand();
  // The reference sets its initial pose once and computes kinematics only: no settling steps.
  const Eigen::Map<const Eigen::Matrix<double, kJoints, 1>> pose(kReachPose.data());
  set_joint_positions(pose);
  initial_tips_ = tip_positions();
  initial_palm_ = palm_position();
  initial_state_ = world().save();
}

void HandReachEnv::initialize_episode(Rng&) { world().restore(initial_state_); }

Vector HandReachEnv::sample_goal(Rng& rng) const { return sample_reach_goal(initial_palm_, initial_tips_, rng); }

Vector HandReachEnv::observation_vector() const {
  Vector obs(spec().observation_dim);
  obs << hand_observation(), achieved_goal();
  return obs;
}

Vector HandReachEnv::achieved_goal() const {
  Vector g(3 * kTips);
  const auto tips = tip_positions();
  for (int i = 0; i < kTips; ++i) g.segment<3>(3 * i) = tips[i];
  return g;
}

std::vector<physics::Marker> HandReachEnv::goal_markers() const {
  // The reference's target sites: 5 mm spheres, red, green, blue, yellow, magenta.
  static const std::array<std::array<float, 4>, kTips> colours = {
      {{1, 0, 0, 1}, {0, 1, 0, 1}, {0, 0, 1, 1}, {1, 1, 0, 1}, {1, 0, 1, 1}}};
  const Vector& g = desired_goal();
  std::vector<physics::Marker> markers;
  if (g.size() != spec().goal_dim) return markers;
  for (int i = 0; i < kTips; ++i) {
    physics::Marker m;
    m.pose.position = g.segment<3>(3 * i);
    m.shape.type = ShapeType::Sphere;
    m.shape.size = Vec3(0.005, 0, 0);
    m.shape.rgba = colours[i];
    m.shape.collides = false;
    m.shape.name = std::string("target") + std::to_string(i);
    markers.push_back(m);
  }
  return markers;
}

// --- HandManipulate ------------------------------------------------------------------------------

std::vector<ManipulateConfig> manipulate_configs() {
  auto config = [](std::string id, std::string details, HandObject object, TargetPosition position,
                   TargetRotation rotation) {
    ManipulateConfig c;
    c.id = std::move(id);
    c.details = std::move(details);
    c.object = object;
    c.goal.target_position = position;
    c.goal.target_rotation = rotation;
    c.goal.distance_threshold = 0.01;
    c.goal.rotation_threshold = 0.1;
    return c;
  };
  using P = TargetPosition;
  using R = TargetRotation;
  std::vector<ManipulateConfig> configs = {
      config("HandManipulateBlock-v0", "Shadow hand: move and turn a 5 cm block in the palm to a goal pose", HandObject::Block,
             P::Random, R::Xyz),
      config("HandManipulateBlockRotateZ-v0", "Shadow hand: turn a block in the palm about the vertical axis",
             HandObject::Block, P::Ignore, R::Z),
      config("HandManipulateBlockRotateParallel-v0",
             "Shadow hand: turn a block to one of the 24 axis-aligned orientations, then about z", HandObject::Block,
             P::Ignore, R::Parallel),
      config("HandManipulateBlockRotateXYZ-v0", "Shadow hand: turn a block in the palm to any orientation",
             HandObject::Block, P::Ignore, R::Xyz),
      config("HandManipulateEgg-v0", "Shadow hand: move and turn an egg in the palm to a goal pose", HandObject::Egg,
             P::Random, R::Xyz),
      config("HandManipulateEggRotate-v0", "Shadow hand: turn an egg in the palm to any orientation", HandObject::Egg,
             P::Ignore, R::Xyz),
      config("HandManipulatePen-v0", "Shadow hand: move and turn a pen to a goal pose (its spin about z is free)",
             HandObject::Pen, P::Random, R::Xyz),
      config("HandManipulatePenRotate-v0", "Shadow hand: turn a pen to a goal orientation (its spin about z is free)",
             HandObject::Pen, P::Ignore, R::Xyz)};
  for (ManipulateConfig& c : configs) {
    if (c.object != HandObject::Pen) continue;
    c.randomize_initial_rotation = false;
    c.goal.ignore_z_target_rotation = true;
    c.goal.distance_threshold = 0.05;
  }
  for (ManipulateConfig& c : configs) c.details += " (gym " + c.id + ")";
  return configs;
}

const ManipulateGoalSpec& manipulate_goal_spec(std::string_view id) {
  static const std::vector<ManipulateConfig> configs = manipulate_configs();
  for (const ManipulateConfig& c : configs)
    if (c.id == id) return c.goal;
  throw std::invalid_argument(std::string(id) + " is not a HandManipulate task");
}

namespace {

// The object's nominal pose in the reference XML: (1, 0.87, 0.2); the pen at euler (-1, 1, 0).
Pose object_start_pose(HandObject object) {
  Pose p{Vec3(1.0, 0.87, 0.2), Quat::Identity()};
  if (object == HandObject::Pen)
    p.orientation = (Quat(Eigen::AngleAxisd(-1.0, Vec3::UnitX())) * Quat(Eigen::AngleAxisd(1.0, Vec3::UnitY()))).normalized();
  return p;
}

Eigen::Vector4d wxyz(const Quat& q) { return {q.w(), q.x(), q.y(), q.z()}; }
Quat to_quat(const Eigen::Vector4d& q) { return Quat(q[0], q[1], q[2], q[3]); }

}  // namespace

HandManipulateEnv::HandManipulateEnv(const ManipulateConfig& config, const EnvOptions& options)
    : HandEnv(task_spec(config), hand::goal_space(config), options, config.control), config_(config) {
  build_world(build_scene());
  bind_hand();
  object_ = world().scene().body_index("object");
  initial_state_ = world().save();
}

Shape HandManipulateEnv::object_shape() const {
  Shape s;
  s.name = "object";
  s.material.sliding_friction = 1.0;  // MuJoCo's default geom friction (1, 0.005, 0.0001), condim 4
  s.material.torsional_friction = 0.005;
  s.material.rolling_friction = 0.0001;
  s.material.contact_dims = 4;
  switch (config_.object) {
    case HandObject::Block:
      s.type = ShapeType::Box;
      s.size = Vec3::Constant(0.025);
      s.rgba = {0.85f, 0.45f, 0.15f, 1.0f};
      break;
    case HandObject::Egg:
      s.type = ShapeType::Ellipsoid;
      s.size = Vec3(0.03, 0.03, 0.04);
      s.rgba = {0.95f, 0.9f, 0.75f, 1.0f};
      break;
    case HandObject::Pen:
      s.type = ShapeType::Capsule;
      s.size = Vec3(0.008, 0.1, 0);
      s.rgba = {0.15f, 0.3f, 0.8f, 1.0f};
      break;
  }
  return s;
}

physics::Scene HandManipulateEnv::build_scene() const {
  // The pen's floor is 0.2 m lower (manipulate_pen.xml): a dropped pen lies farther from the palm.
  physics::Scene scene = hand_scene(config_.object == HandObject::Pen ? -0.2 : 0.0);
  Body object;
  object.name = "object";
  object.pose = object_start_pose(config_.object);
  object.collision.push_back(object_shape());
  object.visual = object.collision;
  // Mass properties of the reference's geoms: the block's density 567, the others' default 1000.
  physics::Inertial& in = object.inertial;
  switch (config_.object) {
    case HandObject::Block: {
      const double edge = 0.05;
      in.mass = 567.0 * edge * edge * edge;
      in.inertia = physics::Mat3::Identity() * in.mass * edge * edge / 6.0;
      break;
    }
    case HandObject::Egg: {
      const Vec3 a(0.03, 0.03, 0.04);
      in.mass = 1000.0 * 4.0 / 3.0 * M_PI * a.x() * a.y() * a.z();
      in.inertia = (in.mass / 5.0 *
                    Vec3(a.y() * a.y() + a.z() * a.z(), a.x() * a.x() + a.z() * a.z(), a.x() * a.x() + a.y() * a.y()))
                       .asDiagonal();
      break;
    }
    case HandObject::Pen: {
      // A cylinder of length 2h and two hemispherical caps.
      const double r = 0.008, h = 0.1, length = 2 * h;
      const double cylinder = 1000.0 * M_PI * r * r * length, caps = 1000.0 * 4.0 / 3.0 * M_PI * r * r * r;
      in.mass = cylinder + caps;
      const double axial = cylinder * r * r / 2 + caps * 2 * r * r / 5;
      const double cap_offset = h + 3 * r / 8;  // centre of mass of each cap from the middle
      const double transverse = cylinder * (3 * r * r + length * length) / 12 +
                                caps * (2 * r * r / 5 - 9 * r * r / 64 + cap_offset * cap_offset);
      in.inertia = Vec3(transverse, transverse, axial).asDiagonal();
      break;
    }
  }
  object.linear_damping = 0.01;  // the free joint's damping="0.01"
  object.angular_damping = 0.01;
  scene.bodies.push_back(object);
  return scene;
}

void HandManipulateEnv::initialize_episode(Rng& rng) {
  const Pose nominal = object_start_pose(config_.object);
  for (reset_attempts_ = 1; reset_attempts_ <= kMaxResetAttempts; ++reset_attempts_) {
    world().restore(initial_state_);
    Eigen::Vector4d quat = wxyz(nominal.orientation);
    if (config_.randomize_initial_rotation) quat = randomize_initial_quat(quat, config_.goal.target_rotation, rng);
    const Vec3 position = nominal.position + sample_position_noise(rng);
    world().set_body_state(object_, Pose{position, to_quat(quat)});
    object_quat_ = quat;
    for (int i = 0; i < kSettleSteps; ++i) {
      apply_action(Vector::Zero(kActuators));
      world().step(kSubsteps);
      track_object_quaternion();
    }
    start_position_ = world().frame_pose(FrameRef::of_body(object_)).position;
    if (start_position_.z() > kOnPalmHeight) return;
  }
  throw std::runtime_error(spec().id + ": the object fell off the palm in " + std::to_string(kMaxResetAttempts) +
                           " reset attempts in a row");
}

void HandManipulateEnv::track_object_quaternion() {
  Eigen::Vector4d q = wxyz(world().frame_pose(FrameRef::of_body(object_)).orientation);
  if (q.dot(object_quat_) < 0) q = -q;
  object_quat_ = q;
}

void HandManipulateEnv::after_physics() { track_object_quaternion(); }

Vector HandManipulateEnv::sample_goal(Rng& rng) const {
  // Around where the reset left the object (the reference samples only there), also mid-episode.
  Vector7 object;
  object << start_position_, object_quat_;
  return sample_manipulate_goal(config_.goal, object, rng);
}

Vector HandManipulateEnv::achieved_goal() const {
  Vector g(7);
  g << world().frame_pose(FrameRef::of_body(object_)).position, object_quat_;
  return g;
}

Vector HandManipulateEnv::observation_vector() const {
  const FrameRef object = FrameRef::of_body(object_);
  const Pose pose = world().frame_pose(object);
  const physics::Twist twist = world().frame_velocity(object);
  // MuJoCo's free-joint velocity: linear in the world frame, angular in the body's own frame.
  Vector obs(spec().observation_dim);
  obs << hand_observation(), twist.linear, pose.orientation.conjugate() * twist.angular, achieved_goal();
  return obs;
}

std::vector<double> HandManipulateEnv::save_task_state() const {
  return {object_quat_[0], object_quat_[1], object_quat_[2], object_quat_[3],
          start_position_.x(), start_position_.y(), start_position_.z()};
}

void HandManipulateEnv::restore_task_state(const std::vector<double>& s) {
  if (s.size() != 7) throw std::invalid_argument(spec().id + ": restore: the task state has " + std::to_string(s.size()) + " values, 7 expected");
  object_quat_ = Eigen::Vector4d(s[0], s[1], s[2], s[3]);
  start_position_ = Vec3(s[4], s[5], s[6]);
}

std::vector<physics::Marker> HandManipulateEnv::goal_markers() const {
  const Vector& g = desired_goal();
  if (g.size() != spec().goal_dim) return {};
  physics::Marker m;
  m.pose.position = g.head<3>();
  // As the reference draws it: beside the object when only the rotation counts.
  if (config_.goal.target_position == TargetPosition::Ignore) m.pose.position.x() += 0.15;
  m.pose.orientation = to_quat(g.tail<4>()).normalized();
  m.shape = object_shape();
  m.shape.rgba[3] = 0.5f;
  m.shape.collides = false;
  m.shape.name = "target";
  return {m};
}

}  // namespace goalbench::tasks::hand
