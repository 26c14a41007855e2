// What the Bullet backend's parts share: the BulletWorld class and the pieces of it that more than
// one part uses. bullet_world.cpp assembles the world, bullet_shapes.cpp makes its collision
// shapes, bullet_filter.cpp decides which colliders meet and how their contacts behave,
// bullet_build.cpp builds the articulations, bodies and welds, bullet_step.cpp steps and finds
// contacts, bullet_state.cpp reads, writes, saves and restores the state.
//
// The parts compile as one translation unit (a unity group in physics/CMakeLists.txt), as when
// they were one file, and everything here keeps the internal linkage it had there: both decide
// what GCC inlines, and so which products and sums it fuses under -march=native.
#pragma once

#include "contact_solver.hpp"
#include "drive_constraints.hpp"
#include "tree_dynamics.hpp"
#include "goalbench/physics/world.hpp"

#include <BulletCollision/BroadphaseCollision/btBroadphaseInterface.h>
#include <BulletCollision/BroadphaseCollision/btOverlappingPairCache.h>
#include <BulletCollision/CollisionDispatch/btCollisionDispatcher.h>
#include <BulletCollision/CollisionDispatch/btDefaultCollisionConfiguration.h>
#include <BulletCollision/CollisionShapes/btCollisionShape.h>
#include <BulletDynamics/Dynamics/btRigidBody.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <array>
#include <memory>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

// The same code builds against Debian's float64 Bullet (the "bullet" backend, linked in) and its
// float build (the "bullet-f32" backend, a plugin loaded apart so the two Bullets never meet).
#ifdef GOALBENCH_BULLET_F32
static_assert(sizeof(btScalar) == sizeof(float), "the bullet-f32 plugin builds against Bullet's float build");
constexpr const char* kBackendName = "bullet-f32";
#else
static_assert(sizeof(btScalar) == sizeof(double), "goalbench links Bullet's float64 build");
constexpr const char* kBackendName = "bullet";
#endif

namespace goalbench::physics::bullet {
namespace {

// Collision margin of every shape: small, as MuJoCo's geom margin of 1 mm, so that boxes keep
// their corners and hulls do not grow.
constexpr double kMargin = 0.001;

btVector3 bt(const Vec3& v) { return btVector3(btScalar(v.x()), btScalar(v.y()), btScalar(v.z())); }
btQuaternion bt(const Quat& q) {
  return btQuaternion(btScalar(q.x()), btScalar(q.y()), btScalar(q.z()), btScalar(q.w()));
}
btTransform bt(const Pose& p) { return btTransform(bt(p.orientation), bt(p.position)); }
Vec3 eig(const btVector3& v) { return {v.x(), v.y(), v.z()}; }
Quat eig(const btQuaternion& q) { return Quat(q.w(), q.x(), q.y(), q.z()); }
Pose eig(const btTransform& t) { return {eig(t.getOrigin()), eig(t.getRotation())}; }

// Every collider carries its FrameRef: user index = kind * 2^20 + owner, user index 2 = link.
void set_collider_frame(btCollisionObject* o, FrameRef ref) {
  o->setUserIndex((ref.kind == FrameRef::Kind::Body ? (1 << 20) : 0) + ref.owner);
  o->setUserIndex2(ref.link);
}
FrameRef collider_frame(const btCollisionObject* o) {
  const int code = o->getUserIndex();
  return FrameRef{code >= (1 << 20) ? FrameRef::Kind::Body : FrameRef::Kind::Link, code & ((1 << 20) - 1),
                  o->getUserIndex2()};
}

// Mass properties gathered in one frame, then put in their principal frame (Bullet wants a
// diagonal inertia in the body's own frame).
struct MassProperties {
  double mass = 0;
  Vec3 com = Vec3::Zero();
  Mat3 inertia = Mat3::Zero();  // about com

