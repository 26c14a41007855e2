// The Bullet backend: articulations become btMultiBody trees (fixed links merged into their
// moving parent), bodies become btRigidBody, welds and joint damping become solver rows
// (drive_constraints.hpp), servos apply joint torques at every physics step.
//
// Exact save/restore: the only state Bullet keeps besides positions and velocities is its contact
// cache (persistent manifolds, overlapping pairs). It is dropped at the start of every step() call
// and rebuilt in a fixed order (a simple broadphase, no sleeping, no randomised solver order), so
// the State vector alone determines what follows.
#include "bullet_world.hpp"

#include "contact_solver.hpp"
#include "drive_constraints.hpp"

#include <BulletCollision/BroadphaseCollision/btSimpleBroadphase.h>
#include <BulletCollision/CollisionDispatch/btCollisionDispatcher.h>
#include <BulletCollision/CollisionDispatch/btCollisionObjectWrapper.h>
#include <BulletCollision/CollisionDispatch/btDefaultCollisionConfiguration.h>
#include <BulletCollision/CollisionDispatch/btManifoldResult.h>
#include <BulletCollision/CollisionShapes/btBoxShape.h>
#include <BulletCollision/CollisionShapes/btCapsuleShape.h>
#include <BulletCollision/CollisionShapes/btCompoundShape.h>
#include <BulletCollision/CollisionShapes/btConvexHullShape.h>
#include <BulletCollision/CollisionShapes/btConvexInternalShape.h>
#include <BulletCollision/CollisionShapes/btCylinderShape.h>
#include <BulletCollision/CollisionShapes/btSphereShape.h>
#include <BulletDynamics/Dynamics/btRigidBody.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <unordered_map>

// The same code builds against Debian's float64 Bullet (the "bullet" backend, linked in) and its
// float build (the "bullet-f32" backend, a plugin loaded apart so the two Bullets never meet).
#ifdef GOALBENCH_BULLET_F32
static_assert(sizeof(btScalar) == sizeof(float), "the bullet-f32 plugin builds against Bullet's float build");
constexpr const char* kBackendName = "bullet-f32";
#else
static_assert(sizeof(btScalar) == sizeof(double), "goalbench links Bullet's float64 build");
constexpr const char* kBackendName = "bullet";
#endif

namespace goalbench::physics {
namespace {

using bullet::JointDrivesConstraint;
using bullet::SoftWeldConstraint;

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

bool frictionless_pair(const btCollisionObject* a, const btCollisionObject* b);

// MuJoCo combines the frictions of two geoms by taking the larger one; an explicit frictionless
// pair (condim 1) has none.
btScalar larger_friction(const btCollisionObject* a, const btCollisionObject* b) {
  return frictionless_pair(a, b) ? 0 : std::max(a->getFriction(), b->getFriction());
}
btScalar larger_rolling(const btCollisionObject* a, const btCollisionObject* b) {
  return frictionless_pair(a, b) ? 0 : std::max(a->getRollingFriction(), b->getRollingFriction());
}
btScalar larger_spinning(const btCollisionObject* a, const btCollisionObject* b) {
  return frictionless_pair(a, b) ? 0 : std::max(a->getSpinningFriction(), b->getSpinningFriction());
}

// MuJoCo's contacts are soft: regularised by (1 - d) / d of the impedance d, pulled back on the time
// scale tc, so a body pressed on a surface sinks ~ g tc^2 (1 - d) / d and creeps where a force pulls
// it (the Fetch gripper settling on the table). Bullet regularises impulses by a CFM where MuJoCo
// regularises accelerations against a diagonal approximation of the inverse inertia, so the CFM
// follows that compliance with one constant, measured on the Fetch gripper pressed on the table
// (it sinks and creeps as the reference's does). As the CFM is absolute where MuJoCo's
// regulariser scales with the inverse inertia, much lighter or heavier parts than the gripper
// behave less alike.
constexpr double kContactCfmPerCompliance = 0.0086;
double contact_cfm(const ContactSoftness& c) {
  const double d = c.impedance_max;
  const double scale = c.time_constant * c.damping_ratio / 0.02;
  return kContactCfmPerCompliance * (1 - d) / d * scale * scale;
}

bool is_link(const btCollisionObject* o) { return btMultiBodyLinkCollider::upcast(o) != nullptr; }
const ContactSoftness& softness_of(const btCollisionObject* o);
bool pyramidal_world(const btCollisionObject* o);

// Every new contact point takes the CFM of its pair's softness. MuJoCo's pyramidal cone bounds the
// sliding friction by |f . t1| + |f . t2| <= mu N, with t1, t2 the tangent axes of MuJoCo's contact
// frame (mju_makeFrame: t1 from world y, or from z when the normal is near y; t2 = n x t1). Two
// friction rows along (t1 +- t2) / sqrt(2), each bounded by mu N / sqrt(2), bound exactly that
// square. Bullet's multibody solver sets its own directions on link contacts (a circular cone), so
// only contacts between bodies of a pyramidal scene take it.
bool contact_added(btManifoldPoint& cp, const btCollisionObjectWrapper* aw, int, int, const btCollisionObjectWrapper* bw,
                   int, int) {
  const btCollisionObject* a = aw->getCollisionObject();
  const btCollisionObject* b = bw->getCollisionObject();
  cp.m_contactCFM = contact_cfm(mix(softness_of(a), softness_of(b)));
  cp.m_contactPointFlags |= BT_CONTACT_FLAG_HAS_CONTACT_CFM;
  if (is_link(a) || is_link(b) || !pyramidal_world(a)) return true;
  const btVector3& n = cp.m_normalWorldOnB;
  btVector3 t1 = std::abs(n.y()) < 0.5 ? btVector3(0, 1, 0) : btVector3(0, 0, 1);
  t1 = (t1 - n * n.dot(t1)).normalized();
  const btVector3 t2 = n.cross(t1);
  cp.m_lateralFrictionDir1 = (t1 + t2) * SIMDSQRT12;
  cp.m_lateralFrictionDir2 = (t1 - t2) * SIMDSQRT12;
  cp.m_combinedFriction *= SIMDSQRT12;
  cp.m_contactPointFlags |= BT_CONTACT_FLAG_LATERAL_FRICTION_INITIALIZED;
  return true;
}

// Revolute joints whose armature is large enough to carry their damping and dry friction
// explicitly (c dt / a <= 0.2).
bool folds_armature(const Joint& j, double dt) {
  // The tolerance keeps models written at the bound (the Shadow hand: c dt = 0.2 a) on one side.
  return j.type == JointType::Revolute && j.armature > 0 && j.damping * dt <= 0.2 * j.armature * (1 + 1e-9);
}


// An ellipsoid of semi-axes a: its support point in direction v is A^2 v / |A v| with A = diag(a).
// Its core is the ellipsoid shrunk by the margin, which Bullet adds back around it.
class EllipsoidShape final : public btConvexInternalShape {
 public:
  explicit EllipsoidShape(const btVector3& semi_axes) : semi_axes_(semi_axes) {
    m_shapeType = CUSTOM_CONVEX_SHAPE_TYPE;
    setMargin(kMargin);
  }
  void setMargin(btScalar margin) override {
    btConvexInternalShape::setMargin(margin);
    core_ = semi_axes_ - btVector3(margin, margin, margin);
  }
  btVector3 localGetSupportingVertexWithoutMargin(const btVector3& v) const override {
    const btVector3 av = v * core_;
    const btScalar n = av.length();
    return n > SIMD_EPSILON ? av * core_ / n : btVector3(core_.x(), 0, 0);
  }
  void batchedUnitVectorGetSupportingVertexWithoutMargin(const btVector3* v, btVector3* out, int n) const override {
    for (int i = 0; i < n; ++i) out[i] = localGetSupportingVertexWithoutMargin(v[i]);
  }
  void calculateLocalInertia(btScalar mass, btVector3& inertia) const override {
    const btVector3 a2 = semi_axes_ * semi_axes_;
    inertia = mass / 5 * btVector3(a2.y() + a2.z(), a2.x() + a2.z(), a2.x() + a2.y());
  }
  // Closed form of Bullet's getAabbSlow, which asks for six support points (and adds the margin
  // twice): the extent along world axis i is |core * row i of the basis|. Compound collisions ask
  // for the object's box once per child shape of every nearby link.
  void getAabb(const btTransform& t, btVector3& lo, btVector3& hi) const override {
    const btMatrix3x3& r = t.getBasis();
    const btScalar pad = 2 * getMargin();
    const btVector3 half((r[0] * core_).length() + pad, (r[1] * core_).length() + pad, (r[2] * core_).length() + pad);
    lo = t.getOrigin() - half;
    hi = t.getOrigin() + half;
  }
  const char* getName() const override { return "Ellipsoid"; }

