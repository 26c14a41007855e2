// The scene description: plain data that a physics backend compiles and steps.
// Backend-neutral by design: every field has one meaning that Bullet and MuJoCo can both honour
// (or refuse with a clear error). Nothing here changes while a world steps.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace goalbench::physics {

using Vec3 = Eigen::Vector3d;
using Quat = Eigen::Quaterniond;  // (w, x, y, z) in the constructor, unit length
using Mat3 = Eigen::Matrix3d;

struct Pose {
  Vec3 position = Vec3::Zero();
  Quat orientation = Quat::Identity();

  Pose operator*(const Pose& child) const {
    return {position + orientation * child.position, orientation * child.orientation};
  }
  Vec3 apply(const Vec3& p) const { return position + orientation * p; }
  Pose inverse() const {
    const Quat inv = orientation.conjugate();
    return {-(inv * position), inv};
  }
};

// How soft a shape's contacts are, in MuJoCo's terms (its defaults here): solref = (time_constant,
// damping_ratio), how fast a penetration is pulled back; solimp = (impedance_min, impedance_max,
// width, midpoint, power), the impedance d rising from min at no penetration to max at `width`
// metres along two power-`power` arcs that meet at `midpoint` of the width. Contacts are
// regularised by (1 - d) / d: a pressed body sinks ~ g tc^2 (1 - d) / d and creeps where pulled.
struct ContactSoftness {
  double time_constant = 0.02;
  double damping_ratio = 1.0;
  double impedance_min = 0.9;
  double impedance_max = 0.95;
  double width = 0.001;
  double midpoint = 0.5;
  double power = 2.0;
  bool operator==(const ContactSoftness&) const = default;
};

// A contact between two shapes takes the mean of their softness (MuJoCo's solmix, equal weights).
ContactSoftness mix(const ContactSoftness& a, const ContactSoftness& b);

// Surface properties of a collision shape. Friction follows MuJoCo's triple: sliding, torsional
// (spinning) and rolling, and its condim: 3 = sliding only, 4 = and torsional, 6 = and rolling.
// Two shapes in contact combine by taking the larger of each (MuJoCo's rule).
struct Material {
  double sliding_friction = 1.0;
  double torsional_friction = 0.005;
  double rolling_friction = 0.0001;
  double restitution = 0.0;
  int contact_dims = 3;
  ContactSoftness softness;
};

// A triangle mesh, shared between shapes. Collision uses its convex hull (as MuJoCo does).
struct Mesh {
  std::string source;  // the file it was read from, for messages
  std::vector<Vec3> vertices;
  std::vector<std::array<int, 3>> triangles;
};

enum class ShapeType { Box, Sphere, Capsule, Cylinder, Ellipsoid, Plane, Mesh };

const char* to_string(ShapeType type);

// One geometric primitive in the frame of the link or body that owns it.
// size: Box = half extents; Sphere = (radius); Capsule / Cylinder = (radius, half length along z);
// Ellipsoid = semi-axes; Plane = (half x, half y) of the drawn extent (collision is infinite, normal +z);
// Mesh = per-axis scale of the mesh vertices.
struct Shape {
  ShapeType type = ShapeType::Box;
  Vec3 size = Vec3(0.05, 0.05, 0.05);
  Pose local;
  std::shared_ptr<const Mesh> mesh;
  Material material;
  std::array<float, 4> rgba = {0.7f, 0.7f, 0.7f, 1.0f};
  bool collides = true;  // false: drawn only (a goal marker, a ghost)
  std::string name;
};

// Mass properties in the owner's frame: centre of mass, and the inertia tensor about it.
struct Inertial {
  double mass = 0.0;
  Vec3 com = Vec3::Zero();
  Mat3 inertia = Mat3::Zero();
};

// How a soft constraint (a limit, a weld) pulls its error e back: e'' = -(2 / (d tc)) e' - e / (d tc r)^2,
// blended with the unconstrained motion by the impedance d. MuJoCo's solref = (tc, r) and solimp's d.
struct Softness {
  double time_constant = 0.02;
  double damping_ratio = 1.0;
  double impedance = 0.95;
};

enum class JointType { Fixed, Revolute, Prismatic };

const char* to_string(JointType type);

// The joint that attaches a link to its parent. `origin` is the pose of the joint frame (and of the
// link frame at q = 0) in the parent link's frame; `axis` is in the joint frame.
struct Joint {
  std::string name;
  JointType type = JointType::Fixed;
  Pose origin;
  Vec3 axis = Vec3::UnitZ();
  std::optional<std::array<double, 2>> limits;  // lower, upper (rad or m)
  Softness limit_softness;
  double damping = 0.0;   // viscous, N·m·s/rad or N·s/m
  double armature = 0.0;  // rotor inertia added in joint space
  // Dry friction: the joint resists motion with up to this torque (N·m) or force (N), MuJoCo's
  // frictionloss and URDF's <dynamics friction>.
  double friction_loss = 0.0;
  double initial_position = 0.0;
};

struct Link {
  std::string name;
  int parent = -1;  // index into Articulation::links; -1 for the root
  Joint joint;      // ignored for the root
  Inertial inertial;
  std::vector<Shape> collision;
  std::vector<Shape> visual;
};

// A tree of links with the root first and every parent before its children.
struct Articulation {
  std::string name;
  Pose base_pose;
  bool fixed_base = true;
  std::vector<Link> links;
  bool self_collision = false;

  int link_index(const std::string& link_name) const;  // -1 if absent
  // The link's index; throws std::invalid_argument naming the articulation and the link if absent.
  int require_link(const std::string& link_name) const;
  int joint_index(const std::string& joint_name) const;  // link index of the joint's child, -1 if absent
};

