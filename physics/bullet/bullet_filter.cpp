// The Bullet backend's contact rules: which colliders meet (a pair filter decided once per world,
// a dispatcher and a broad phase that ask it), and how their contacts behave: MuJoCo's friction
// combination through Bullet's global contact callbacks, and either Bullet's law (a CFM and the
// pyramid per point, set in contact_added) or MuJoCo's (the pair's softness, inverse weights and
// point count, which the solver asks the filter for: ContactLaws).
#include "bullet_world_impl.hpp"

#include <BulletCollision/BroadphaseCollision/btSimpleBroadphase.h>
#include <BulletCollision/CollisionDispatch/btCollisionObjectWrapper.h>
#include <BulletCollision/CollisionDispatch/btManifoldResult.h>
#include <BulletCollision/CollisionShapes/btCompoundShape.h>
#include <BulletCollision/NarrowPhaseCollision/btPersistentManifold.h>

#include <cmath>
#include <stdexcept>

namespace goalbench::physics::bullet {
namespace {

// Bullet's law (ContactLaw::Bullet, pybullet's scenes): a contact's rows get a CFM from its
// softness. Bullet regularises impulses by a CFM where MuJoCo regularises accelerations against a
// diagonal approximation of the inverse inertia, so the CFM follows MuJoCo's compliance
// (1 - d) / d with one constant, measured once on the Fetch gripper pressed on the table. Such a CFM
// is absolute: light parts meet stiffer contacts than MuJoCo's, heavy ones softer. MuJoCo's law
// (contact_solver_soft.cpp) has none of this.
constexpr double kContactCfmPerCompliance = 0.0086;
double contact_cfm(const ContactSoftness& c) {
  const double d = c.impedance_max;
  const double scale = c.time_constant * c.damping_ratio / 0.02;
  return kContactCfmPerCompliance * (1 - d) / d * scale * scale;
}

// A world's contact rules, which every collider reaches through its user pointer. Pairs the
// description excludes, and static-with-static, never reach the narrow phase; links of one multibody
// meet only where the description pairs them or the multibody self-collides. It also keeps each
// collider's contact softness and inverse weight and the scene's contact law and friction cone, for
// contact_added and the solver.
class PairFilter final : public btOverlapFilterCallback, public ContactLaws {
 public:
  struct Pair {
    const btCollisionObject* a;
    const btCollisionObject* b;
    bool frictionless = false;
  };
  // `colliders` are every collision object of the world; each gets its place in the pair table.
  PairFilter(std::vector<Pair> excluded, std::vector<Pair> included,
             std::unordered_map<const btCollisionObject*, ContactSoftness> softness,
             std::unordered_map<const btCollisionObject*, double> weight,
             std::unordered_map<const btCollisionShape*, ShapeType> shape_types, ContactLaw law, bool pyramidal,
             const std::vector<btCollisionObject*>& colliders)
      : excluded_(std::move(excluded)), included_(std::move(included)), softness_(std::move(softness)),
        weight_(std::move(weight)), shape_types_(std::move(shape_types)), law_(law), pyramidal_(pyramidal),
        count_(colliders.size()),
        collides_(count_ * count_), paired_(count_ * count_) {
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
  bool pyramidal() const override { return pyramidal_; }
  bool mujoco_law() const { return law_ == ContactLaw::MuJoCo; }
  std::optional<SoftContact> soft(const btCollisionObject* a, const btCollisionObject* b) const override {
    if (law_ != ContactLaw::MuJoCo) return std::nullopt;
    return SoftContact{mix(softness_.at(a), softness_.at(b)), weight_.at(a) + weight_.at(b)};
  }

  int mujoco_points(const btPersistentManifold& manifold) const override {
    if (manifold.getNumContacts() == 0) return 0;
    const btManifoldPoint& p = manifold.getContactPoint(0);
    return mujoco_contacts(shape_type(manifold.getBody0(), p.m_index0), shape_type(manifold.getBody1(), p.m_index1));
  }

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
  // The description's type of the shape a point of `o` lies on: `index` picks a compound's child.
  std::optional<ShapeType> shape_type(const btCollisionObject* o, int index) const {
    const btCollisionShape* shape = o->getCollisionShape();
    if (shape->isCompound()) {
      const auto* compound = static_cast<const btCompoundShape*>(shape);
      if (index < 0 || index >= compound->getNumChildShapes()) return std::nullopt;
      shape = compound->getChildShape(index);
    }
    const auto found = shape_types_.find(shape);
    return found == shape_types_.end() ? std::nullopt : std::optional<ShapeType>(found->second);
  }
  // MuJoCo's mjCOLLISIONFUNC table (engine_collision_driver.c) and what its colliders return at
  // most (engine_collision_primitive.c, engine_collision_box.c; mjc_Convex, MPR, returns one),
  // capped at the four points of Bullet's manifold.
  static int mujoco_contacts(std::optional<ShapeType> a, std::optional<ShapeType> b) {
    if (!a || !b) return 1;
    if (*b == ShapeType::Plane) std::swap(a, b);
    if (*a == ShapeType::Plane) {
      switch (*b) {
        case ShapeType::Sphere: case ShapeType::Ellipsoid: return 1;
        case ShapeType::Capsule: return 2;
        default: return 4;  // cylinder, box, mesh (mjc_PlaneConvex takes a mesh's vertices)
      }
    }
    const auto is = [&](ShapeType x, ShapeType y) { return (*a == x && *b == y) || (*a == y && *b == x); };
    if (is(ShapeType::Capsule, ShapeType::Capsule) || is(ShapeType::Capsule, ShapeType::Box)) return 2;
    if (is(ShapeType::Box, ShapeType::Box)) return 4;
    return 1;
  }

  std::unordered_map<const btCollisionObject*, double> weight_;
  std::unordered_map<const btCollisionShape*, ShapeType> shape_types_;
  ContactLaw law_;
  bool pyramidal_;
  std::size_t count_;
  std::vector<char> collides_, paired_;  // count_ x count_, by user index 3
};

// Every collider's user pointer is its world's filter (none until the world installs it).
const PairFilter* filter_of(const btCollisionObject* o) { return static_cast<const PairFilter*>(o->getUserPointer()); }
bool frictionless_pair(const btCollisionObject* a, const btCollisionObject* b) {
  const PairFilter* filter = filter_of(a);
  return filter != nullptr && filter->frictionless(a, b);
}
const ContactSoftness& softness_of(const btCollisionObject* o) { return filter_of(o)->softness(o); }
bool pyramidal_world(const btCollisionObject* o) { return filter_of(o)->pyramidal(); }
bool mujoco_law_world(const btCollisionObject* o) { return filter_of(o)->mujoco_law(); }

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

bool is_link(const btCollisionObject* o) { return btMultiBodyLinkCollider::upcast(o) != nullptr; }

// Under Bullet's law every new contact point takes the CFM of its pair's softness (MuJoCo's law
// sets up its rows in the solver). MuJoCo's pyramidal cone bounds the sliding friction by
// |f . t1| + |f . t2| <= mu N, with t1, t2 the tangent axes of MuJoCo's contact frame
// (mju_makeFrame: t1 from world y, or from z when the normal is near y; t2 = n x t1). Two friction
// rows along (t1 +- t2) / sqrt(2), each bounded by mu N / sqrt(2), bound exactly that square.
// Bullet's multibody solver sets its own directions on link contacts (a circular cone), so under
// Bullet's law only contacts between bodies of a pyramidal scene take it.
bool contact_added(btManifoldPoint& cp, const btCollisionObjectWrapper* aw, int, int, const btCollisionObjectWrapper* bw,
                   int, int) {
  const btCollisionObject* a = aw->getCollisionObject();
  const btCollisionObject* b = bw->getCollisionObject();
  if (mujoco_law_world(a)) return true;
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

// Bullet's dispatcher asks each multibody link whether it collides with another link of its own
// multibody (only with self-collision on); a described pair collides regardless.
class PairDispatcher final : public btCollisionDispatcher {
 public:
  using btCollisionDispatcher::btCollisionDispatcher;
  bool needsCollision(const btCollisionObject* a, const btCollisionObject* b) override {
    if (const auto* la = btMultiBodyLinkCollider::upcast(a))
      if (const auto* lb = btMultiBodyLinkCollider::upcast(b))
        if (la->m_multiBody == lb->m_multiBody) {
          const PairFilter* filter = filter_of(a);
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


void install_contact_callbacks() {
  gCalculateCombinedFrictionCallback = &larger_friction;
  gCalculateCombinedRollingFrictionCallback = &larger_rolling;
  gCalculateCombinedSpinningFrictionCallback = &larger_spinning;
  gContactAddedCallback = &contact_added;  // every collider asks for it: see configure_object
}

std::unique_ptr<btCollisionDispatcher> make_pair_dispatcher(btCollisionConfiguration* configuration) {
  return std::make_unique<PairDispatcher>(configuration);
}

std::unique_ptr<btBroadphaseInterface> make_filtered_broadphase() { return std::make_unique<FilteredBroadphase>(); }

void BulletWorld::install_pair_filter() {
  // A link's collisions are its moving owner's collider's; a link or body without shapes has none.
  auto collider_of = [&](const FrameRef& f) -> const btCollisionObject* {
    if (f.kind == FrameRef::Kind::Body) return bodies_.at(f.owner).body.get();
    const int owner = bullet_link(f.owner, f.link, "contact pair");
    const FrameRef carrier = FrameRef::of_link(f.owner, owner < 0 ? 0 : articulations_[f.owner].moving[owner]);
    for (const auto& c : articulations_[f.owner].colliders)
      if (collider_frame(c.get()) == carrier) return c.get();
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
    if (is_link(x) && scene_.contact_law == ContactLaw::Bullet)
      for (const auto& [y, sy] : collider_softness_)
        if (y != x) link_friction_cfm = std::max(link_friction_cfm, contact_cfm(mix(sx, sy)));
  world_->getSolverInfo().m_frictionCFM = link_friction_cfm;
  std::vector<btCollisionObject*> colliders;
  for (auto& a : articulations_)
    for (auto& c : a.colliders) colliders.push_back(c.get());
  for (auto& b : bodies_) colliders.push_back(b.body.get());
  auto filter = std::make_unique<PairFilter>(std::move(excluded), std::move(included), std::move(collider_softness_),
                                             std::move(collider_weight_), std::move(shape_types_), scene_.contact_law,
                                             scene_.friction_cone == FrictionCone::Pyramidal, colliders);
  solver_->set_contact_laws(filter.get());
  world_->getPairCache()->setOverlapFilterCallback(filter.get());
  for (btCollisionObject* c : colliders) c->setUserPointer(filter.get());
  filter_ = std::move(filter);
}

}  // namespace
}  // namespace goalbench::physics::bullet