 private:
  btVector3 semi_axes_;
  btVector3 core_;
};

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
};

class PairFilter;
class PairDispatcher;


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

  State save() const override;
  void restore(const State& state) override;

 private:
  btCollisionShape* make_shape(const Shape& shape, const std::string& owner);
  btCollisionShape* make_owner_shape(const Gathered& g, const Pose& principal, const std::string& owner);
  void configure_object(btCollisionObject* object, const Material& m, FrameRef ref);
  void build_articulation(int index);
  void build_body(int index);
  int bullet_link(int articulation, int link, const char* what) const;
  void update_kinematics(int articulation);
  void drop_contact_caches();
  std::size_t state_size() const;

  Scene scene_;
  std::unique_ptr<btDefaultCollisionConfiguration> configuration_;
  std::unique_ptr<PairDispatcher> dispatcher_;
  std::unique_ptr<btBroadphaseInterface> broadphase_;
  bullet::StepTrees trees_;  // this step's factorised trees, for the world and the solver
  std::unique_ptr<bullet::ContactSolver> solver_;
  std::unique_ptr<bullet::MultiBodyWorld> world_;
  std::unique_ptr<PairFilter> filter_;
  std::unordered_map<const btCollisionObject*, ContactSoftness> collider_softness_;  // until filter_ holds it
  std::vector<std::unique_ptr<btCollisionShape>> shapes_;
  std::vector<ArticulationData> articulations_;
  std::vector<BodyData> bodies_;
  std::vector<SoftWeldConstraint*> welds_;
  std::vector<bullet::StepStartRows*> step_start_rows_;
  // Passive joint forces applied as torques, for joints whose armature keeps them stable.
  struct ExplicitPassive {
    int articulation, link;  // Bullet link
    double damping;
    double friction_loss;
    double own_inertia;  // the link's own (with its armature) about the axis: at most what a torque moves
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

// A world's contact rules, which every collider reaches through its user pointer. Pairs the
// description excludes, and static-with-static, never reach the narrow phase; links of one multibody
// meet only where the description pairs them or the multibody self-collides. It also keeps each
// collider's contact softness and the scene's friction cone, for contact_added.
class PairFilter : public btOverlapFilterCallback {
 public:
  struct Pair {
    const btCollisionObject* a;
    const btCollisionObject* b;
    bool frictionless = false;
  };
  // `colliders` are every collision object of the world; each gets its place in the pair table.
  PairFilter(std::vector<Pair> excluded, std::vector<Pair> included,
             std::unordered_map<const btCollisionObject*, ContactSoftness> softness, bool pyramidal,
             const std::vector<btCollisionObject*>& colliders)
      : excluded_(std::move(excluded)), included_(std::move(included)), softness_(std::move(softness)),
        pyramidal_(pyramidal), count_(colliders.size()), collides_(count_ * count_), paired_(count_ * count_) {
    // Decided once per pair: the broad phase asks for every overlapping pair at every physics step.
    for (std::size_t i = 0; i < count_; ++i) colliders[i]->setUserIndex3(static_cast<int>(i));
    for (std::size_t i = 0; i < count_; ++i)
      for (std::size_t j = 0; j < count_; ++j) {
        const btCollisionObject* a = colliders[i];
        const btCollisionObject* b = colliders[j];
        paired_[i * count_ + j] = find(included_, a, b) != nullptr;
        collides_[i * count_ + j] = !find(excluded_, a, b) && (!same_multibody(a, b) || paired_[i * count_ + j] ||
                                                               btMultiBodyLinkCollider::upcast(a)->checkCollideWithOverride(b));
      }
  }

  const ContactSoftness& softness(const btCollisionObject* o) const { return softness_.at(o); }
  bool pyramidal() const { return pyramidal_; }

  bool needBroadphaseCollision(btBroadphaseProxy* p0, btBroadphaseProxy* p1) const override {
    if (!(p0->m_collisionFilterGroup & p1->m_collisionFilterMask) ||
        !(p1->m_collisionFilterGroup & p0->m_collisionFilterMask))
      return false;
    return collides_[slot(static_cast<const btCollisionObject*>(p0->m_clientObject),
                          static_cast<const btCollisionObject*>(p1->m_clientObject))];
  }