// A free rigid body (an object), or a static one (a table, the floor) when `is_static`.
struct Body {
  std::string name;
  Pose pose;
  Inertial inertial;  // ignored for static bodies
  std::vector<Shape> collision;
  std::vector<Shape> visual;
  bool is_static = false;
  double linear_damping = 0.0;   // viscous, on the free joint, N·s/m
  double angular_damping = 0.0;  // viscous, N·m·s/rad
};

// Names a link of an articulation or a body: the things poses can be read from.
struct FrameRef {
  enum class Kind { Link, Body } kind = Kind::Link;
  int owner = 0;  // articulation index for Link; body index for Body
  int link = 0;   // link index within the articulation (Link only)

  static FrameRef of_link(int articulation, int link) { return {Kind::Link, articulation, link}; }
  static FrameRef of_body(int body) { return {Kind::Body, body, 0}; }
  bool operator==(const FrameRef&) const = default;
};

// A position servo on one 1-DoF joint: force = kp * (control - q) - kv * qdot, the control clipped
// to control_range and the force to force_range (MuJoCo's <position> actuator).
struct PositionServo {
  std::string name;
  int articulation = 0;
  int link = 0;  // the child link of the driven joint
  double kp = 0.0;
  double kv = 0.0;
  std::array<double, 2> control_range = {-1e300, 1e300};
  std::optional<std::array<double, 2>> force_range;
};

// A soft 6-D weld of a link to a target pose that the caller moves (MuJoCo's mocap weld).
struct TargetWeld {
  std::string name;
  int articulation = 0;
  int link = 0;
  Pose link_offset;  // the welded frame in the link's frame
  Softness softness;
  Pose initial_target;
};

// A fixed tendon: a length L = sum coef_i q_i over joints of one articulation, held inside
// `range` by soft unilateral limits (MuJoCo's limited <fixed> tendon). Two joints and a narrow
// range couple them with slack, as the Shadow hand's distal joints follow their middle joints.
struct FixedTendon {
  struct Term {
    int link = 0;  // the child link of a 1-DoF joint
    double coef = 1.0;
  };
  std::string name;
  int articulation = 0;
  std::vector<Term> terms;
  std::array<double, 2> range = {0.0, 0.0};
  Softness softness;
};

// Two links of one articulation that collide although its links otherwise do not (MuJoCo's
// explicit <pair>, as the Shadow hand's finger-thumb pairs); frictionless is MuJoCo's condim 1.
struct CollisionPair {
  int articulation = 0;
  int link_a = 0, link_b = 0;
  bool frictionless = false;
};

struct ContactExclusion {
  FrameRef a, b;
};

// A named viewpoint for renderers (MJCF's <camera>), in MuJoCo's free-camera terms: the camera
// looks at `lookat` from `distance` metres away; azimuth (degrees about +z, 0 = looking along +x)
// and elevation (degrees, negative = looking down) give the viewing direction
// (cos e cos a, cos e sin a, sin e). fovy: vertical field of view in degrees. Physics ignores it.
struct Camera {
  std::string name;
  Vec3 lookat = Vec3::Zero();
  double distance = 2.0;
  double azimuth = 90.0;
  double elevation = -45.0;
  double fovy = 45.0;
};

// A shape drawn beside the scene's own, where a goal is (a translucent sphere, a ghost object):
// tasks give them, renderers draw them; never part of physics, never collides.
struct Marker {
  Pose pose;    // in the world frame
  Shape shape;  // in the marker's frame (shape.local composes after pose)
};

// MuJoCo's two friction cones. Pyramidal (its default, and the Gymnasium-Robotics models'): the
// sliding friction lies in the square |f . t1| + |f . t2| <= mu N of the contact frame's tangent
// axes, so a body sliding along a diagonal of them feels mu N / sqrt(2); elliptic: |f| <= mu N in
// every direction (Bullet's own cone, and pybullet's).
enum class FrictionCone { Pyramidal, Elliptic };

// How the Bullet backend makes contacts yield. MuJoCo: MuJoCo's soft constraints (its
// mj_makeImpedance), each contact regularised by (1 - d) / d of its bodies' inverse weights at the
// model's zero pose and pulled back by its shapes' ContactSoftness, as the Gymnasium-Robotics models
// are stepped. Bullet: Bullet's own rows, as pybullet steps panda-gym's scenes (Baumgarte feedback;
// the softness sets only a small constant CFM). The MuJoCo backend has MuJoCo's law either way.
enum class ContactLaw { MuJoCo, Bullet };

struct Scene {
  double timestep = 0.002;
  Vec3 gravity = Vec3(0, 0, -9.81);
  int solver_iterations = 50;
  FrictionCone friction_cone = FrictionCone::Pyramidal;
  ContactLaw contact_law = ContactLaw::MuJoCo;
  std::vector<Articulation> articulations;
  std::vector<Body> bodies;
  std::vector<PositionServo> servos;
  std::vector<TargetWeld> welds;
  std::vector<FixedTendon> tendons;
  std::vector<ContactExclusion> contact_exclusions;
  std::vector<CollisionPair> collision_pairs;
  std::vector<Camera> cameras;  // views for renderers; the first is the task's default view

  int body_index(const std::string& name) const;         // -1 if absent
  int articulation_index(const std::string& name) const;  // -1 if absent

  // Throws std::invalid_argument naming the element and the problem (a negative mass, a link whose
  // parent comes after it, a servo on a fixed joint, ...).
  void validate() const;
};

}  // namespace goalbench::physics