  void add(const Inertial& in, const Pose& frame) {
    if (in.mass <= 0) return;
    const Vec3 c = frame.apply(in.com);
    const Mat3 R = frame.orientation.toRotationMatrix();
    const Mat3 I = R * in.inertia * R.transpose();
    const double total = mass + in.mass;
    const Vec3 new_com = (mass * com + in.mass * c) / total;
    auto shifted = [&](const Mat3& Ic, double m, const Vec3& p) {
      const Vec3 d = p - new_com;
      return Mat3(Ic + m * (d.squaredNorm() * Mat3::Identity() - d * d.transpose()));
    };
    inertia = shifted(inertia, mass, com) + shifted(I, in.mass, c);
    com = new_com;
    mass = total;
  }

  // The principal frame (pose in the gathering frame) and the principal moments.
  std::pair<Pose, Vec3> principal() const {
    Eigen::SelfAdjointEigenSolver<Mat3> eig(inertia);
    Mat3 axes = eig.eigenvectors();
    if (axes.determinant() < 0) axes.col(2) = -axes.col(2);
    Vec3 moments = eig.eigenvalues().cwiseMax(1e-9);
    Pose frame{com, Quat(axes).normalized()};
    return {frame, moments};
  }
};

// What one Bullet collision object / dynamic unit gathers from the description.
struct Gathered {
  MassProperties mass;
  std::vector<std::pair<const Shape*, Pose>> shapes;  // shape and its pose in the owner's frame
  Material material;
  bool has_material = false;
  bool mixed_softness = false;  // shapes of differing contact softness, which one Bullet object cannot carry

  void add_shapes(const std::vector<Shape>& list, const Pose& frame) {
    for (const Shape& s : list) {
      shapes.emplace_back(&s, frame * s.local);
      const Material& m = s.material;
      if (!has_material) {
        material = m;
        has_material = true;
      } else {  // one Bullet object has one material: keep the larger values, as MuJoCo combines
        material.sliding_friction = std::max(material.sliding_friction, m.sliding_friction);
        material.torsional_friction = std::max(material.torsional_friction, m.torsional_friction);
        material.rolling_friction = std::max(material.rolling_friction, m.rolling_friction);
        material.restitution = std::max(material.restitution, m.restitution);
        material.contact_dims = std::max(material.contact_dims, m.contact_dims);
        mixed_softness = mixed_softness || !(m.softness == material.softness);
      }
    }
  }
};

struct ArticulationData {
  std::unique_ptr<btMultiBody> body;
  std::vector<int> owner;        // description link -> Bullet link (-1 = base)
  std::vector<Pose> in_owner;    // description link frame in the owner's description frame
  std::vector<Pose> principal;   // per Bullet link + 1 (index 0 = base): owner frame -> Bullet frame
  std::vector<int> moving;       // description links with a joint, in Bullet link order
  std::vector<std::unique_ptr<btMultiBodyLinkCollider>> colliders;
  std::vector<std::unique_ptr<btMultiBodyConstraint>> constraints;
};

struct BodyData {
  std::unique_ptr<btRigidBody> body;
  Pose principal;  // Bullet's centre-of-mass frame in the body frame
  // Damping kept per step, MuJoCo's implicit Euler: m / (m + dt c), I_k / (I_k + dt c) per principal
  // axis (BulletWorld::step applies them; Bullet's own damping is one fraction per second for all
  // three axes, which rounds to a full stop for the hand's objects).
  bool damped = false;
  double keep_linear = 1;
  btVector3 keep_angular{1, 1, 1};
};

// The contact rules of bullet_filter.cpp. The world installs them before it adds colliders
// (Bullet's contact callbacks are global), and its pair filter once every collider is built.
void install_contact_callbacks();
std::unique_ptr<btCollisionDispatcher> make_pair_dispatcher(btCollisionConfiguration* configuration);
std::unique_ptr<btBroadphaseInterface> make_filtered_broadphase();

// The Bullet backend's World (bullet_world.cpp tells how it maps the description and keeps its
// state exact).
class BulletWorld final : public World {
 public:
  explicit BulletWorld(const Scene& scene);
  ~BulletWorld() override;

  const Scene& scene() const override { return scene_; }
  std::string_view backend_name() const override { return kBackendName; }
  void step(int n) override;
  double time() const override { return time_; }