  bool paired(const btCollisionObject* a, const btCollisionObject* b) const { return paired_[slot(a, b)]; }
  bool frictionless(const btCollisionObject* a, const btCollisionObject* b) const {
    const Pair* p = find(included_, a, b);
    return p != nullptr && p->frictionless;
  }

  // Every collider carries its FrameRef: user index = kind * 2^20 + owner, user index 2 = link.
  static FrameRef decode(const btCollisionObject* o) {
    const int code = o->getUserIndex();
    return FrameRef{code >= (1 << 20) ? FrameRef::Kind::Body : FrameRef::Kind::Link, code & ((1 << 20) - 1),
                    o->getUserIndex2()};
  }

 private:
  static const Pair* find(const std::vector<Pair>& pairs, const btCollisionObject* x, const btCollisionObject* y) {
    for (const Pair& p : pairs)
      if ((p.a == x && p.b == y) || (p.a == y && p.b == x)) return &p;
    return nullptr;
  }
  static bool same_multibody(const btCollisionObject* a, const btCollisionObject* b) {
    const auto* la = btMultiBodyLinkCollider::upcast(a);
    const auto* lb = btMultiBodyLinkCollider::upcast(b);
    return la != nullptr && lb != nullptr && la->m_multiBody == lb->m_multiBody;
  }
  std::size_t slot(const btCollisionObject* a, const btCollisionObject* b) const {
    return static_cast<std::size_t>(a->getUserIndex3()) * count_ + static_cast<std::size_t>(b->getUserIndex3());
  }
  std::vector<Pair> excluded_, included_;
  std::unordered_map<const btCollisionObject*, ContactSoftness> softness_;
  bool pyramidal_;
  std::size_t count_;
  std::vector<char> collides_, paired_;  // count_ x count_, by user index 3
};

// Bullet's dispatcher asks each multibody link whether it collides with another link of its own
// multibody (only with self-collision on); a described pair collides regardless.
class PairDispatcher final : public btCollisionDispatcher {
 public:
  using btCollisionDispatcher::btCollisionDispatcher;
  bool needsCollision(const btCollisionObject* a, const btCollisionObject* b) override {
    if (const auto* la = btMultiBodyLinkCollider::upcast(a))
      if (const auto* lb = btMultiBodyLinkCollider::upcast(b))
        if (la->m_multiBody == lb->m_multiBody) {
          const auto* filter = static_cast<const PairFilter*>(a->getUserPointer());
          if (filter != nullptr && filter->paired(a, b)) return true;
        }
    return btCollisionDispatcher::needsCollision(a, b);
  }
};

// Bullet's simple broad phase, swept over only the pairs the pair cache's filter lets through, in
// Bullet's order. Its own sweep asks the cache about every pair of boxes at every step, though
// the filter refuses most of them (the links of one hand) and its decisions are fixed per world.
class FilteredBroadphase final : public btSimpleBroadphase {
 public:
  btBroadphaseProxy* createProxy(const btVector3& lo, const btVector3& hi, int shape_type, void* user, int group,
                                 int mask, btDispatcher* dispatcher) override {
    candidates_stale_ = true;
    return btSimpleBroadphase::createProxy(lo, hi, shape_type, user, group, mask, dispatcher);
  }
  void destroyProxy(btBroadphaseProxy* proxy, btDispatcher* dispatcher) override {
    candidates_stale_ = true;
    btSimpleBroadphase::destroyProxy(proxy, dispatcher);
  }

  // btSimpleBroadphase::calculateOverlappingPairs without the refused pairs, which it could never add.
  void calculateOverlappingPairs(btDispatcher* dispatcher) override {
    if (candidates_stale_ || filter_ != m_pairCache->getOverlapFilterCallback()) find_candidates();
    for (const auto& [p0, p1] : candidates_) {
      if (aabbOverlap(p0, p1)) {
        if (!m_pairCache->findPair(p0, p1)) m_pairCache->addOverlappingPair(p0, p1);
      } else if (m_pairCache->findPair(p0, p1)) {
        m_pairCache->removeOverlappingPair(p0, p1, dispatcher);
      }
    }
  }

 private:
  void find_candidates() {
    // Bullet's sweep removes pairs at once only with a cache that does not defer removals.
    if (m_pairCache->hasDeferredRemoval()) throw std::logic_error("bullet: broad phase needs an immediate pair cache");
    candidates_.clear();
    for (int i = 0; i <= m_LastHandleIndex; ++i) {
      if (m_pHandles[i].m_clientObject == nullptr) continue;
      for (int j = i + 1; j <= m_LastHandleIndex; ++j)
        if (m_pHandles[j].m_clientObject != nullptr && m_pairCache->needsBroadphaseCollision(&m_pHandles[i], &m_pHandles[j]))
          candidates_.emplace_back(&m_pHandles[i], &m_pHandles[j]);
    }
    filter_ = m_pairCache->getOverlapFilterCallback();
    candidates_stale_ = false;
  }