  void set_servo_control(int servo, double control) override;
  double servo_control(int servo) const override { return controls_.at(servo); }
  void set_weld_target(int weld, const Pose& target) override;
  Pose weld_target(int weld) const override { return weld_targets_.at(weld); }

  Pose frame_pose(const FrameRef& frame) const override;
  Twist frame_velocity(const FrameRef& frame, const Vec3& offset) const override;
  double joint_position(int articulation, int link) const override;
  double joint_velocity(int articulation, int link) const override;
  std::vector<Contact> contacts() const override;

  void set_joint_state(int articulation, int link, double position, double velocity) override;
  void set_body_state(int body, const Pose& pose, const Twist& velocity) override;

  void save_into(State& s) const override;
  void restore(const State& state) override;

 private:
  // bullet_shapes.cpp
  btCollisionShape* make_shape(const Shape& shape, const std::string& owner);
  btCollisionShape* make_owner_shape(const Gathered& g, const Pose& principal, const std::string& owner);
  // bullet_filter.cpp
  void install_pair_filter();
  // bullet_build.cpp
  void configure_object(btCollisionObject* object, const Material& m, FrameRef ref);
  void build_articulation(int index);
  void build_body(int index);
  void build_welds();
  void add_rows(ArticulationData& a, std::unique_ptr<StepStartRows> rows);
  std::array<double, 2> inverse_weight_at_zero(int articulation, int link, const btVector3& com);
  void find_inverse_weights();
  // bullet_step.cpp
  void update_kinematics(int articulation);
  void drop_contact_caches();
  // bullet_state.cpp
  int bullet_link(int articulation, int link, const char* what) const;
  int moving_link(int articulation, int link, const char* what) const;
  std::size_t state_size() const;

  Scene scene_;
  std::unique_ptr<btDefaultCollisionConfiguration> configuration_;
  std::unique_ptr<btCollisionDispatcher> dispatcher_;
  std::unique_ptr<btBroadphaseInterface> broadphase_;
  StepTrees trees_;  // this step's factorised trees, for the world and the solver
  StepStartVelocities start_velocities_;  // this physics step's, for the solver's MuJoCo-law rows
  std::unique_ptr<ContactSolver> solver_;
  std::unique_ptr<MultiBodyWorld> world_;
  std::unique_ptr<btOverlapFilterCallback> filter_;  // bullet_filter.cpp's PairFilter
  std::unordered_map<const btCollisionObject*, ContactSoftness> collider_softness_;  // until filter_ holds it
  std::unordered_map<const btCollisionObject*, double> collider_weight_;  // MuJoCo's body_invweight0, likewise
  std::unordered_map<const btCollisionShape*, ShapeType> shape_types_;    // each leaf shape's, likewise
  std::vector<std::unique_ptr<btCollisionShape>> shapes_;
  std::vector<ArticulationData> articulations_;
  std::vector<BodyData> bodies_;
  std::vector<SoftWeldConstraint*> welds_;
  std::vector<StepStartRows*> step_start_rows_;
  // Passive joint forces applied as torques, for joints whose armature keeps them stable.
  struct ExplicitPassive {
    int articulation, link;  // Bullet link
    double damping;
    double friction_loss;
    double own_inertia;  // the link's own (with its armature) about the axis: at most what a torque moves
    bool implicit_damping;  // dt c is on the joint's diagonal of the factorised inertia (a fixed base)
  };
  std::vector<ExplicitPassive> explicit_passive_;
  std::vector<double> controls_;
  std::vector<Pose> weld_targets_;
  double time_ = 0;
  // Set when a write moved things since the last physics step: contacts() then finds them anew.
  mutable bool contacts_stale_ = false;
  // Scratch for kinematics and velocities, sized once.
  mutable btAlignedObjectArray<btQuaternion> scratch_q_;
  mutable btAlignedObjectArray<btVector3> scratch_v_;
  mutable std::vector<btVector3> scratch_omega_, scratch_vel_;
};

}  // namespace
}  // namespace goalbench::physics::bullet