  std::vector<std::pair<btSimpleBroadphaseProxy*, btSimpleBroadphaseProxy*>> candidates_;
  const btOverlapFilterCallback* filter_ = nullptr;
  bool candidates_stale_ = true;
};

// Every collider's user pointer is its world's filter.
const PairFilter& filter_of(const btCollisionObject* o) { return *static_cast<const PairFilter*>(o->getUserPointer()); }
bool frictionless_pair(const btCollisionObject* a, const btCollisionObject* b) {
  const auto* filter = static_cast<const PairFilter*>(a->getUserPointer());
  return filter != nullptr && filter->frictionless(a, b);
}
const ContactSoftness& softness_of(const btCollisionObject* o) { return filter_of(o).softness(o); }
bool pyramidal_world(const btCollisionObject* o) { return filter_of(o).pyramidal(); }

BulletWorld::BulletWorld(const Scene& scene) : scene_(scene) {
  gCalculateCombinedFrictionCallback = &larger_friction;
  gCalculateCombinedRollingFrictionCallback = &larger_rolling;
  gCalculateCombinedSpinningFrictionCallback = &larger_spinning;
  gContactAddedCallback = &contact_added;  // every collider asks for it: see configure_object

  configuration_ = std::make_unique<btDefaultCollisionConfiguration>();
  dispatcher_ = std::make_unique<PairDispatcher>(configuration_.get());
  broadphase_ = std::make_unique<FilteredBroadphase>();
  solver_ = std::make_unique<bullet::ContactSolver>(trees_);
  world_ = std::make_unique<bullet::MultiBodyWorld>(dispatcher_.get(), broadphase_.get(), solver_.get(),
                                                     configuration_.get(), trees_);
  world_->setGravity(bt(scene_.gravity));
  world_->setForceUpdateAllAabbs(false);  // static bodies never move: no box updates for them
  btContactSolverInfo& info = world_->getSolverInfo();
  info.m_numIterations = scene_.solver_iterations;
  info.m_timeStep = scene_.timestep;
  info.m_solverMode &= ~SOLVER_RANDMIZE_ORDER;
  // Our rows start from their last impulses (within one step() call: drop_contact_caches() clears
  // them), so few iterations converge.
  info.m_solverMode |= SOLVER_USE_ARTICULATED_WARMSTARTING;
  // The pyramid's fixed friction directions (pyramid_friction), kept by the solver. The world
  // already solves two friction directions per contact.
  if (scene_.friction_cone == FrictionCone::Pyramidal) info.m_solverMode |= SOLVER_ENABLE_FRICTION_DIRECTION_CACHING;

  for (std::size_t i = 0; i < scene_.articulations.size(); ++i) build_articulation(static_cast<int>(i));
  for (std::size_t i = 0; i < scene_.bodies.size(); ++i) build_body(static_cast<int>(i));

  // A link's collisions are its moving owner's collider's; a link or body without shapes has none.
  auto collider_of = [&](const FrameRef& f) -> const btCollisionObject* {
    if (f.kind == FrameRef::Kind::Body) return bodies_.at(f.owner).body.get();
    const int owner = bullet_link(f.owner, f.link, "contact pair");
    const FrameRef carrier = FrameRef::of_link(f.owner, owner < 0 ? 0 : articulations_[f.owner].moving[owner]);
    for (const auto& c : articulations_[f.owner].colliders)
      if (PairFilter::decode(c.get()) == carrier) return c.get();
    return nullptr;
  };
  std::vector<PairFilter::Pair> excluded, included;
  for (const ContactExclusion& e : scene_.contact_exclusions) excluded.push_back({collider_of(e.a), collider_of(e.b)});
  for (const CollisionPair& p : scene_.collision_pairs)
    included.push_back({collider_of(FrameRef::of_link(p.articulation, p.link_a)),
                        collider_of(FrameRef::of_link(p.articulation, p.link_b)), p.frictionless});
  // Bullet's multibody solver gives the friction rows of link contacts one CFM per world: the
  // softest pair's that involves a link (in the task scenes all such pairs are alike).
  double link_friction_cfm = 0;
  for (const auto& [x, sx] : collider_softness_)
    if (is_link(x))
      for (const auto& [y, sy] : collider_softness_)
        if (y != x) link_friction_cfm = std::max(link_friction_cfm, contact_cfm(mix(sx, sy)));
  world_->getSolverInfo().m_frictionCFM = link_friction_cfm;
  std::vector<btCollisionObject*> colliders;
  for (auto& a : articulations_)
    for (auto& c : a.colliders) colliders.push_back(c.get());
  for (auto& b : bodies_) colliders.push_back(b.body.get());
  filter_ = std::make_unique<PairFilter>(std::move(excluded), std::move(included), std::move(collider_softness_),
                                         scene_.friction_cone == FrictionCone::Pyramidal, colliders);
  world_->getPairCache()->setOverlapFilterCallback(filter_.get());
  for (btCollisionObject* c : colliders) c->setUserPointer(filter_.get());

  controls_.assign(scene_.servos.size(), 0.0);
  for (const TargetWeld& w : scene_.welds) {
    ArticulationData& a = articulations_[w.articulation];
    const int owner = a.owner[w.link];
    const Pose link_in_bullet = a.principal[owner + 1].inverse() * a.in_owner[w.link] * w.link_offset;
    auto weld = std::make_unique<SoftWeldConstraint>(a.body.get(), owner, bt(link_in_bullet.position),
                                                     bt(link_in_bullet.orientation), w.softness);
    welds_.push_back(weld.get());
    step_start_rows_.push_back(weld.get());
    world_->addMultiBodyConstraint(weld.get());
    a.constraints.push_back(std::move(weld));
    weld_targets_.push_back(w.initial_target);
    welds_.back()->set_target(bt(w.initial_target.position), bt(w.initial_target.orientation));
  }

  std::size_t max_links = 1;
  for (const auto& a : articulations_) max_links = std::max<std::size_t>(max_links, a.body->getNumLinks() + 1);
  scratch_omega_.resize(max_links);
  scratch_vel_.resize(max_links);
}

BulletWorld::~BulletWorld() {
  for (auto& a : articulations_) {
    for (auto& c : a.constraints) world_->removeMultiBodyConstraint(c.get());
    for (auto& c : a.colliders) world_->removeCollisionObject(c.get());
    world_->removeMultiBody(a.body.get());
  }
  for (auto& b : bodies_) world_->removeRigidBody(b.body.get());
}

btCollisionShape* BulletWorld::make_shape(const Shape& s, const std::string& owner) {
  std::unique_ptr<btCollisionShape> shape;
  switch (s.type) {
    case ShapeType::Box: shape = std::make_unique<btBoxShape>(bt(s.size)); break;
    case ShapeType::Sphere: shape = std::make_unique<btSphereShape>(s.size.x()); break;
    case ShapeType::Capsule: shape = std::make_unique<btCapsuleShapeZ>(s.size.x(), 2 * s.size.y()); break;
    case ShapeType::Cylinder:
      shape = std::make_unique<btCylinderShapeZ>(btVector3(s.size.x(), s.size.x(), s.size.y()));
      break;
    case ShapeType::Plane:
      // A slab 1 km wide below the plane instead of Bullet's infinite plane, whose unbounded box
      // would pair it with every collider in the broad phase.
      shape = std::make_unique<btBoxShape>(btVector3(500, 500, 0.5));
      break;
    case ShapeType::Ellipsoid:
      shape = std::make_unique<EllipsoidShape>(bt(s.size));
      break;
    case ShapeType::Mesh: {
      auto hull = std::make_unique<btConvexHullShape>();
      for (const Vec3& v : s.mesh->vertices) hull->addPoint(bt(v.cwiseProduct(s.size)), false);
      hull->recalcLocalAabb();
      hull->optimizeConvexHull();
      shape = std::move(hull);
      break;
    }
  }
  if (!shape) throw std::invalid_argument("bullet: " + owner + ": unsupported shape");
  shape->setMargin(kMargin);
  shapes_.push_back(std::move(shape));
  return shapes_.back().get();
}

// One shape as it is when it sits at the Bullet frame; else a compound of all.
btCollisionShape* BulletWorld::make_owner_shape(const Gathered& g, const Pose& principal, const std::string& owner) {
  if (g.shapes.empty()) return nullptr;
  if (g.mixed_softness)
    throw std::invalid_argument("bullet: " + owner + ": shapes of different contact softness in one rigid part are not "
                                "supported (Bullet takes one per collision object)");
  const Pose to_bullet = principal.inverse();
  if (g.shapes.size() == 1 && g.shapes[0].first->type != ShapeType::Plane) {
    const Pose local = to_bullet * g.shapes[0].second;
    if (local.position.norm() < 1e-12 && local.orientation.angularDistance(Quat::Identity()) < 1e-12)
      return make_shape(*g.shapes[0].first, owner);
  }
  auto compound = std::make_unique<btCompoundShape>(false, static_cast<int>(g.shapes.size()));
  for (const auto& [shape, pose] : g.shapes) {
    Pose local = to_bullet * pose;
    if (shape->type == ShapeType::Plane) local = local * Pose{Vec3(0, 0, -0.5), Quat::Identity()};
    compound->addChildShape(bt(local), make_shape(*shape, owner));
  }
  compound->setMargin(kMargin);
  shapes_.push_back(std::move(compound));
  return shapes_.back().get();
}

void BulletWorld::configure_object(btCollisionObject* o, const Material& m, FrameRef ref) {
  // Torsional and rolling friction act only with the contact dimensions that carry them; with the
  // max-combine, a contact gets them when either side has them (MuJoCo takes the larger condim).
  o->setFriction(m.sliding_friction);
  o->setSpinningFriction(m.contact_dims >= 4 ? m.torsional_friction : 0.0);
  o->setRollingFriction(m.contact_dims >= 6 ? m.rolling_friction : 0.0);
  o->setRestitution(m.restitution);
  o->setActivationState(DISABLE_DEACTIVATION);
  o->setUserIndex((ref.kind == FrameRef::Kind::Body ? (1 << 20) : 0) + ref.owner);
  o->setUserIndex2(ref.link);
  o->setCollisionFlags(o->getCollisionFlags() | btCollisionObject::CF_CUSTOM_MATERIAL_CALLBACK);  // contact_added
  collider_softness_[o] = m.softness;
}

void BulletWorld::build_articulation(int index) {
  const Articulation& desc = scene_.articulations[index];
  ArticulationData a;
  const std::size_t n = desc.links.size();
  a.owner.assign(n, -1);
  a.in_owner.assign(n, Pose{});
  // Fixed links merge into the nearest moving ancestor (or the base).
  std::vector<int> bullet_of_owner_desc;  // Bullet link -> description link of the owner
  for (std::size_t i = 1; i < n; ++i) {
    const Link& l = desc.links[i];
    if (l.joint.type == JointType::Fixed) {
      a.owner[i] = a.owner[l.parent];
      a.in_owner[i] = a.in_owner[l.parent] * l.joint.origin;
    } else {
      a.owner[i] = static_cast<int>(a.moving.size());
      a.moving.push_back(static_cast<int>(i));
    }
  }
  const int num_links = static_cast<int>(a.moving.size());
  std::vector<Gathered> gathered(num_links + 1);
  for (std::size_t i = 0; i < n; ++i) {
    Gathered& g = gathered[a.owner[i] + 1];
    g.mass.add(desc.links[i].inertial, a.in_owner[i]);
    g.add_shapes(desc.links[i].collision, a.in_owner[i]);
  }
  // A revolute joint's armature becomes inertia about its axis, on its link: the joint's own
  // inertia gains exactly a (as in MuJoCo); ancestors whose axes are not parallel see some of it too.
  // That keeps such joints out of the solver: with a >= dt c / 0.2 their damping is applied
  // explicitly and stays stable.
  for (std::size_t i = 1; i < n; ++i) {
    const Joint& j = desc.links[i].joint;
    if (!folds_armature(j, scene_.timestep)) continue;
    const Vec3 axis = j.axis.normalized();  // in the link's own frame, which a moving link owns
    gathered[a.owner[i] + 1].mass.inertia += j.armature * axis * axis.transpose();
  }

  a.principal.resize(num_links + 1);
  std::vector<Vec3> moments(num_links + 1, Vec3::Zero());
  for (int b = 0; b <= num_links; ++b) {
    const bool base = b == 0;
    if (base && desc.fixed_base) continue;  // a fixed base keeps its own frame and no mass
    const std::string name = desc.name + " link '" + desc.links[base ? 0 : a.moving[b - 1]].name + "'";
    if (gathered[b].mass.mass <= 0)
      throw std::invalid_argument("bullet: " + name + ": a moving link needs a positive mass");
    std::tie(a.principal[b], moments[b]) = gathered[b].mass.principal();
  }

  const double base_mass = desc.fixed_base ? 0.0 : gathered[0].mass.mass;
  a.body = std::make_unique<btMultiBody>(num_links, base_mass, bt(moments[0]), desc.fixed_base, false);
  a.body->setBaseWorldTransform(bt(desc.base_pose * a.principal[0]));
  for (int b = 1; b <= num_links; ++b) {
    const int li = a.moving[b - 1];
    const Link& l = desc.links[li];
    const int parent_bullet = a.owner[l.parent];
    const Pose& parent_principal = a.principal[parent_bullet + 1];
    const Pose& principal = a.principal[b];
    const Pose joint_in_parent = a.in_owner[l.parent] * l.joint.origin;  // in the parent owner's frame
    const Quat this_in_parent = parent_principal.orientation.conjugate() * joint_in_parent.orientation *
                                principal.orientation;
    const btQuaternion rot_parent_to_this = bt(this_in_parent.conjugate());
    const btVector3 axis = bt(principal.orientation.conjugate() * l.joint.axis.normalized());
    const btVector3 parent_com_to_pivot = bt(parent_principal.inverse().apply(joint_in_parent.position));
    const btVector3 pivot_to_com = bt(principal.orientation.conjugate() * principal.position);
    const double mass = gathered[b].mass.mass;
    if (l.joint.type == JointType::Revolute)
      a.body->setupRevolute(b - 1, mass, bt(moments[b]), parent_bullet, rot_parent_to_this, axis,
                            parent_com_to_pivot, pivot_to_com, true);
    else
      a.body->setupPrismatic(b - 1, mass, bt(moments[b]), parent_bullet, rot_parent_to_this, axis,
                             parent_com_to_pivot, pivot_to_com, true);
  }
  a.body->finalizeMultiDof();
  a.body->setHasSelfCollision(desc.self_collision);
  a.body->setCanSleep(false);
  a.body->setLinearDamping(0);
  a.body->setAngularDamping(0);
  a.body->setMaxCoordinateVelocity(1e3);
  a.body->setUseGyroTerm(true);
  world_->addMultiBody(a.body.get());

  for (int b = 0; b <= num_links; ++b) {
    const int desc_link = b == 0 ? 0 : a.moving[b - 1];
    const std::string name = desc.name + " link '" + desc.links[desc_link].name + "'";
    btCollisionShape* shape = make_owner_shape(gathered[b], a.principal[b], name);
    if (!shape) continue;
    auto collider = std::make_unique<btMultiBodyLinkCollider>(a.body.get(), b - 1);
    collider->setCollisionShape(shape);
    configure_object(collider.get(), gathered[b].material, FrameRef::of_link(index, desc_link));
    const bool is_static = b == 0 && desc.fixed_base;
    const int group = is_static ? btBroadphaseProxy::StaticFilter : btBroadphaseProxy::DefaultFilter;
    const int mask = is_static ? btBroadphaseProxy::AllFilter ^ btBroadphaseProxy::StaticFilter
                               : btBroadphaseProxy::AllFilter;
    if (is_static) collider->setCollisionFlags(collider->getCollisionFlags() | btCollisionObject::CF_STATIC_OBJECT);
    world_->addCollisionObject(collider.get(), group, mask);
    if (b == 0)
      a.body->setBaseCollider(collider.get());
    else
      a.body->getLink(b - 1).m_collider = collider.get();
    a.colliders.push_back(std::move(collider));
  }

  if (a.colliders.empty())
    throw std::invalid_argument("bullet: articulation '" + desc.name +
                                "': needs at least one collision shape (Bullet solves joint rows per collision island)");
  std::vector<JointDrivesConstraint::Joint> driven;
  for (int b = 1; b <= num_links; ++b) {
    const Joint& j = desc.links[a.moving[b - 1]].joint;
    if (folds_armature(j, scene_.timestep)) {
      if (j.damping > 0 || j.friction_loss > 0) {
        const MassProperties& own = gathered[b].mass;  // in the link frame, the joint at its origin
        const Vec3 axis = j.axis.normalized();
        const double inertia = axis.dot(own.inertia * axis) + own.mass * axis.cross(own.com).squaredNorm();
        explicit_passive_.push_back({index, b - 1, j.damping, j.friction_loss, inertia});
      }
      if (j.limits) driven.push_back({b - 1, 0.0, 0.0, 0.0, j.limits, j.limit_softness});
    } else if (j.damping > 0 || j.armature > 0 || j.friction_loss > 0 || j.limits) {
      driven.push_back({b - 1, j.damping, j.armature, j.friction_loss, j.limits, j.limit_softness});
    }
    a.body->setJointPos(b - 1, j.initial_position);
  }
  if (!driven.empty()) {
    auto drives = std::make_unique<JointDrivesConstraint>(a.body.get(), std::move(driven));
    world_->addMultiBodyConstraint(drives.get());
    step_start_rows_.push_back(drives.get());
    a.constraints.push_back(std::move(drives));
  }
  std::vector<bullet::TendonLimitsConstraint::Tendon> tendons;
  for (const FixedTendon& t : scene_.tendons) {
    if (t.articulation != index) continue;
    bullet::TendonLimitsConstraint::Tendon tendon{{}, t.range, t.softness};
    for (const FixedTendon::Term& term : t.terms) tendon.terms.emplace_back(a.owner[term.link], term.coef);
    tendons.push_back(std::move(tendon));
  }
  if (!tendons.empty()) {
    auto limits = std::make_unique<bullet::TendonLimitsConstraint>(a.body.get(), std::move(tendons));
    world_->addMultiBodyConstraint(limits.get());
    step_start_rows_.push_back(limits.get());
    a.constraints.push_back(std::move(limits));
  }
  articulations_.push_back(std::move(a));
  update_kinematics(index);
}

void BulletWorld::build_body(int index) {
  const Body& desc = scene_.bodies[index];
  Gathered g;
  g.add_shapes(desc.collision, Pose{});
  BodyData data;
  Vec3 moments = Vec3::Zero();
  double mass = 0;
  if (!desc.is_static) {
    g.mass.add(desc.inertial, Pose{});
    std::tie(data.principal, moments) = g.mass.principal();
    mass = g.mass.mass;
  }
  btCollisionShape* shape = make_owner_shape(g, data.principal, "body '" + desc.name + "'");
  if (!shape) {
    if (!desc.is_static) throw std::invalid_argument("bullet: body '" + desc.name + "': a moving body needs a collision shape");
    shapes_.push_back(std::make_unique<btCompoundShape>());  // a static marker: nothing to touch
    shape = shapes_.back().get();
  }
  btRigidBody::btRigidBodyConstructionInfo info(mass, nullptr, shape, bt(moments));
  info.m_startWorldTransform = bt(desc.pose * data.principal);
  data.body = std::make_unique<btRigidBody>(info);
  configure_object(data.body.get(), g.material, FrameRef::of_body(index));
  if (!desc.is_static) {
    // Viscous damping c becomes Bullet's per-second velocity fraction: v *= (1 - d)^dt = exp(-c/m dt).
    const double lin = 1 - std::exp(-desc.linear_damping / mass);
    const double ang = 1 - std::exp(-desc.angular_damping / moments.mean());
    data.body->setDamping(lin, ang);
    data.body->setSleepingThresholds(0, 0);
  }
  world_->addRigidBody(data.body.get());
  if (desc.collision.empty()) data.body->setCollisionFlags(data.body->getCollisionFlags() | btCollisionObject::CF_NO_CONTACT_RESPONSE);
  bodies_.push_back(std::move(data));
}

int BulletWorld::bullet_link(int articulation, int link, const char* what) const {
  if (articulation < 0 || articulation >= static_cast<int>(articulations_.size()))
    throw std::out_of_range(std::string("bullet: ") + what + ": no articulation " + std::to_string(articulation));
  const auto& a = articulations_[articulation];
  if (link < 0 || link >= static_cast<int>(a.owner.size()))
    throw std::out_of_range(std::string("bullet: ") + what + ": no link " + std::to_string(link));
  return a.owner[link];
}

void BulletWorld::update_kinematics(int articulation) {
  btMultiBody* body = articulations_[articulation].body.get();
  scratch_q_.resize(body->getNumLinks() + 1);
  scratch_v_.resize(body->getNumLinks() + 1);
  body->forwardKinematics(scratch_q_, scratch_v_);
  body->updateCollisionObjectWorldTransforms(scratch_q_, scratch_v_);
}

void BulletWorld::drop_contact_caches() {
  // Warm-start impulses of our rows are contact-cache-like state too.
  for (auto& a : articulations_)
    for (auto& c : a.constraints)
      for (int r = 0; r < c->getNumRows(); ++r) c->internalSetAppliedImpulse(r, 0);
  btOverlappingPairCache* cache = world_->getPairCache();
  btBroadphasePairArray& pairs = cache->getOverlappingPairArray();
  while (pairs.size() > 0) {
    btBroadphasePair& last = pairs[pairs.size() - 1];
    cache->removeOverlappingPair(last.m_pProxy0, last.m_pProxy1, dispatcher_.get());
  }
}

void BulletWorld::step(int n) {
  drop_contact_caches();
  contacts_stale_ = false;
  for (int k = 0; k < n; ++k) {
    for (std::size_t s = 0; s < scene_.servos.size(); ++s) {
      const PositionServo& servo = scene_.servos[s];
      btMultiBody* body = articulations_[servo.articulation].body.get();
      const int link = articulations_[servo.articulation].owner[servo.link];
      double force = servo.kp * (controls_[s] - body->getJointPos(link)) - servo.kv * body->getJointVel(link);
      if (servo.force_range) force = std::clamp(force, (*servo.force_range)[0], (*servo.force_range)[1]);
      body->addJointTorque(link, force);
    }
    for (const ExplicitPassive& p : explicit_passive_) {
      btMultiBody* body = articulations_[p.articulation].body.get();
      const double v = body->getJointVel(p.link);
      // Dry friction as a torque (a solver row per joint would cost a pass over the tree each): at
      // most the friction loss, and with the damping no more than stops the link's own inertia
      // within the step, so it holds a load below the friction loss to a creep of one step's gain.
      const double stopping = std::max(0.0, p.own_inertia / scene_.timestep - p.damping) * std::abs(v);
      const double friction = std::copysign(std::min(p.friction_loss, stopping), v);
      body->addJointTorque(p.link, -p.damping * v - friction);
    }
    for (bullet::StepStartRows* rows : step_start_rows_) rows->capture_start_velocities();
    world_->stepSimulation(scene_.timestep, 0, scene_.timestep);
    time_ += scene_.timestep;
  }
  // Link frames as restore() computes them, so reads after a step and after a restore agree to the bit.
  for (std::size_t a = 0; a < articulations_.size(); ++a) update_kinematics(static_cast<int>(a));
}

void BulletWorld::set_servo_control(int servo, double control) {
  const PositionServo& s = scene_.servos.at(servo);
  controls_[servo] = std::clamp(control, s.control_range[0], s.control_range[1]);
}

void BulletWorld::set_weld_target(int weld, const Pose& target) {
  weld_targets_.at(weld) = target;
  welds_[weld]->set_target(bt(target.position), bt(target.orientation.normalized()));
}

Pose BulletWorld::frame_pose(const FrameRef& f) const {
  if (f.kind == FrameRef::Kind::Body) {
    const BodyData& b = bodies_.at(f.owner);
    return eig(b.body->getCenterOfMassTransform()) * b.principal.inverse();
  }
  const int owner = bullet_link(f.owner, f.link, "frame_pose");
  const ArticulationData& a = articulations_[f.owner];
  const btTransform t = owner < 0 ? a.body->getBaseWorldTransform() : a.body->getLink(owner).m_cachedWorldTransform;
  return eig(t) * a.principal[owner + 1].inverse() * a.in_owner[f.link];
}

Twist BulletWorld::frame_velocity(const FrameRef& f, const Vec3& offset) const {
  const Pose pose = frame_pose(f);
  const Vec3 point = pose.apply(offset);
  Vec3 omega, v_com, com;
  if (f.kind == FrameRef::Kind::Body) {
    const btRigidBody& b = *bodies_.at(f.owner).body;
    omega = eig(b.getAngularVelocity());
    v_com = eig(b.getLinearVelocity());
    com = eig(b.getCenterOfMassPosition());
  } else {
    const ArticulationData& a = articulations_[f.owner];
    const int owner = a.owner[f.link];
    a.body->compTreeLinkVelocities(scratch_omega_.data(), scratch_vel_.data());
    const btTransform t = owner < 0 ? a.body->getBaseWorldTransform() : a.body->getLink(owner).m_cachedWorldTransform;
    // compTreeLinkVelocities reports each link's velocities in the link's own frame.
    omega = eig(t.getBasis() * scratch_omega_[owner + 1]);
    v_com = eig(t.getBasis() * scratch_vel_[owner + 1]);
    com = eig(t.getOrigin());
  }
  return {v_com + omega.cross(point - com), omega};
}

double BulletWorld::joint_position(int articulation, int link) const {
  const int owner = bullet_link(articulation, link, "joint_position");
  if (owner < 0 || articulations_[articulation].moving[owner] != link)
    throw std::invalid_argument("bullet: joint_position: link " + std::to_string(link) + " has no moving joint");
  return articulations_[articulation].body->getJointPos(owner);
}

double BulletWorld::joint_velocity(int articulation, int link) const {
  const int owner = bullet_link(articulation, link, "joint_velocity");
  if (owner < 0 || articulations_[articulation].moving[owner] != link)
    throw std::invalid_argument("bullet: joint_velocity: link " + std::to_string(link) + " has no moving joint");
  return articulations_[articulation].body->getJointVel(owner);
}

std::vector<Contact> BulletWorld::contacts() const {
  if (contacts_stale_) {
    // Collision detection alone: it fills the contact cache, which the next step() drops anyway.
    world_->performDiscreteCollisionDetection();
    contacts_stale_ = false;
  }
  std::vector<Contact> out;
  for (int m = 0; m < dispatcher_->getNumManifolds(); ++m) {
    const btPersistentManifold* manifold = dispatcher_->getManifoldByIndexInternal(m);
    for (int p = 0; p < manifold->getNumContacts(); ++p) {
      const btManifoldPoint& pt = manifold->getContactPoint(p);
      if (pt.getDistance() > kMargin) continue;
      out.push_back({PairFilter::decode(manifold->getBody0()), PairFilter::decode(manifold->getBody1()), eig(pt.getPositionWorldOnB()),
                     eig(pt.m_normalWorldOnB), pt.getDistance(), pt.getAppliedImpulse()});
    }
  }
  return out;
}

void BulletWorld::set_joint_state(int articulation, int link, double position, double velocity) {
  const int owner = bullet_link(articulation, link, "set_joint_state");
  ArticulationData& a = articulations_[articulation];
  if (owner < 0 || a.moving[owner] != link)
    throw std::invalid_argument("bullet: set_joint_state: link " + std::to_string(link) + " has no moving joint");
  a.body->setJointPos(owner, position);
  a.body->setJointVel(owner, velocity);
  update_kinematics(articulation);
  contacts_stale_ = true;
}

void BulletWorld::set_body_state(int body, const Pose& pose, const Twist& velocity) {
  BodyData& b = bodies_.at(body);
  const btTransform t = bt(pose * b.principal);
  b.body->setCenterOfMassTransform(t);
  b.body->setInterpolationWorldTransform(t);
  b.body->setLinearVelocity(bt(velocity.linear));
  b.body->setAngularVelocity(bt(velocity.angular));
  b.body->setInterpolationLinearVelocity(bt(velocity.linear));
  b.body->setInterpolationAngularVelocity(bt(velocity.angular));
  b.body->clearForces();
  b.body->updateInertiaTensor();
  contacts_stale_ = true;
}

std::size_t BulletWorld::state_size() const {
  std::size_t n = 0;
  for (const auto& a : articulations_) n += 13 + 2 * a.body->getNumLinks();
  n += 18 * bodies_.size() + controls_.size() + 7 * weld_targets_.size();
  return n;
}

State BulletWorld::save() const {
  // Orientations are saved in the form Bullet keeps them (a multibody's base quaternion, a rigid
  // body's basis matrix): converting between the two forms is not exact to the bit.
  State s;
  s.time = time_;
  s.values.reserve(state_size());
  auto put3 = [&](const btVector3& v) { s.values.insert(s.values.end(), {v.x(), v.y(), v.z()}); };
  auto put_quat = [&](const btQuaternion& q) { s.values.insert(s.values.end(), {q.x(), q.y(), q.z(), q.w()}); };
  for (const auto& a : articulations_) {
    put3(a.body->getBasePos());
    put_quat(a.body->getWorldToBaseRot());
    put3(a.body->getBaseOmega());
    put3(a.body->getBaseVel());
    for (int j = 0; j < a.body->getNumLinks(); ++j) {
      s.values.push_back(a.body->getJointPos(j));
      s.values.push_back(a.body->getJointVel(j));
    }
  }
  for (const auto& b : bodies_) {
    const btTransform& t = b.body->getCenterOfMassTransform();
    put3(t.getOrigin());
    for (int r = 0; r < 3; ++r) put3(t.getBasis()[r]);
    put3(b.body->getLinearVelocity());
    put3(b.body->getAngularVelocity());
  }
  s.values.insert(s.values.end(), controls_.begin(), controls_.end());
  for (const Pose& p : weld_targets_) {
    s.values.insert(s.values.end(), {p.position.x(), p.position.y(), p.position.z()});
    s.values.insert(s.values.end(), {p.orientation.w(), p.orientation.x(), p.orientation.y(), p.orientation.z()});
  }
  return s;
}

void BulletWorld::restore(const State& s) {
  if (s.values.size() != state_size())
    throw std::invalid_argument("bullet: restore: the state has " + std::to_string(s.values.size()) +
                                " values, this scene needs " + std::to_string(state_size()));
  std::size_t i = 0;
  auto get3 = [&] {
    const btVector3 v(s.values[i], s.values[i + 1], s.values[i + 2]);
    i += 3;
    return v;
  };
  auto get_quat = [&] {
    const btQuaternion q(s.values[i], s.values[i + 1], s.values[i + 2], s.values[i + 3]);
    i += 4;
    return q;
  };
  for (std::size_t k = 0; k < articulations_.size(); ++k) {
    btMultiBody* body = articulations_[k].body.get();
    body->setBasePos(get3());
    body->setWorldToBaseRot(get_quat());
    body->setBaseOmega(get3());
    body->setBaseVel(get3());
    for (int j = 0; j < body->getNumLinks(); ++j) {
      body->setJointPos(j, s.values[i++]);
      body->setJointVel(j, s.values[i++]);
    }
    body->clearForcesAndTorques();
    update_kinematics(static_cast<int>(k));
  }
  for (auto& b : bodies_) {
    btTransform t;
    t.setOrigin(get3());
    const btVector3 r0 = get3(), r1 = get3(), r2 = get3();
    t.setBasis(btMatrix3x3(r0.x(), r0.y(), r0.z(), r1.x(), r1.y(), r1.z(), r2.x(), r2.y(), r2.z()));
    b.body->setCenterOfMassTransform(t);
    b.body->setInterpolationWorldTransform(t);
    b.body->setLinearVelocity(get3());
    b.body->setAngularVelocity(get3());
    b.body->setInterpolationLinearVelocity(b.body->getLinearVelocity());
    b.body->setInterpolationAngularVelocity(b.body->getAngularVelocity());
    b.body->clearForces();
    b.body->updateInertiaTensor();
  }
  for (double& c : controls_) c = s.values[i++];
  for (std::size_t w = 0; w < weld_targets_.size(); ++w) {
    Pose p;
    p.position = Vec3(s.values[i], s.values[i + 1], s.values[i + 2]);
    p.orientation = Quat(s.values[i + 3], s.values[i + 4], s.values[i + 5], s.values[i + 6]);
    i += 7;
    set_weld_target(static_cast<int>(w), p);
  }
  time_ = s.time;
  drop_contact_caches();
  contacts_stale_ = true;
}

}  // namespace

std::unique_ptr<World> make_bullet_world(const Scene& scene) { return std::make_unique<BulletWorld>(scene); }

#ifdef GOALBENCH_BULLET_F32
// The plugin's entry point, found with dlsym by load_plugin_world().
extern "C" __attribute__((visibility("default"))) World* goalbench_make_world(const Scene* scene) {
  return new BulletWorld(*scene);
}
#endif

}  // namespace goalbench::physics
